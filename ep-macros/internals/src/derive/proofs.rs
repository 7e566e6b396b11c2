//! Compile-time proofs that the declared invariants are conserved: `dI/dt = ∇I · F` must be
//! identically zero along the derived flow.
//!
//! With a closed-form velocity the derivative is a symbolic expression in `(mu, a)` and the
//! engine's zero test decides it (exact normal form for polynomials, randomized evaluation
//! modulo 2^61 - 1 for rational functions, randomized floating point with functions). When the
//! velocity is solved at run time, the same derivative is evaluated at random states with the
//! velocity solved there: exactly modulo the prime when `l` is quadratic in xi, in floating point
//! (relative tolerance 1e-9 against the size of the terms) otherwise.

// Index loops mirror the tensor formulas (c_ij^k, rho(e_i)_rs, Gaussian elimination).
#![allow(clippy::needless_range_loop)]

use super::legendre::{Inverse, Legendre};
use super::modular::{self, Residues};
use super::symbols::Symbols;
use crate::model::SystemDecl;
use crate::symbolic::{print, Expr, Pool, ZeroMethod, ZeroTest};
use std::collections::BTreeMap;

/// Trials of the randomized tests for run-time-solved velocities.
const TRIALS: u32 = 8;
const SEED: u64 = 0x7072_6f6f_6673;

/// `∇q · F`, velocity kept as symbols.
fn time_derivative(pool: &mut Pool, syms: &Symbols, q: Expr, rhs: &[Expr]) -> Expr {
    let terms: Vec<Expr> = syms
        .state()
        .iter()
        .zip(rhs)
        .map(|(&s, &f)| {
            let g = pool.diff(q, s);
            pool.mul(g, f)
        })
        .collect();
    pool.sum(&terms)
}

pub fn prove_all(
    pool: &mut Pool,
    syms: &Symbols,
    decl: &SystemDecl,
    legendre: &Legendre,
    rhs: &[Expr],
    energy: Expr,
    invariants: &[Expr],
) -> syn::Result<Vec<ZeroMethod>> {
    // The energy is conserved by every EP system: a failure here is a bug in ep, not the
    // user's, and stops the expansion rather than emitting wrong equations.
    if let Inverse::Explicit(_) = legendre.inverse {
        let d = time_derivative_closed(pool, syms, legendre, energy, rhs);
        if let ZeroTest::NonZero { simplified } = pool.zero_test(d) {
            let shown = print::unicode(pool, simplified, &|s: &str| s.to_string());
            return Err(syn::Error::new(
                decl.attr_span,
                format!("internal error in ep: the derived energy is not conserved (dh/dt = {shown}); please report this declaration"),
            ));
        }
    }
    let mut proofs = Vec::with_capacity(invariants.len());
    for (inv, &q) in decl.conserved.iter().zip(invariants) {
        let result = match &legendre.inverse {
            Inverse::Explicit(_) => {
                let d = time_derivative_closed(pool, syms, legendre, q, rhs);
                match pool.zero_test(d) {
                    ZeroTest::Zero { how } => Ok(how),
                    ZeroTest::NonZero { simplified } => Err(simplified),
                }
            }
            Inverse::Solve { quadratic } => {
                let d = time_derivative(pool, syms, q, rhs);
                randomized(pool, syms, legendre, d, *quadratic)
            }
        };
        match result {
            Ok(how) => proofs.push(how),
            Err(derivative) => {
                let shown = print::unicode(pool, derivative, &|s: &str| s.to_string());
                return Err(syn::Error::new(
                    inv.name.span(),
                    format!(
                        "the declared invariant `{}` is not conserved by the derived equations: \
                         along the flow d/dt {} = {}, which is not identically zero",
                        inv.name, inv.name, shown
                    ),
                ));
            }
        }
    }
    Ok(proofs)
}

/// `d/dt q(x, xi(x))` with the closed-form velocity substituted.
fn time_derivative_closed(
    pool: &mut Pool,
    syms: &Symbols,
    legendre: &Legendre,
    q: Expr,
    rhs: &[Expr],
) -> Expr {
    let Inverse::Explicit(xi) = &legendre.inverse else {
        unreachable!("only called for closed-form velocities")
    };
    let map: BTreeMap<Expr, Expr> = syms
        .velocity
        .iter()
        .copied()
        .zip(xi.iter().copied())
        .collect();
    let q = pool.substitute(q, &map);
    let rhs: Vec<Expr> = rhs.iter().map(|&f| pool.substitute(f, &map)).collect();
    time_derivative(pool, syms, q, &rhs)
}

