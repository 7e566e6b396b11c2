//! No circles of imports in any crate of the workspace: each module depends only on what sits
//! below it. Every crate is checked: each member's library and programs (`src/lib.rs`,
//! `src/main.rs`, `src/bin/`), and its tests, benchmarks and examples (`tests/`, `benches/`,
//! `examples/`); a crate's files are those its root reaches through `mod NAME;`.
//!
//! A file's imports are the module paths it names outside its unit tests (`#[cfg(test)] mod
//! NAME { .. }`), comments and string literals: `crate::a::b`, `super::a`, `self::a`, the items
//! of `use crate::{a, b}` groups, and its child modules by bare name (`child::item`). A path
//! lands in the deepest module it names; a name that module brings in with `use` (a re-export
//! such as `pub use system::System;` in `lib.rs`, or a `#[macro_export]` macro at the root) is
//! followed to the file it comes from, so that naming `crate::System` imports `system.rs`, not
//! `lib.rs`. Paths inside an inline `mod NAME { .. }` are read from it. Two checks fail, naming
//! the files and, for each import of the circle, the path that makes it:
//!
//! - a circle of files, of any length, `super::` included: a strongly connected component of
//!   the file-import graph with more than one file;
//! - a circle of folders: at each folder, its units (the folder's own file, each child file,
//!   and each child folder taken whole, with everything below it) import one another in a
//!   circle. Top-level files that import `relativistic/` while a file in `relativistic/`
//!   imports them back are such a circle, though no two files import each other.

use std::collections::{BTreeMap, BTreeSet, VecDeque};
use std::path::{Path, PathBuf};

type Module = Vec<String>;

/// The source files a crate may reach, by path: read from disk, or written out by a unit case.
type Sources = BTreeMap<PathBuf, String>;

/// Which module imports which.
type Graph = BTreeMap<Module, BTreeSet<Module>>;

/// Every `.rs` file under `dir`, read.
fn read_tree(dir: &Path, out: &mut Sources) {
    for entry in std::fs::read_dir(dir).expect("a source directory") {
        let path = entry.expect("a directory entry").path();
        if path.is_dir() {
            if path.file_name().is_some_and(|n| n == "target") {
                continue;
            }
            read_tree(&path, out);
        } else if path.extension().is_some_and(|e| e == "rs") {
            let text = std::fs::read_to_string(&path).expect("a source file");
            out.insert(path, text);
        }
    }
}

/// The source with comments and the contents of string and character literals blanked (line
/// breaks kept), so that neither names a module.
fn without_comments_and_literals(source: &str) -> String {
    let c: Vec<char> = source.chars().collect();
    let mut out = String::with_capacity(source.len());
    let blank = |out: &mut String, ch: char| out.push(if ch == '\n' { '\n' } else { ' ' });
    let mut i = 0;
    while i < c.len() {
        let ident_before = i > 0 && (c[i - 1].is_alphanumeric() || c[i - 1] == '_');
        if c[i] == '/' && c.get(i + 1) == Some(&'/') {
            while i < c.len() && c[i] != '\n' {
                i += 1;
            }
        } else if c[i] == '/' && c.get(i + 1) == Some(&'*') {
            // Block comments nest.
            let mut depth = 0;
            while i < c.len() {
                if c[i] == '/' && c.get(i + 1) == Some(&'*') {
                    depth += 1;
                    blank(&mut out, ' ');
                    blank(&mut out, ' ');
                    i += 2;
                } else if c[i] == '*' && c.get(i + 1) == Some(&'/') {
                    depth -= 1;
                    blank(&mut out, ' ');
                    blank(&mut out, ' ');
                    i += 2;
                    if depth == 0 {
                        break;
                    }
                } else {
                    blank(&mut out, c[i]);
                    i += 1;
                }
            }
        } else if let Some((open, hashes)) = raw_string_at(&c, i).filter(|_| !ident_before) {
            // A raw string: up to the quote followed by as many `#`.
            out.push('"');
            i = open + 1;
            while i < c.len() {
                if c[i] == '"' && c[i + 1..].iter().take_while(|&&h| h == '#').count() >= hashes {
                    i += 1 + hashes;
                    break;
                }
                blank(&mut out, c[i]);
                i += 1;
            }
            out.push('"');
        } else if c[i] == '"' {
            out.push('"');
            i += 1;
            while i < c.len() && c[i] != '"' {
                if c[i] == '\\' {
                    blank(&mut out, c[i]);
                    i += 1;
                }
                if i < c.len() {
                    blank(&mut out, c[i]);
                    i += 1;
                }
            }
            out.push('"');
            i += 1;
        } else if c[i] == '\'' && (c.get(i + 1) == Some(&'\\') || c.get(i + 2) == Some(&'\'')) {
            // A character literal (`'a`, a lifetime, has no closing quote after one character).
            out.push('\'');
            i += 1;
            i += if c.get(i) == Some(&'\\') { 2 } else { 1 };
            while i < c.len() && c[i] != '\'' {
                i += 1;
            }
            out.push('\'');
            i += 1;
        } else {
            out.push(c[i]);
            i += 1;
        }
    }
    out
}

