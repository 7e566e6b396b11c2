//! The fuzz campaign of the declaration language (`ep_tests::fuzz`): a bounded, seeded
//! campaign on every test run, and the cases that once failed.
//!
//! `EP_FUZZ_CASES` (default 20,000) and `EP_FUZZ_SEED` (default 1) set the campaign;
//! `scripts/fuzz-declarations.sh N` runs a long one in release mode.

use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

use ep_tests::fuzz::{case, corpus, run_case, Verdict};

/// The bound on one case's CPU time (the slower of its two paths, measured as this thread's
/// CPU time so that a busy machine does not count): a second in an optimized build, where the
/// long campaign of `scripts/fuzz-declarations.sh` runs (its slowest case of 6,000 took
/// 0.37 s); the test profile's build (opt-level 1, debug assertions) is up to about twice as
/// slow, so three seconds there. `EP_FUZZ_CASE_SECONDS` overrides both.
fn case_time() -> Duration {
    let default = if cfg!(debug_assertions) { 3 } else { 1 };
    Duration::from_secs(env_or("EP_FUZZ_CASE_SECONDS", default))
}

/// The bound on one case's peak heap.
const CASE_BYTES: usize = 256 << 20;

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("..")
}

fn env_or(name: &str, default: u64) -> u64 {
    std::env::var(name)
        .ok()
        .and_then(|v| v.replace('_', "").parse().ok())
        .unwrap_or(default)
}

/// A case's problem, or a bound it broke.
fn failure(text: &str, v: &Verdict) -> Option<String> {
    let bound = case_time();
    let why = v
        .problem()
        .or_else(|| (v.time > bound).then(|| format!("took {:?} (bound {bound:?})", v.time)));
    let why = why.or_else(|| {
        (v.peak_bytes > CASE_BYTES).then(|| format!("peak heap {} MB", v.peak_bytes >> 20))
    });
    why.map(|w| format!("{w}\n--- case ---\n{text}\n------------"))
}

#[test]
fn campaign_ends_every_case_in_a_declaration_or_an_error_inside_the_text() {
    let cases = env_or("EP_FUZZ_CASES", 20_000);
    let seed = env_or("EP_FUZZ_SEED", 1);
    let corpus = corpus(&root());
    assert!(corpus.len() >= 100, "corpus of {} texts", corpus.len());
    let started = Instant::now();
    // Two threads, each taking every other case: a case depends on (seed, index) alone.
    let threads = 2u64;
    let results: Vec<(Vec<String>, usize, usize, Duration, usize)> = std::thread::scope(|s| {
        let handles: Vec<_> = (0..threads)
            .map(|k| {
                let corpus = &corpus;
                s.spawn(move || {
                    let (mut failures, mut accepted, mut tokens) = (Vec::new(), 0, 0);
                    let (mut slowest, mut peak) = (Duration::ZERO, 0);
                    for i in (k..cases).step_by(threads as usize) {
                        let text = case(seed, i, corpus);
                        let v = run_case(&text);
                        accepted += usize::from(v.accepted);
                        tokens += usize::from(v.macro_refused.is_some());
                        slowest = slowest.max(v.time);
                        peak = peak.max(v.peak_bytes);
                        if let Some(f) = failure(&text, &v) {
                            failures.push(format!("case {i} (seed {seed}): {f}"));
                        }
                    }
                    (failures, accepted, tokens, slowest, peak)
                })
            })
            .collect();
        handles.into_iter().map(|h| h.join().unwrap()).collect()
    });
    let failures: Vec<String> = results.iter().flat_map(|r| r.0.clone()).collect();
    let accepted: usize = results.iter().map(|r| r.1).sum();
    let tokens: usize = results.iter().map(|r| r.2).sum();
    let slowest = results.iter().map(|r| r.3).max().unwrap();
    let peak = results.iter().map(|r| r.4).max().unwrap();
    eprintln!(
        "fuzz: {cases} cases (seed {seed}) in {:.1} s: {accepted} declared, {tokens} reached the \
         macro's engine, slowest {:.1} ms, peak heap {:.1} MB",
        started.elapsed().as_secs_f64(),
        slowest.as_secs_f64() * 1e3,
        peak as f64 / 1e6
    );
    // The campaign is not vacuous: it declares systems (reaching derivation and proofs) and
    // measures memory (the counting allocator is installed).
    assert!(
        accepted as u64 * 20 >= cases,
        "only {accepted} of {cases} declared"
    );
    assert!(
        peak > 0,
        "no heap measured: is the counting allocator installed?"
    );
    assert!(
        failures.is_empty(),
        "{} failing cases:\n{}",
        failures.len(),
        failures.join("\n")
    );
}

#[test]
fn cases_that_once_failed_stay_fixed() {
    let dir = root().join("tests/fuzz/regressions");
    let mut files: Vec<PathBuf> = std::fs::read_dir(&dir)
        .unwrap()
        .flatten()
        .map(|e| e.path())
        .filter(|p| p.extension().is_some_and(|e| e == "txt"))
        .collect();
    files.sort();
    assert!(
        !files.is_empty(),
        "no regression cases in {}",
        dir.display()
    );
    for path in files {
        let text = std::fs::read_to_string(&path).unwrap();
        let v = run_case(&text);
        if let Some(f) = failure(&text, &v) {
            panic!("{}: {f}", path.display());
        }
    }
}
