//! The built-in families `so(N)` and `se(N)`, as data: basis names, defining matrices and
//! structure constants for any `N`.
//!
//! Basis of `so(N)` (pinned): `E_ij = e_i e_j^T - e_j e_i^T` for `i < j`, lexicographic
//! (`E12, E13, .., E1N, E23, ..`). It is a coordinate basis of the antisymmetric matrices: the
//! coefficient of `E_ij` in an antisymmetric `X` is the entry `X_ij`, so velocities and momenta
//! are the upper-triangle entries of `Omega` and `M`, row by row. Brackets, from
//! `(e_i e_j^T)(e_k e_l^T) = delta_jk e_i e_l^T`:
//!
//! `[E_ij, E_kl] = delta_jk E_il - delta_jl E_ik - delta_ik E_jl + delta_il E_jk`
//!
//! (with `E_ba = -E_ab` and `E_aa = 0`). `se(N) = so(N) ⋉ R^N`: the rotations above, then the
//! translations `T_1..T_N` (the standard basis `e_1..e_N` of R^N), as `(N+1) × (N+1)` affine
//! matrices `[[A, v], [0, 0]]`; `[E_ij, T_k] = E_ij e_k = delta_jk T_i - delta_ik T_j` and
//! `[T_k, T_l] = 0`.
//!
//! The structure constants are written from these formulas rather than solved for from the
//! matrices (the solve costs `O(dim^2)` exact eliminations, minutes for `so(20)`); the unit
//! tests check the formulas against the matrix commutators.

use crate::checked::Matrix;
use crate::linalg;
use crate::rational::Rational;

/// Structure constants `c[i][j][k]`.
pub type Structure = Vec<Vec<Vec<Rational>>>;

/// `dim so(N) = N (N - 1) / 2`.
pub fn so_dim(n: usize) -> usize {
    n * n.saturating_sub(1) / 2
}

/// The position of `E_ab` (`a < b`, zero-based) in the lexicographic basis of `so(N)`.
pub fn so_index(n: usize, a: usize, b: usize) -> usize {
    debug_assert!(a < b && b < n);
    // Rows 0..a contribute (n - 1) + (n - 2) + .. + (n - a) elements.
    a * (2 * n - a - 1) / 2 + (b - a - 1)
}

/// The pairs `(i, j)`, `i < j` (zero-based), in basis order.
pub fn so_pairs(n: usize) -> Vec<(usize, usize)> {
    let mut out = Vec::with_capacity(so_dim(n));
    for i in 0..n {
        for j in i + 1..n {
            out.push((i, j));
        }
    }
    out
}

/// Basis names of `so(N)`: `E12, E13, ..` with one-based indices, written `E1_10` with an
/// underscore when `N ≥ 10` so that every name reads one way (`E1_11` against `E11_1`).
pub fn so_basis(n: usize) -> Vec<String> {
    so_pairs(n)
        .into_iter()
        .map(|(i, j)| {
            if n >= 10 {
                format!("E{}_{}", i + 1, j + 1)
            } else {
                format!("E{}{}", i + 1, j + 1)
            }
        })
        .collect()
}

/// Basis names of `se(N)`: those of `so(N)`, then `T1..TN`.
pub fn se_basis(n: usize) -> Vec<String> {
    let mut names = so_basis(n);
    names.extend((1..=n).map(|k| format!("T{k}")));
    names
}

/// `E_ij` as a `size × size` matrix (`size ≥ n`; the block sits at the top left).
fn e_matrix(size: usize, i: usize, j: usize) -> Matrix {
    let mut m = linalg::zeros(size, size);
    m[i][j] = Rational::ONE;
    m[j][i] = Rational::int(-1);
    m
}

/// The defining matrices of `so(N)`: the `N × N` matrices `E_ij`, basis order.
pub fn so_matrices(n: usize) -> Vec<Matrix> {
    so_pairs(n)
        .into_iter()
        .map(|(i, j)| e_matrix(n, i, j))
        .collect()
}

/// The defining matrices of `se(N)`: `[[E_ij, 0], [0, 0]]`, then `[[0, e_k], [0, 0]]`, all
/// `(N+1) × (N+1)`.
pub fn se_matrices(n: usize) -> Vec<Matrix> {
    let mut out: Vec<Matrix> = so_pairs(n)
        .into_iter()
        .map(|(i, j)| e_matrix(n + 1, i, j))
        .collect();
    out.extend((0..n).map(|k| {
        let mut m = linalg::zeros(n + 1, n + 1);
        m[k][n] = Rational::ONE;
        m
    }));
    out
}

