//! The relativistic systems in `ep list` and `ep simulate`, run as the built binary: listing,
//! default runs with the pinned JSON keys and conserved invariants, the orbit and the spin
//! precession measured from the CSV against the textbook closed forms, every method, the
//! spin-phase picture, and bad input.
//!
//! Closed forms (natural units, c = 1; a positive charge e in B along +z, motion ⟂ B, lab
//! time t): the momentum turns at the cyclotron frequency `dφ/dt = −e|B|/(γ m)` (Jackson,
//! *Classical Electrodynamics*, 3rd ed., section 12.2), and the rest-frame spin turns relative
//! to the momentum at `dθ/dt = −a e|B|/m` with `a = g/2 − 1`, for any γ (BMT; Jackson section
//! 11.11, the g-2 frequency). The defaults are m = e = |B| = 1, g = 2.4, γ = 2: −0.5 and −0.2.

use crate::support::{check_xml, ep, json, ok, scratch, stderr, RELATIVISTIC, SYSTEMS};
use serde_json::Value;

fn f(v: &Value) -> f64 {
    v.as_f64().unwrap_or_else(|| panic!("not a number: {v}"))
}

fn listed(name: &str) -> Value {
    json(&["list", "--json"])["systems"]
        .as_array()
        .unwrap()
        .iter()
        .find(|s| s["name"] == name)
        .unwrap_or_else(|| panic!("{name} not listed"))
        .clone()
}

/// A CSV file as its header and rows of numbers.
fn read_csv(path: &std::path::Path) -> (Vec<String>, Vec<Vec<f64>>) {
    let text = std::fs::read_to_string(path).unwrap();
    let mut lines = text.lines();
    let header = lines
        .next()
        .unwrap()
        .split(',')
        .map(str::to_string)
        .collect();
    let rows = lines
        .map(|l| l.split(',').map(|x| x.parse().unwrap()).collect())
        .collect();
    (header, rows)
}

/// The column `name` of a CSV.
fn column(header: &[String], rows: &[Vec<f64>], name: &str) -> Vec<f64> {
    let k = header
        .iter()
        .position(|h| h == name)
        .unwrap_or_else(|| panic!("no column {name} in {header:?}"));
    rows.iter().map(|r| r[k]).collect()
}

/// Add multiples of 2π so that consecutive samples differ by less than π.
fn unwrap(a: &[f64]) -> Vec<f64> {
    let tau = std::f64::consts::TAU;
    let mut out: Vec<f64> = Vec::with_capacity(a.len());
    for &x in a {
        let v = match out.last() {
            Some(&p) => x - ((x - p) / tau).round() * tau,
            None => x,
        };
        out.push(v);
    }
    out
}

/// The least-squares slope of `y` against `t`.
fn slope(t: &[f64], y: &[f64]) -> f64 {
    let n = t.len() as f64;
    let (tm, ym) = (t.iter().sum::<f64>() / n, y.iter().sum::<f64>() / n);
    let stt: f64 = t.iter().map(|ti| (ti - tm).powi(2)).sum();
    let sty: f64 = t.iter().zip(y).map(|(ti, yi)| (ti - tm) * (yi - ym)).sum();
    sty / stt
}

/// The rest-frame spin of a spin 4-vector `w` for the unit 4-velocity `u` (the boost without
/// rotation): `s = w_vec − w0 u_vec / (1 + u0)`.
fn rest_spin(u: [f64; 4], w: [f64; 4]) -> [f64; 3] {
    let k = w[0] / (1.0 + u[0]);
    [w[1] - k * u[1], w[2] - k * u[2], w[3] - k * u[3]]
}

/// The two fitted rates about z: the spin relative to the momentum, `dθ/dt`, and the momentum
/// direction, `dφ/dt`, from 4-velocities and spin 4-vectors along a run.
fn rates(t: &[f64], u: &[[f64; 4]], w: &[[f64; 4]]) -> (f64, f64) {
    let theta: Vec<f64> = u
        .iter()
        .zip(w)
        .map(|(u, w)| {
            let s = rest_spin(*u, *w);
            (u[1] * s[1] - u[2] * s[0]).atan2(u[1] * s[0] + u[2] * s[1])
        })
        .collect();
    let phi: Vec<f64> = u.iter().map(|u| u[2].atan2(u[1])).collect();
    (slope(t, &unwrap(&theta)), slope(t, &unwrap(&phi)))
}

