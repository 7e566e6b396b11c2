//! Every subcommand of the built `ep` binary on every system, run as a user would run it.

use crate::support::{check_xml, ep_in, json, ok, scratch, stderr, stdout, RELATIVISTIC, SYSTEMS};
use serde_json::Value;

fn f(v: &Value) -> f64 {
    v.as_f64().unwrap_or_else(|| panic!("not a number: {v}"))
}

/// `ep list --json`, by system name.
fn listing() -> Vec<Value> {
    json(&["list", "--json"])["systems"]
        .as_array()
        .expect("systems")
        .clone()
}

/// The listing of the declared (`#[euler_poincare]`) systems only.
fn declared() -> Vec<Value> {
    listing()
        .into_iter()
        .filter(|s| SYSTEMS.contains(&s["name"].as_str().unwrap()))
        .collect()
}

fn system<'a>(list: &'a [Value], name: &str) -> &'a Value {
    list.iter()
        .find(|s| s["name"] == name)
        .unwrap_or_else(|| panic!("{name} not listed"))
}

#[test]
fn no_arguments_runs_the_demo_table_and_picture() {
    let dir = scratch("demo");
    let o = ep_in(&dir, &[]);
    assert!(o.status.success());
    let out = stdout(&o);
    // One row per method with the energy and Casimir columns; the structure-preserving methods
    // keep both to round-off over t = 100, the explicit ones drift above 1e-12.
    for (method, preserving) in [
        ("rk4", false),
        ("dopri5", false),
        ("implicit-midpoint", true),
        ("gauss4", true),
        ("gauss6", true),
    ] {
        let row = out
            .lines()
            .find(|l| l.starts_with("heavy-top") && l.split_whitespace().nth(1) == Some(method))
            .unwrap_or_else(|| panic!("no row for {method}: {out}"));
        let cols: Vec<&str> = row.split_whitespace().collect();
        let n = cols.len();
        let (de, dc): (f64, f64) = (cols[n - 3].parse().unwrap(), cols[n - 2].parse().unwrap());
        let sps: f64 = cols[n - 1].parse().unwrap();
        assert!(sps > 0.0);
        if preserving {
            assert!(de < 1e-13 && dc < 1e-13, "{row}");
        } else {
            assert!(de > 1e-12 && dc > 1e-12, "{row}");
        }
    }
    // rkmk4 steps by the coadjoint action: both Casimirs to round-off, the energy to O(h^4).
    let row = out
        .lines()
        .find(|l| l.starts_with("heavy-top") && l.split_whitespace().nth(1) == Some("rkmk4"))
        .unwrap_or_else(|| panic!("no row for rkmk4: {out}"));
    let cols: Vec<&str> = row.split_whitespace().collect();
    let n = cols.len();
    let (de, dc): (f64, f64) = (cols[n - 3].parse().unwrap(), cols[n - 2].parse().unwrap());
    assert!(dc < 1e-13 && de < 1e-7, "{row}");
    assert!(out.contains("wrote picture: ep-out/heavy-top.svg"), "{out}");
    let svg = std::fs::read_to_string(dir.join("ep-out/heavy-top.svg")).expect("the demo's SVG");
    assert!(svg.starts_with("<svg") && check_xml(&svg) > 100);
    assert!(svg.contains("Nutation") && svg.contains("Energy error"));
    // `ep demo` is the same program; `--t-end` shortens every run (and the test).
    let again = ep_in(&dir, &["demo", "--out-dir", "pics", "--t-end", "1"]);
    assert!(again.status.success() && dir.join("pics/heavy-top.svg").exists());
    let short = stdout(&again);
    assert!(short.contains("to t = 1, h = 0.01"), "{short}");
    let rk4 = short
        .lines()
        .find(|l| l.starts_with("heavy-top") && l.split_whitespace().nth(1) == Some("rk4"))
        .unwrap_or_else(|| panic!("no rk4 row: {short}"));
    assert_eq!(rk4.split_whitespace().nth(2), Some("100"), "{rk4}");
    let refused = ep_in(&dir, &["demo", "--t-end", "-1"]);
    assert_eq!(refused.status.code(), Some(2));
    assert_eq!(
        stderr(&refused).trim().lines().count(),
        1,
        "{}",
        stderr(&refused)
    );
}

