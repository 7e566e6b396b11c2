//! Bad input and failing runs of the built `ep` binary: one line on stderr that names the
//! problem (with the closest valid names), exit status 2 for input and 1 for a numerical
//! failure, nothing on stdout, never a panic.

mod cli_support;

use cli_support::{ep, scratch, stderr};

/// Run `ep args`, expect exit status `code`, empty stdout and exactly one stderr line
/// containing every `hint`.
fn fails(args: &[&str], code: i32, hints: &[&str]) {
    let o = ep(args);
    let err = stderr(&o);
    assert_eq!(o.status.code(), Some(code), "ep {args:?}: {err}");
    assert!(o.stdout.is_empty(), "ep {args:?} printed to stdout");
    assert_eq!(err.lines().count(), 1, "ep {args:?}: not one line:\n{err}");
    assert!(
        err.starts_with("ep: ") && !err.contains("panicked"),
        "{err}"
    );
    for hint in hints {
        assert!(err.contains(hint), "ep {args:?}: `{hint}` not in: {err}");
    }
}

#[test]
fn unknown_names_suggest_the_closest() {
    fails(
        &["simulate", "heavy-tp"],
        2,
        &["unknown system `heavy-tp`", "did you mean `heavy-top`?"],
    );
    fails(
        &["equations", "lagrange"],
        2,
        &["did you mean `lagrange-top`?"],
    );
    fails(&["stability", "kirchof"], 2, &["did you mean `kirchhoff`?"]);
    fails(
        &["simulate", "heavy-top", "--set", "chi4=1"],
        2,
        &["unknown parameter `chi4`", "`chi1`", "`chi2`", "`chi3`"],
    );
    fails(
        &["simulate", "lagrange-top", "--set", "i2=1"],
        2,
        &["unknown parameter `i2`", "did you mean `i1` or `i3`?"],
    );
    fails(
        &["simulate", "heavy-top", "--method", "gaus4"],
        2,
        &["unknown method `gaus4`", "did you mean `gauss4`?"],
    );
    fails(
        &["stability", "heavy-top", "--equilibrium", "uprigth"],
        2,
        &["unknown equilibrium `uprigth`", "did you mean `upright`?"],
    );
    fails(
        &["stability", "lagrange-top", "--sweep", "spn=0..10"],
        2,
        &["unknown parameter `spn`", "did you mean `spin`?"],
    );
    fails(
        &["simulate", "heavy-top", "--bogus"],
        2,
        &["unexpected argument '--bogus'"],
    );
    fails(&["simulate"], 2, &["<SYSTEM>"]);
}

#[test]
fn malformed_and_out_of_domain_numbers() {
    fails(
        &["simulate", "heavy-top", "--set", "i1=abc"],
        2,
        &["`abc` is not a number"],
    );
    fails(
        &["simulate", "heavy-top", "--set", "i1"],
        2,
        &["NAME=VALUE"],
    );
    fails(
        &["simulate", "heavy-top", "--dt", "fast"],
        2,
        &["--dt", "`fast` is not a number"],
    );
    fails(
        &["simulate", "heavy-top", "--dt", "0"],
        2,
        &["--dt", "must be > 0"],
    );
    fails(
        &["simulate", "heavy-top", "--dt", "-0.1"],
        2,
        &["--dt", "must be > 0"],
    );
    fails(
        &["simulate", "heavy-top", "--t-end", "-1"],
        2,
        &["--t-end", "must be >= 0"],
    );
    fails(
        &["simulate", "heavy-top", "--t-end", "inf"],
        2,
        &["--t-end", "not finite"],
    );
    fails(
        &["simulate", "heavy-top", "--rtol", "0"],
        2,
        &["--rtol", "must be > 0"],
    );
    fails(
        &["simulate", "heavy-top", "--atol", "-1e-9"],
        2,
        &["--atol", "must be > 0"],
    );
    fails(
        &["simulate", "heavy-top", "--record-every", "0"],
        2,
        &["--record-every", "must be >= 1"],
    );
    fails(
        &["simulate", "heavy-top", "--state", "1,2,x,4,5,6"],
        2,
        &["`x` is not a number"],
    );
    fails(
        &["stability", "lagrange-top", "--sweep", "spin=0-10"],
        2,
        &["FROM..TO"],
    );
    fails(
        &["stability", "free-rigid-body", "--equilibrium", "axis=4"],
        2,
        &["`axis` must be one of 1, 2, 3"],
    );
    fails(
        &["stability", "free-rigid-body", "--sweep", "axis=1..3"],
        2,
        &["cannot be swept"],
    );
}