/// Evaluate `d(mu, a, xi)` at random states with `xi` solved from `mu = dl/dxi`; `Ok` if it
/// vanishes at every trial, `Err(d)` otherwise.
fn randomized(
    pool: &Pool,
    syms: &Symbols,
    legendre: &Legendre,
    d: Expr,
    quadratic: bool,
) -> Result<ZeroMethod, Expr> {
    let n = syms.velocity.len();
    let mut rng = Residues::new(SEED);
    let mut inputs: Vec<Expr> = vec![d];
    inputs.extend(legendre.momentum_map.iter().copied());
    inputs.extend(legendre.hessian.iter().flatten().copied());
    if quadratic {
        let mut exact = true;
        for _ in 0..TRIALS {
            let mut point = modular::random_point_mod(pool, &inputs, &mut rng);
            for s in syms
                .momentum
                .iter()
                .chain(&syms.advected)
                .chain(&syms.fields)
            {
                point.entry(*s).or_insert_with(|| rng.residue());
            }
            for &v in &syms.velocity {
                point.insert(v, 0);
            }
            let h: Option<Vec<Vec<u64>>> = legendre
                .hessian
                .iter()
                .map(|row| {
                    row.iter()
                        .map(|&e| pool.eval_mod(e, &|s| point[&s]))
                        .collect()
                })
                .collect();
            let b: Option<Vec<u64>> = legendre
                .momentum_map
                .iter()
                .map(|&e| pool.eval_mod(e, &|s| point[&s]))
                .collect();
            let (Some(h), Some(b)) = (h, b) else {
                exact = false;
                break;
            };
            let target: Vec<u64> = (0..n)
                .map(|i| crate::modp::sub(point[&syms.momentum[i]], b[i]))
                .collect();
            let Some(xi) = modular::solve(h, target) else {
                continue; // a singular point of the Legendre map: try another
            };
            for (i, &v) in syms.velocity.iter().enumerate() {
                point.insert(v, xi[i]);
            }
            match pool.eval_mod(d, &|s| point[&s]) {
                Some(0) => {}
                Some(_) => return Err(d),
                None => {
                    exact = false;
                    break;
                }
            }
        }
        if exact {
            return Ok(ZeroMethod::ModularRandomized {
                trials: TRIALS,
                prime: modular::PRIME,
            });
        }
    }
    // Floating point: Newton on mu = dl/dxi at each random state.
    let mut evaluated = 0;
    for _ in 0..TRIALS {
        let mut point = modular::random_point_f64(pool, &inputs, &mut rng);
        for s in syms
            .momentum
            .iter()
            .chain(&syms.advected)
            .chain(&syms.fields)
        {
            point.entry(*s).or_insert_with(|| rng.uniform(0.5, 1.5));
        }
        let mut xi = vec![0.0; n];
        let mut converged = false;
        for _ in 0..60 {
            for (i, &v) in syms.velocity.iter().enumerate() {
                point.insert(v, xi[i]);
            }
            let r: Vec<f64> = (0..n)
                .map(|i| {
                    pool.eval_f64(legendre.momentum_map[i], &|s| point[&s])
                        - point[&syms.momentum[i]]
                })
                .collect();
            let h: Vec<Vec<f64>> = legendre
                .hessian
                .iter()
                .map(|row| {
                    row.iter()
                        .map(|&e| pool.eval_f64(e, &|s| point[&s]))
                        .collect()
                })
                .collect();
            let Some(step) = modular::solve_f64(h, r) else {
                break;
            };
            let size = xi.iter().fold(0.0f64, |m, v| m.max(v.abs())).max(1.0);
            for i in 0..n {
                xi[i] -= step[i];
            }
            if step.iter().all(|s| s.abs() <= 1e-14 * size) {
                converged = true;
                break;
            }
        }
        if !converged {
            continue;
        }
        for (i, &v) in syms.velocity.iter().enumerate() {
            point.insert(v, xi[i]);
        }
        let value = pool.eval_f64(d, &|s| point[&s]);
        let scale = term_scale(pool, d, &point);
        if !value.is_finite() || value.abs() > 1e-9 * scale.max(1e-300) {
            return Err(d);
        }
        evaluated += 1;
    }
    if evaluated == 0 {
        // No random state had a solvable Legendre map: nothing was shown, so nothing is claimed.
        return Err(d);
    }
    Ok(ZeroMethod::FloatRandomized { trials: evaluated })
}

/// A size for `d` at `point` against which round-off is judged: the sum of the magnitudes of
/// its top-level terms.
fn term_scale(pool: &Pool, d: Expr, point: &BTreeMap<Expr, f64>) -> f64 {
    match pool.node(d) {
        crate::symbolic::Node::Add(terms) => terms
            .iter()
            .map(|(c, t)| (c.to_f64() * pool.eval_f64(*t, &|s| point[&s])).abs())
            .sum(),
        _ => pool.eval_f64(d, &|s| point[&s]).abs(),
    }
}
