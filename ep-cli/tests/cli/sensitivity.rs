//! `ep sensitivity`: the JSON of every declared system, and the derivatives it prints checked
//! against differences of whole `ep simulate` runs (an independent path: plain runs from
//! perturbed initial states and `--set` parameters, through the same command line).

use crate::support::{ep, json, RELATIVISTIC, SYSTEMS};
use serde_json::Value;

fn numbers(v: &Value) -> Vec<f64> {
    v.as_array()
        .unwrap_or_else(|| panic!("not an array: {v}"))
        .iter()
        .map(|x| x.as_f64().unwrap())
        .collect()
}

fn joined(x: &[f64]) -> String {
    x.iter()
        .map(|v| format!("{v:e}"))
        .collect::<Vec<_>>()
        .join(",")
}

const RUN: [&str; 6] = ["--method", "gauss6", "--dt", "0.01", "--t-end", "2"];

fn simulated(state: &[f64], set: &[String]) -> Vec<f64> {
    let state = joined(state);
    let mut args = vec!["simulate", "heavy-top", "--json", "--state", state.as_str()];
    args.extend(RUN);
    for s in set {
        args.push("--set");
        args.push(s);
    }
    numbers(&json(&args)["final_state"])
}

#[test]
fn every_declared_system_prints_both_sensitivities() {
    for name in SYSTEMS {
        let v = json(&["sensitivity", name, "--t-end", "0.5"]);
        let n = v["state_names"].as_array().unwrap().len();
        let p = v["parameters"].as_array().unwrap().len();
        assert_eq!(v["system"], name);
        assert_eq!(numbers(&v["final_state"]).len(), n);
        let dx_dx0 = v["dx_dx0"].as_array().unwrap();
        let dx_dp = v["dx_dp"].as_array().unwrap();
        assert_eq!(dx_dx0.len(), n, "{name}");
        assert_eq!(dx_dp.len(), n, "{name}");
        assert!(dx_dx0.iter().all(|r| numbers(r).len() == n), "{name}");
        assert!(dx_dp.iter().all(|r| numbers(r).len() == p), "{name}");
    }
}

#[test]
fn heavy_top_sensitivities_match_differences_of_simulate_runs() {
    let x0 = [0.4, -0.3, 1.1, 0.2, 0.3, 0.9];
    let state = joined(&x0);
    let mut args = vec!["sensitivity", "heavy-top", "--state", state.as_str()];
    args.extend(RUN);
    let v = json(&args);
    let dx_dx0: Vec<Vec<f64>> = v["dx_dx0"]
        .as_array()
        .unwrap()
        .iter()
        .map(numbers)
        .collect();
    let dx_dp: Vec<Vec<f64>> = v["dx_dp"].as_array().unwrap().iter().map(numbers).collect();
    let delta = 1e-6;
    for k in 0..6 {
        let (mut plus, mut minus) = (x0, x0);
        plus[k] += delta;
        minus[k] -= delta;
        let (a, b) = (simulated(&plus, &[]), simulated(&minus, &[]));
        for i in 0..6 {
            let fd = (a[i] - b[i]) / (2.0 * delta);
            assert!(
                (dx_dx0[i][k] - fd).abs() < 1e-7,
                "dx{i}/dx0_{k}: {} vs {fd}",
                dx_dx0[i][k]
            );
        }
    }
    let listing = json(&["list", "--json"]);
    let top = listing["systems"]
        .as_array()
        .unwrap()
        .iter()
        .find(|s| s["name"] == "heavy-top")
        .unwrap();
    let params: Vec<(String, f64)> = v["parameters"]
        .as_array()
        .unwrap()
        .iter()
        .map(|p| {
            let name = p.as_str().unwrap().to_string();
            let value = top["parameters"][&name].as_f64().unwrap();
            (name, value)
        })
        .collect();
    for (k, (name, value)) in params.iter().enumerate() {
        let a = simulated(&x0, &[format!("{name}={:e}", value + delta)]);
        let b = simulated(&x0, &[format!("{name}={:e}", value - delta)]);
        for i in 0..6 {
            let fd = (a[i] - b[i]) / (2.0 * delta);
            assert!(
                (dx_dp[i][k] - fd).abs() < 1e-7,
                "dx{i}/d{name}: {} vs {fd}",
                dx_dp[i][k]
            );
        }
    }
}

#[test]
fn a_system_without_a_parameter_jacobian_is_a_usage_error() {
    let out = ep(&["sensitivity", RELATIVISTIC[0]]);
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8(out.stderr).unwrap();
    assert_eq!(err.lines().count(), 1, "{err}");
    assert!(err.contains("no generated parameter Jacobian"), "{err}");
}