#[test]
fn wrong_state_lengths() {
    fails(
        &["simulate", "heavy-top", "--state", "1,2,3"],
        2,
        &[
            "--state has 3 components",
            "heavy-top has 6",
            "p1, p2, p3, g1, g2, g3",
        ],
    );
    fails(
        &["simulate", "free-rigid-body", "--state", "1,2,3,4"],
        2,
        &["--state has 4 components", "has 3"],
    );
    fails(
        &["stability", "free-rigid-body", "--state", "1,2"],
        2,
        &["2 components", "expected 3"],
    );
}

#[test]
fn unwritable_or_misnamed_outputs_fail_before_the_run() {
    fails(
        &[
            "simulate",
            "heavy-top",
            "--out",
            "/nonexistent-ep-dir/run.csv",
        ],
        2,
        &["--out", "/nonexistent-ep-dir/run.csv", "cannot write"],
    );
    fails(
        &[
            "simulate",
            "heavy-top",
            "--plot",
            "/nonexistent-ep-dir/run.svg",
        ],
        2,
        &["--plot", "cannot write"],
    );
    fails(
        &["simulate", "heavy-top", "--out", "run.txt"],
        2,
        &["must end in .csv or .json"],
    );
    fails(
        &["simulate", "heavy-top", "--plot", "run.png"],
        2,
        &["must end in .svg"],
    );
    // A directory is not a file.
    let dir = scratch("outdir");
    let d = dir.join("sub.csv");
    std::fs::create_dir_all(&d).unwrap();
    fails(
        &["simulate", "heavy-top", "--out", d.to_str().unwrap()],
        2,
        &["cannot write"],
    );
    // A run too long to record is refused up front.
    fails(
        &["simulate", "heavy-top", "--dt", "1e-9"],
        2,
        &["raise --record-every or --dt"],
    );
}

#[test]
fn equilibria_that_do_not_exist() {
    // The default heavy top's centre of mass is off every principal axis: it cannot spin upright.
    fails(
        &["stability", "heavy-top", "--set", "spin=1"],
        2,
        &["not on a principal axis", "--set chi1=0 --set chi2=0"],
    );
    // ...but it can once chi is on axis 3.
    let o = ep(&[
        "stability",
        "heavy-top",
        "--set",
        "chi1=0",
        "--set",
        "chi2=0",
        "--set",
        "spin=1",
        "--json",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    // A state that is not an equilibrium is a numerical verdict (status 1).
    fails(
        &["stability", "free-rigid-body", "--state", "1,1,1"],
        1,
        &["not an equilibrium"],
    );
    // No change of stability in the interval (the steady rotation about axis 3 is stable).
    fails(
        &["stability", "free-rigid-body", "--sweep", "spin=0.5..2"],
        1,
        &["no change of stability"],
    );
}

#[test]
fn numerical_failures_exit_1_and_leave_no_file() {
    let dir = scratch("numerical");
    let out = dir.join("failed.csv");
    let p = out.to_str().unwrap();
    // A step of 100 is far beyond the Newton iteration's reach for this top.
    fails(
        &[
            "simulate",
            "heavy-top",
            "--method",
            "implicit-midpoint",
            "--dt",
            "100",
            "--t-end",
            "1000",
            "--out",
            p,
        ],
        1,
        &["heavy-top", "Newton iteration did not converge"],
    );
    assert!(!out.exists(), "the output of a failed run is removed");
    // RK4 with h = 5 is unstable and overflows.
    fails(
        &[
            "simulate",
            "heavy-top",
            "--method",
            "rk4",
            "--dt",
            "5",
            "--t-end",
            "10000",
        ],
        1,
        &["non-finite"],
    );
}
