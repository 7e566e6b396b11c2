//! `ep simulate --declaration` of states far beyond any fixed list of sizes: rigid bodies on
//! so(7), so(10) and so(20) (states of 21, 45 and 190 momenta), their declaration files
//! generated here: so(7) and so(10) from explicit brackets, so(20) as the built-in `so(20)`
//! (its 3,420 nonzero brackets, written out, exceed the bound on a declaration's tokens). The
//! basis is `E_ij = e_i e_j^T - e_j e_i^T` for `i < j` in lexicographic order, with
//! `[E_ij, E_kl] = δ_jk E_il − δ_ik E_jl − δ_jl E_ik + δ_il E_jk` and `E_ba = −E_ab`; the
//! Lagrangian `l = 1/2 sum_{i<j} (J_i + J_j) w_ij^2` with `J_i = i`. References, independent of
//! the program: the Casimir `tr M^2 = -2 sum p_ij^2` and the energy are conserved by the flow,
//! and the equation is `dM/dt = [M, Omega]` (`M_ij = p_ij`, `Omega_ij = p_ij / (J_i + J_j)`),
//! computed here with plain matrices and compared with the run's first steps.

use crate::support::{json, scratch};

/// The basis pairs `(i, j)`, `i < j`, 1-based, lexicographic.
fn pairs(n: usize) -> Vec<(usize, usize)> {
    (1..=n)
        .flat_map(|i| (i + 1..=n).map(move |j| (i, j)))
        .collect()
}

/// `E_ab` as `(sign, index of E_min(a,b),max(a,b))`, `None` for `a == b`.
fn element(n: usize, a: usize, b: usize) -> Option<(i32, usize)> {
    if a == b {
        return None;
    }
    let (lo, hi, sign) = if a < b { (a, b, 1) } else { (b, a, -1) };
    let index = pairs(n).iter().position(|&p| p == (lo, hi))?;
    Some((sign, index))
}

/// `[E_ij, E_kl]` from the formula, as `(coefficient, basis index)` terms.
fn bracket(n: usize, (i, j): (usize, usize), (k, l): (usize, usize)) -> Vec<(i32, usize)> {
    let d = |a: usize, b: usize| i32::from(a == b);
    let mut terms: Vec<(i32, usize)> = Vec::new();
    for (c, a, b) in [
        (d(j, k), i, l),
        (-d(i, k), j, l),
        (-d(j, l), i, k),
        (d(i, l), j, k),
    ] {
        if c == 0 {
            continue;
        }
        if let Some((s, e)) = element(n, a, b) {
            match terms.iter_mut().find(|t| t.1 == e) {
                Some(t) => t.0 += c * s,
                None => terms.push((c * s, e)),
            }
        }
    }
    terms.retain(|t| t.0 != 0);
    terms
}

/// The declaration file of the so(n) rigid body, with the initial state `x0`: the algebra given
/// by its brackets, or (`builtin`) as `so(n)`, whose pinned basis is the same.
fn declaration(n: usize, x0: &[f64], builtin: bool) -> String {
    let p = pairs(n);
    let name = |prefix: &str, (i, j): (usize, usize)| format!("{prefix}{i}_{j}");
    let list = |prefix: &str| {
        p.iter()
            .map(|&ij| name(prefix, ij))
            .collect::<Vec<_>>()
            .join(", ")
    };
    let mut brackets = Vec::new();
    for a in 0..p.len() {
        for b in a + 1..p.len() {
            let terms = bracket(n, p[a], p[b]);
            if terms.is_empty() {
                continue;
            }
            let rhs: Vec<String> = terms
                .iter()
                .map(|&(c, e)| format!("{c} * {}", name("e", p[e])))
                .collect();
            brackets.push(format!(
                "[{}, {}] = {}",
                name("e", p[a]),
                name("e", p[b]),
                rhs.join(" + ")
            ));
        }
    }
    let kinetic: Vec<String> = p
        .iter()
        .map(|&(i, j)| format!("{} * {w} * {w}", i + j, w = name("w", (i, j))))
        .collect();
    let state: Vec<String> = x0.iter().map(|v| format!("{v:e}")).collect();
    if builtin {
        return format!(
            "algebra = so({n}),\nvelocity = [{}],\nmomentum = [{}],\nlagrangian = 0.5 * ({}),\nstate = [{}]\n",
            list("w"),
            list("p"),
            kinetic.join(" + "),
            state.join(", ")
        );
    }
    format!(
        "algebra(basis = [{}], brackets = [{}]),\nvelocity = [{}],\nmomentum = [{}],\nlagrangian = 0.5 * ({}),\nstate = [{}]\n",
        list("e"),
        brackets.join(", "),
        list("w"),
        list("p"),
        kinetic.join(" + "),
        state.join(", ")
    )
}

/// `M` (antisymmetric, `M_ij = p_ij` for `i < j`) from the momenta.
fn matrix(n: usize, p: &[f64], scale: impl Fn(usize, usize) -> f64) -> Vec<Vec<f64>> {
    let mut m = vec![vec![0.0; n]; n];
    for (k, &(i, j)) in pairs(n).iter().enumerate() {
        m[i - 1][j - 1] = p[k] * scale(i, j);
        m[j - 1][i - 1] = -p[k] * scale(i, j);
    }
    m
}

