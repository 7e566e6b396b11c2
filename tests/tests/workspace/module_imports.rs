//! No two files of a crate import each other (issue 11: each module depends only on what sits
//! below it). A file's imports are the module paths it names outside its unit tests:
//! `crate::a::b`, `super::a`, `self::a`, the items of `use crate::{a, b}` groups, and in a
//! `mod.rs`/`lib.rs` its child modules by bare name (`child::item`). Two files that name each
//! other, `super::` included, fail here with both names.

use std::collections::{BTreeMap, BTreeSet};
use std::path::{Path, PathBuf};

/// The crates checked, as source directories relative to the workspace root.
const CRATES: [&str; 2] = ["ep-cli/src", "ep-systems/src"];

type Module = Vec<String>;

fn rust_files(dir: &Path, out: &mut Vec<PathBuf>) {
    for entry in std::fs::read_dir(dir).expect("a source directory") {
        let path = entry.expect("a directory entry").path();
        if path.is_dir() {
            rust_files(&path, out);
        } else if path.extension().is_some_and(|e| e == "rs") {
            out.push(path);
        }
    }
}

/// The module a file defines: `a/b.rs` and `a/b/mod.rs` are `[a, b]`, `lib.rs` is `[]`.
fn module_of(root: &Path, file: &Path) -> Option<Module> {
    let rel = file.strip_prefix(root).ok()?.with_extension("");
    let mut parts: Module = rel
        .components()
        .map(|c| c.as_os_str().to_string_lossy().into_owned())
        .collect();
    if parts.first().is_some_and(|p| p == "bin") {
        return None;
    }
    if parts
        .last()
        .is_some_and(|p| p == "mod" || p == "lib" || p == "main")
    {
        parts.pop();
    }
    Some(parts)
}

/// The source without its `#[cfg(test)] mod tests` tail and without `//` comments.
fn code(source: &str) -> String {
    let body = source
        .find("#[cfg(test)]\nmod tests")
        .map_or(source, |i| &source[..i]);
    body.lines()
        .map(|l| l.find("//").map_or(l, |i| &l[..i]))
        .collect::<Vec<_>>()
        .join("\n")
}

/// Every `a::b::c` path in `code`, with `a::{b, c::d}` groups expanded to `a::b`, `a::c`.
fn paths(code: &str) -> Vec<Vec<String>> {
    let chars: Vec<char> = code.chars().collect();
    let ident = |i: usize| -> Option<(String, usize)> {
        let start = i;
        let mut j = i;
        while j < chars.len() && (chars[j].is_alphanumeric() || chars[j] == '_') {
            j += 1;
        }
        (j > start).then(|| (chars[start..j].iter().collect(), j))
    };
    let mut out = Vec::new();
    let mut i = 0;
    while i < chars.len() {
        let boundary = i == 0
            || !(chars[i - 1].is_alphanumeric() || chars[i - 1] == '_' || chars[i - 1] == ':');
        let Some((first, mut j)) = ident(i).filter(|_| boundary) else {
            i += 1;
            continue;
        };
        let mut path = vec![first];
        loop {
            if chars.get(j) == Some(&':') && chars.get(j + 1) == Some(&':') {
                if let Some((next, k)) = ident(j + 2) {
                    path.push(next);
                    j = k;
                    continue;
                }
                if chars.get(j + 2) == Some(&'{') {
                    // A group: the first segment of each item.
                    let end = (j + 2..chars.len())
                        .find(|&k| chars[k] == '}')
                        .unwrap_or(chars.len());
                    let group: String = chars[j + 3..end].iter().collect();
                    for item in group.split(',') {
                        let head = item.trim().split("::").next().unwrap_or("").trim();
                        let head = head.split_whitespace().next().unwrap_or("");
                        if !head.is_empty() && head != "self" {
                            let mut p = path.clone();
                            p.push(head.to_string());
                            out.push(p);
                        }
                    }
                    j = end;
                }
            }
            break;
        }
        if path.len() > 1 {
            out.push(path);
        }
        i = j.max(i + 1);
    }
    out
}

