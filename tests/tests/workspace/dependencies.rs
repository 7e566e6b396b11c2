//! The dependency tree: one major version of syn (the macro, thiserror, clap and serde's derive
//! must agree, or every build compiles two syn's), and no dependency held below its newest
//! major, so that depending on ep never constrains the user's other dependencies (a user crate
//! that wants the newest thiserror must resolve). Read offline from the manifests and Cargo.lock.
//!
//! One hold lives in Cargo.lock only, never in a manifest: `half` (criterion -> ciborium ->
//! half, benchmarks only) is locked at 2.6.0, because half >= 2.7 pulls zerocopy-derive, still
//! on syn 2 (`cargo update -p half --precise 2.6.0`). A user's crate resolves its own lock, so
//! this constrains nobody; drop it when zerocopy-derive moves to syn 3.

use std::path::{Path, PathBuf};

/// The newest major version of every direct dependency outside the workspace (for `0.x`
/// crates the major is `0.x`). Kept up to date by hand: `cargo update --verbose` reports
/// "Unchanged NAME vX (available: vY)" when a semver-incompatible version is out, and
/// `cargo info NAME` shows the newest; then raise the requirement in the manifest, this table
/// and the code together. A new direct dependency must be added here (and accepted first:
/// the project keeps its tree lean).
const CURRENT_MAJORS: &[(&str, &str)] = &[
    ("approx", "0.7"),
    ("clap", "4"),
    // 0.138 is out, but asks for Rust 1.97; 0.135 is the newest that builds with 1.95.
    ("cranelift-codegen", "0.135"),
    ("cranelift-frontend", "0.135"),
    ("cranelift-jit", "0.135"),
    ("cranelift-module", "0.135"),
    ("cranelift-native", "0.135"),
    ("criterion", "0.8"),
    ("indicatif", "0.18"),
    ("nalgebra", "0.35"),
    ("num-bigint", "0.5"),
    ("num-integer", "0.1"),
    ("num-traits", "0.2"),
    ("numpy", "0.30"),
    ("plotters", "0.3"),
    ("proc-macro2", "1"),
    ("proptest", "1"),
    ("pyo3", "0.30"),
    ("quote", "1"),
    ("rayon", "1"),
    ("serde_json", "1"),
    ("syn", "3"),
    ("thiserror", "2"),
    ("trybuild", "1"),
];

fn workspace_root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .parent()
        .expect("tests/ sits in the workspace root")
        .to_path_buf()
}

