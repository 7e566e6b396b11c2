//! Proofs modulo the group relations: an invariant whose time derivative is not identically
//! zero in the entries of g may still vanish on the group, where `g^T eta g = eta` (`eta = 1`
//! for SO(3), the Lorentz metric for SO(3,1); the rotation or Lorentz block of an affine g).
//!
//! The derivative is decided with g replaced by `D C(s)`, `C` the Cayley transform of the
//! algebra element `s` and `D` every diagonal sign matrix, at random integer points s
//! ([`POINTS`] per component), each identity in the remaining symbols by the engine's zero
//! test; a proof found here says: conserved for every g on the group. Why these points reach
//! the whole group is in docs/derivations.md, "Invariants that hold on the group only".

use std::collections::BTreeMap;

use super::modular::Residues;
use super::symbols::Symbols;
use crate::checked::{Group, Matrix};
use crate::rational::Rational;
use crate::symbolic::{Expr, Pool, ZeroMethod, ZeroTest};

/// The diagonal metric `eta` (with `eta_0 = 1`) of the generators' linear `m × m` block, from
/// `rho^T eta + eta rho = 0`; `None` if the generators preserve no diagonal metric.
fn diagonal_metric(generators: &[Matrix], m: usize) -> Option<Vec<Rational>> {
    let mut eta: Vec<Option<Rational>> = vec![None; m];
    eta[0] = Some(Rational::ONE);
    // Propagate eta_b = -eta_a rho_ab / rho_ba along nonzero pairs until nothing changes.
    let mut changed = true;
    while changed {
        changed = false;
        for rho in generators {
            for a in 0..m {
                for b in 0..m {
                    let (ab, ba) = (rho[a][b], rho[b][a]);
                    if a == b || ab.is_zero() || ba.is_zero() {
                        continue;
                    }
                    if let (Some(ea), None) = (eta[a], eta[b]) {
                        eta[b] = Some(ea.checked_mul(ab)?.checked_div(ba)?.checked_neg()?);
                        changed = true;
                    }
                }
            }
        }
    }
    let eta: Vec<Rational> = eta.into_iter().collect::<Option<_>>()?;
    // Check rho^T eta + eta rho = 0 on the whole block.
    let preserved = generators.iter().all(|rho| {
        (0..m).all(|a| {
            (0..m).all(|b| {
                let lhs = rho[b][a].checked_mul(eta[b]);
                let rhs = eta[a].checked_mul(rho[a][b]);
                matches!((lhs, rhs), (Some(l), Some(r)) if l.checked_add(r).is_some_and(Rational::is_zero))
            })
        })
    });
    preserved.then_some(eta)
}

/// `(1 - A)^-1 (1 + A)` by Gauss–Jordan elimination in the pool; `None` if a pivot vanishes
/// identically.
fn cayley(pool: &mut Pool, a: &[Vec<Expr>]) -> Option<Vec<Vec<Expr>>> {
    let n = a.len();
    let one = pool.one();
    let mut left: Vec<Vec<Expr>> = (0..n)
        .map(|r| {
            (0..n)
                .map(|c| {
                    let id = if r == c { one } else { pool.zero() };
                    pool.sub(id, a[r][c])
                })
                .collect()
        })
        .collect();
    let mut right: Vec<Vec<Expr>> = (0..n)
        .map(|r| {
            (0..n)
                .map(|c| {
                    let id = if r == c { one } else { pool.zero() };
                    pool.add(id, a[r][c])
                })
                .collect()
        })
        .collect();
    for p in 0..n {
        let pivot = left[p][p];
        if pool.zero_test(pivot).is_zero() {
            return None;
        }
        for c in 0..n {
            left[p][c] = pool.div(left[p][c], pivot).ok()?;
            right[p][c] = pool.div(right[p][c], pivot).ok()?;
        }
        for r in (0..n).filter(|&r| r != p) {
            let factor = left[r][p];
            if pool.is_zero_node(factor) {
                continue;
            }
            for c in 0..n {
                let t = pool.mul(factor, left[p][c]);
                left[r][c] = pool.sub(left[r][c], t);
                let t = pool.mul(factor, right[p][c]);
                right[r][c] = pool.sub(right[r][c], t);
            }
        }
    }
    Some(right)
}

/// The Cayley parametrization of the identity component: the symbols s and the entries of
/// `C(s)`, with the size m of the linear block whose sign matrices reach the other components.
struct Cayley {
    s: Vec<Expr>,
    c: Vec<Vec<Expr>>,
    m: usize,
}

/// `C(s)` for the group's generators; `None` if the group's relations are not of the form
/// `g^T eta g = eta` with a diagonal eta.
fn parametrization(pool: &mut Pool, group: &Group) -> Option<Cayley> {
    let m = group.rows.min(group.size);
    diagonal_metric(&group.generators, m)?;
    let s: Vec<Expr> = (0..group.generators.len())
        .map(|i| pool.symbol(&format!("__ep_cayley_{i}")))
        .collect();
    let a: Vec<Vec<Expr>> = (0..group.size)
        .map(|r| {
            (0..group.size)
                .map(|c| {
                    let terms: Vec<Expr> = group
                        .generators
                        .iter()
                        .zip(&s)
                        .filter(|(rho, _)| !rho[r][c].is_zero())
                        .map(|(rho, &si)| pool.scale(rho[r][c], si))
                        .collect();
                    pool.sum(&terms)
                })
                .collect()
        })
        .collect();
    let c = cayley(pool, &a)?;
    Some(Cayley { s, c, m })
}