#[test]
fn list_shows_every_system_with_algebra_state_and_parameter_defaults() {
    let list = listing();
    let names: Vec<&str> = list.iter().map(|s| s["name"].as_str().unwrap()).collect();
    assert_eq!(names, [&SYSTEMS[..], &RELATIVISTIC[..]].concat());
    let heavy = system(&list, "heavy-top");
    assert_eq!(heavy["algebra"], "so(3) ⋉ R^3");
    assert_eq!(heavy["state_size"], 6);
    assert_eq!(
        heavy["state_names"],
        serde_json::json!(["p1", "p2", "p3", "g1", "g2", "g3"])
    );
    assert_eq!(f(&heavy["parameters"]["chi3"]), 0.9);
    assert_eq!(system(&list, "kirchhoff")["algebra"], "se(3)");
    assert_eq!(system(&list, "free-rigid-body")["state_size"], 3);
    assert_eq!(
        f(&system(&list, "lagrange-top")["equilibria"][0]["parameters"]["spin"]),
        5.0
    );
    // The text form carries the same facts.
    let text = ok(&["list"]);
    for name in SYSTEMS {
        assert!(text.contains(&format!("{name} - ")), "{name}");
    }
    assert!(
        text.contains("i1=1 i2=1.5 i3=2.5 m=1 g=1 chi1=0.1 chi2=0.2 chi3=0.9"),
        "{text}"
    );
    assert!(text.contains("state (6)   p1 p2 p3 g1 g2 g3"));
}

#[test]
fn equations_of_every_system_in_unicode_and_latex() {
    // The declared systems' equations are in component form; the relativistic ones' are
    // checked in cli_g2.rs.
    for sys in declared() {
        let name = sys["name"].as_str().unwrap();
        let text = ok(&["equations", name]);
        for component in sys["state_names"].as_array().unwrap() {
            let line = format!("d{}/dt = ", component.as_str().unwrap());
            assert!(text.contains(&line), "{name}: no `{line}` in\n{text}");
        }
        let latex = ok(&["equations", name, "--latex"]);
        assert!(
            latex.contains("\\begin{aligned}") && latex.contains("\\dot{"),
            "{name}: {latex}"
        );
        assert!(!latex.contains("d/dt ="), "{name}: LaTeX, not Unicode");
    }
    // The heavy top's equations are docs/ARCHITECTURE.md's check: dPi/dt = Pi x Omega + m g Gamma x chi.
    let heavy = ok(&["equations", "heavy-top"]);
    assert!(
        heavy.contains("dp1/dt = −chi2·g·g3·m + chi3·g·g2·m + p2·w3 − p3·w2"),
        "{heavy}"
    );
}

#[test]
fn simulate_every_system_with_defaults_and_the_pinned_json_keys() {
    for sys in listing() {
        let name = sys["name"].as_str().unwrap();
        let v = json(&["simulate", name, "--t-end", "2", "--json"]);
        crate::support::assert_pinned_keys(&v, name);
        assert_eq!(v["system"], name);
        assert_eq!(v["method"], sys["defaults"]["method"]);
        assert_eq!(f(&v["t_end"]), 2.0);
        assert_eq!(v["state_names"], sys["state_names"]);
        assert_eq!(
            v["final_state"].as_array().unwrap().len(),
            sys["state_size"].as_u64().unwrap() as usize
        );
        // Fixed step: exactly t_end / dt steps.
        let dt = f(&sys["defaults"]["dt"]);
        assert_eq!(
            v["steps"].as_u64().unwrap(),
            (2.0 / dt).round() as u64,
            "{name}"
        );
        let invariants = v["max_invariant_deviation"].as_object().unwrap();
        let declared: Vec<&str> = sys["invariants"]
            .as_array()
            .unwrap()
            .iter()
            .map(|i| i.as_str().unwrap())
            .collect();
        assert_eq!(
            invariants
                .keys()
                .map(String::as_str)
                .collect::<Vec<_>>()
                .len(),
            declared.len()
        );
        // Every default method is a Gauss method: energy and invariants to round-off; a
        // forced system's energy changes by the work of its force instead.
        if v["energy_conserved"] == true {
            assert!(f(&v["max_energy_deviation"]) < 1e-12, "{name}: {v}");
        } else {
            assert!(f(&v["max_energy_deviation"]) > 1e-6, "{name}: {v}");
        }
        for d in declared {
            assert!(f(&invariants[d]) < 1e-11, "{name}: {d} {}", invariants[d]);
        }
        assert!(f(&v["wall_time_s"]) >= 0.0);
    }
}

