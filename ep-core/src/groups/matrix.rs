//! The matrix exponential of a fixed-size matrix, for algebras without a closed form (so(3,1),
//! the Poincaré algebra as 5x5 affine matrices, declared algebras), and the general Cayley
//! transform, for any square size: on the stack for fixed sizes (`SMatrix`), with a small LU solve.
//!
//! Method: scaling and squaring with diagonal Padé approximants, Higham, "The scaling and
//! squaring method for the matrix exponential revisited", SIAM J. Matrix Anal. Appl. 26 (2005)
//! 1179–1193, Algorithm 2.3 (the one MATLAB's `expm` used): the degree `m` in {3, 5, 7, 9, 13}
//! is the smallest whose bound `theta_m` exceeds `|A|_1`; above `theta_13` the matrix is scaled
//! by `2^-s` into range and the result squared `s` times. The thresholds make the backward
//! error at most the unit round-off `2^-53` in exact arithmetic.

use crate::dim::product;
use nalgebra::allocator::Allocator;
use nalgebra::{DefaultAllocator, Dim, OMatrix};

/// Higham (2005), Table 2.3: `theta_m` for m = 3, 5, 7, 9, 13.
const THETA: [f64; 5] = [
    1.495_585_217_958_292e-2,
    2.539_398_330_063_23e-1,
    9.504_178_996_162_932e-1,
    2.097_847_961_257_068,
    5.371_920_351_148_152,
];

/// Coefficients `b_j` of the numerator `p_m(x) = sum b_j x^j` of the `[m/m]` Padé approximant
/// to `e^x`, normalised so that `b_m = 1`: `b_j ∝ (2m - j)! m! / ((2m)! j! (m - j)!)`.
/// (The unit test `pade_coefficients_match_the_factorial_formula` recomputes them exactly.)
pub(crate) const B3: [f64; 4] = [120.0, 60.0, 12.0, 1.0];
pub(crate) const B5: [f64; 6] = [30240.0, 15120.0, 3360.0, 420.0, 30.0, 1.0];
pub(crate) const B7: [f64; 8] = [
    17297280.0, 8648640.0, 1995840.0, 277200.0, 25200.0, 1512.0, 56.0, 1.0,
];
pub(crate) const B9: [f64; 10] = [
    17643225600.0,
    8821612800.0,
    2075673600.0,
    302702400.0,
    30270240.0,
    2162160.0,
    110880.0,
    3960.0,
    90.0,
    1.0,
];
pub(crate) const B13: [f64; 14] = [
    64764752532480000.0,
    32382376266240000.0,
    7771770303897600.0,
    1187353796428800.0,
    129060195264000.0,
    10559470521600.0,
    670442572800.0,
    33522128640.0,
    1323241920.0,
    40840800.0,
    960960.0,
    16380.0,
    182.0,
    1.0,
];

/// The 1-norm (largest column sum of absolute values), the norm Higham's bounds are stated in.
pub fn norm1<D: Dim>(a: &OMatrix<f64, D, D>) -> f64
where
    DefaultAllocator: Allocator<D, D>,
{
    (0..a.ncols())
        .map(|j| a.column(j).iter().map(|x| x.abs()).sum::<f64>())
        .fold(0.0, f64::max)
}

/// `exp(a)`, accurate to a small multiple of the unit round-off relative to `|exp(a)|` for
/// normal and moderately non-normal `a` (scaling and squaring with diagonal Padé approximants,
/// Higham 2005, Algorithm 2.3). `None` if `a` has a non-finite entry or the result
/// overflows. For any square dimension, fixed (`SMatrix`) or run-time.
pub fn expm<D: Dim>(a: &OMatrix<f64, D, D>) -> Option<OMatrix<f64, D, D>>
where
    DefaultAllocator: Allocator<D, D>,
{
    if !a.iter().all(|x| x.is_finite()) {
        return None;
    }
    let (d, _) = a.shape_generic();
    let n1 = norm1(a);
    let id = OMatrix::<f64, D, D>::identity_generic(d, d);
    let a2 = product(a, a);
    // Low degrees: u = a * odd part, v = even part, both in powers of a2.
    let low = |b: &[f64]| -> Option<OMatrix<f64, D, D>> {
        let mut pw = id.clone(); // a2^k
        let mut u = OMatrix::<f64, D, D>::zeros_generic(d, d);
        let mut v = OMatrix::<f64, D, D>::zeros_generic(d, d);
        for k in 0..b.len() / 2 {
            v += &pw * b[2 * k];
            u += &pw * b[2 * k + 1];
            pw = product(&pw, &a2);
        }
        pade_quotient(&product(a, &u), &v)
    };
    let result = if n1 <= THETA[0] {
        low(&B3)
    } else if n1 <= THETA[1] {
        low(&B5)
    } else if n1 <= THETA[2] {
        low(&B7)
    } else if n1 <= THETA[3] {
        low(&B9)
    } else {
        let s = (n1 / THETA[4]).log2().ceil().max(0.0);
        // `s` is at most ~1100 for finite input (|a|_1 < 2^1024 * D).
        let scale = 2f64.powi(-(s as i32));
        let a1 = a * scale;
        let r = pade13(&a1)?;
        let mut r = r;
        for _ in 0..(s as i32) {
            r = product(&r, &r);
        }
        Some(r)
    }?;
    result.iter().all(|x| x.is_finite()).then_some(result)
}