/// Random points s per component: an identity that fails on the group fails at a random point
/// with probability at least `1 - delta / SAMPLE_SPAN` (Schwartz–Zippel, `delta` the degree in
/// s of the derivative's numerator), so all of them pass with probability at most
/// `(delta / SAMPLE_SPAN)^POINTS`.
const POINTS: usize = 3;

/// The integers s_i are drawn from `[-2^20, 2^20]`.
const SAMPLE_SPAN: u64 = (1 << 21) + 1;

/// Seed of the deterministic random points (the macro's output never depends on the run).
const SEED: u64 = 0x6f6e_5f67_726f_7570;

/// Random attempts allowed per point (a point where `1 - A` is singular is drawn again).
const ATTEMPTS: usize = 8;

/// How `d` was shown to vanish on the whole group (see the module docs): `d` with g replaced by
/// `D C(s)`, for every diagonal sign matrix D and [`POINTS`] random integer points s, passes
/// the engine's zero test (in the remaining symbols); the weakest method any case needed.
/// `None` if a case fails, or if the group's relations are not of the supported form.
pub fn vanishes_on_group(
    pool: &mut Pool,
    syms: &Symbols,
    group: &Group,
    d: Expr,
) -> Option<ZeroMethod> {
    let cayley = parametrization(pool, group)?;
    let mut rng = Residues::new(SEED);
    let mut weakest = ZeroMethod::ExactNormalForm;
    for _ in 0..POINTS {
        let c = (0..ATTEMPTS).find_map(|_| cayley_at_random_point(pool, &cayley, &mut rng))?;
        for signs in 0u32..1 << cayley.m {
            let mut map = BTreeMap::new();
            for (row, c_row) in c.iter().enumerate().take(group.rows) {
                let flip = row < cayley.m && signs & (1 << row) != 0;
                for (col, &entry) in c_row.iter().enumerate() {
                    let entry = if flip { pool.neg(entry) } else { entry };
                    map.insert(syms.group[group.index(row, col)], entry);
                }
            }
            let on_group = pool.try_substitute(d, &map).ok()?;
            match pool.zero_test(on_group) {
                ZeroTest::Zero { how } => {
                    if how != ZeroMethod::ExactNormalForm {
                        weakest = how;
                    }
                }
                ZeroTest::NonZero { .. } => return None,
            }
        }
    }
    Some(weakest)
}

/// `C(s)` at random integers s (exact rationals); `None` where `1 - A(s)` is singular.
fn cayley_at_random_point(
    pool: &mut Pool,
    cayley: &Cayley,
    rng: &mut Residues,
) -> Option<Vec<Vec<Expr>>> {
    let map: BTreeMap<Expr, Expr> = cayley
        .s
        .iter()
        .map(|&s| {
            let k = (rng.next_u64() % SAMPLE_SPAN) as i64 - (1 << 20);
            (s, pool.int(k))
        })
        .collect();
    cayley
        .c
        .iter()
        .map(|row| {
            row.iter()
                .map(|&e| pool.try_substitute(e, &map).ok())
                .collect()
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::diagonal_metric;
    use crate::builtins;
    use crate::rational::Rational;

    fn metric(name: &str, m: usize) -> Option<Vec<Rational>> {
        let b = builtins::lookup(name).unwrap();
        diagonal_metric(&b.matrices(), m)
    }

    #[test]
    fn metrics_of_the_built_in_groups() {
        let one = Rational::ONE;
        assert_eq!(metric("so3", 3), Some(vec![one; 3]));
        // se3: the rotation block of the affine matrices.
        assert_eq!(metric("se3", 3), Some(vec![one; 3]));
        // so(3,1): one sign differs from the other three (Minkowski), whichever the convention.
        let eta = metric("so31", 4).unwrap();
        let negatives = eta.iter().filter(|e| e.is_negative()).count();
        assert!(negatives == 1 || negatives == 3, "{eta:?}");
        assert!(eta.iter().all(|e| e.abs() == one), "{eta:?}");
        assert_eq!(metric("poincare", 4), Some(eta));
    }

    #[test]
    fn generators_preserving_no_diagonal_metric_are_refused() {
        // The antisymmetric generator needs eta_1 = eta_0, the symmetric one eta_1 = -eta_0:
        // together they preserve no diagonal metric.
        let r = |n: i128| Rational::new(n, 1).unwrap();
        let antisymmetric = vec![vec![r(0), r(-1)], vec![r(1), r(0)]];
        let symmetric = vec![vec![r(0), r(1)], vec![r(1), r(0)]];
        assert!(diagonal_metric(std::slice::from_ref(&antisymmetric), 2).is_some());
        assert!(diagonal_metric(&[antisymmetric, symmetric], 2).is_none());
    }
}