#[test]
fn implicit_midpoint_keeps_the_heavy_top_casimirs_and_rk4_does_not() {
    let base = [
        "simulate",
        "heavy-top",
        "--dt",
        "0.05",
        "--t-end",
        "20",
        "--json",
        "--method",
    ];
    let mid = json(&[&base[..], &["implicit-midpoint"]].concat());
    assert_eq!(mid["method"], "implicit-midpoint");
    assert_eq!(mid["steps"], 400);
    for name in ["gravity_norm", "spin_along_gravity"] {
        assert!(
            f(&mid["max_invariant_deviation"][name]) < 1e-12,
            "{name}: {mid}"
        );
    }
    // The heavy top's energy is quadratic too, so the midpoint rule keeps it as well.
    assert!(f(&mid["max_energy_deviation"]) < 1e-12);
    let rk4 = json(&[&base[..], &["rk4"]].concat());
    assert!(
        f(&rk4["max_invariant_deviation"]["gravity_norm"]) > 1e-9,
        "{rk4}"
    );
    // Dopri5 is adaptive: the tolerances are used, dt is only the first step.
    let dopri = json(&[
        "simulate",
        "heavy-top",
        "--method",
        "dopri5",
        "--rtol",
        "1e-6",
        "--atol",
        "1e-8",
        "--t-end",
        "5",
        "--json",
    ]);
    assert_eq!(f(&dopri["settings"]["rtol"]), 1e-6);
    assert!(dopri["steps"].as_u64().unwrap() > 0);
}

#[test]
fn state_and_parameters_from_the_command_line() {
    // Steady rotation about axis 3 of the free body: an equilibrium, so the state stays put.
    let v = json(&[
        "simulate",
        "free-rigid-body",
        "--state",
        "0,0,1.5",
        "--set",
        "i3=0.5",
        "--t-end",
        "3",
        "--json",
    ]);
    assert_eq!(v["final_state"], serde_json::json!([0.0, 0.0, 1.5]));
    assert_eq!(f(&v["parameters"]["i3"]), 0.5);
    // Negative components are values, not flags.
    let v = json(&[
        "simulate",
        "free-rigid-body",
        "--state",
        "-1,0,0",
        "--t-end",
        "0",
        "--json",
    ]);
    assert_eq!(v["final_state"], serde_json::json!([-1.0, 0.0, 0.0]));
    assert_eq!(v["steps"], 0);
}

#[test]
fn csv_header_and_rows_follow_record_every() {
    let dir = scratch("csv");
    let path = dir.join("top.csv");
    let p = path.to_str().unwrap();
    let out = ok(&[
        "simulate",
        "lagrange-top",
        "--dt",
        "0.01",
        "--t-end",
        "1",
        "--record-every",
        "7",
        "--out",
        p,
    ]);
    assert!(out.contains(&format!("wrote trajectory: {p}")));
    let text = std::fs::read_to_string(&path).unwrap();
    let mut lines = text.lines();
    assert_eq!(
        lines.next(),
        Some("t,p1,p2,p3,g1,g2,g3,energy,gravity_norm,spin_along_gravity,axial_spin")
    );
    let rows: Vec<Vec<f64>> = lines
        .map(|l| l.split(',').map(|x| x.parse().unwrap()).collect())
        .collect();
    // 100 steps: the initial state, steps 7, 14, ..., 98, and the last one.
    assert_eq!(rows.len(), 1 + 14 + 1);
    assert!(rows.iter().all(|r| r.len() == 11));
    assert_eq!(rows[0][0], 0.0);
    assert!((rows[1][0] - 0.07).abs() < 1e-12);
    assert_eq!(rows[rows.len() - 1][0], 1.0);
    // The axial spin column is p3, conserved exactly.
    assert!(rows.iter().all(|r| r[10] == r[3] && r[3] == 3.0));
}

#[test]
fn json_trajectory_file() {
    let dir = scratch("json");
    let path = dir.join("body.json");
    ok(&[
        "simulate",
        "kirchhoff",
        "--t-end",
        "0.5",
        "--record-every",
        "10",
        "--out",
        path.to_str().unwrap(),
    ]);
    let v: Value = serde_json::from_str(&std::fs::read_to_string(&path).unwrap()).unwrap();
    assert_eq!(v["system"], "kirchhoff");
    // 50 steps every 10th: 6 states.
    assert_eq!(v["times"].as_array().unwrap().len(), 6);
    assert_eq!(v["states"].as_array().unwrap().len(), 6);
    assert_eq!(v["states"][0].as_array().unwrap().len(), 6);
    assert_eq!(
        v["invariant_values"]["impulse_norm"]
            .as_array()
            .unwrap()
            .len(),
        6
    );
}

