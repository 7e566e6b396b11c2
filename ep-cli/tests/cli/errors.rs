//! Bad input and failing runs of the built `ep` binary: one line on stderr that names the
//! problem (with the closest valid names), exit status 2 for input and 1 for a numerical
//! failure, nothing on stdout, never a panic.

use crate::support::{ep, json, scratch, stderr};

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
    // A run too long to record is refused up front...
    fails(
        &[
            "simulate",
            "heavy-top",
            "--dt",
            "1e-6",
            "--max-steps",
            "1e9",
        ],
        2,
        &[
            "would record 5.000e7 states",
            "raise --record-every or --dt",
        ],
    );
    // ...and one with more steps than the step budget, naming the budget.
    fails(
        &["simulate", "heavy-top", "--dt", "1e-9"],
        2,
        &[
            "would take 5.000e10 steps",
            "more than --max-steps 10000000",
            "raise --max-steps, raise --dt or shorten --t-end",
        ],
    );
}

/// Negative numbers are values, each value is checked against its own domain with a
/// message naming the setting, and every run's work is bounded before it starts where it can be.
#[test]
fn negative_values_domains_and_budgets() {
    // Negative numbers reach the value parsers (not "unexpected argument '-1'") and are judged
    // by the domain of what they set.
    // A negative field is the field reversed (along -z): the anomalous precession has the same
    // rate a e |B| / 2 pi m (Jackson 11.11) in the other sense. Compared with the +1.45 T run,
    // an independent run of the same physics; zero is no field at all and is refused.
    let reversed = json(&["g2", "--field", "-1.45", "--magic", "--json"]);
    let forward = json(&["g2", "--field", "1.45", "--magic", "--json"]);
    let rate = |v: &serde_json::Value, key: &str| v[key].as_f64().expect("a number");
    let (f_rev, f_fwd) = (rate(&reversed, "f_a_hz"), rate(&forward, "f_a_hz"));
    assert!(
        (f_rev - f_fwd).abs() <= 1e-9 * f_fwd,
        "{f_rev} against {f_fwd}"
    );
    let (w_rev, w_fwd) = (
        rate(&reversed, "omega_a_rad_s"),
        rate(&forward, "omega_a_rad_s"),
    );
    assert!(
        w_rev * w_fwd < 0.0,
        "the sense reverses: {w_rev} against {w_fwd}"
    );
    fails(
        &["g2", "--field", "0", "--magic"],
        2,
        &["`field` = 0", "nonzero"],
    );
    fails(
        &["g2", "--field", "1.45", "--magic", "--anomaly", "-0.5"],
        2,
        &["`anomaly` = -0.5", "needs a > 0"],
    );
    fails(
        &["g2", "--field", "1.45", "--magic", "--mass-mev", "-105"],
        2,
        &["`mass_mev` = -105"],
    );
    // A negative charge is physics: accepted (the positive muon's antiparticle).
    let o = ep(&[
        "g2", "--field", "1.45", "--magic", "--charge", "-1", "--json",
    ]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    // A negative field component of a relativistic system is physics too.
    let o = ep(&["simulate", "bmt", "--set", "b3=-1", "--t-end", "0.5"]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    // Malformed ranges are refused, not read as 0..0.1.
    fails(
        &["stability", "lagrange-top", "--sweep", "spin=0...10"],
        2,
        &["malformed range `0...10`"],
    );
    // Domains: an inertia must be > 0, named; zero is bad input, not a singular Newton matrix.
    fails(
        &["simulate", "heavy-top", "--set", "i1=-1"],
        2,
        &["heavy-top: i1 = -1 must be > 0", "moment of inertia"],
    );
    fails(
        &["simulate", "heavy-top", "--set", "i1=0"],
        2,
        &["i1 = 0 must be > 0"],
    );
    fails(&["simulate", "kirchhoff", "--set", "m2=0"], 2, &["m2 = 0"]);
    fails(
        &["simulate", "manakov-top", "--set", "j1=0", "--set", "j2=0"],
        2,
        &["j1 + j2 = 0 must be > 0"],
    );
    fails(
        &["stability", "free-rigid-body", "--sweep", "i1=-1..2"],
        2,
        &["free-rigid-body: i1 = -1 must be > 0"],
    );
    // A field, gravity, a centre of mass: any finite real, negative included.
    let o = ep(&[
        "simulate",
        "heavy-top",
        "--set",
        "g=-9.81",
        "--set",
        "chi1=-1",
        "--t-end",
        "1",
    ]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    // Tolerances below what double precision delivers are refused before the run...
    fails(
        &[
            "simulate",
            "heavy-top",
            "--method",
            "dopri5",
            "--rtol",
            "1e-30",
            "--atol",
            "5e-324",
            "--t-end",
            "1",
        ],
        2,
        &["rtol must be at least 2.2e-15"],
    );
    // ...and an adaptive run that needs more steps than its budget stops there, naming it
    // (the stiff top, `g = 1e10`, with a small budget to keep the test short).
    fails(
        &[
            "simulate",
            "heavy-top",
            "--set",
            "g=1e10",
            "--method",
            "dopri5",
            "--t-end",
            "100",
            "--max-steps",
            "1e5",
        ],
        1,
        &["exceeded max_steps = 100000 steps", "raise --max-steps"],
    );
    fails(
        &[
            "simulate",
            "heavy-top",
            "--method",
            "dopri5",
            "--max-steps",
            "1e9",
        ],
        2,
        &[
            "may record up to",
            "raise --record-every or lower --max-steps",
        ],
    );
    // A large field: the step follows the cyclotron period, so the run is refused with an
    // estimate instead of stalling (the relativistic defaults are about ten seconds of work).
    for system in [
        "reduced-charged-particle",
        "bmt",
        "charged-spinning-particle",
    ] {
        fails(
            &["simulate", system, "--set", "b3=1e6", "--t-end", "1"],
            2,
            &["the run would take 2.000e7 steps", "raise --max-steps"],
        );
    }
}

/// Non-finite numbers are an error, never a verdict or `inf` in JSON, and messages
/// name the setting the user gave.
#[test]
fn non_finite_results_are_errors() {
    // A Jacobian that overflows: no "spectrally stable" from inf.
    fails(
        &[
            "stability",
            "free-rigid-body",
            "--equilibrium",
            "axis=2,spin=1e155",
        ],
        1,
        &["not finite", "no stability verdict"],
    );
    fails(
        &[
            "stability",
            "free-rigid-body",
            "--equilibrium",
            "axis=2,spin=1e155",
            "--json",
        ],
        1,
        &["no stability verdict"],
    );
    fails(
        &["g2", "--field", "1e300", "--magic", "--json"],
        2,
        &["`field` = 1e300", "use a smaller field"],
    );
    // The Lorentz factor, not the number of periods, is what makes this run too long.
    fails(
        &["g2", "--gamma", "1e300", "--field", "1.45"],
        2,
        &["`gamma` = 1e300", "use a smaller gamma"],
    );
    fails(
        &["g2", "--field", "1.45", "--magic", "--periods", "1e9"],
        2,
        &["`periods`", "ask for fewer"],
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
