//! The declaration cache and the memory of dropped declarations: a cached text takes new
//! parameter values (checked against the closed-form Euler equations of the free rigid body),
//! and declaring 2,000 different texts, evaluating and dropping each, leaves the resident
//! memory within 30 MB of where it started (native code, tapes and metadata freed).

use std::collections::BTreeMap;

use ep_core::nalgebra::SVector;
use ep_core::LiePoisson;
use ep_declare::{declare_with, Backend};
use ep_tests::at_size::at_size;

/// The free rigid body with moments of inertia `i1, i2, i3` and `c` added to the first (so
/// each `c` is a new text).
fn free_body(c: &str) -> String {
    format!(
        "algebra = so3, velocity = [w1, w2, w3], momentum = [p1, p2, p3],
         lagrangian = 0.5 * ((i1 + {c}) * w1 * w1 + i2 * w2 * w2 + i3 * w3 * w3)"
    )
}

fn params(i: [f64; 3]) -> BTreeMap<String, f64> {
    BTreeMap::from([
        ("i1".to_string(), i[0]),
        ("i2".to_string(), i[1]),
        ("i3".to_string(), i[2]),
    ])
}

/// Euler's equations `dp/dt = p × w`, `w = (p1/i1, p2/i2, p3/i3)`, written out here.
fn euler(p: [f64; 3], i: [f64; 3]) -> [f64; 3] {
    let w = [p[0] / i[0], p[1] / i[1], p[2] / i[2]];
    [
        p[1] * w[2] - p[2] * w[1],
        p[2] * w[0] - p[0] * w[2],
        p[0] * w[1] - p[1] * w[0],
    ]
}

/// The same text declared again with other parameter values (a cache hit) evaluates with the
/// new values, and the first declaration keeps its own, through both back ends.
#[test]
fn a_cached_text_takes_new_parameter_values() {
    let text = free_body("0.0");
    let p = [0.3, -0.7, 1.1];
    for backend in [Backend::Native, Backend::Tape] {
        let first = declare_with(&text, &params([1.0, 2.0, 3.0]), backend).expect("declares");
        let second = declare_with(&text, &params([1.5, 2.0, 4.0]), backend).expect("declares");
        let again = declare_with(&text, &params([1.0, 2.0, 3.0]), backend).expect("declares");
        for (d, i) in [
            (&first, [1.0, 2.0, 3.0]),
            (&second, [1.5, 2.0, 4.0]),
            (&again, [1.0, 2.0, 3.0]),
        ] {
            let got = d.rhs(&p).expect("three components");
            let want = euler(p, i);
            for k in 0..3 {
                assert!(
                    (got[k] - want[k]).abs() <= 1e-15,
                    "{}: dp{}/dt = {} against {}",
                    backend.name(),
                    k + 1,
                    got[k],
                    want[k]
                );
            }
        }
        // A value for a name that is no parameter is still refused on a cached text.
        let mut wrong = params([1.0, 2.0, 3.0]);
        wrong.insert("i4".to_string(), 1.0);
        assert!(declare_with(&text, &wrong, backend).is_err());
    }
}

/// The resident set size in bytes (`/proc/self/statm`, pages).
fn resident_bytes() -> usize {
    let statm = std::fs::read_to_string("/proc/self/statm").expect("/proc/self/statm");
    let pages: usize = statm
        .split_whitespace()
        .nth(1)
        .and_then(|s| s.parse().ok())
        .expect("the resident page count");
    pages * 4096
}

const CHILD: &str = "EP_TESTS_MEMORY_CHILD";

/// 2,000 different texts declared natively, each evaluated through `DeclaredSystem` (its
/// right-hand side, Jacobian, energy, invariants' names) and dropped, the cache emptied: the
/// resident memory grows by less than 30 MB. Measured in a child process running this test
/// alone, so that the other tests of the binary do not move the number.
#[test]
fn dropped_declarations_free_their_memory() {
    if std::env::var_os(CHILD).is_none() {
        let exe = std::env::current_exe().expect("the test binary");
        let out = std::process::Command::new(exe)
            .args([
                "native_cache::dropped_declarations_free_their_memory",
                "--exact",
                "--test-threads=1",
                "--nocapture",
            ])
            .env(CHILD, "1")
            .output()
            .expect("the test binary runs");
        let text = String::from_utf8_lossy(&out.stdout).to_string()
            + &String::from_utf8_lossy(&out.stderr);
        assert!(out.status.success(), "{text}");
        assert!(text.contains("1 passed"), "the child ran no test: {text}");
        return;
    }
    let x = SVector::<f64, 3>::new(0.3, -0.7, 1.1);
    let one = |k: usize| {
        let d = declare_with(
            &free_body(&format!("0.{k:04}")),
            &params([1.0, 2.0, 3.0]),
            Backend::Native,
        )
        .expect("declares");
        assert_eq!(d.backend(), Backend::Native);
        let sys = at_size::<3>(&d).expect("three components");
        let sum: f64 = sys.rhs(&x).sum() + sys.jacobian(&x).sum() + sys.energy(&x);
        assert!(sum.is_finite());
        assert!(sys.conserved_names().is_empty());
    };
    // The first declarations set up what lives for the whole process (the instruction set,
    // thread-local buffers, the allocator's arenas).
    for k in 0..50 {
        one(9000 + k);
    }
    ep_declare::clear_cache();
    let start = resident_bytes();
    for k in 0..2000 {
        one(k);
    }
    ep_declare::clear_cache();
    let end = resident_bytes();
    let grown = end.saturating_sub(start);
    println!("resident memory: {start} bytes before, {end} after 2,000 declarations");
    assert!(
        grown < 30 << 20,
        "2,000 dropped declarations left {grown} more bytes resident"
    );
}