fn read(path: &Path) -> String {
    std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

/// The root manifest and every member's, as `(path, text)`.
fn manifests() -> Vec<(PathBuf, String)> {
    let root = workspace_root();
    let root_manifest = read(&root.join("Cargo.toml"));
    let members_line = root_manifest
        .lines()
        .find(|l| l.trim_start().starts_with("members"))
        .expect("the root manifest lists its members on one line");
    let list = &members_line[members_line.find('[').expect("a list") + 1
        ..members_line.rfind(']').expect("a closed list")];
    let mut out = vec![(root.join("Cargo.toml"), root_manifest.clone())];
    for member in list.split(',').map(|m| m.trim().trim_matches('"')) {
        if member.is_empty() {
            continue;
        }
        let path = root.join(member).join("Cargo.toml");
        out.push((path.clone(), read(&path)));
    }
    out
}

/// A dependency requirement written in a manifest.
#[derive(Debug)]
struct Requirement {
    manifest: String,
    name: String,
    version: String,
}

/// The `name = "req"` and `name = { version = "req", .. }` entries of every dependency table
/// (`[dependencies]`, `[dev-dependencies]`, `[build-dependencies]`, target-specific ones and
/// `[workspace.dependencies]`); path-only and `workspace = true` entries have no requirement.
fn requirements(path: &Path, text: &str) -> Vec<Requirement> {
    let mut out = Vec::new();
    let mut in_deps = false;
    for line in text.lines().map(str::trim) {
        if line.starts_with('[') {
            in_deps = line
                .trim_matches(|c| c == '[' || c == ']')
                .ends_with("dependencies");
            continue;
        }
        if !in_deps || line.starts_with('#') || line.is_empty() {
            continue;
        }
        let Some((name, value)) = line.split_once('=') else {
            continue;
        };
        let (name, value) = (name.trim(), value.trim());
        let version = if let Some(quoted) = value.strip_prefix('"') {
            quoted.split('"').next().map(str::to_string)
        } else {
            value
                .find("version")
                .and_then(|i| value[i..].split('"').nth(1))
                .map(str::to_string)
        };
        if let Some(version) = version {
            out.push(Requirement {
                manifest: path.display().to_string(),
                name: name.to_string(),
                version,
            });
        }
    }
    out
}

/// The major of a version or caret requirement: `2.0.21` -> `2`, `0.35.0` -> `0.35`, `0.7` ->
/// `0.7`.
fn major(version: &str) -> String {
    let mut parts = version.trim_start_matches('^').split('.');
    let first = parts.next().unwrap_or_default();
    if first == "0" {
        format!("0.{}", parts.next().unwrap_or_default())
    } else {
        first.to_string()
    }
}

/// Every `(name, version)` in Cargo.lock.
fn locked_packages() -> Vec<(String, String)> {
    let lock = read(&workspace_root().join("Cargo.lock"));
    let mut out = Vec::new();
    let mut lines = lock.lines();
    while let Some(line) = lines.next() {
        if let Some(name) = line.strip_prefix("name = \"") {
            let version = lines.next().expect("a version line follows the name");
            let version = version
                .trim_start_matches("version = \"")
                .trim_end_matches('"');
            out.push((name.trim_end_matches('"').to_string(), version.to_string()));
        }
    }
    out
}

#[test]
fn one_major_version_of_syn_in_the_lock_file() {
    let mut majors: Vec<String> = locked_packages()
        .into_iter()
        .filter(|(name, _)| name == "syn")
        .map(|(_, version)| major(&version))
        .collect();
    assert!(!majors.is_empty(), "syn is in the lock file");
    majors.dedup();
    assert_eq!(majors, vec!["3"], "syn majors in Cargo.lock: {majors:?}");
}

/// A requirement other than a plain caret one (`1`, `0.35`, `^2.0`) holds the dependency back
/// (`<2.0.19`, `~4.5`, `=1.0.1`) or pins it, and a user depending on ep inherits the hold.
#[test]
fn no_manifest_holds_a_dependency_back() {
    let mut held = Vec::new();
    let mut seen = 0;
    for (path, text) in manifests() {
        for req in requirements(&path, &text) {
            seen += 1;
            let plain = req
                .version
                .trim_start_matches('^')
                .chars()
                .all(|c| c.is_ascii_digit() || c == '.');
            if !plain {
                held.push(format!(
                    "{}: {} = \"{}\"",
                    req.manifest, req.name, req.version
                ));
            }
        }
    }
    assert!(seen >= 10, "the manifests were read ({seen} requirements)");
    assert!(held.is_empty(), "held dependencies: {held:#?}");
}

/// Every direct dependency from outside the workspace asks for, and is locked at, its newest
/// major (the table above).
#[test]
fn direct_dependencies_are_on_their_newest_major() {
    let locked = locked_packages();
    let mut problems = Vec::new();
    for (path, text) in manifests() {
        for req in requirements(&path, &text) {
            let Some(&(_, current)) = CURRENT_MAJORS.iter().find(|(n, _)| *n == req.name) else {
                problems.push(format!(
                    "{}: `{}` is not in CURRENT_MAJORS (a new dependency: add it with its newest major)",
                    req.manifest, req.name
                ));
                continue;
            };
            if major(&req.version) != current {
                problems.push(format!(
                    "{}: {} = \"{}\", but its newest major is {current}",
                    req.manifest, req.name, req.version
                ));
            }
            if !locked
                .iter()
                .any(|(n, v)| *n == req.name && major(v) == current)
            {
                problems.push(format!("Cargo.lock has no {} {current}.x", req.name));
            }
        }
    }
    assert!(problems.is_empty(), "{problems:#?}");
}

#[test]
fn the_manifest_reader_sees_holds_and_majors() {
    let text = "[dependencies]\nthiserror = \">=2.0, <2.0.19\"\nclap = { version = \"~4.5\", features = [\"derive\"] }\nep-core.workspace = true\n[dev-dependencies]\nsyn = \"3\"\n";
    let reqs = requirements(Path::new("Cargo.toml"), text);
    let found: Vec<(&str, &str)> = reqs
        .iter()
        .map(|r| (r.name.as_str(), r.version.as_str()))
        .collect();
    assert_eq!(
        found,
        [
            ("thiserror", ">=2.0, <2.0.19"),
            ("clap", "~4.5"),
            ("syn", "3")
        ]
    );
    assert_eq!(major("0.35.0"), "0.35");
    assert_eq!(major("2.0.21"), "2");
    assert_eq!(major("^1.2"), "1");
}

/// The workspace's manifest, and the manifests of the library crates a user of the systems
/// compiles, by package name.
const WORKSPACE_MANIFEST: &str = include_str!("../../../Cargo.toml");
const MANIFESTS: [(&str, &str); 5] = [
    ("ep-systems", include_str!("../../../ep-systems/Cargo.toml")),
    ("ep-core", include_str!("../../../ep-core/Cargo.toml")),
    ("ep-macros", include_str!("../../../ep-macros/Cargo.toml")),
    (
        "ep-macros-internals",
        include_str!("../../../ep-macros/internals/Cargo.toml"),
    ),
    ("ep-declare", include_str!("../../../ep-declare/Cargo.toml")),
];

/// The dependencies from outside the workspace each of [`MANIFESTS`] may have (normal and build
/// dependencies; dev-dependencies do not reach users). Adding one is a decision: make it here,
/// with the reason, not by accident. `ep-systems` has none: the command line (clap, plotters,
/// indicatif, serde_json) lives in `ep-cli`.
const ALLOWED_EXTERNAL: [(&str, &[&str]); 5] = [
    ("ep-systems", &[]),
    // Linear algebra for the states and Jacobians; the error enum's derive; the thread pool of
    // the beam ensembles (ensemble.rs).
    ("ep-core", &["nalgebra", "rayon", "thiserror"]),
    // The proc-macro entry point hands token streams to the engine.
    ("ep-macros", &["proc-macro2"]),
    // The engine parses the declaration and emits tokens; exact rationals of any size fall
    // back from i128 to num-bigint (with its integer and trait crates, which it pulls anyway).
    (
        "ep-macros-internals",
        &[
            "num-bigint",
            "num-integer",
            "num-traits",
            "proc-macro2",
            "quote",
            "syn",
        ],
    ),
    // The run-time declaration path: the engine's syn types and token streams (proc-macro2
    // with `span-locations` for line and column outside a proc macro), nalgebra for the
    // fixed-size systems and the velocity solve; Cranelift (pure Rust) for the native code
    // of the declarations' programs.
    (
        "ep-declare",
        &[
            "cranelift-codegen",
            "cranelift-frontend",
            "cranelift-jit",
            "cranelift-module",
            "cranelift-native",
            "nalgebra",
            "proc-macro2",
            "quote",
            "syn",
        ],
    ),
];

/// The names under `[workspace.dependencies]` that are the workspace's own crates (`path = ...`).
fn workspace_crates() -> Vec<String> {
    table_entries(WORKSPACE_MANIFEST, |header| {
        header == "workspace.dependencies"
    })
    .into_iter()
    .filter(|(_, spec)| spec.contains("path"))
    .map(|(name, _)| name)
    .collect()
}

/// `(name, rest of the line)` for every entry of the tables whose header `wanted` accepts:
/// `name = "1"`, `name = { ... }` and `name.workspace = true` all give `name`.
fn table_entries(manifest: &str, wanted: impl Fn(&str) -> bool) -> Vec<(String, String)> {
    let mut inside = false;
    let mut out = Vec::new();
    for line in manifest.lines() {
        let line = line.trim();
        if line.starts_with('[') {
            inside = wanted(line.trim_matches(|c| c == '[' || c == ']'));
            continue;
        }
        if !inside || line.is_empty() || line.starts_with('#') {
            continue;
        }
        let Some((key, spec)) = line.split_once('=') else {
            continue;
        };
        let key = key.trim();
        let name = key
            .strip_suffix(".workspace")
            .unwrap_or(key)
            .trim_matches('"');
        out.push((name.to_string(), format!("{key} = {}", spec.trim())));
    }
    out
}

/// The dependencies a user of the crate compiles: `[dependencies]`, `[build-dependencies]` and
/// their `[target.'...'.*]` forms (not `[dev-dependencies]`).
fn shipped_dependencies(manifest: &str) -> Vec<String> {
    let mut names: Vec<String> = table_entries(manifest, |h| {
        h == "dependencies"
            || h == "build-dependencies"
            || (h.starts_with("target.")
                && (h.ends_with(".dependencies") || h.ends_with(".build-dependencies")))
    })
    .into_iter()
    .map(|(name, _)| name)
    .collect();
    names.sort();
    names.dedup();
    names
}

#[test]
fn the_table_parser_reads_every_form_of_dependency() {
    let manifest = "[package]\nname = \"x\"\n\n[dependencies]\n# a comment\na.workspace = true\n\
                    b = \"1\"\nc = { version = \"2\", features = [\"d\"] }\n\n[dev-dependencies]\n\
                    e = \"1\"\n\n[target.'cfg(unix)'.dependencies]\nf = \"1\"\n\
                    [build-dependencies]\ng = \"1\"\n";
    assert_eq!(shipped_dependencies(manifest), ["a", "b", "c", "f", "g"]);
    let crates = workspace_crates();
    for name in ["ep-core", "ep-macros", "ep-macros-internals", "ep-systems"] {
        assert!(crates.iter().any(|c| c == name), "{name} in {crates:?}");
    }
    assert!(!crates.iter().any(|c| c == "nalgebra"), "{crates:?}");
}

/// `ep-systems` depends on `ep-core` alone, and every library below it only on the
/// dependencies [`ALLOWED_EXTERNAL`] lists for it, so `cargo tree -p ep-systems` is ep-core's
/// tree: a new dependency anywhere in it fails here until this test's list says why.
#[test]
fn the_systems_and_the_core_have_exactly_their_listed_dependencies() {
    let workspace = workspace_crates();
    for ((name, manifest), (allowed_name, allowed)) in MANIFESTS.iter().zip(ALLOWED_EXTERNAL) {
        assert_eq!(*name, allowed_name);
        let deps = shipped_dependencies(manifest);
        let (internal, external): (Vec<String>, Vec<String>) =
            deps.into_iter().partition(|d| workspace.contains(d));
        let mut allowed: Vec<&str> = allowed.to_vec();
        allowed.sort();
        assert_eq!(
            external, allowed,
            "{name}: dependencies from outside the workspace (update ALLOWED_EXTERNAL with the reason)"
        );
        // The workspace crates it uses are checked too: no way around the list through a
        // crate that is not in it.
        for dep in &internal {
            assert!(
                MANIFESTS.iter().any(|(n, _)| n == dep),
                "{name} depends on the workspace crate {dep}, whose dependencies this test does not check"
            );
        }
    }
    assert_eq!(
        shipped_dependencies(MANIFESTS[0].1),
        ["ep-core"],
        "ep-systems depends on ep-core alone"
    );
}

/// The same from Cargo.lock, which also lists dev-dependencies: the `ep-systems` entry names
/// `ep-core` and nothing else.
#[test]
fn the_lock_file_gives_ep_systems_ep_core_alone() {
    let lock = include_str!("../../../Cargo.lock");
    let entry = lock
        .split("[[package]]")
        .find(|p| p.lines().any(|l| l.trim() == "name = \"ep-systems\""))
        .expect("ep-systems is in Cargo.lock");
    let deps: Vec<&str> = match entry.split_once("dependencies = [") {
        Some((_, rest)) => rest
            .split(']')
            .next()
            .unwrap_or("")
            .split(',')
            .map(|d| d.trim().trim_matches('"'))
            .filter(|d| !d.is_empty())
            .collect(),
        None => Vec::new(),
    };
    assert_eq!(deps, ["ep-core"], "ep-systems' entry in Cargo.lock");
}

/// criterion (with what it pulls in: regex, serde's derive, a C compiler for `alloca`) is
/// about a minute of building. `cargo test --workspace` compiles a package's dev-dependencies
/// for its test targets, so only ep-bench, whose library and binaries are not test targets,
/// may name it; a benchmark elsewhere belongs in `bench/benches/`.
#[test]
fn only_the_bench_package_depends_on_criterion() {
    let mut holders = Vec::new();
    for (path, text) in manifests() {
        let entries = table_entries(&text, |h| {
            h.ends_with("dependencies") && h != "workspace.dependencies"
        });
        if entries.iter().any(|(name, _)| name == "criterion") {
            holders.push(
                path.strip_prefix(workspace_root())
                    .unwrap()
                    .display()
                    .to_string(),
            );
        }
    }
    assert_eq!(holders, ["bench/Cargo.toml"]);
    let bench = read(&workspace_root().join("bench/Cargo.toml"));
    let lib = &bench[bench
        .find("[lib]")
        .expect("bench/Cargo.toml has a [lib] table")..];
    let lib = &lib[..lib[1..].find("\n[").map_or(lib.len(), |i| i + 1)];
    assert!(
        lib.contains("test = false"),
        "ep-bench's library must not be a test target: {lib}"
    );
}