/// Run `ep simulate name args --out FILE.csv` and read the CSV back.
fn simulate_csv(name: &str, args: &[&str]) -> (Vec<String>, Vec<Vec<f64>>) {
    let dir = scratch(&format!("rel-{name}"));
    let path = dir.join("run.csv");
    let mut all = vec!["-q", "simulate", name, "--out", path.to_str().unwrap()];
    all.extend_from_slice(args);
    ok(&all);
    read_csv(&path)
}

const CYCLOTRON: f64 = -0.5;
const PRECESSION: f64 = -0.2;

/// What `ep list` must say of a system: name, state size, some parameters with their defaults,
/// and a phrase of its algebra.
type Expected = (
    &'static str,
    usize,
    &'static [(&'static str, f64)],
    &'static str,
);

#[test]
fn list_shows_the_relativistic_systems_with_their_parameters() {
    let all = json(&["list", "--json"]);
    let names: Vec<&str> = all["systems"]
        .as_array()
        .unwrap()
        .iter()
        .map(|s| s["name"].as_str().unwrap())
        .collect();
    assert_eq!(names, [&SYSTEMS[..], &RELATIVISTIC[..]].concat());
    let expect: [Expected; 4] = [
        (
            "free-spinning-particle",
            25,
            &[("m", 1.0), ("lambda", 0.5)],
            "poincaré = so(3,1) ⋉ R^{3,1}",
        ),
        (
            "reduced-charged-particle",
            35,
            &[
                ("m", 1.0),
                ("lambda", 1e-3),
                ("e", 1.0),
                ("g_factor", 2.4),
                ("b3", 1.0),
            ],
            "poincaré ⋉ R^10",
        ),
        (
            "charged-spinning-particle",
            14,
            &[
                ("mass", 1.0),
                ("charge", 1.0),
                ("g", 2.4),
                ("spin", 1e-3),
                ("e1", 0.0),
            ],
            "spacetime (z, p, S)",
        ),
        (
            "bmt",
            12,
            &[
                ("mass", 1.0),
                ("charge", 1.0),
                ("g", 2.4),
                ("b1", 0.0),
                ("b3", 1.0),
            ],
            "hand-written BMT",
        ),
    ];
    for (name, size, params, algebra) in expect {
        let s = listed(name);
        assert_eq!(s["state_size"], size, "{name}");
        assert_eq!(s["state_names"].as_array().unwrap().len(), size);
        assert_eq!(s["default_state"].as_array().unwrap().len(), size);
        assert!(s["algebra"].as_str().unwrap().contains(algebra), "{s}");
        for (p, v) in params {
            assert_eq!(f(&s["parameters"][p]), *v, "{name} {p}");
        }
        assert!(s["energy_definition"]
            .as_str()
            .unwrap()
            .contains("lab energy"));
        assert!(s["equilibria"].as_array().unwrap().is_empty());
        assert!(!s["invariants"].as_array().unwrap().is_empty());
    }
    let charged = listed("charged-spinning-particle");
    let field: Vec<&str> = charged["parameters"]
        .as_object()
        .unwrap()
        .keys()
        .map(String::as_str)
        .filter(|k| k.len() == 2)
        .collect();
    assert_eq!(field, ["b1", "b2", "b3", "e1", "e2", "e3"]);
    let text = ok(&["list"]);
    assert!(
        text.contains("bmt - Thomas-BMT spin equation with the Lorentz force in a uniform field")
    );
    assert!(text.contains("parameters  mass=1 charge=1 g=2.4 e1=0 e2=0 e3=0 b1=0 b2=0 b3=1"));
    assert!(
        text.contains("state (12)  z0 z1 z2 z3 u0 u1 u2 u3 W0 W1 W2 W3"),
        "{text}"
    );
    assert!(text.contains("energy      lab energy m u⁰ − e E·x"));
}