/// A raw string (`r"..."`, `r#"..."#`, `br".."`) starting at `i`: the position of its opening
/// quote and its number of `#`.
fn raw_string_at(c: &[char], i: usize) -> Option<(usize, usize)> {
    let k = match (c.get(i), c.get(i + 1)) {
        (Some('r'), _) => i + 1,
        (Some('b'), Some('r')) => i + 2,
        _ => return None,
    };
    let hashes = c[k..].iter().take_while(|&&h| h == '#').count();
    (c.get(k + hashes) == Some(&'"')).then_some((k + hashes, hashes))
}

/// The position after the whitespace from `i`.
fn skip_space(c: &[char], mut i: usize) -> usize {
    while i < c.len() && c[i].is_whitespace() {
        i += 1;
    }
    i
}

/// The identifier at `i` and the position after it.
fn ident_at(c: &[char], i: usize) -> Option<(String, usize)> {
    let mut j = i;
    while j < c.len() && (c[j].is_alphanumeric() || c[j] == '_') {
        j += 1;
    }
    (j > i).then(|| (c[i..j].iter().collect(), j))
}

/// The position after the bracketed group opening at `i` (`[..]`, `(..)` or `{..}`).
fn after_group(c: &[char], i: usize) -> usize {
    let mut depth = 0usize;
    let mut j = i;
    while j < c.len() {
        match c[j] {
            '[' | '(' | '{' => depth += 1,
            ']' | ')' | '}' => {
                depth -= 1;
                if depth == 0 {
                    return j + 1;
                }
            }
            _ => {}
        }
        j += 1;
    }
    c.len()
}

/// The code of a file, what its imports are read from: without comments, literals and its
/// unit tests (`#[cfg(test)]`, further attributes, then `mod NAME { .. }`).
fn code(source: &str) -> String {
    let mut c: Vec<char> = without_comments_and_literals(source).chars().collect();
    let marker: Vec<char> = "#[cfg(test)]".chars().collect();
    let mut i = 0;
    while i + marker.len() <= c.len() {
        if c[i..i + marker.len()] != marker[..] {
            i += 1;
            continue;
        }
        let mut j = skip_space(&c, i + marker.len());
        while c.get(j) == Some(&'#') {
            j = skip_space(&c, after_group(&c, j + 1));
        }
        if let Some((word, k)) = ident_at(&c, j) {
            if word == "pub" {
                j = skip_space(&c, k);
                if c.get(j) == Some(&'(') {
                    j = skip_space(&c, after_group(&c, j));
                }
            }
        }
        let body = ident_at(&c, j)
            .filter(|(s, _)| s == "mod")
            .and_then(|(_, k)| ident_at(&c, skip_space(&c, k)))
            .map(|(_, k)| skip_space(&c, k))
            .filter(|&k| c.get(k) == Some(&'{'));
        if let Some(open) = body {
            let end = after_group(&c, open);
            for ch in &mut c[i..end] {
                if *ch != '\n' {
                    *ch = ' ';
                }
            }
            i = end;
        } else {
            i += marker.len();
        }
    }
    c.into_iter().collect()
}

/// The file modules `code` declares: every `mod NAME;`.
fn declared_modules(code: &str) -> Vec<String> {
    let c: Vec<char> = code.chars().collect();
    let mut out = Vec::new();
    let mut i = 0;
    while i < c.len() {
        let boundary = i == 0 || !(c[i - 1].is_alphanumeric() || c[i - 1] == '_');
        match ident_at(&c, i) {
            Some((word, j)) if boundary => {
                if word == "mod" {
                    if let Some((name, k)) = ident_at(&c, skip_space(&c, j)) {
                        if c.get(skip_space(&c, k)) == Some(&';') {
                            out.push(name);
                        }
                    }
                }
                i = j;
            }
            _ => i += 1,
        }
    }
    out
}

