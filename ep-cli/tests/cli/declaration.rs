//! `ep simulate --declaration FILE.ep`: a system declared in a file runs like the built-in
//! with the same declaration (the reference: the compiled `heavy-top`, an independent path
//! through the macro's generated code), and a bad declaration is one line with the checker's
//! message and position, exit status 2.

use crate::support::{ep, json, scratch, stderr};

/// ep-systems' heavy top as a declaration file, with the CLI's default parameters.
const TOP: &str = "\
// The heavy top, as ep_systems::HeavyTop declares it.
algebra = so3,
velocity = [w1, w2, w3],
momentum = [p1, p2, p3],
advected(gamma = [g1, g2, g3], rep = vector),
lagrangian = 0.5 * (i1 * w1 * w1 + i2 * w2 * w2 + i3 * w3 * w3)
    - m * g * (chi1 * g1 + chi2 * g2 + chi3 * g3),
conserved(
    gravity_norm = g1 * g1 + g2 * g2 + g3 * g3,
    spin_along_gravity = p1 * g1 + p2 * g2 + p3 * g3,
),
param i1 = 1
param i2 = 1.5
param i3 = 2.5
param m = 1
param g = 1
param chi1 = 0.1
param chi2 = 0.2
param chi3 = 0.9
state = [0.4, -0.3, 2.0, 0.1, 0.2, 0.9746794344808964]
";

fn write(name: &str, text: &str) -> String {
    let dir = scratch(name);
    let path = dir.join("system.ep");
    std::fs::write(&path, text).expect("write the declaration");
    path.display().to_string()
}

fn final_state(v: &serde_json::Value) -> Vec<f64> {
    v["final_state"]
        .as_array()
        .expect("final_state")
        .iter()
        .map(|x| x.as_f64().expect("number"))
        .collect()
}

#[test]
fn a_declared_heavy_top_runs_like_the_built_in() {
    let path = write("declared-top", TOP);
    let run = [
        "--method", "gauss6", "--dt", "0.01", "--t-end", "5", "--json",
    ];
    let mut declared = vec!["simulate", "--declaration", path.as_str()];
    declared.extend(run);
    let a = json(&declared);
    let mut built_in = vec![
        "simulate",
        "heavy-top",
        "--state",
        "0.4,-0.3,2.0,0.1,0.2,0.9746794344808964",
    ];
    built_in.extend(run);
    let b = json(&built_in);
    let (xa, xb) = (final_state(&a), final_state(&b));
    assert_eq!(xa.len(), 6);
    for (p, q) in xa.iter().zip(&xb) {
        assert!((p - q).abs() < 1e-12, "declared {xa:?} vs built-in {xb:?}");
    }
    assert_eq!(a["system"], "declared");
    let dev = a["max_energy_deviation"]
        .as_f64()
        .expect("energy deviation");
    assert!(dev < 1e-12, "energy kept: {dev}");

    // `--set` overrides a `param` line: a heavier top runs differently.
    declared.extend(["--set", "m=2"]);
    let c = json(&declared);
    assert!((final_state(&c)[0] - xa[0]).abs() > 1e-6);
}

/// Expect exit status 2, nothing on stdout, one stderr line containing every hint.
fn refused(args: &[&str], hints: &[&str]) {
    let o = ep(args);
    let err = stderr(&o);
    assert_eq!(o.status.code(), Some(2), "ep {args:?}: {err}");
    assert!(o.stdout.is_empty());
    assert_eq!(err.lines().count(), 1, "not one line:\n{err}");
    for hint in hints {
        assert!(err.contains(hint), "`{hint}` not in: {err}");
    }
}

#[test]
fn bad_declarations_are_one_line_with_the_position() {
    let false_invariant = TOP.replace("conserved(\n", "conserved(\n    bad = p1 * p1,\n");
    let path = write("false-invariant", &false_invariant);
    refused(
        &["simulate", "--declaration", &path],
        &[
            "line 9, column 5:",
            "the declared invariant `bad` is not conserved by the derived equations",
        ],
    );
    let missing = TOP.replace("param chi3 = 0.9\n", "");
    let path = write("missing-param", &missing);
    refused(
        &["simulate", "--declaration", &path],
        &["line 7, column 40:", "`chi3`", "gives it no value"],
    );
    let bad_value = TOP.replace("param g = 1", "param g = heavy");
    let path = write("bad-value", &bad_value);
    refused(
        &["simulate", "--declaration", &path],
        &["line 16:", "is not a number (in `g = heavy`)"],
    );
    let short_state = TOP.replace("state = [0.4, ", "state = [");
    let path = write("short-state", &short_state);
    refused(
        &["simulate", "--declaration", &path],
        &["`state` has 5 values", "6 components"],
    );
    refused(
        &["simulate", "--declaration", "/nonexistent/top.ep"],
        &["cannot read it"],
    );
    let path = write("unknown-set", TOP);
    refused(
        &["simulate", "--declaration", &path, "--set", "chi4=1"],
        &["`chi4`, which the declaration does not use"],
    );
}