#[test]
fn plots_of_every_system_are_well_formed_svg() {
    let dir = scratch("plots");
    for name in SYSTEMS {
        let path = dir.join(format!("{name}.svg"));
        let out = ok(&[
            "simulate",
            name,
            "--t-end",
            "1",
            "--record-every",
            "3",
            "--plot",
            path.to_str().unwrap(),
        ]);
        assert!(out.contains("wrote plot:"), "{out}");
        let svg = std::fs::read_to_string(&path).unwrap();
        assert!(
            svg.starts_with("<svg") && svg.trim_end().ends_with("</svg>"),
            "{name}"
        );
        assert!(check_xml(&svg) > 50, "{name}");
        assert!(
            svg.contains("<polyline") && svg.contains("time t") && svg.contains("Conservation"),
            "{name}"
        );
        let top = name.ends_with("-top") && !name.starts_with("manakov");
        assert_eq!(
            svg.contains("Nutation"),
            top,
            "{name}: nutation panel only for tops"
        );
    }
}

#[test]
fn sleeping_top_loses_stability_at_the_critical_spin() {
    // omega_c = 2 sqrt(I1 m g l) / I3 = 2 sqrt(1) / 0.5 = 4 (Kibble & Berkshire, eq. 12.26).
    let v = json(&[
        "stability",
        "lagrange-top",
        "--set",
        "i1=1",
        "--set",
        "i3=0.5",
        "--set",
        "m=1",
        "--set",
        "g=1",
        "--set",
        "l=1",
        "--sweep",
        "spin=0..10",
        "--json",
    ]);
    assert!((f(&v["critical"]) - 4.0).abs() < 1e-6, "{v}");
    let eig = v["eigenvalues"].as_array().unwrap();
    assert_eq!(eig.len(), 6);
    assert!(eig.iter().all(|e| e.as_array().map(Vec::len) == Some(2)));
    // Another parameter set: I1 = 1, I3 = 1, m g l = 1 gives omega_c = 2.
    let v = json(&[
        "stability",
        "lagrange-top",
        "--set",
        "i3=1",
        "--sweep",
        "spin=0..10",
        "--json",
    ]);
    assert!((f(&v["critical"]) - 2.0).abs() < 1e-6, "{v}");
    // The sweep may also run over a system parameter, with the spin fixed: at spin 5 and
    // I3 = 0.5 the top sleeps while I3^2 omega^2 = 6.25 > 4 I1 m g l, i.e. I1 < 1.5625.
    let v = json(&[
        "stability",
        "lagrange-top",
        "--equilibrium",
        "upright,spin=5",
        "--sweep",
        "i1=0.5..3",
        "--json",
    ]);
    assert!((f(&v["critical"]) - 1.5625).abs() < 1e-6, "{v}");
}

#[test]
fn a_sweep_reports_every_change_of_stability_inside_its_interval() {
    // Stable at both ends of [-5, 5] (|spin| above omega_c = 2 sqrt(I1 m g l) / I3 = 4, the
    // defaults I1 = 1, I3 = 0.5, m g l = 1) and unstable between: two changes, at -4 and +4,
    // which the ends alone would hide.
    let v = json(&[
        "stability",
        "lagrange-top",
        "--sweep",
        "spin=-5..5",
        "--json",
    ]);
    let changes = v["sweep"]["changes"].as_array().unwrap();
    assert_eq!(changes.len(), 2, "{v}");
    assert!((f(&changes[0]["critical"]) + 4.0).abs() < 1e-8, "{v}");
    assert!((f(&changes[1]["critical"]) - 4.0).abs() < 1e-8, "{v}");
    assert_eq!(f(&v["critical"]), f(&changes[0]["critical"]));
    assert_eq!(v["sweep"]["samples"], 64);
    let text = ok(&["stability", "lagrange-top", "--sweep", "spin=-5..5"]);
    assert!(text.contains("2 changes of stability on [-5, 5]"), "{text}");
    // With only the two ends sampled, the two changes cancel: reported as none, the message
    // saying what was looked at.
    let o = crate::support::ep(&[
        "stability",
        "lagrange-top",
        "--sweep",
        "spin=-5..5",
        "--sweep-samples",
        "2",
    ]);
    // A numerical verdict, not a usage error: status 1, as for any interval without a change.
    assert_eq!(o.status.code(), Some(1));
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(err.contains("spectrally stable at both ends"), "{err}");
    // Three samples see the unstable middle.
    let v = json(&[
        "stability",
        "lagrange-top",
        "--sweep",
        "spin=-5..5",
        "--sweep-samples",
        "3",
        "--json",
    ]);
    assert_eq!(v["sweep"]["changes"].as_array().unwrap().len(), 2, "{v}");
    let o = crate::support::ep(&[
        "stability",
        "lagrange-top",
        "--sweep",
        "spin=-5..5",
        "--sweep-samples",
        "1",
    ]);
    assert_eq!(o.status.code(), Some(2), "one sample is refused");
}

