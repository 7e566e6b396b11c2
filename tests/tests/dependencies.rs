//! The dependency tree stays lean and coherent: one major version of syn (the project's rule:
//! the macro, thiserror, clap and serde's derive must agree, or every build compiles two syn's;
//! read from Cargo.lock), and the libraries a user of the systems compiles (`ep-systems`,
//! `ep-core` and the macro) have exactly the dependencies listed here (read from their
//! manifests and Cargo.lock).

#[test]
fn one_major_version_of_syn_in_the_lock_file() {
    let lock = include_str!("../../Cargo.lock");
    let mut majors: Vec<&str> = Vec::new();
    let mut lines = lock.lines();
    while let Some(line) = lines.next() {
        if line == "name = \"syn\"" {
            let version = lines.next().expect("a version line follows the name");
            let major = version
                .trim_start_matches("version = \"")
                .split('.')
                .next()
                .expect("a major version");
            majors.push(major);
        }
    }
    assert!(!majors.is_empty(), "syn is in the lock file");
    majors.dedup();
    assert_eq!(majors, vec!["2"], "syn majors in Cargo.lock: {majors:?}");
}

/// The workspace's manifest, and the manifests of the library crates a user of the systems
/// compiles, by package name.
const WORKSPACE_MANIFEST: &str = include_str!("../../Cargo.toml");
const MANIFESTS: [(&str, &str); 4] = [
    ("ep-systems", include_str!("../../ep-systems/Cargo.toml")),
    ("ep-core", include_str!("../../ep-core/Cargo.toml")),
    ("ep-macros", include_str!("../../ep-macros/Cargo.toml")),
    (
        "ep-macros-internals",
        include_str!("../../ep-macros/internals/Cargo.toml"),
    ),
];

/// The dependencies from outside the workspace each of [`MANIFESTS`] may have (normal and build
/// dependencies; dev-dependencies do not reach users). Adding one is a decision: make it here,
/// with the reason, not by accident. `ep-systems` has none: the command line (clap, plotters,
/// indicatif, serde_json) lives in `ep-cli`.
const ALLOWED_EXTERNAL: [(&str, &[&str]); 4] = [
    ("ep-systems", &[]),
    // Linear algebra for the states and Jacobians; the error enum's derive.
    ("ep-core", &["nalgebra", "thiserror"]),
    // The proc-macro entry point hands token streams to the engine.
    ("ep-macros", &["proc-macro2"]),
    // The engine parses the declaration and emits tokens.
    ("ep-macros-internals", &["proc-macro2", "quote", "syn"]),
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
    let lock = include_str!("../../Cargo.lock");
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