#[test]
fn the_declared_reduced_charged_particle_runs_its_first_order_flow() {
    // The example file (ep-systems' ReducedChargedParticle text) against the compiled system's
    // own flow integrated here: an independent path through the macro's generated code.
    use ep_core::nalgebra::SVector;
    use ep_core::{Method, Simulation};
    use ep_systems::relativistic::spinning::{ReducedChargedParticle, ReducedFlow};
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../examples/declarations/reduced-charged-particle.ep"
    );
    let a = json(&[
        "simulate",
        "--declaration",
        path,
        "--method",
        "gauss6",
        "--dt",
        "0.01",
        "--t-end",
        "1",
        "--json",
    ]);
    let xa = final_state(&a);
    assert_eq!(xa.len(), 35);
    let names = a["state_names"].as_array().expect("state_names");
    assert_eq!(
        (names[0].as_str(), names[34].as_str()),
        (Some("fj1"), Some("g44"))
    );
    let text = std::fs::read_to_string(path).expect("the example");
    let line = text
        .lines()
        .find_map(|l| l.strip_prefix("state = ["))
        .expect("a state line");
    let x0: Vec<f64> = line
        .trim_end_matches(']')
        .split(',')
        .map(|v| v.trim().parse().expect("a number"))
        .collect();
    let particle = ReducedChargedParticle {
        m: 1.0,
        lambda: 1e-3,
        e: 1.0,
        g_factor: 2.4,
    };
    let flow = ReducedFlow::new(&particle).expect("flow");
    let run = Simulation::new(&flow, SVector::<f64, 35>::from_column_slice(&x0))
        .method(Method::Gauss6)
        .dt(0.01)
        .t_end(1.0)
        .run()
        .expect("compiled run");
    for (k, (p, q)) in xa.iter().zip(run.last().iter()).enumerate() {
        assert!(
            (p - q).abs() < 1e-11 * (1.0 + q.abs()),
            "[{k}]: declared {p} vs compiled {q}"
        );
    }
}

#[test]
fn a_first_order_declaration_of_any_shape_runs() {
    // A spin in two fields, `l = lambda w3 - k e3.(u + v)` with u, v advected (configuration 6,
    // algebra so3, group matrix 3: state 15, a shape no built-in has). The axis s = g e3 obeys
    // ds/dt = (k / lambda) B x s with B = U + V fixed in space (here u0 + v0, g0 = 1): it
    // precesses about B at the rate k |B| / lambda. The reference is that closed form.
    let text = "\
algebra = so3,
velocity = [w1, w2, w3],
momentum = [p1, p2, p3],
advected(u = [u1, u2, u3], rep = vector),
advected(v = [v1, v2, v3], rep = vector),
lagrangian = lambda * w3 - k * (u3 + v3),
gauge(w3 = 1),
param lambda = 0.8
param k = 1.3
state = [0.6, 0, 0.8, 0, 0.6, 0.8, 1, 0, 0, 0, 1, 0, 0, 0, 1]
";
    let path = write("first-order-any-shape", text);
    let t_end = 2.0;
    let v = json(&[
        "simulate",
        "--declaration",
        &path,
        "--method",
        "gauss6",
        "--dt",
        "0.01",
        "--t-end",
        "2",
        "--json",
    ]);
    let x = final_state(&v);
    assert_eq!(x.len(), 15);
    let b: [f64; 3] = [0.6, 0.6, 1.6];
    let norm = (b[0] * b[0] + b[1] * b[1] + b[2] * b[2]).sqrt();
    let n = [b[0] / norm, b[1] / norm, b[2] / norm];
    let theta = 1.3 * norm * t_end / 0.8;
    // Rodrigues' rotation of s0 = e3 about n by theta.
    let (c, s) = (theta.cos(), theta.sin());
    let n_cross_e3 = [n[1], -n[0], 0.0];
    let expected: Vec<f64> = (0..3)
        .map(|i| {
            let e3 = if i == 2 { 1.0 } else { 0.0 };
            e3 * c + n_cross_e3[i] * s + n[i] * n[2] * (1.0 - c)
        })
        .collect();
    // The third column of the row-major g (entries 6..15).
    let axis = [x[6 + 2], x[6 + 5], x[6 + 8]];
    for (i, (got, want)) in axis.iter().zip(&expected).enumerate() {
        assert!(
            (got - want).abs() < 1e-9,
            "s[{i}]: {got} vs closed form {want}"
        );
    }
}