/// `dM/dt = [M, Omega]` at `p`, as momenta (the entries above the diagonal).
fn reference_rhs(n: usize, p: &[f64]) -> Vec<f64> {
    let m = matrix(n, p, |_, _| 1.0);
    let w = matrix(n, p, |i, j| 1.0 / (i + j) as f64);
    pairs(n)
        .iter()
        .map(|&(i, j)| {
            let (r, c) = (i - 1, j - 1);
            (0..n).map(|k| m[r][k] * w[k][c] - w[r][k] * m[k][c]).sum()
        })
        .collect()
}

fn numbers(v: &serde_json::Value) -> Vec<f64> {
    v.as_array()
        .expect("an array")
        .iter()
        .map(|x| x.as_f64().expect("a number"))
        .collect()
}

/// A deterministic state of `m` momenta of order one.
fn start(m: usize) -> Vec<f64> {
    (0..m)
        .map(|k| ((k as f64 + 1.0) * 0.754_877_666).fract() - 0.5)
        .collect()
}

fn casimir(p: &[f64]) -> f64 {
    p.iter().map(|v| v * v).sum()
}

/// Run the so(n) body with `method`, step `dt`, to `t_end`; returns the JSON.
fn run(n: usize, x0: &[f64], method: &str, dt: &str, t_end: &str) -> serde_json::Value {
    let builtin = n > 10;
    let dir = scratch(&format!("so{n}-{method}-{t_end}"));
    let path = dir.join("body.ep");
    std::fs::write(&path, declaration(n, x0, builtin)).expect("write the declaration");
    let path = path.display().to_string();
    json(&[
        "simulate",
        "--declaration",
        &path,
        "--method",
        method,
        "--dt",
        dt,
        "--t-end",
        t_end,
        "--json",
    ])
}

/// One so(n) body: a run keeps `sum p^2` (so `tr M^2`) and the energy to `tolerance`, and moves
/// the state; and a short run's difference quotient is `[M, Omega]` to first order.
fn so_n_body(n: usize, method: &str, dt: &str, t_end: &str, tolerance: f64) {
    let m = n * (n - 1) / 2;
    let x0 = start(m);
    let v = run(n, &x0, method, dt, t_end);
    let x1 = numbers(&v["final_state"]);
    assert_eq!(x1.len(), m, "so({n}): the state has {m} momenta");
    let (c0, c1) = (casimir(&x0), casimir(&x1));
    assert!(
        (c1 - c0).abs() <= tolerance * c0,
        "so({n}): tr M^2 moved from {c0} to {c1}"
    );
    let dev = v["max_energy_deviation"]
        .as_f64()
        .expect("energy deviation");
    assert!(dev <= tolerance, "so({n}): energy deviation {dev:e}");
    let moved: f64 = x0
        .iter()
        .zip(&x1)
        .map(|(a, b)| (a - b).abs())
        .fold(0.0, f64::max);
    assert!(moved > 1e-3, "so({n}): the body did not move ({moved:e})");

    // dM/dt = [M, Omega]: (x(h) - x0) / h = f(x0) + O(h), with h = 1e-4 (one step).
    let h = 1e-4;
    let short = run(n, &x0, method, "1e-4", "1e-4");
    let x_h = numbers(&short["final_state"]);
    let f = reference_rhs(n, &x0);
    let scale = f.iter().map(|v| v.abs()).fold(0.0, f64::max);
    for k in 0..m {
        let quotient = (x_h[k] - x0[k]) / h;
        assert!(
            (quotient - f[k]).abs() <= 1e-3 * scale,
            "so({n}): component {k}: (x(h) - x0) / h = {quotient} against [M, Omega] = {}",
            f[k]
        );
    }
}

#[test]
fn the_brackets_are_antisymmetric_and_close_on_the_basis() {
    let n = 4;
    let p = pairs(n);
    for &a in &p {
        for &b in &p {
            let ab = bracket(n, a, b);
            let ba: Vec<(i32, usize)> = bracket(n, b, a).iter().map(|&(c, e)| (-c, e)).collect();
            assert_eq!(ab, ba, "[{a:?}, {b:?}]");
        }
    }
    // [E_12, E_23] = E_13 and [E_12, E_13] = -E_23.
    assert_eq!(bracket(n, (1, 2), (2, 3)), vec![(1, 1)]);
    assert_eq!(bracket(n, (1, 2), (1, 3)), vec![(-1, 3)]);
}

#[test]
fn an_so7_body_state_21_runs_with_gauss6() {
    so_n_body(7, "gauss6", "0.01", "2", 1e-12);
}

#[test]
fn an_so10_body_state_45_runs_with_gauss6() {
    so_n_body(10, "gauss6", "0.01", "1", 1e-12);
}

#[test]
fn an_so20_body_state_190_runs_with_dop853() {
    so_n_body(20, "dop853", "0.01", "0.5", 1e-8);
}