/// The `vector` representation of `se(N)` on R^N: rotations by `E_ij`, translations by zero.
pub fn se_vector(n: usize) -> Vec<Matrix> {
    let mut out = so_matrices(n);
    out.extend((0..n).map(|_| linalg::zeros(n, n)));
    out
}

/// Add `sign · E_ab` (any `a`, `b`: `E_ba = -E_ab`, `E_aa = 0`) to the coefficients `out`.
fn add_e(out: &mut [Rational], n: usize, a: usize, b: usize, sign: i128) {
    let (index, sign) = match a.cmp(&b) {
        std::cmp::Ordering::Less => (so_index(n, a, b), sign),
        std::cmp::Ordering::Greater => (so_index(n, b, a), -sign),
        std::cmp::Ordering::Equal => return,
    };
    // Each coefficient receives at most one term (the four deltas of one bracket select
    // distinct E's), so this never leaves {-1, 0, 1}.
    out[index] = Rational::int(sign);
}

/// `[E_ij, E_kl]` in the rotation coordinates (the first `so_dim(n)` of `len`).
fn so_bracket(
    n: usize,
    len: usize,
    (i, j): (usize, usize),
    (k, l): (usize, usize),
) -> Vec<Rational> {
    let mut out = vec![Rational::ZERO; len];
    if j == k {
        add_e(&mut out, n, i, l, 1);
    }
    if j == l {
        add_e(&mut out, n, i, k, -1);
    }
    if i == k {
        add_e(&mut out, n, j, l, -1);
    }
    if i == l {
        add_e(&mut out, n, j, k, 1);
    }
    out
}

/// The structure constants of `so(N)`.
pub fn so_structure(n: usize) -> Structure {
    let pairs = so_pairs(n);
    let dim = pairs.len();
    pairs
        .iter()
        .map(|&p| pairs.iter().map(|&q| so_bracket(n, dim, p, q)).collect())
        .collect()
}

/// The structure constants of `se(N)`.
pub fn se_structure(n: usize) -> Structure {
    let pairs = so_pairs(n);
    let rot = pairs.len();
    let dim = rot + n;
    // [E_ij, T_k] = delta_jk T_i - delta_ik T_j.
    let rot_trans = |(i, j): (usize, usize), k: usize| {
        let mut out = vec![Rational::ZERO; dim];
        if j == k {
            out[rot + i] = Rational::ONE;
        }
        if i == k {
            out[rot + j] = Rational::int(-1);
        }
        out
    };
    let neg = |v: Vec<Rational>| -> Vec<Rational> { v.into_iter().map(|x| -x).collect() };
    (0..dim)
        .map(|a| {
            (0..dim)
                .map(|b| match (a < rot, b < rot) {
                    (true, true) => so_bracket(n, dim, pairs[a], pairs[b]),
                    (true, false) => rot_trans(pairs[a], b - rot),
                    (false, true) => neg(rot_trans(pairs[b], a - rot)),
                    (false, false) => vec![Rational::ZERO; dim],
                })
                .collect()
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::builtins::structure_from_matrices;

    #[test]
    fn indices_follow_the_lexicographic_order() {
        for n in 2..8 {
            for (position, (i, j)) in so_pairs(n).into_iter().enumerate() {
                assert_eq!(so_index(n, i, j), position, "n = {n}, ({i}, {j})");
            }
            assert_eq!(so_pairs(n).len(), so_dim(n));
        }
        assert_eq!(so_basis(4), ["E12", "E13", "E14", "E23", "E24", "E34"]);
        assert_eq!(so_basis(10)[8], "E1_10");
        assert_eq!(se_basis(2), ["E12", "T1", "T2"]);
    }

    #[test]
    fn formulas_equal_the_matrix_commutators() {
        // The exact solve of builtins::structure_from_matrices is the independent path.
        for n in 2..=5 {
            assert_eq!(
                so_structure(n),
                structure_from_matrices(&so_matrices(n)).unwrap(),
                "so({n})"
            );
            assert_eq!(
                se_structure(n),
                structure_from_matrices(&se_matrices(n)).unwrap(),
                "se({n})"
            );
        }
    }
}