/// Every default run: the pinned keys, `t_end` of three cyclotron turns at γ = 2 (12π; 10 for
/// the free particle), the fixed step count, and the invariants. The default methods are Gauss
/// methods, which keep the quadratic invariants (mass shell, |W|², S·p, the field's Casimirs)
/// and the linear lab energy to round-off: 1e-12 relative over the default run (the largest
/// seen is 6e-15).
#[test]
fn default_runs_keep_the_invariants() {
    for name in RELATIVISTIC {
        let sys = listed(name);
        let v = json(&["simulate", name, "--json"]);
        crate::support::assert_pinned_keys(&v, name);
        assert_eq!(v["system"], name);
        assert_eq!(v["method"], sys["defaults"]["method"]);
        assert_eq!(v["state_names"], sys["state_names"]);
        let t_end = if name == "free-spinning-particle" {
            10.0
        } else {
            12.0 * std::f64::consts::PI
        };
        assert!(
            (f(&v["t_end"]) - t_end).abs() < 1e-12,
            "{name}: {}",
            v["t_end"]
        );
        let dt = f(&sys["defaults"]["dt"]);
        assert_eq!(v["steps"].as_u64().unwrap(), (t_end / dt).ceil() as u64);
        assert_eq!(
            v["final_state"].as_array().unwrap().len(),
            v["state_names"].as_array().unwrap().len()
        );
        assert!(f(&v["max_energy_deviation"]) < 1e-12, "{name}: {v}");
        let inv = v["max_invariant_deviation"].as_object().unwrap();
        let declared: Vec<&str> = sys["invariants"]
            .as_array()
            .unwrap()
            .iter()
            .map(|i| i.as_str().unwrap())
            .collect();
        assert_eq!(inv.keys().count(), declared.len());
        for d in declared {
            assert!(f(&inv[d]) < 1e-12, "{name}: {d} = {}", inv[d]);
        }
    }
}

/// BMT from its CSV: the orbit turns at `−e|B|/(γm)` with `γ = u0 = 2` and the spin gains on
/// it at `−a e|B|/m`, to 1e-9 (Gauss6 with 250 steps per turn); the lab time column is `z0`.
#[test]
fn bmt_cyclotron_and_precession_rates_from_the_csv() {
    let (h, rows) = simulate_csv("bmt", &[]);
    assert_eq!(
        h.join(","),
        "t,z0,z1,z2,z3,u0,u1,u2,u3,W0,W1,W2,W3,energy,u_norm,spin_dot_u,spin_norm"
    );
    let t = column(&h, &rows, "t");
    assert_eq!(t, column(&h, &rows, "z0"), "t is the lab time z0");
    let four = |p: &str| -> Vec<[f64; 4]> {
        let cols: Vec<Vec<f64>> = (0..4)
            .map(|i| column(&h, &rows, &format!("{p}{i}")))
            .collect();
        (0..rows.len())
            .map(|k| std::array::from_fn(|i| cols[i][k]))
            .collect()
    };
    let u = four("u");
    assert!((u[0][0] - 2.0).abs() < 1e-12, "gamma = 2");
    let (precession, cyclotron) = rates(&t, &u, &four("W"));
    assert!((cyclotron / CYCLOTRON - 1.0).abs() < 1e-9, "{cyclotron}");
    assert!((precession / PRECESSION - 1.0).abs() < 1e-9, "{precession}");
    // g = 2, the Dirac value: the spin keeps its angle to the momentum.
    let (h, rows) = simulate_csv("bmt", &["--set", "g=2", "--t-end", "10"]);
    let t = column(&h, &rows, "t");
    let u: Vec<[f64; 4]> = (0..rows.len())
        .map(|k| std::array::from_fn(|i| column(&h, &rows, &format!("u{i}"))[k]))
        .collect();
    let w: Vec<[f64; 4]> = (0..rows.len())
        .map(|k| std::array::from_fn(|i| column(&h, &rows, &format!("W{i}"))[k]))
        .collect();
    let (precession, _) = rates(&t, &u, &w);
    assert!(precession.abs() < 1e-10, "{precession}");
}