#[test]
fn stability_at_every_systems_default_equilibrium() {
    // The relativistic particles have no equilibria (relativistic.rs checks the error).
    for sys in declared() {
        let name = sys["name"].as_str().unwrap();
        let v = json(&["stability", name, "--json"]);
        let n = sys["state_size"].as_u64().unwrap() as usize;
        assert_eq!(v["eigenvalues"].as_array().unwrap().len(), n, "{name}");
        assert_eq!(v["equilibrium_state"].as_array().unwrap().len(), n);
        let text = ok(&["stability", name]);
        assert!(
            text.contains("eigenvalues of the linearization") && text.contains("verdict"),
            "{text}"
        );
    }
}

#[test]
fn free_rigid_body_axes_and_the_tennis_racket() {
    // Rotation about the middle axis of I = (2, 1, 2/3) at Omega2 = 1 grows at
    // Omega2 sqrt((I2 - I1)(I3 - I2) / (I1 I3)) = sqrt((-1)(-1/3) / (4/3)) = 1/2.
    let v = json(&[
        "stability",
        "free-rigid-body",
        "--equilibrium",
        "axis=2,spin=1",
        "--json",
    ]);
    assert!((f(&v["largest_real_part"]) - 0.5).abs() < 1e-12, "{v}");
    assert_eq!(v["spectrally_stable"], false);
    for axis in ["1", "3"] {
        let v = json(&[
            "stability",
            "free-rigid-body",
            "--equilibrium",
            &format!("steady,axis={axis}"),
            "--json",
        ]);
        assert_eq!(v["spectrally_stable"], true, "axis {axis}: {v}");
    }
    // Family parameters through --set mean the same as inside --equilibrium.
    let a = json(&["stability", "lagrange-top", "--set", "spin=3", "--json"]);
    let b = json(&[
        "stability",
        "lagrange-top",
        "--equilibrium",
        "upright,spin=3",
        "--json",
    ]);
    assert_eq!(a["eigenvalues"], b["eigenvalues"]);
    assert_eq!(a["spectrally_stable"], false, "spin 3 < 4 topples");
    // A state given directly.
    let v = json(&["stability", "free-rigid-body", "--state", "0,0,2", "--json"]);
    assert_eq!(v["spectrally_stable"], true);
}

#[test]
fn help_documents_the_syntax_and_quiet_keeps_results() {
    let help = ok(&["stability", "--help"]);
    for needle in [
        "--equilibrium",
        "--sweep",
        "NAME=FROM..TO",
        "upright(spin=5)",
        "steady(axis=3, spin=1)",
    ] {
        assert!(help.contains(needle), "{needle} not in\n{help}");
    }
    let o = crate::support::ep(&["--quiet", "simulate", "free-rigid-body", "--t-end", "1"]);
    assert!(o.status.success() && o.stderr.is_empty());
    assert!(stdout(&o).contains("conservation over"));
    assert!(ok(&["--version"]).starts_with("ep "));
}

#[test]
fn gravity_gradient_stabilizes_the_least_inertia_axis() {
    // I = (1, 2, 3), 3 mu / r^3 = 3, at rest with body axis j along the vertical: the attitude
    // modes have lambda^2 = 3 (i_j - i_b) / i_a and 3 (i_j - i_a) / i_b (a, b the other axes;
    // ep-systems/src/gravity_gradient.rs). Axis 1, the least inertia, is the stable one
    // (gravity-gradient stabilization, Hughes, "Spacecraft Attitude Dynamics"); axis 2 grows at
    // sqrt(3 (2 - 1) / 3) = 1, axis 3 at sqrt(3 (3 - 2) / 1) = sqrt(3).
    let stable = json(&[
        "stability",
        "gravity-gradient",
        "--equilibrium",
        "axis=1",
        "--json",
    ]);
    assert_eq!(stable["spectrally_stable"], true, "{stable}");
    for (axis, rate) in [("2", 1.0), ("3", 3f64.sqrt())] {
        let v = json(&[
            "stability",
            "gravity-gradient",
            "--equilibrium",
            &format!("vertical-axis,axis={axis}"),
            "--json",
        ]);
        assert_eq!(v["spectrally_stable"], false, "axis {axis}: {v}");
        assert!(
            (f(&v["largest_real_part"]) - rate).abs() < 1e-9,
            "axis {axis}: {v}"
        );
    }
    let text = ok(&["equations", "gravity-gradient"]);
    assert!(
        text.contains("dr11/dt") && text.contains("dp1/dt"),
        "{text}"
    );
}
