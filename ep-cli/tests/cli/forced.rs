//! Forced systems in the `ep` program (`damped-spacecraft`, `friction-top`): forces set through
//! the parameters, the energy reported as not conserved, and the results against closed forms
//! derived by hand (not by the code under test).

use crate::support::{ep, json, ok, scratch, stderr};
use serde_json::Value;

fn numbers(v: &Value) -> Vec<f64> {
    v.as_array()
        .unwrap_or_else(|| panic!("not an array: {v}"))
        .iter()
        .map(|x| x.as_f64().unwrap())
        .collect()
}

/// The damped spacecraft (`a = 2, c = 1`, default state `Pi = (0.6, -0.4, 0.2)`) with `k`
/// and `tau` set on the command line: `w3(t) = tau/k + (w3(0) - tau/k) e^{-k t / c}` and the
/// transverse rate's modulus `|z(t)| = |z(0)| e^{-k t / a}` (it turns, its size only decays).
#[test]
fn damped_spacecraft_spins_up_as_the_closed_form_says() {
    let (a, c, k, tau, t): (f64, f64, f64, f64, f64) = (2.0, 1.0, 0.1, 0.5, 20.0);
    let v = json(&[
        "simulate",
        "damped-spacecraft",
        "--set",
        "k=0.1",
        "--set",
        "tau=0.5",
        "--t-end",
        "20",
        "--method",
        "gauss6",
        "--dt",
        "0.01",
        "--json",
    ]);
    assert_eq!(v["parameters"]["k"], 0.1);
    assert_eq!(v["energy_conserved"], false);
    let x = numbers(&v["final_state"]);
    let w3 = tau / k + (0.2 / c - tau / k) * (-k * t / c).exp();
    let transverse = (0.3f64.hypot(0.2)) * (-k * t / a).exp();
    assert!((x[2] - c * w3).abs() < 1e-10, "p3 = {} vs {}", x[2], c * w3);
    assert!(
        (x[0].hypot(x[1]) - a * transverse).abs() < 1e-10,
        "|(p1, p2)| = {} vs {}",
        x[0].hypot(x[1]),
        a * transverse
    );
    // The energy grew from 0.15 by the work of the torque; that is no conservation error.
    assert!(v["energy"]["max_abs"].as_f64().unwrap() > 1.0);
}

#[test]
fn the_summary_says_the_energy_is_not_conserved() {
    let forced = ok(&["simulate", "friction-top", "--t-end", "2"]);
    assert!(forced.contains("(not conserved)"), "{forced}");
    assert!(
        forced.contains("the energy is not conserved: the declared force does work"),
        "{forced}"
    );
    let free = ok(&["simulate", "heavy-top", "--t-end", "2"]);
    assert!(!free.contains("not conserved"), "{free}");
    let list = json(&["list", "--json"]);
    let conserved = |name: &str| {
        list["systems"]
            .as_array()
            .unwrap()
            .iter()
            .find(|s| s["name"] == name)
            .unwrap_or_else(|| panic!("{name} listed"))["energy_conserved"]
            .clone()
    };
    assert_eq!(conserved("damped-spacecraft"), false);
    assert_eq!(conserved("friction-top"), false);
    assert_eq!(conserved("heavy-top"), true);
    let text = ok(&["list"]);
    assert!(
        text.contains("  conserved   gravity_norm\n  energy      not conserved"),
        "{text}"
    );
}

/// Pivot friction: `dE/dt = -k |Omega|^2 <= 0`, so the recorded energy never rises (beyond
/// round-off) and falls in all; `|Gamma|^2` stays 1 (proved along the forced flow).
#[test]
fn friction_top_loses_energy_and_keeps_gravity_norm() {
    let dir = scratch("friction-top");
    let path = dir.join("run.json");
    ok(&[
        "simulate",
        "friction-top",
        "--set",
        "k=0.2",
        "--t-end",
        "10",
        "--out",
        path.to_str().unwrap(),
    ]);
    let run: Value = serde_json::from_str(&std::fs::read_to_string(&path).unwrap()).unwrap();
    let energy = numbers(&run["energy_values"]);
    for pair in energy.windows(2) {
        assert!(pair[1] <= pair[0] + 1e-12, "energy rose: {pair:?}");
    }
    assert!(energy[0] - energy[energy.len() - 1] > 0.1, "{energy:?}");
    let v = json(&[
        "simulate",
        "friction-top",
        "--set",
        "k=0.2",
        "--t-end",
        "10",
        "--json",
    ]);
    let drift = v["max_invariant_deviation"]["gravity_norm"]
        .as_f64()
        .unwrap();
    assert!(drift < 1e-12, "gravity_norm drifted by {drift:e}");
}

/// `ep sensitivity` on the damped spacecraft: `dp3(T)/dtau = (c/k)(1 - e^{-k T / c})` from
/// the closed form of `w3`.
#[test]
fn sensitivity_to_the_torque_matches_the_closed_form() {
    let (c, k, t): (f64, f64, f64) = (1.0, 0.1, 3.0);
    let v = json(&[
        "sensitivity",
        "damped-spacecraft",
        "--t-end",
        "3",
        "--method",
        "gauss6",
        "--dt",
        "0.01",
    ]);
    let names = v["parameters"].as_array().unwrap();
    let tau = names.iter().position(|n| n == "tau").unwrap();
    let row = numbers(&v["dx_dp"][2]);
    let expected = c / k * (1.0 - (-k * t / c).exp());
    assert!(
        (row[tau] - expected).abs() < 1e-10,
        "{} vs {expected}",
        row[tau]
    );
}

#[test]
fn bad_parameters_and_sections_are_one_line_and_exit_2() {
    let cases: [(&[&str], &str); 4] = [
        (
            &["simulate", "damped-spacecraft", "--set", "k=-1"],
            "must be >= 0",
        ),
        (
            &["simulate", "damped-spacecraft", "--set", "tau=abc"],
            "not a number",
        ),
        (
            &["simulate", "friction-top", "--set", "damping=1"],
            "did you mean",
        ),
        (
            &["section", "friction-top", "--plane", "g3=0"],
            "the system is forced",
        ),
    ];
    for (args, expect) in cases {
        let o = ep(args);
        let err = stderr(&o);
        assert_eq!(o.status.code(), Some(2), "{args:?}: {err}");
        assert_eq!(err.trim().lines().count(), 1, "{args:?}: {err}");
        assert!(err.contains(expect), "{args:?}: {err}");
    }
}