/// The seed's particle (corrected torque) and the fully reduced particle precess like BMT in
/// a uniform B: at λ = 1e-3 their departures are second order in the field and below 1e-9 of
/// the rates here. The spin 4-vector is computed in the test from each model's own state: for
/// the seed's S with rotation part j = (S23, S31, S12) and boost part k = (S01, S02, S03),
/// W = (u·j, u0 j + k × u) (W = ½ ε u S with ε^0123 = +1); for the reduced particle the body
/// axes in the lab, u = Λe0 and W ∝ Λe3.
#[test]
fn seed_and_reduced_particles_precess_at_the_bmt_rate() {
    let (h, rows) = simulate_csv("charged-spinning-particle", &[]);
    assert_eq!(
        h[..15].join(","),
        "t,z0,z1,z2,z3,p0,p1,p2,p3,s23,s31,s12,s01,s02,s03"
    );
    let t = column(&h, &rows, "t");
    let col = |n: &str| column(&h, &rows, n);
    let p = ["p0", "p1", "p2", "p3"].map(col);
    let j = ["s23", "s31", "s12"].map(col);
    let k = ["s01", "s02", "s03"].map(col);
    let mut u = Vec::new();
    let mut w = Vec::new();
    for r in 0..rows.len() {
        let m = (p[0][r].powi(2) - p[1][r].powi(2) - p[2][r].powi(2) - p[3][r].powi(2)).sqrt();
        let uu: [f64; 4] = std::array::from_fn(|i| p[i][r] / m);
        let (jj, kk) = ([j[0][r], j[1][r], j[2][r]], [k[0][r], k[1][r], k[2][r]]);
        let uv = [uu[1], uu[2], uu[3]];
        let cross = [
            kk[1] * uv[2] - kk[2] * uv[1],
            kk[2] * uv[0] - kk[0] * uv[2],
            kk[0] * uv[1] - kk[1] * uv[0],
        ];
        let w0 = uv[0] * jj[0] + uv[1] * jj[1] + uv[2] * jj[2];
        let ww = [
            w0,
            uu[0] * jj[0] + cross[0],
            uu[0] * jj[1] + cross[1],
            uu[0] * jj[2] + cross[2],
        ];
        // The reconstruction is a spin 4-vector: orthogonal to u.
        assert!((-ww[0] * uu[0] + ww[1] * uu[1] + ww[2] * uu[2] + ww[3] * uu[3]).abs() < 1e-9);
        u.push(uu);
        w.push(ww);
    }
    let (precession, cyclotron) = rates(&t, &u, &w);
    assert!(
        (cyclotron / CYCLOTRON - 1.0).abs() < 1e-9,
        "seed {cyclotron}"
    );
    assert!(
        (precession / PRECESSION - 1.0).abs() < 1e-9,
        "seed {precession}"
    );

    let (h, rows) = simulate_csv("reduced-charged-particle", &[]);
    assert_eq!(h[..11].join(","), "t,fj1,fj2,fj3,fk1,fk2,fk3,c0,c1,c2,c3");
    let t = column(&h, &rows, "t");
    let frame = |c: usize| -> Vec<[f64; 4]> {
        let cols: Vec<Vec<f64>> = (0..4)
            .map(|r| column(&h, &rows, &format!("L{r}{c}")))
            .collect();
        (0..rows.len())
            .map(|k| std::array::from_fn(|r| cols[r][k]))
            .collect()
    };
    let (precession, cyclotron) = rates(&t, &frame(0), &frame(3));
    assert!(
        (cyclotron / CYCLOTRON - 1.0).abs() < 1e-9,
        "reduced {cyclotron}"
    );
    assert!(
        (precession / PRECESSION - 1.0).abs() < 1e-9,
        "reduced {precession}"
    );
}