/// The modules of the crate whose root file is `root`, each with its file: the root is `[]`,
/// and `mod b;` in module `[a]` is `[a, b]`, in `a/b.rs` or `a/b/mod.rs`.
fn crate_modules(root: &Path, sources: &Sources) -> BTreeMap<Module, PathBuf> {
    let mut modules = BTreeMap::new();
    let mut todo = vec![(Module::new(), root.to_path_buf())];
    while let Some((module, file)) = todo.pop() {
        let Some(text) = sources.get(&file) else {
            continue;
        };
        let parent = file.parent().unwrap_or(Path::new("")).to_path_buf();
        let dir = if module.is_empty() || file.file_name().is_some_and(|n| n == "mod.rs") {
            parent
        } else {
            parent.join(file.file_stem().expect("a file name"))
        };
        for name in declared_modules(&code(text)) {
            let mut child = module.clone();
            child.push(name.clone());
            let flat = dir.join(format!("{name}.rs"));
            let nested = dir.join(&name).join("mod.rs");
            if let Some(f) = [flat, nested].into_iter().find(|f| sources.contains_key(f)) {
                todo.push((child, f));
            }
        }
        modules.insert(module, file);
    }
    modules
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

/// The names each module brings in with `use` (re-exports and private imports alike), with
/// the path each stands for: `use a::{b::C, d as e};` gives `C: a::b::C` and `e: a::d`.
type Uses = BTreeMap<Module, BTreeMap<String, Vec<String>>>;

/// The tokens of a `use` tree: identifiers, `::`, `{`, `}`, `,` and `*`.
fn use_tokens(text: &str) -> Vec<String> {
    let c: Vec<char> = text.chars().collect();
    let mut out = Vec::new();
    let mut i = 0;
    while i < c.len() {
        if let Some((word, j)) = ident_at(&c, i) {
            out.push(word);
            i = j;
        } else if c[i] == ':' && c.get(i + 1) == Some(&':') {
            out.push("::".to_string());
            i += 2;
        } else if "{},*".contains(c[i]) {
            out.push(c[i].to_string());
            i += 1;
        } else {
            i += 1;
        }
    }
    out
}

/// The names a `use` tree brings in, from `tokens[*i]` on, each with its path after `prefix`.
fn use_tree(
    tokens: &[String],
    i: &mut usize,
    prefix: &[String],
    out: &mut Vec<(String, Vec<String>)>,
) {
    let mut path = prefix.to_vec();
    let at = |i: usize| tokens.get(i).map(String::as_str);
    while at(*i) == Some("::") {
        *i += 1;
    }
    match at(*i) {
        Some("{") => {
            *i += 1;
            while !matches!(at(*i), None | Some("}")) {
                use_tree(tokens, i, &path, out);
                if at(*i) == Some(",") {
                    *i += 1;
                }
            }
            *i += 1;
        }
        Some("*") => *i += 1,
        Some(word) if word != "," && word != "}" => {
            path.push(word.to_string());
            *i += 1;
            if at(*i) == Some("::") {
                *i += 1;
                use_tree(tokens, i, &path, out);
                return;
            }
            if path.last().is_some_and(|w| w == "self") {
                path.pop();
            }
            let mut name = path.last().cloned().unwrap_or_default();
            if at(*i) == Some("as") {
                name = at(*i + 1).unwrap_or("_").to_string();
                *i += 2;
            }
            if name != "_" && !name.is_empty() {
                out.push((name, path));
            }
        }
        _ => *i += 1,
    }
}

/// The names of the `#[macro_export] macro_rules! NAME` in `code`.
fn exported_macros(code: &str) -> Vec<String> {
    let c: Vec<char> = code.chars().collect();
    let marker: Vec<char> = "#[macro_export]".chars().collect();
    let mut out = Vec::new();
    for i in 0..c.len().saturating_sub(marker.len()) {
        if c[i..i + marker.len()] != marker[..] {
            continue;
        }
        let mut j = skip_space(&c, i + marker.len());
        while c.get(j) == Some(&'#') {
            j = skip_space(&c, after_group(&c, j + 1));
        }
        let name = ident_at(&c, j)
            .filter(|(w, _)| w == "macro_rules")
            .map(|(_, k)| skip_space(&c, k))
            .filter(|&k| c.get(k) == Some(&'!'))
            .and_then(|k| ident_at(&c, skip_space(&c, k + 1)));
        if let Some((name, _)) = name {
            out.push(name);
        }
    }
    out
}

/// Every name the `use` declarations of `code` bring in, with its path as written.
fn use_declarations(code: &str) -> Vec<(String, Vec<String>)> {
    let c: Vec<char> = code.chars().collect();
    let mut out = Vec::new();
    let mut i = 0;
    while i < c.len() {
        let boundary =
            i == 0 || !(c[i - 1].is_alphanumeric() || c[i - 1] == '_' || c[i - 1] == ':');
        match ident_at(&c, i) {
            Some((word, j)) if boundary => {
                if word == "use" && c.get(j).is_some_and(|ch| ch.is_whitespace()) {
                    let end = (j..c.len()).find(|&k| c[k] == ';').unwrap_or(c.len());
                    let text: String = c[j..end].iter().collect();
                    let tokens = use_tokens(&text);
                    let mut k = 0;
                    while k < tokens.len() {
                        use_tree(&tokens, &mut k, &[], &mut out);
                    }
                    i = end;
                } else {
                    i = j;
                }
            }
            _ => i += 1,
        }
    }
    out
}

/// Every module a path can name, file modules and the inline `mod NAME { .. }` inside them,
/// each with the file module it is in.
type Scopes = BTreeMap<Module, Module>;

/// The code of a file cut at its inline modules: each piece with the path of the inline module
/// it is in, relative to the file's module (`[]` outside them).
fn scoped(code: &str) -> Vec<(Vec<String>, String)> {
    let c: Vec<char> = code.chars().collect();
    let mut pieces = vec![(Vec::new(), String::new())];
    // The open inline modules: name and the brace depth inside them.
    let mut open: Vec<(String, usize)> = Vec::new();
    let mut depth = 0;
    let mut i = 0;
    while i < c.len() {
        let boundary = i == 0 || !(c[i - 1].is_alphanumeric() || c[i - 1] == '_');
        let inline = ident_at(&c, i)
            .filter(|(w, _)| boundary && w == "mod")
            .and_then(|(_, j)| ident_at(&c, skip_space(&c, j)))
            .map(|(name, k)| (name, skip_space(&c, k)))
            .filter(|&(_, k)| c.get(k) == Some(&'{'));
        if let Some((name, k)) = inline {
            depth += 1;
            open.push((name, depth));
            let scope = open.iter().map(|(n, _)| n.clone()).collect();
            pieces.push((scope, String::new()));
            i = k + 1;
            continue;
        }
        match c[i] {
            '{' => depth += 1,
            '}' => {
                if open.last().is_some_and(|&(_, d)| d == depth) {
                    open.pop();
                    let scope = open.iter().map(|(n, _)| n.clone()).collect();
                    pieces.push((scope, String::new()));
                    depth -= 1;
                    i += 1;
                    continue;
                }
                depth = depth.saturating_sub(1);
            }
            _ => {}
        }
        pieces.last_mut().expect("a piece").1.push(c[i]);
        i += 1;
    }
    pieces
}

/// The path from the crate root that `path`, written in `module`, names; `None` for a path into
/// another crate (or to a name that is not a module's child).
fn absolute(module: &Module, path: &[String], scopes: &Scopes) -> Option<Module> {
    let mut full: Module = match path[0].as_str() {
        "crate" => Vec::new(),
        "super" | "self" => module.clone(),
        _ => {
            // A child module named without a prefix.
            let mut child = module.clone();
            child.push(path[0].clone());
            if !scopes.contains_key(&child) {
                return None;
            }
            let mut full = module.clone();
            full.extend(path.iter().cloned());
            return Some(full);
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
    Some(full)
}

/// The module the path `full` (from the crate root) lands in: its longest prefix that is a
/// module, or, when that module brings the next name in with a `use` (a re-export such as
/// `pub use system::System;` in `lib.rs`), the module that name comes from.
fn land(full: Module, scopes: &Scopes, uses: &Uses, depth: usize) -> Module {
    let k = (0..=full.len())
        .rev()
        .find(|&k| scopes.contains_key(&full[..k]))
        .unwrap_or(0);
    let module = full[..k].to_vec();
    if depth < 16 && k < full.len() {
        if let Some(path) = uses.get(&module).and_then(|u| u.get(&full[k])) {
            if let Some(mut next) = absolute(&module, path, scopes) {
                next.extend(full[k + 1..].iter().cloned());
                if next != full {
                    return land(next, scopes, uses, depth + 1);
                }
            }
        }
    }
    module
}

/// The file module a path written in `scope` lands in, if it names a module of the crate.
fn target(scope: &Module, path: &[String], scopes: &Scopes, uses: &Uses) -> Option<Module> {
    let full = absolute(scope, path, scopes)?;
    scopes.get(&land(full, scopes, uses, 0)).cloned()
}

/// How one module imports another: the first path that does it, as written.
type How = BTreeMap<(Module, Module), String>;

/// The import graph of a crate's modules (every module a node, no module importing itself),
/// and for each import the first path that makes it.
fn imports(modules: &BTreeMap<Module, PathBuf>, sources: &Sources) -> (Graph, How) {
    let mut scopes: Scopes = modules.keys().map(|m| (m.clone(), m.clone())).collect();
    // Every piece of code: its file module, the (inline) module it is in, the text.
    let mut pieces = Vec::new();
    for (module, file) in modules {
        for (inner, text) in scoped(&code(&sources[file])) {
            let mut scope = module.clone();
            scope.extend(inner);
            scopes
                .entry(scope.clone())
                .or_insert_with(|| module.clone());
            pieces.push((module, scope, text));
        }
    }
    let mut uses = Uses::new();
    for (module, scope, text) in &pieces {
        let names = uses.entry(scope.clone()).or_default();
        for (name, path) in use_declarations(text) {
            names.entry(name).or_insert(path);
        }
        // A `#[macro_export]` macro is named at the crate root (`crate::NAME`, `$crate::NAME`)
        // but comes from its file, as if the root re-exported it.
        for name in exported_macros(text) {
            let mut path = vec!["crate".to_string()];
            path.extend((*module).iter().cloned());
            path.push(name.clone());
            uses.entry(Module::new())
                .or_default()
                .entry(name)
                .or_insert(path);
        }
    }
    let mut deps = Graph::new();
    let mut how = How::new();
    for (module, scope, text) in &pieces {
        let edges = deps.entry((*module).clone()).or_default();
        for path in paths(text) {
            let Some(t) = target(scope, &path, &scopes, &uses) else {
                continue;
            };
            if &t != *module {
                how.entry(((*module).clone(), t.clone()))
                    .or_insert_with(|| path.join("::"));
                edges.insert(t);
            }
        }
    }
    (deps, how)
}

/// The import graph alone.
fn import_graph(modules: &BTreeMap<Module, PathBuf>, sources: &Sources) -> Graph {
    imports(modules, sources).0
}

/// The strongly connected components of `graph` with more than one node, each sorted (Tarjan's
/// algorithm).
fn circles<N: Ord + Clone>(graph: &BTreeMap<N, BTreeSet<N>>) -> Vec<Vec<N>> {
    struct State<'g, N> {
        graph: &'g BTreeMap<N, BTreeSet<N>>,
        index: BTreeMap<&'g N, usize>,
        low: BTreeMap<&'g N, usize>,
        stack: Vec<&'g N>,
        on_stack: BTreeSet<&'g N>,
        out: Vec<Vec<N>>,
    }
    fn visit<'g, N: Ord + Clone>(s: &mut State<'g, N>, v: &'g N) {
        let n = s.index.len();
        s.index.insert(v, n);
        s.low.insert(v, n);
        s.stack.push(v);
        s.on_stack.insert(v);
        for w in s.graph.get(v).into_iter().flatten() {
            let Some((w, _)) = s.graph.get_key_value(w) else {
                continue;
            };
            if !s.index.contains_key(w) {
                visit(s, w);
                let low = s.low[v].min(s.low[w]);
                s.low.insert(v, low);
            } else if s.on_stack.contains(w) {
                let low = s.low[v].min(s.index[w]);
                s.low.insert(v, low);
            }
        }
        if s.low[v] == s.index[v] {
            let mut component = Vec::new();
            while let Some(w) = s.stack.pop() {
                s.on_stack.remove(w);
                component.push(w.clone());
                if w == v {
                    break;
                }
            }
            if component.len() > 1 {
                component.sort();
                s.out.push(component);
            }
        }
    }
    let mut s = State {
        graph,
        index: BTreeMap::new(),
        low: BTreeMap::new(),
        stack: Vec::new(),
        on_stack: BTreeSet::new(),
        out: Vec::new(),
    };
    for v in graph.keys() {
        if !s.index.contains_key(v) {
            visit(&mut s, v);
        }
    }
    s.out.sort();
    s.out
}

/// One circle through `component` (a strongly connected component of `graph`), from its first
/// node back to it: the shortest such path, `[a, b, .., a]`.
fn one_circle<N: Ord + Clone>(graph: &BTreeMap<N, BTreeSet<N>>, component: &[N]) -> Vec<N> {
    let start = &component[0];
    let inside: BTreeSet<&N> = component.iter().collect();
    let mut parent: BTreeMap<&N, &N> = BTreeMap::new();
    let mut seen = BTreeSet::from([start]);
    let mut queue = VecDeque::from([start]);
    while let Some(v) = queue.pop_front() {
        for w in graph.get(v).into_iter().flatten() {
            if w == start {
                let mut path = vec![start.clone()];
                let mut u = v;
                loop {
                    path.push(u.clone());
                    if u == start {
                        break;
                    }
                    u = parent[u];
                }
                path.reverse();
                return path;
            }
            if inside.contains(w) && seen.insert(w) {
                parent.insert(w, v);
                queue.push_back(w);
            }
        }
    }
    unreachable!("a strongly connected component has a circle through each node")
}

/// A module as the check prints it: `a/b`, the root as `root` (`lib`, `main`, ..).
fn module_name(module: &Module, root: &str) -> String {
    if module.is_empty() {
        root.to_string()
    } else {
        module.join("/")
    }
}

/// A unit of a folder at the folder level: its own file, or a child (a file, or a folder with
/// everything below it).
#[derive(Clone, PartialEq, Eq, PartialOrd, Ord)]
enum Unit {
    Own,
    Child(String),
}

/// What the check found in one crate, as printable lines.
#[derive(Debug, Default)]
struct Found {
    /// Circles of files: the files of each component, and one circle through them.
    files: Vec<String>,
    /// Circles of units of one folder, at least one of them a folder: the units, and for each
    /// step of one circle an import that makes it.
    folders: Vec<String>,
}

/// The circles of the crate with root file `root`.
fn check_crate(root: &Path, sources: &Sources) -> Found {
    let modules = crate_modules(root, sources);
    let (deps, how) = imports(&modules, sources);
    let root_name = root
        .file_stem()
        .map_or("root".to_string(), |s| s.to_string_lossy().into_owned());
    let name = |m: &Module| module_name(m, &root_name);
    let step = |a: &Module, b: &Module| {
        format!(
            "{} imports {} by `{}`",
            name(a),
            name(b),
            how[&(a.clone(), b.clone())]
        )
    };
    let mut found = Found::default();
    for component in circles(&deps) {
        let circle = one_circle(&deps, &component);
        let files: Vec<String> = component.iter().map(name).collect();
        let steps: Vec<String> = circle.windows(2).map(|w| step(&w[0], &w[1])).collect();
        found
            .files
            .push(format!("{}: {}", files.join(", "), steps.join("; ")));
    }
    // Each import between two files is an import between two units of the folder where their
    // paths part: `[a, x] -> [b, y]` is `a -> b` in the root, `[a] -> [a, c]` is `Own -> c` in
    // `[a]`.
    let mut by_folder: BTreeMap<Module, BTreeMap<Unit, BTreeSet<Unit>>> = BTreeMap::new();
    let mut witness: BTreeMap<(Module, Unit, Unit), (Module, Module)> = BTreeMap::new();
    for (a, targets) in &deps {
        for b in targets {
            let k = a.iter().zip(b).take_while(|(x, y)| x == y).count();
            let folder: Module = a[..k].to_vec();
            let unit = |m: &Module| {
                if m.len() == k {
                    Unit::Own
                } else {
                    Unit::Child(m[k].clone())
                }
            };
            let (ua, ub) = (unit(a), unit(b));
            let graph = by_folder.entry(folder.clone()).or_default();
            graph.entry(ub.clone()).or_default();
            graph.entry(ua.clone()).or_default().insert(ub.clone());
            witness
                .entry((folder, ua, ub))
                .or_insert_with(|| (a.clone(), b.clone()));
        }
    }
    for (folder, graph) in &by_folder {
        let is_folder = |u: &Unit| match u {
            Unit::Own => false,
            Unit::Child(c) => {
                let mut m = folder.clone();
                m.push(c.clone());
                modules
                    .keys()
                    .any(|k| k.len() > m.len() && k.starts_with(&m))
            }
        };
        let unit_name = |u: &Unit| match u {
            Unit::Own => format!("{} (the folder's own file)", name(folder)),
            Unit::Child(c) => {
                let mut m = folder.clone();
                m.push(c.clone());
                if is_folder(u) {
                    format!("{}/", name(&m))
                } else {
                    name(&m)
                }
            }
        };
        for component in circles(graph) {
            if !component.iter().any(is_folder) {
                continue; // A circle of files only: reported above.
            }
            let circle = one_circle(graph, &component);
            let steps: Vec<String> = circle
                .windows(2)
                .map(|w| {
                    let (a, b) = &witness[&(folder.clone(), w[0].clone(), w[1].clone())];
                    step(a, b)
                })
                .collect();
            let units: Vec<String> = circle.iter().map(unit_name).collect();
            found.folders.push(format!(
                "in {}: {}: {}",
                if folder.is_empty() {
                    "the crate root".to_string()
                } else {
                    format!("{}/", name(folder))
                },
                units.join(" -> "),
                steps.join("; ")
            ));
        }
    }
    found
}

/// The workspace's members, from the root manifest's `members = [..]`.
fn members(root: &Path) -> Vec<String> {
    let manifest = std::fs::read_to_string(root.join("Cargo.toml")).expect("the root manifest");
    let start = manifest.find("members").expect("a members list");
    let open = start + manifest[start..].find('[').expect("a list");
    let close = open + manifest[open..].find(']').expect("a closed list");
    manifest[open + 1..close]
        .split(',')
        .map(|m| m.trim().trim_matches('"').to_string())
        .filter(|m| !m.is_empty())
        .collect()
}

/// The root files of the crates of a member: `src/lib.rs`, `src/main.rs` (or a `lib.rs` at the
/// member's top, as the ui package has), and each file or folder with a `main.rs` in
/// `src/bin/`, `tests/`, `benches/` and `examples/`.
fn crate_roots(member: &Path) -> Vec<PathBuf> {
    let mut roots: Vec<PathBuf> = ["src/lib.rs", "src/main.rs", "lib.rs"]
        .iter()
        .map(|r| member.join(r))
        .filter(|r| r.is_file())
        .collect();
    for dir in ["src/bin", "tests", "benches", "examples"] {
        let Ok(entries) = std::fs::read_dir(member.join(dir)) else {
            continue;
        };
        let mut found: Vec<PathBuf> = entries
            .map(|e| e.expect("a directory entry").path())
            .filter_map(|p| {
                if p.is_dir() {
                    Some(p.join("main.rs")).filter(|m| m.is_file())
                } else {
                    p.extension().is_some_and(|e| e == "rs").then_some(p)
                }
            })
            .collect();
        found.sort();
        roots.extend(found);
    }
    roots
}

/// Sources from `(path, text)` pairs, for the unit cases.
fn sources(files: &[(&str, &str)]) -> Sources {
    files
        .iter()
        .map(|(p, t)| (PathBuf::from(p), t.to_string()))
        .collect()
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
    let mut files = Sources::new();
    read_tree(&dir, &mut files);
    let found = check_crate(&dir.join("lib.rs"), &files);
    assert_eq!(
        found.files,
        ["a, a/c: a imports a/c by `c::Z`; a/c imports a by `super::Y`"],
        "{found:?}"
    );
    assert!(found.folders.is_empty(), "{found:?}");
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn a_circle_of_two_files_is_found() {
    let crate_ = sources(&[
        ("src/lib.rs", "mod a;\nmod b;\n"),
        ("src/a.rs", "use crate::b::B;\npub struct A;\n"),
        ("src/b.rs", "pub struct B;\nfn f() { super::a::A; }\n"),
    ]);
    let found = check_crate(Path::new("src/lib.rs"), &crate_);
    assert_eq!(
        found.files,
        ["a, b: a imports b by `crate::b::B`; b imports a by `super::a::A`"],
        "{found:?}"
    );
}

#[test]
fn a_circle_of_three_files_is_found_though_no_two_import_each_other() {
    let crate_ = sources(&[
        ("src/lib.rs", "pub mod a;\npub mod b;\npub mod c;\n"),
        ("src/a.rs", "use crate::b::B;\n"),
        ("src/b.rs", "use crate::c::C;\n"),
        ("src/c.rs", "use crate::a::A;\n"),
    ]);
    let modules = crate_modules(Path::new("src/lib.rs"), &crate_);
    let deps = import_graph(&modules, &crate_);
    for (a, targets) in &deps {
        for b in targets {
            assert!(!deps[b].contains(a), "{a:?} and {b:?} import each other");
        }
    }
    let found = check_crate(Path::new("src/lib.rs"), &crate_);
    assert_eq!(found.files, ["a, b, c: a imports b by `crate::b::B`; b imports c by `crate::c::C`; c imports a by `crate::a::A`"], "{found:?}");
}

#[test]
fn a_circle_between_a_folder_and_its_sibling_files_is_found() {
    // `top` imports a file of `rel/`, and another file of `rel/` imports `top`: no circle of
    // files, but `top` and `rel/` import each other.
    let crate_ = sources(&[
        ("src/lib.rs", "pub mod rel;\npub mod top;\n"),
        (
            "src/top.rs",
            "use crate::rel::inner::Inner;\npub struct Top;\n",
        ),
        ("src/rel/mod.rs", "pub mod inner;\npub mod other;\n"),
        ("src/rel/inner.rs", "pub struct Inner;\n"),
        ("src/rel/other.rs", "use crate::top::Top;\n"),
    ]);
    let found = check_crate(Path::new("src/lib.rs"), &crate_);
    assert!(found.files.is_empty(), "{found:?}");
    assert_eq!(
        found.folders,
        [
            "in the crate root: rel/ -> top -> rel/: rel/other imports top by `crate::top::Top`; \
         top imports rel/inner by `crate::rel::inner::Inner`"
        ],
        "{found:?}"
    );
}

#[test]
fn a_re_export_is_followed_to_the_file_that_defines_the_name() {
    // `b` names `crate::A`, `crate::Zed` and `crate::z::Z`, which the root brings in from `a`
    // and `a/z`, and `$crate::zed!`, a macro that `mac` exports at the root; the root calls
    // into `b`: `b` depends on `a`, `a/z` and `mac`, not on the root. What the root itself
    // defines (`helper`) is an import of the root.
    let mut files = vec![
        (
            "src/lib.rs",
            "pub mod a;\npub mod b;\nmod mac;\npub use a::{z::Z as Zed, A};\nuse self::a::z;\n\
             pub fn helper() {}\nfn f() { b::run(); }\n",
        ),
        ("src/a/mod.rs", "pub mod z;\npub struct A;\n"),
        ("src/a/z.rs", "pub struct Z;\n"),
        (
            "src/b.rs",
            "use crate::{Zed, A};\npub fn run() { crate::z::Z; $crate::zed!(); }\n",
        ),
        (
            "src/mac.rs",
            "#[macro_export]\n#[doc(hidden)]\nmacro_rules! zed {\n    () => {};\n}\n",
        ),
    ];
    let crate_ = sources(&files);
    let modules = crate_modules(Path::new("src/lib.rs"), &crate_);
    let deps = import_graph(&modules, &crate_);
    let m = |s: &str| -> Module { s.split('/').map(str::to_string).collect() };
    assert_eq!(
        deps[&m("b")],
        BTreeSet::from([m("a"), m("a/z"), m("mac")]),
        "{deps:?}"
    );
    let found = check_crate(Path::new("src/lib.rs"), &crate_);
    assert!(found.files.is_empty(), "{found:?}");
    assert!(found.folders.is_empty(), "{found:?}");
    files[3].1 = "use crate::{Zed, A};\npub fn run() { crate::helper(); }\n";
    let found = check_crate(Path::new("src/lib.rs"), &sources(&files));
    assert_eq!(
        found.files,
        ["lib, b: lib imports b by `b::run`; b imports lib by `crate::helper`"],
        "{found:?}"
    );
}

#[test]
fn paths_in_an_inline_module_are_read_from_it() {
    // `crate::prelude::A` goes through the root's inline `prelude` to `a` itself, and `super::`
    // inside `a`'s inline `inner` is `a`: neither is an import of the root, so no circle with
    // the root, which imports `a`.
    let crate_ = sources(&[
        (
            "src/lib.rs",
            "pub mod a;\npub mod prelude {\n    pub use crate::a::A;\n}\n",
        ),
        (
            "src/a.rs",
            "pub struct A;\npub struct B;\nfn f() { crate::prelude::A; }\n\
             mod inner {\n    use super::B;\n    fn g() { if true { super::f(); } }\n}\n",
        ),
    ]);
    let modules = crate_modules(Path::new("src/lib.rs"), &crate_);
    let deps = import_graph(&modules, &crate_);
    let m = |s: &str| -> Module { s.split('/').map(str::to_string).collect() };
    assert_eq!(deps[&Module::new()], BTreeSet::from([m("a")]), "{deps:?}");
    assert!(deps[&m("a")].is_empty(), "{deps:?}");
    let found = check_crate(Path::new("src/lib.rs"), &crate_);
    assert!(found.files.is_empty(), "{found:?}");
}

#[test]
fn an_acyclic_crate_has_no_circles() {
    // Layers: lib re-exports, `a` uses `b` and `c`, `b` uses `c`, the folder `d/` uses `c` and
    // its own files; comments, strings, unit tests and a file no `mod` reaches do not count.
    let crate_ = sources(&[
        (
            "src/lib.rs",
            "pub mod a;\npub mod b;\npub mod c;\npub mod d;\npub use a::A;\n",
        ),
        (
            "src/a.rs",
            "use crate::b::B;\nuse crate::{c, d::e};\npub struct A;\n",
        ),
        (
            "src/b.rs",
            "use crate::c::C;\n// crate::a::A\nconst S: &str = \"crate::a::A\";\n\
             const R: &str = r#\"super::a\"#;\nconst Q: char = '\"';\n\
             const E: char = '\\''; const T: &str = \"crate::a::A\";\n\
             #[cfg(test)]\n#[allow(unused)]\nmod tests {\n    use crate::a::A;\n}\n\
             pub struct B<'a>(&'a str);\n",
        ),
        (
            "src/c.rs",
            "pub struct C;\n/* crate::a /* nested */ crate::b */\n",
        ),
        ("src/d/mod.rs", "pub mod e;\npub mod f;\npub use e::E;\n"),
        (
            "src/d/e.rs",
            "use super::f::F;\nuse crate::c::C;\npub struct E;\n",
        ),
        ("src/d/f.rs", "pub struct F;\n"),
        ("src/unused.rs", "use crate::a::A;\n"),
    ]);
    let modules = crate_modules(Path::new("src/lib.rs"), &crate_);
    assert_eq!(modules.len(), 7, "{modules:?}");
    let deps = import_graph(&modules, &crate_);
    let m = |s: &str| -> Module { s.split('/').map(str::to_string).collect() };
    assert!(deps[&m("a")].contains(&m("d")), "{deps:?}");
    assert!(deps[&m("d/e")].contains(&m("d/f")), "{deps:?}");
    assert!(!deps[&m("b")].contains(&m("a")), "{deps:?}");
    let found = check_crate(Path::new("src/lib.rs"), &crate_);
    assert!(found.files.is_empty(), "{found:?}");
    assert!(found.folders.is_empty(), "{found:?}");
}

#[test]
fn no_crate_of_the_workspace_has_a_circle() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("..");
    let mut problems = Vec::new();
    let mut crates = 0;
    let mut files = 0;
    for member in members(&root) {
        let dir = root.join(&member);
        let mut sources = Sources::new();
        read_tree(&dir, &mut sources);
        let roots = crate_roots(&dir);
        assert!(!roots.is_empty(), "{member}: no crate root found");
        for krate in roots {
            let shown = krate
                .strip_prefix(&root)
                .unwrap_or(&krate)
                .display()
                .to_string();
            crates += 1;
            files += crate_modules(&krate, &sources).len();
            let found = check_crate(&krate, &sources);
            for f in found.files {
                problems.push(format!("{shown}: files in a circle: {f}"));
            }
            for f in found.folders {
                problems.push(format!("{shown}: folders in a circle {f}"));
            }
        }
    }
    println!("{crates} crates, {files} files checked");
    // The walk reaches every kind of crate: libraries, programs, test folders.
    assert!(
        crates >= 20 && files >= 300,
        "{crates} crates, {files} files"
    );
    assert!(
        problems.is_empty(),
        "import circles:\n{}",
        problems.join("\n")
    );
}
