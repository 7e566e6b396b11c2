//! `ep section`, run as the built binary: the crossings it writes lie on the plane, cross it in
//! the asked direction and lie on one energy surface with the base state's Casimirs, all
//! judged by the heavy top's equations written out here by hand (not the generated code):
//!
//! `H = sum p_i^2 / (2 I_i) + m g chi.Gamma`, `dGamma/dt = Gamma × Omega`, `Omega_i = p_i / I_i`,
//! Casimirs `|Gamma|^2` and `p.Gamma`.
//!
//! The crossing times are checked against an independent path: the same orbit integrated with
//! a different method (Dop853 at a tight tolerance against Gauss6), whose crossings must agree.
//! Also: determinism in the seed, the CSV and SVG, and bad input (one line, exit 2).

use crate::support::{check_xml, ep, json, scratch, stderr};

/// The heavy top's default parameters (`ep list`): I = (1, 1.5, 2.5), m = g = 1,
/// chi = (0.1, 0.2, 0.9).
const INERTIA: [f64; 3] = [1.0, 1.5, 2.5];
const CHI: [f64; 3] = [0.1, 0.2, 0.9];

fn energy(x: &[f64]) -> f64 {
    (0..3)
        .map(|i| x[i] * x[i] / (2.0 * INERTIA[i]))
        .sum::<f64>()
        + (0..3).map(|i| CHI[i] * x[3 + i]).sum::<f64>()
}

/// `d g3 / dt = (Gamma × Omega)_3 = g1 w2 - g2 w1`.
fn g3_rate(x: &[f64]) -> f64 {
    x[3] * x[1] / INERTIA[1] - x[4] * x[0] / INERTIA[0]
}

/// The rows of a section CSV: orbit, t, then the six state components.
fn rows(path: &std::path::Path) -> Vec<Vec<f64>> {
    let text = std::fs::read_to_string(path).unwrap();
    let mut lines = text.lines();
    assert_eq!(lines.next().unwrap(), "orbit,t,p1,p2,p3,g1,g2,g3");
    lines
        .map(|l| l.split(',').map(|v| v.parse::<f64>().unwrap()).collect())
        .collect()
}

#[test]
fn crossings_lie_on_the_plane_rise_and_share_one_energy_surface() {
    let dir = scratch("section-surface");
    let csv = dir.join("s.csv");
    let svg = dir.join("s.svg");
    let v = json(&[
        "section",
        "heavy-top",
        "--plane",
        "g3=0",
        "--direction",
        "rising",
        "--count",
        "300",
        "--orbits",
        "12",
        "--method",
        "gauss6",
        "--dt",
        "0.02",
        "--out",
        csv.to_str().unwrap(),
        "--plot",
        svg.to_str().unwrap(),
        "--json",
    ]);
    assert_eq!(v["points"], 300);
    assert_eq!(v["orbits"], 12);
    assert_eq!(v["short_orbits"], 0);
    let e = v["energy"].as_f64().unwrap();
    // The default state's energy, by hand.
    let base = [0.4, -0.3, 2.0, 0.1, 0.2, 0.974_679_434_480_896_4];
    assert!((e - energy(&base)).abs() < 1e-14, "{e}");
    let spin_along_gravity: f64 = (0..3).map(|i| base[i] * base[3 + i]).sum();
    let rows = rows(&csv);
    assert_eq!(rows.len(), 300);
    let mut per_orbit = [0usize; 12];
    let mut last_t = [f64::NEG_INFINITY; 12];
    for r in &rows {
        let orbit = r[0] as usize;
        let (t, x) = (r[1], &r[2..]);
        per_orbit[orbit] += 1;
        assert!(t > last_t[orbit], "times increase within an orbit");
        last_t[orbit] = t;
        assert!(x[5].abs() < 1e-12, "on the plane: g3 = {}", x[5]);
        assert!(g3_rate(x) > 0.0, "rising: dg3/dt = {}", g3_rate(x));
        // A crossing is a point of the step's collocation polynomial (cubic for Gauss6), not a
        // step end, so it keeps the invariants to the interpolant's accuracy, O(h^4) ~ 1e-7
        // h-scaled here, not to round-off as the steps do.
        assert!(
            (energy(x) - e).abs() < 1e-8 * e.abs(),
            "energy {}",
            energy(x)
        );
        let norm: f64 = x[3..].iter().map(|g| g * g).sum();
        assert!((norm - 1.0).abs() < 1e-8, "|Gamma|^2 = {norm}");
        let pg: f64 = (0..3).map(|i| x[i] * x[3 + i]).sum();
        assert!((pg - spin_along_gravity).abs() < 1e-8, "p.Gamma = {pg}");
    }
    assert!(per_orbit.iter().all(|&n| n == 25), "{per_orbit:?}");
    // The orbits differ: they are scattered about the base state, not copies of it.
    let firsts: Vec<f64> = (0..12)
        .map(|k| rows.iter().find(|r| r[0] as usize == k).unwrap()[4])
        .collect();
    assert!(firsts.windows(2).all(|w| w[0] != w[1]));
    let doc = std::fs::read_to_string(&svg).unwrap();
    check_xml(&doc);
    assert!(
        doc.matches("<circle").count() >= 300,
        "one dot per crossing"
    );
}