/// The free particle moves on a straight line at `v = p/p⁰` (the default `γβ = (0.6, 0, 0.8)`,
/// `γ = √2`, from `z = (0, 0.5, −1, 0)`), and its momentum, spin and total angular momentum stay
/// put to round-off with every method (the flow is `dΛ/dt = 0`, `dz/dt` constant).
#[test]
fn free_particle_moves_straight_and_keeps_everything() {
    let v = json(&["simulate", "free-spinning-particle", "--json"]);
    let names: Vec<&str> = v["state_names"]
        .as_array()
        .unwrap()
        .iter()
        .map(|n| n.as_str().unwrap())
        .collect();
    let at = |n: &str| f(&v["final_state"][names.iter().position(|x| *x == n).unwrap()]);
    let gamma = 2f64.sqrt();
    assert!((at("z0") - 10.0).abs() < 1e-12);
    assert!((at("z1") - (0.5 + 10.0 * 0.6 / gamma)).abs() < 1e-12);
    assert!((at("z2") + 1.0).abs() < 1e-12);
    assert!((at("z3") - 10.0 * 0.8 / gamma).abs() < 1e-12);
    for m in ep_core::Method::ALL {
        let args = [
            "simulate",
            "free-spinning-particle",
            "--method",
            m.name(),
            "--json",
        ];
        if m.steps_on_coadjoint_orbit() {
            // A first-order system has no coadjoint generator: refused as bad input.
            fails(&args, 2, m.name());
            continue;
        }
        let v = json(&args);
        assert_eq!(v["method"], m.name());
        for (k, d) in v["max_invariant_deviation"].as_object().unwrap() {
            assert!(f(d) < 1e-13, "{}: {k} = {d}", m.name());
        }
    }
}

/// Every method on every charged system over two cyclotron radians: it runs, and the lab
/// energy (linear in the state for BMT and the reduced particle, so kept by every Runge–Kutta
/// method; nonlinear in the derived seed particle's group element) stays put. Implicit methods keep the mass shell (BMT: `u·u`) to round-off.
#[test]
fn every_method_runs_on_every_charged_system() {
    for name in &RELATIVISTIC[1..] {
        for m in ep_core::Method::ALL {
            let args = [
                "simulate",
                name,
                "--method",
                m.name(),
                "--t-end",
                "4",
                "--json",
            ];
            if m.steps_on_coadjoint_orbit() {
                // The charged particles' fields are written by hand, with no algebra to act by.
                fails(&args, 2, m.name());
                continue;
            }
            let v = json(&args);
            assert_eq!(v["method"], m.name());
            // The seed's particle integrates the macro-derived model, whose state is the group
            // element: its lab energy `M Lambda^0_0 - e E.x` is not linear in that state, so an
            // explicit method keeps it only to its truncation error (RK4 at the default step:
            // about 1e-7); the Gauss methods and the midpoint rule keep it to round-off.
            let bound = if *name == "charged-spinning-particle" && !m.is_implicit() {
                1e-6
            } else {
                1e-9
            };
            assert!(
                f(&v["max_energy_deviation"]) < bound,
                "{name} {}: {v}",
                m.name()
            );
            if m.is_implicit() {
                let key = if *name == "bmt" {
                    "u_norm"
                } else {
                    "mass_shell"
                };
                let shell = f(&v["max_invariant_deviation"][key]);
                assert!(shell < 1e-11, "{name} {}: mass shell {shell}", m.name());
            }
        }
    }
}

#[test]
fn plots_have_the_spin_phase_panel() {
    let dir = scratch("rel-plots");
    for name in RELATIVISTIC {
        let path = dir.join(format!("{name}.svg"));
        let out = ok(&[
            "simulate",
            name,
            "--t-end",
            "6",
            "--plot",
            path.to_str().unwrap(),
        ]);
        assert!(out.contains("wrote plot:"), "{out}");
        let svg = std::fs::read_to_string(&path).unwrap();
        assert!(svg.starts_with("<svg") && check_xml(&svg) > 50, "{name}");
        for label in [
            "θ = ∠(p̂, s_rest) about n [rad]",
            "lab time t = z⁰ − z⁰(0)",
            "Conservation",
            "<polyline",
            "<circle",
        ] {
            assert!(svg.contains(label), "{name}: no `{label}`");
        }
        if name == "free-spinning-particle" {
            assert!(svg.contains("constant for the free particle"));
        } else {
            assert!(svg.contains("BMT: θ(0) − a (e/m)|B| t"), "{name}");
        }
        // The lab time z0 (= t) is not drawn: it would flatten every other curve.
        assert!(!svg.contains(">\nz0\n</text>"), "{name}");
    }
}

