//! Running the built `ep` binary from the CLI tests.

use std::path::PathBuf;
use std::process::{Command, Output};
use std::sync::atomic::{AtomicUsize, Ordering};

/// Every system the CLI must know, in `ep list` order.
pub const SYSTEMS: [&str; 10] = [
    "free-rigid-body",
    "heavy-top",
    "lagrange-top",
    "kovalevskaya-top",
    "kirchhoff",
    "rigid-body-so4",
    "manakov-top",
    "gravity-gradient",
    "damped-spacecraft",
    "friction-top",
];

/// The relativistic systems, listed after [`SYSTEMS`] (they implement the CLI's system trait
/// directly and have no equilibria).
pub const RELATIVISTIC: [&str; 4] = [
    "free-spinning-particle",
    "reduced-charged-particle",
    "charged-spinning-particle",
    "bmt",
];

/// Run `ep` with `args` in the current directory.
pub fn ep(args: &[&str]) -> Output {
    ep_in(&std::env::temp_dir(), args)
}

/// Run `ep` with `args` in `dir`.
pub fn ep_in(dir: &std::path::Path, args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_ep"))
        .args(args)
        .current_dir(dir)
        .output()
        .expect("the ep binary runs")
}

/// stdout as text.
pub fn stdout(o: &Output) -> String {
    String::from_utf8(o.stdout.clone()).expect("stdout is UTF-8")
}

/// stderr as text.
pub fn stderr(o: &Output) -> String {
    String::from_utf8(o.stderr.clone()).expect("stderr is UTF-8")
}

/// Run `ep` expecting success, and return stdout.
pub fn ok(args: &[&str]) -> String {
    let o = ep(args);
    assert!(o.status.success(), "ep {args:?} failed: {}", stderr(&o));
    stdout(&o)
}

/// Run `ep ... --json` expecting success, and parse the one JSON object on stdout.
pub fn json(args: &[&str]) -> serde_json::Value {
    let out = ok(args);
    assert_eq!(out.trim().lines().count(), 1, "one line of JSON: {out}");
    serde_json::from_str(out.trim())
        .unwrap_or_else(|e| panic!("ep {args:?}: not JSON ({e}): {out}"))
}

/// A fresh scratch directory for one test. The tests of all modules run in one process, in
/// parallel: a counter keeps two calls with the same `name` apart.
pub fn scratch(name: &str) -> PathBuf {
    static CALLS: AtomicUsize = AtomicUsize::new(0);
    let call = CALLS.fetch_add(1, Ordering::Relaxed);
    let dir =
        std::env::temp_dir().join(format!("ep-cli-test-{}-{name}-{call}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).expect("scratch directory");
    dir
}

/// The elements of an SVG (or any XML) document nest properly: every start tag is closed in
/// order, and text holds no stray `<`. Returns the number of elements.
pub fn check_xml(doc: &str) -> usize {
    let mut stack: Vec<String> = Vec::new();
    let mut count = 0;
    let mut rest = doc;
    while let Some(start) = rest.find('<') {
        let after = &rest[start + 1..];
        let end = after.find('>').expect("every < has its >");
        let tag = &after[..end];
        assert!(!tag.contains('<'), "stray < inside a tag: {tag}");
        if tag.starts_with('?') || tag.starts_with('!') {
        } else if let Some(name) = tag.strip_prefix('/') {
            let open = stack
                .pop()
                .unwrap_or_else(|| panic!("closing </{name}> without an opening tag"));
            assert_eq!(open, name.trim(), "misnested tags");
        } else {
            count += 1;
            if !tag.ends_with('/') {
                let name = tag.split_whitespace().next().unwrap_or("").to_string();
                stack.push(name);
            }
        }
        rest = &after[end + 1..];
    }
    assert!(stack.is_empty(), "unclosed elements: {stack:?}");
    count
}

/// The keys `ep simulate --json` must print (pinned: scripts rely on them).
pub const SIMULATE_JSON_KEYS: [&str; 9] = [
    "system",
    "method",
    "t_end",
    "state_names",
    "final_state",
    "max_energy_deviation",
    "max_invariant_deviation",
    "steps",
    "wall_time_s",
];

/// Panics unless the `--json` summary `v` of system `name` has every pinned key.
pub fn assert_pinned_keys(v: &serde_json::Value, name: &str) {
    for key in SIMULATE_JSON_KEYS {
        assert!(v.get(key).is_some(), "{name}: no `{key}`");
    }
}