#[test]
fn crossing_times_agree_between_independent_methods() {
    let dir = scratch("section-methods");
    let run = |method: &[&str], name: &str| {
        let csv = dir.join(name);
        let mut args = vec![
            "section",
            "heavy-top",
            "--plane",
            "g3=0.3",
            "--direction",
            "both",
            "--count",
            "30",
            "--orbits",
            "3",
            "--out",
            csv.to_str().unwrap(),
            "--json",
        ];
        args.extend_from_slice(method);
        json(&args);
        rows(&csv)
    };
    let gauss = run(&["--method", "gauss6", "--dt", "0.005"], "g.csv");
    let dop = run(
        &["--method", "dop853", "--rtol", "1e-13", "--atol", "1e-15"],
        "d.csv",
    );
    assert_eq!(gauss.len(), dop.len());
    for (a, b) in gauss.iter().zip(&dop) {
        assert_eq!(a[0], b[0]);
        assert!((a[1] - b[1]).abs() < 1e-8, "t: {} vs {}", a[1], b[1]);
        for k in 2..8 {
            assert!((a[k] - b[k]).abs() < 1e-8, "x: {a:?} vs {b:?}");
        }
        assert!((a[7] - 0.3).abs() < 1e-12 && (b[7] - 0.3).abs() < 1e-12);
    }
    // Both directions alternate along an orbit.
    let signs: Vec<bool> = gauss
        .iter()
        .filter(|r| r[0] == 0.0)
        .map(|r| g3_rate(&r[2..]) > 0.0)
        .collect();
    assert!(signs.windows(2).all(|w| w[0] != w[1]), "{signs:?}");
}

#[test]
fn the_section_is_a_function_of_the_seed() {
    let dir = scratch("section-seed");
    let run = |seed: &str, name: &str| {
        let csv = dir.join(name);
        json(&[
            "section",
            "heavy-top",
            "--plane",
            "g3=0",
            "--count",
            "40",
            "--orbits",
            "4",
            "--seed",
            seed,
            "--out",
            csv.to_str().unwrap(),
            "--json",
        ]);
        std::fs::read_to_string(csv).unwrap()
    };
    assert_eq!(run("7", "a.csv"), run("7", "b.csv"));
    assert_ne!(run("7", "a.csv"), run("8", "c.csv"));
}

#[test]
fn bad_input_is_one_line_and_exit_2() {
    let cases: &[(&[&str], &str)] = &[
        (&["section", "heavy-top", "--plane", "g9=0"], "g9"),
        (&["section", "heavy-top", "--plane", "g3"], "plane"),
        (
            &["section", "heavy-top", "--plane", "g3=0", "--count", "0"],
            "count",
        ),
        (
            &[
                "section",
                "heavy-top",
                "--plane",
                "g3=0",
                "--count",
                "5",
                "--orbits",
                "6",
            ],
            "orbits",
        ),
        (
            &["section", "heavy-top", "--plane", "g3=0", "--count", "1e9"],
            "count",
        ),
        (
            &["section", "heavy-top", "--plane", "g3=0", "--axes", "p1"],
            "axes",
        ),
        (
            &["section", "heavy-top", "--plane", "g3=0", "--axes", "p1,q7"],
            "q7",
        ),
        (
            &[
                "section",
                "heavy-top",
                "--plane",
                "g3=0",
                "--direction",
                "up",
            ],
            "direction",
        ),
        // Below the bottom of the potential there is no energy surface.
        (
            &[
                "section",
                "heavy-top",
                "--plane",
                "g3=0",
                "--energy",
                "-100",
            ],
            "level set",
        ),
        // |Gamma| = 1 never reaches g3 = 2.
        (&["section", "heavy-top", "--plane", "g3=2"], "level set"),
        (
            &["section", "bmt", "--plane", "u1=0"],
            "no Poincaré sections",
        ),
        (
            &["section", "heavy-top", "--plane", "g3=0", "--out", "x.json"],
            "csv",
        ),
    ];
    for (args, needle) in cases {
        let o = ep(args);
        let err = stderr(&o);
        assert_eq!(o.status.code(), Some(2), "ep {args:?}: {err}");
        assert_eq!(err.trim().lines().count(), 1, "ep {args:?}: {err}");
        assert!(
            err.to_lowercase().contains(&needle.to_lowercase()),
            "ep {args:?}: {err} lacks {needle}"
        );
    }
}

#[test]
fn a_step_budget_that_runs_out_is_a_numerical_error() {
    let o = ep(&[
        "section",
        "heavy-top",
        "--plane",
        "g3=0",
        "--count",
        "100",
        "--max-steps",
        "1000",
    ]);
    assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
    assert!(stderr(&o).contains("--max-steps"), "{}", stderr(&o));
}