/// Run `ep args` expecting exit `code`, nothing on stdout and one stderr line with `hint`.
fn fails(args: &[&str], code: i32, hint: &str) {
    let o = ep(args);
    let err = stderr(&o);
    assert_eq!(o.status.code(), Some(code), "ep {args:?}: {err}");
    assert!(o.stdout.is_empty(), "ep {args:?} printed to stdout");
    assert_eq!(err.lines().count(), 1, "ep {args:?}: {err}");
    assert!(err.contains(hint), "ep {args:?}: `{hint}` not in {err}");
}

#[test]
fn bad_input_is_one_line_and_status_2_and_failed_runs_status_1() {
    let usage: [(&[&str], &str); 7] = [
        (
            &["simulate", "bmt", "--set", "mas=1"][..],
            "did you mean `mass`?",
        ),
        (
            &["simulate", "reduced-charged-particle", "--set", "g=2"][..],
            "did you mean `m` or `e`?",
        ),
        (
            &["simulate", "bmt", "--set", "g=two"][..],
            "`two` is not a number",
        ),
        (
            &["simulate", "bmt", "--set", "mass=0"][..],
            "must be finite and > 0",
        ),
        (
            &["simulate", "charged-spinning-particle", "--set", "spin=-1"][..],
            "spin",
        ),
        (
            &["simulate", "free-spinning-particle", "--set", "lambda=0"][..],
            "lambda = 0 must be > 0",
        ),
        (
            &["simulate", "reduced-charged-particle", "--set", "m=-1"][..],
            "m = -1 must be > 0",
        ),
    ];
    for (args, hint) in usage {
        fails(args, 2, hint);
    }
    for (name, n) in [
        ("free-spinning-particle", 25),
        ("reduced-charged-particle", 35),
        ("charged-spinning-particle", 14),
        ("bmt", 12),
    ] {
        fails(
            &["simulate", name, "--state", "1,2,3"],
            2,
            &format!("has {n}"),
        );
        fails(&["stability", name], 2, "has no built-in equilibria");
    }
    // States off their constraints.
    fails(
        &["simulate", "bmt", "--state", "0,0,0,0,2,0,0,0,0,1,0,0"],
        2,
        "u·u = −1",
    );
    fails(
        &["simulate", "bmt", "--state", "0,0,0,0,1,0,0,0,1,0,0,0"],
        2,
        "W·u = 0",
    );
    fails(
        &[
            "simulate",
            "charged-spinning-particle",
            "--state",
            "0,0,0,0,2,0,0,0,1,0,0,0,0,0",
        ],
        2,
        "mass shell",
    );
    let ones = vec!["1"; 25].join(",");
    fails(
        &["simulate", "free-spinning-particle", "--state", &ones],
        2,
        "last row",
    );
    // The reduced particle's state must carry the lab field of the parameters.
    let x0: Vec<String> = listed("reduced-charged-particle")["default_state"]
        .as_array()
        .unwrap()
        .iter()
        .map(|v| v.to_string())
        .collect();
    fails(
        &[
            "simulate",
            "reduced-charged-particle",
            "--set",
            "b3=2",
            "--state",
            &x0.join(","),
        ],
        2,
        "not the lab field",
    );
    // A step far too long for Newton: a numerical failure, status 1.
    fails(
        &[
            "simulate",
            "charged-spinning-particle",
            "--dt",
            "20",
            "--t-end",
            "100",
        ],
        1,
        "Newton iteration did not converge",
    );
}