/// The file module a path from `module` lands in, if it names one of `modules`.
fn target(module: &Module, path: &[String], modules: &BTreeSet<Module>) -> Option<Module> {
    let mut full: Module = match path[0].as_str() {
        "crate" => Vec::new(),
        "super" | "self" => module.clone(),
        _ => {
            // A child module named without a prefix (only a parent can do that).
            let mut child = module.clone();
            child.push(path[0].clone());
            return modules.contains(&child).then_some(child);
        }
    };
    let mut rest = &path[1..];
    if path[0] != "crate" {
        let mut segs = path.iter();
        while let Some(s) = segs.clone().next() {
            match s.as_str() {
                "super" => {
                    full.pop();
                }
                "self" => {}
                _ => break,
            }
            segs.next();
        }
        rest = &path[path.len() - segs.len()..];
    }
    full.extend(rest.iter().cloned());
    (0..=full.len())
        .rev()
        .map(|k| full[..k].to_vec())
        .find(|m| modules.contains(m))
}

/// Pairs of files of the crate at `src` that import each other.
fn mutual_imports(src: &Path) -> Vec<(String, String)> {
    let mut files = Vec::new();
    rust_files(src, &mut files);
    let modules: BTreeMap<Module, PathBuf> = files
        .into_iter()
        .filter_map(|f| module_of(src, &f).map(|m| (m, f)))
        .collect();
    let names: BTreeSet<Module> = modules.keys().cloned().collect();
    let mut deps: BTreeMap<Module, BTreeSet<Module>> = BTreeMap::new();
    for (module, file) in &modules {
        let text = code(&std::fs::read_to_string(file).expect("a source file"));
        for path in paths(&text) {
            if let Some(t) = target(module, &path, &names).filter(|t| t != module) {
                deps.entry(module.clone()).or_default().insert(t);
            }
        }
    }
    let mut pairs = Vec::new();
    for (a, targets) in &deps {
        for b in targets {
            if a < b && deps.get(b).is_some_and(|back| back.contains(a)) {
                let name = |m: &Module| {
                    if m.is_empty() {
                        "lib".to_string()
                    } else {
                        m.join("/")
                    }
                };
                pairs.push((name(a), name(b)));
            }
        }
    }
    pairs
}

#[test]
fn the_path_reader_sees_every_form_of_import() {
    let found = paths(
        "use super::model::{About, Model};\nuse crate::errors::CliError;\nfn f() { run::integrate(x); super::params::check(); }",
    );
    for want in [
        vec!["super", "model", "About"],
        vec!["super", "model", "Model"],
        vec!["crate", "errors", "CliError"],
        vec!["run", "integrate"],
        vec!["super", "params", "check"],
    ] {
        assert!(
            found.contains(&want.iter().map(|s| s.to_string()).collect()),
            "{want:?} in {found:?}"
        );
    }
    // A pair of files that use each other is found, through `super::` and a parent's bare
    // child name alike.
    let dir = std::env::temp_dir().join(format!("ep-module-imports-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(dir.join("a")).unwrap();
    std::fs::write(dir.join("lib.rs"), "pub mod a;\npub mod b;\nuse b::X;\n").unwrap();
    std::fs::write(dir.join("b.rs"), "use crate::a::Y;\n").unwrap();
    std::fs::write(dir.join("a/mod.rs"), "pub mod c;\npub use c::Z;\n").unwrap();
    std::fs::write(
        dir.join("a/c.rs"),
        "use super::Y;\n#[cfg(test)]\nmod tests {\n    use crate::b::X;\n}\n",
    )
    .unwrap();
    let pairs = mutual_imports(&dir);
    assert_eq!(pairs, [("a".to_string(), "a/c".to_string())], "{pairs:?}");
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn no_two_files_import_each_other() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("..");
    let mut cycles = Vec::new();
    for krate in CRATES {
        for (a, b) in mutual_imports(&root.join(krate)) {
            cycles.push(format!("{krate}: {a} <-> {b}"));
        }
    }
    assert!(
        cycles.is_empty(),
        "files that import each other:\n{}",
        cycles.join("\n")
    );
}
