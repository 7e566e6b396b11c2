//! Gauss–Legendre collocation coefficients, and the eigen-decomposition `A = T Λ T⁻¹` of their
//! Runge–Kutta matrix that lets Newton's method work with `N x N` systems.
//!
//! The simplified Newton iteration for the `s` stage equations needs the `sN x sN` matrix
//! `I - h A ⊗ J`. With `A = T Λ T⁻¹` it decouples into one `N x N` system `(I - h λ_k J) w_k = g_k`
//! per eigenvalue. The Gauss matrices have one real eigenvalue for `s = 1`, one complex-conjugate
//! pair for `s = 2`, and one real eigenvalue plus one pair for `s = 3`; since the stage vector is
//! real, the pair's two systems are complex conjugates of each other and one complex solve covers
//! both. So Gauss6 costs one real and one complex `N x N` factorization per step instead of one
//! `3N x 3N` factorization, and no matrix larger than `N x N` is ever formed (which also keeps
//! every size a plain const generic on stable Rust).
//!
//! The coefficients are the exact ones (Hairer, Nørsett & Wanner I, Table II.7.3-7.4) written with
//! `sqrt(3)` and `sqrt(15)`; `T` is computed once, at construction, in complex arithmetic. `T`
//! only enters the Newton *matrix* (the stage residual uses `A` itself), so its round-off affects
//! how fast Newton converges, never what it converges to.

use std::sync::OnceLock;

use nalgebra::{Complex, DMatrix, DVector};

/// The real eigenvalue of `A` with its column of `T` and row of `T⁻¹` (both real).
#[derive(Debug, Clone, Copy)]
pub(crate) struct RealMode<const S: usize> {
    pub(crate) lambda: f64,
    pub(crate) t_col: [f64; S],
    pub(crate) tinv_row: [f64; S],
}

/// One eigenvalue of a complex-conjugate pair (the one with positive imaginary part), with its
/// column of `T` and row of `T⁻¹`; the partner's are the complex conjugates.
#[derive(Debug, Clone, Copy)]
pub(crate) struct PairMode<const S: usize> {
    pub(crate) lambda: Complex<f64>,
    pub(crate) t_col: [Complex<f64>; S],
    pub(crate) tinv_row: [Complex<f64>; S],
}

/// An `s`-stage Gauss–Legendre method: Butcher coefficients, the diagonalization of `A`, and the
/// matrix that extrapolates one step's collocation polynomial to the next step's stages.
#[derive(Debug, Clone, Copy)]
pub struct GaussTableau<const S: usize> {
    a: [[f64; S]; S],
    b: [f64; S],
    c: [f64; S],
    pub(crate) real: Option<RealMode<S>>,
    pub(crate) pair: Option<PairMode<S>>,
    /// `extrapolation(1.0)`, precomputed for the common equal-step case.
    pub(crate) extrapolate_equal: [[f64; S]; S],
}

impl GaussTableau<1> {
    /// [`Self::midpoint`], computed once per process.
    pub(crate) fn cached_midpoint() -> Self {
        static CACHE: OnceLock<GaussTableau<1>> = OnceLock::new();
        *CACHE.get_or_init(Self::midpoint)
    }

    /// The implicit midpoint rule: `c = 1/2`, `a = 1/2`, `b = 1`. Order 2.
    pub fn midpoint() -> Self {
        Self::from_coefficients([[0.5]], [1.0], [0.5])
    }
}

impl GaussTableau<2> {
    /// [`Self::gauss4`], computed once per process.
    pub(crate) fn cached_gauss4() -> Self {
        static CACHE: OnceLock<GaussTableau<2>> = OnceLock::new();
        *CACHE.get_or_init(Self::gauss4)
    }

    /// 2-stage Gauss–Legendre, order 4.
    pub fn gauss4() -> Self {
        let r = 3f64.sqrt() / 6.0;
        Self::from_coefficients(
            [[0.25, 0.25 - r], [0.25 + r, 0.25]],
            [0.5, 0.5],
            [0.5 - r, 0.5 + r],
        )
    }
}

impl GaussTableau<3> {
    /// [`Self::gauss6`], computed once per process.
    pub(crate) fn cached_gauss6() -> Self {
        static CACHE: OnceLock<GaussTableau<3>> = OnceLock::new();
        *CACHE.get_or_init(Self::gauss6)
    }

    /// 3-stage Gauss–Legendre, order 6.
    pub fn gauss6() -> Self {
        let r = 15f64.sqrt();
        Self::from_coefficients(
            [
                [5.0 / 36.0, 2.0 / 9.0 - r / 15.0, 5.0 / 36.0 - r / 30.0],
                [5.0 / 36.0 + r / 24.0, 2.0 / 9.0, 5.0 / 36.0 - r / 24.0],
                [5.0 / 36.0 + r / 30.0, 2.0 / 9.0 + r / 15.0, 5.0 / 36.0],
            ],
            [5.0 / 18.0, 4.0 / 9.0, 5.0 / 18.0],
            [0.5 - r / 10.0, 0.5, 0.5 + r / 10.0],
        )
    }
}

