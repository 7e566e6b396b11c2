//! A little linear algebra over the integers modulo [`PRIME`] (arithmetic in [`crate::modp`]) and
//! in floating point, and the random points, for the randomized tests the derivation needs
//! where no closed form is built (the rank of the Legendre map's Hessian, the first-order
//! constraint's rank).

// Index loops mirror the tensor formulas (c_ij^k, rho(e_i)_rs, Gaussian elimination).
#![allow(clippy::needless_range_loop)]

pub use crate::modp::PRIME;
use crate::modp::{inv, mul, sub};

/// Deterministic pseudo-random residues (SplitMix64), so macro output never depends on the
/// run.
#[derive(Debug, Clone)]
pub struct Residues(u64);

impl Residues {
    /// Seeded stream.
    pub fn new(seed: u64) -> Self {
        Residues(seed)
    }

    /// Next raw 64-bit value.
    pub fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }

    /// Next residue in `[1, PRIME)`.
    pub fn residue(&mut self) -> u64 {
        1 + self.next_u64() % (PRIME - 1)
    }

    /// Next float in `[lo, hi)`.
    pub fn uniform(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * ((self.next_u64() >> 11) as f64 / (1u64 << 53) as f64)
    }
}

/// Rank of a matrix over GF(PRIME).
pub fn rank(mut m: Vec<Vec<u64>>) -> usize {
    let rows = m.len();
    let cols = m.first().map_or(0, Vec::len);
    let mut rank = 0;
    for c in 0..cols {
        let Some(pivot) = (rank..rows).find(|&r| m[r][c] != 0) else {
            continue;
        };
        m.swap(rank, pivot);
        let inv_p = inv(m[rank][c]).expect("pivot is nonzero");
        for r in 0..rows {
            if r != rank && m[r][c] != 0 {
                let f = mul(m[r][c], inv_p);
                for k in c..cols {
                    let v = mul(f, m[rank][k]);
                    m[r][k] = sub(m[r][k], v);
                }
            }
        }
        rank += 1;
    }
    rank
}

/// Solve `m x = b` over GF(PRIME); `None` if `m` is singular.
pub fn solve(mut m: Vec<Vec<u64>>, mut b: Vec<u64>) -> Option<Vec<u64>> {
    let n = m.len();
    for c in 0..n {
        let pivot = (c..n).find(|&r| m[r][c] != 0)?;
        m.swap(c, pivot);
        b.swap(c, pivot);
        let inv_p = inv(m[c][c])?;
        for r in 0..n {
            if r != c && m[r][c] != 0 {
                let f = mul(m[r][c], inv_p);
                for k in c..n {
                    let v = mul(f, m[c][k]);
                    m[r][k] = sub(m[r][k], v);
                }
                let v = mul(f, b[c]);
                b[r] = sub(b[r], v);
            }
        }
    }
    Some(
        (0..n)
            .map(|i| mul(b[i], inv(m[i][i]).expect("nonzero pivot")))
            .collect(),
    )
}

/// Rank of a float matrix by Gaussian elimination with partial pivoting; entries below
/// `tol * max|entry|` count as zero.
pub fn rank_f64(mut m: Vec<Vec<f64>>, tol: f64) -> usize {
    let rows = m.len();
    let cols = m.first().map_or(0, Vec::len);
    let scale = m.iter().flatten().fold(0.0f64, |s, v| s.max(v.abs()));
    if scale == 0.0 || !scale.is_finite() {
        return 0;
    }
    let mut rank = 0;
    for c in 0..cols {
        let (pivot, best) = (rank..rows)
            .map(|r| (r, m[r][c].abs()))
            .fold((rank, 0.0), |acc, x| if x.1 > acc.1 { x } else { acc });
        if best <= tol * scale {
            continue;
        }
        m.swap(rank, pivot);
        for r in rank + 1..rows {
            let f = m[r][c] / m[rank][c];
            for k in c..cols {
                m[r][k] -= f * m[rank][k];
            }
        }
        rank += 1;
    }
    rank
}

/// Solve `m x = b` in floating point with partial pivoting; `None` if singular.
pub fn solve_f64(mut m: Vec<Vec<f64>>, mut b: Vec<f64>) -> Option<Vec<f64>> {
    let n = m.len();
    for c in 0..n {
        let pivot = (c..n).max_by(|&i, &j| m[i][c].abs().total_cmp(&m[j][c].abs()))?;
        if m[pivot][c] == 0.0 || !m[pivot][c].is_finite() {
            return None;
        }
        m.swap(c, pivot);
        b.swap(c, pivot);
        for r in c + 1..n {
            let f = m[r][c] / m[c][c];
            for k in c..n {
                m[r][k] -= f * m[c][k];
            }
            b[r] -= f * b[c];
        }
    }
    let mut x = vec![0.0; n];
    for i in (0..n).rev() {
        let s: f64 = (i + 1..n).map(|k| m[i][k] * x[k]).sum();
        x[i] = (b[i] - s) / m[i][i];
    }
    Some(x)
}

/// A random residue for every atom of `exprs` (free symbol or external call), assigned in the
/// atoms' canonical order.
pub fn random_point_mod(
    pool: &crate::symbolic::Pool,
    exprs: &[crate::symbolic::Expr],
    rng: &mut Residues,
) -> std::collections::BTreeMap<crate::symbolic::Expr, u64> {
    atoms(pool, exprs)
        .into_iter()
        .map(|s| (s, rng.residue()))
        .collect()
}

/// A random value in `[0.5, 1.5)` for every atom of `exprs` (free symbol or external call;
/// positive, so `sqrt` and `ln` of simple arguments stay real).
pub fn random_point_f64(
    pool: &crate::symbolic::Pool,
    exprs: &[crate::symbolic::Expr],
    rng: &mut Residues,
) -> std::collections::BTreeMap<crate::symbolic::Expr, f64> {
    atoms(pool, exprs)
        .into_iter()
        .map(|s| (s, rng.uniform(0.5, 1.5)))
        .collect()
}

/// The free symbols and external calls: the evaluators ask their environment for both.
fn atoms(
    pool: &crate::symbolic::Pool,
    exprs: &[crate::symbolic::Expr],
) -> std::collections::BTreeSet<crate::symbolic::Expr> {
    pool.atoms(exprs)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn solve_over_the_prime() {
        // [[2, 1], [1, 3]] x = [3, 5] -> x = [4/5, 7/5]
        let x = solve(vec![vec![2, 1], vec![1, 3]], vec![3, 5]).unwrap();
        let five_inv = inv(5).unwrap();
        assert_eq!(x, vec![mul(4, five_inv), mul(7, five_inv)]);
        assert!(solve(vec![vec![1, 2], vec![2, 4]], vec![1, 1]).is_none());
    }

    #[test]
    fn ranks() {
        assert_eq!(rank(vec![vec![1, 2], vec![2, 4]]), 1);
        assert_eq!(rank(vec![vec![1, 0], vec![0, 1]]), 2);
        assert_eq!(rank_f64(vec![vec![1.0, 2.0], vec![2.0, 4.0]], 1e-12), 1);
        assert_eq!(rank_f64(vec![vec![0.0, 1.0], vec![1.0, 0.0]], 1e-12), 2);
        let x = solve_f64(vec![vec![0.0, 1.0], vec![2.0, 0.0]], vec![3.0, 4.0]).unwrap();
        assert_eq!(x, vec![2.0, 3.0]);
    }
}