/// The degree-13 approximant, evaluated as in Higham (2005), eq. (2.4), with six products.
fn pade13<D: Dim>(a: &OMatrix<f64, D, D>) -> Option<OMatrix<f64, D, D>>
where
    DefaultAllocator: Allocator<D, D>,
{
    let b = &B13;
    let (d, _) = a.shape_generic();
    let id = OMatrix::<f64, D, D>::identity_generic(d, d);
    let a2 = product(a, a);
    let a4 = product(&a2, &a2);
    let a6 = product(&a4, &a2);
    let u_inner = product(&a6, &(&a6 * b[13] + &a4 * b[11] + &a2 * b[9]))
        + &a6 * b[7]
        + &a4 * b[5]
        + &a2 * b[3]
        + &id * b[1];
    let u = product(a, &u_inner);
    let v = product(&a6, &(&a6 * b[12] + &a4 * b[10] + &a2 * b[8]))
        + &a6 * b[6]
        + &a4 * b[4]
        + &a2 * b[2]
        + &id * b[0];
    pade_quotient(&u, &v)
}

/// `(v - u)^{-1} (v + u)`, the Padé quotient `q_m(A)^{-1} p_m(A)`.
fn pade_quotient<D: Dim>(
    u: &OMatrix<f64, D, D>,
    v: &OMatrix<f64, D, D>,
) -> Option<OMatrix<f64, D, D>>
where
    DefaultAllocator: Allocator<D, D>,
{
    solve(&(v - u), &(v + u))
}

/// The general Cayley transform `cay(a) = (I - a/2)^{-1} (I + a/2)`.
///
/// For `a` in a quadratic Lie algebra (`a^T J + J a = 0`: so(n), so(3,1), sp(2n)) the result is
/// exactly in the group, `cay(a)^T J cay(a) = J`; affine matrices `[[w, v], [0, 0]]` map to
/// affine matrices. `None` if `I - a/2` is singular (an eigenvalue of `a` equal to 2, possible
/// for boosts: the eigenvalues of `h K_i` are `±h`) or the input is non-finite.
pub fn cayley<D: Dim>(a: &OMatrix<f64, D, D>) -> Option<OMatrix<f64, D, D>>
where
    DefaultAllocator: Allocator<D, D>,
{
    if !a.iter().all(|x| x.is_finite()) {
        return None;
    }
    let (d, _) = a.shape_generic();
    let id = OMatrix::<f64, D, D>::identity_generic(d, d);
    let half = a * 0.5;
    solve(&(&id - &half), &(&id + &half))
}

/// Solve `m x = rhs` by Gaussian elimination with partial pivoting (on the stack for fixed
/// sizes).
///
/// `None` when a pivot is zero or the result is non-finite (numerically singular `m`).
pub fn solve<D: Dim, C: Dim>(
    m: &OMatrix<f64, D, D>,
    rhs: &OMatrix<f64, D, C>,
) -> Option<OMatrix<f64, D, C>>
where
    DefaultAllocator: Allocator<D, D> + Allocator<D, C>,
{
    let mut a = m.clone();
    let mut b = rhs.clone();
    let n = a.nrows();
    let cols = b.ncols();
    for k in 0..n {
        let mut p = k;
        for i in k + 1..n {
            if a[(i, k)].abs() > a[(p, k)].abs() {
                p = i;
            }
        }
        if a[(p, k)] == 0.0 || !a[(p, k)].is_finite() {
            return None;
        }
        if p != k {
            a.swap_rows(p, k);
            b.swap_rows(p, k);
        }
        let piv = a[(k, k)];
        for i in k + 1..n {
            let f = a[(i, k)] / piv;
            if f != 0.0 {
                for j in k..n {
                    a[(i, j)] -= f * a[(k, j)];
                }
                for j in 0..cols {
                    b[(i, j)] -= f * b[(k, j)];
                }
            }
        }
    }
    for k in (0..n).rev() {
        for j in 0..cols {
            let mut s = b[(k, j)];
            for i in k + 1..n {
                s -= a[(k, i)] * b[(i, j)];
            }
            b[(k, j)] = s / a[(k, k)];
        }
    }
    b.iter().all(|x| x.is_finite()).then_some(b)
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::SMatrix;

    /// Exact integer arithmetic: b_j ∝ (2m - j)! m! / ((2m)! j! (m - j)!), normalised to b_m = 1.
    #[test]
    fn pade_coefficients_match_the_factorial_formula() {
        fn fact(n: u128) -> u128 {
            (1..=n).product::<u128>().max(1)
        }
        let tables: [(u128, &[f64]); 5] = [(3, &B3), (5, &B5), (7, &B7), (9, &B9), (13, &B13)];
        for (m, b) in tables {
            // Dividing by b_m = m! / (2m)! leaves b_j = (2m - j)! / (j! (m - j)!).
            for j in 0..=m {
                let exact = fact(2 * m - j) / (fact(j) * fact(m - j));
                assert_eq!(exact as f64, b[j as usize], "m = {m}, j = {j}");
            }
        }
    }

    #[test]
    fn solve_recovers_a_known_solution() {
        let m = SMatrix::<f64, 3, 3>::new(0.0, 2.0, 1.0, 1.0, 1.0, 0.0, 3.0, 0.0, 1.0);
        let x = SMatrix::<f64, 3, 2>::new(1.0, -1.0, 2.0, 0.5, -3.0, 4.0);
        let got = solve(&m, &(m * x)).unwrap();
        assert!((got - x).abs().max() < 1e-14);
        assert!(
            solve(
                &SMatrix::<f64, 2, 2>::new(1.0, 2.0, 2.0, 4.0),
                &SMatrix::<f64, 2, 1>::new(1.0, 1.0)
            )
            .is_none()
        );
    }
}