impl<const S: usize> GaussTableau<S> {
    /// The Runge–Kutta matrix `A`.
    pub fn a(&self) -> &[[f64; S]; S] {
        &self.a
    }

    /// The weights `b`.
    pub fn b(&self) -> &[f64; S] {
        &self.b
    }

    /// The nodes `c`.
    pub fn c(&self) -> &[f64; S] {
        &self.c
    }

    /// Build the tableau and diagonalize `A`. Internal: only called with the Gauss coefficients
    /// above, whose `A` has at most one real eigenvalue and one complex pair, all simple.
    fn from_coefficients(a: [[f64; S]; S], b: [f64; S], c: [f64; S]) -> Self {
        let (lambdas, t) = eigen_decomposition(&a);
        let tinv = t
            .clone()
            .try_inverse()
            .expect("the Gauss matrix A is diagonalizable");
        let mut real = None;
        let mut pair = None;
        for (k, &lambda) in lambdas.iter().enumerate() {
            if lambda.im.abs() <= 1e-12 * lambda.norm() {
                assert!(real.is_none(), "at most one real eigenvalue is supported");
                real = Some(RealMode {
                    lambda: lambda.re,
                    t_col: std::array::from_fn(|i| t[(i, k)].re),
                    tinv_row: std::array::from_fn(|i| tinv[(k, i)].re),
                });
            } else if lambda.im > 0.0 {
                assert!(pair.is_none(), "at most one complex pair is supported");
                pair = Some(PairMode {
                    lambda,
                    t_col: std::array::from_fn(|i| t[(i, k)]),
                    tinv_row: std::array::from_fn(|i| tinv[(k, i)]),
                });
            }
        }
        let mut tab = GaussTableau {
            a,
            b,
            c,
            real,
            pair,
            extrapolate_equal: [[0.0; S]; S],
        };
        tab.extrapolate_equal = tab.extrapolation(1.0);
        tab
    }

    /// The matrix `E(r)` with `Z'_j = sum_i E_ji Z_i`: the previous step's collocation polynomial
    /// `u` (through `(0, 0)` and `(c_i, Z_i)` in units of the previous step), evaluated at the new
    /// stage times `1 + r c_j` (with `r = h_new / h_prev`), minus its end value `u(1)`, which for
    /// a collocation method is exactly the new step's starting point.
    pub(crate) fn extrapolation(&self, r: f64) -> [[f64; S]; S] {
        std::array::from_fn(|j| {
            let theta = 1.0 + r * self.c[j];
            std::array::from_fn(|i| lagrange(&self.c, i, theta) - lagrange(&self.c, i, 1.0))
        })
    }
}

/// The Lagrange basis polynomial on the nodes `{0, c_1, .., c_s}` that is 1 at `c_i` and 0 at the
/// other nodes, evaluated at `theta`.
fn lagrange<const S: usize>(c: &[f64; S], i: usize, theta: f64) -> f64 {
    let mut v = theta / c[i];
    for (m, &cm) in c.iter().enumerate() {
        if m != i {
            v *= (theta - cm) / (c[i] - cm);
        }
    }
    v
}

/// Eigenvalues and eigenvectors of a small real matrix, in complex arithmetic. Eigenvalues come
/// from nalgebra's Schur decomposition; each eigenvector from inverse iteration with a slightly
/// perturbed shift, normalized so that its largest entry is 1 (which makes the eigenvector of a
/// real eigenvalue exactly real). The eigenvector of `conj(λ)` is set to the conjugate of that of
/// `λ`, so the pair symmetry the Newton solver relies on holds exactly.
fn eigen_decomposition<const S: usize>(
    a: &[[f64; S]; S],
) -> (Vec<Complex<f64>>, DMatrix<Complex<f64>>) {
    let real = DMatrix::<f64>::from_fn(S, S, |i, j| a[i][j]);
    let mut lambdas: Vec<Complex<f64>> =
        real.clone().complex_eigenvalues().iter().copied().collect();
    // Canonical order: real ones first, then each pair as (+im, -im).
    lambdas.sort_by(|x, y| {
        (x.im.abs() > 1e-12)
            .cmp(&(y.im.abs() > 1e-12))
            .then(x.re.total_cmp(&y.re))
            .then(y.im.total_cmp(&x.im))
    });
    let ac = real.map(|v| Complex::new(v, 0.0));
    let mut t = DMatrix::<Complex<f64>>::zeros(S, S);
    let mut k = 0;
    while k < S {
        let lambda = lambdas[k];
        let shift = lambda * Complex::new(1.0 + 1e-9, 0.0);
        let m = &ac - DMatrix::<Complex<f64>>::identity(S, S) * shift;
        let lu = m.lu();
        let mut v = DVector::<Complex<f64>>::from_element(S, Complex::new(1.0, 0.0));
        for _ in 0..4 {
            v = lu.solve(&v).expect("shifted matrix is regular");
            let big = v
                .iter()
                .copied()
                .max_by(|p, q| p.norm().total_cmp(&q.norm()))
                .unwrap();
            v /= big;
        }
        if lambda.im.abs() <= 1e-12 * lambda.norm() {
            v.iter_mut().for_each(|z| z.im = 0.0);
            t.set_column(k, &v);
            k += 1;
        } else {
            t.set_column(k, &v);
            t.set_column(k + 1, &v.map(|z| z.conj()));
            lambdas[k + 1] = lambda.conj();
            k += 2;
        }
    }
    (lambdas, t)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Reassemble `A` from the stored modes, the way the Newton solver uses them:
    /// `A = sum_real λ t tinv^T + 2 Re(λ t tinv^T)` for the pair.
    fn reassemble<const S: usize>(tab: &GaussTableau<S>) -> [[f64; S]; S] {
        std::array::from_fn(|i| {
            std::array::from_fn(|j| {
                let mut v = 0.0;
                if let Some(m) = tab.real {
                    v += m.t_col[i] * m.lambda * m.tinv_row[j];
                }
                if let Some(m) = tab.pair {
                    v += 2.0 * (m.t_col[i] * m.lambda * m.tinv_row[j]).re;
                }
                v
            })
        })
    }

    fn check<const S: usize>(tab: GaussTableau<S>) {
        // T only preconditions the Newton iteration (the residual uses A itself), so an error of
        // a few ulps here changes the convergence rate negligibly and the solution not at all.
        let back = reassemble(&tab);
        for (i, (row, exact)) in back.iter().zip(&tab.a).enumerate() {
            for (j, (v, e)) in row.iter().zip(exact).enumerate() {
                assert!((v - e).abs() < 1e-14, "A[{i}][{j}]: {v} vs {e}");
            }
        }
        // Order conditions B(2s)/C(s) spot checks: sum b = 1, sum_j a_ij = c_i, sum b c = 1/2.
        assert!((tab.b.iter().sum::<f64>() - 1.0).abs() < 1e-15);
        for i in 0..S {
            assert!((tab.a[i].iter().sum::<f64>() - tab.c[i]).abs() < 1e-15);
        }
        let bc: f64 = (0..S).map(|i| tab.b[i] * tab.c[i]).sum();
        assert!((bc - 0.5).abs() < 1e-15);
        // Extrapolating with r = 0 lands on the previous step's end point: E(0) = 0.
        assert!(
            tab.extrapolation(0.0)
                .iter()
                .flatten()
                .all(|v| v.abs() < 1e-13)
        );
    }

    #[test]
    fn t_lambda_tinv_reassembles_a() {
        let m = GaussTableau::midpoint();
        assert!(m.real.is_some() && m.pair.is_none());
        check(m);
        let g4 = GaussTableau::gauss4();
        assert!(g4.real.is_none() && g4.pair.is_some());
        // Closed form: λ = 1/4 ± i/(4 sqrt 3).
        let l = g4.pair.unwrap().lambda;
        assert!((l.re - 0.25).abs() < 1e-15 && (l.im - 1.0 / (4.0 * 3f64.sqrt())).abs() < 1e-15);
        check(g4);
        let g6 = GaussTableau::gauss6();
        assert!(g6.real.is_some() && g6.pair.is_some());
        check(g6);
    }

    /// The collocation polynomial extrapolation is exact for a polynomial of degree s: take
    /// x(t) = t^s on a step [0, 1] (so Z_i = c_i^s), predict the next step's stages.
    #[test]
    fn extrapolation_is_exact_for_degree_s() {
        fn run<const S: usize>(tab: GaussTableau<S>, r: f64) {
            let z: [f64; S] = std::array::from_fn(|i| tab.c[i].powi(S as i32));
            let e = tab.extrapolation(r);
            for (j, (row, cj)) in e.iter().zip(&tab.c).enumerate() {
                let pred: f64 = row.iter().zip(&z).map(|(eji, zi)| eji * zi).sum();
                let exact = (1.0 + r * cj).powi(S as i32) - 1.0;
                assert!(
                    (pred - exact).abs() < 1e-13,
                    "s={S} r={r} j={j}: {pred} vs {exact}"
                );
            }
        }
        for r in [1.0, 0.37] {
            run(GaussTableau::midpoint(), r);
            run(GaussTableau::gauss4(), r);
            run(GaussTableau::gauss6(), r);
        }
    }
}
