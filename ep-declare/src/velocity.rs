//! The velocity of a declaration without a closed-form Legendre inverse, solved at run time
//! exactly as the macro's generated `__ep_velocity` does: two Newton steps from `xi = 0` when
//! `l` is quadratic in xi, otherwise `ep_core::legendre::invert` (damped Newton from several
//! starts). No velocity (a singular Hessian, a failed inversion) gives NaN, which the
//! integrators report as `Error::NonFiniteState`, never a silently wrong velocity.

use ep_core::nalgebra::{DMatrix, DVector, SMatrix, SVector};

use crate::compile::Solve;

/// The largest algebra dimension a non-quadratic run-time solve supports (the dimension is a
/// const generic of `ep_core::legendre::invert`; the built-in algebras go up to 10).
pub const MAX_NEWTON_DIM: usize = 10;

/// `(xi, H)` at the state `x` (`H = d²l/dxi²` at the solution).
pub fn solve(s: &Solve, n: usize, params: &[f64], x: &[f64]) -> (Vec<f64>, DMatrix<f64>) {
    let residual = |xi: &[f64]| -> (DVector<f64>, DMatrix<f64>) {
        let mut inputs = Vec::with_capacity(x.len() + n);
        inputs.extend_from_slice(x);
        inputs.extend_from_slice(xi);
        let out = s.legendre.eval_vec(&inputs, params);
        (
            DVector::from_column_slice(&out[..n]),
            DMatrix::from_row_slice(n, n, &out[n..]),
        )
    };
    if s.quadratic {
        let mut xi = DVector::<f64>::zeros(n);
        let mut h = DMatrix::<f64>::zeros(n, n);
        for _ in 0..2 {
            let (r, hessian) = residual(xi.as_slice());
            h = hessian;
            match h.clone().lu().solve(&r) {
                Some(step) => xi -= step,
                None => return (vec![f64::NAN; n], h),
            }
        }
        return (xi.as_slice().to_vec(), h);
    }
    newton(n, x, &residual)
}

macro_rules! newton_dims {
    ($n:expr, $x:expr, $residual:expr; $($d:literal)*) => {
        match $n {
            $($d => invert_fixed::<$d>($x, $residual),)*
            _ => (vec![f64::NAN; $n], DMatrix::from_element($n, $n, f64::NAN)),
        }
    };
}

fn newton(
    n: usize,
    x: &[f64],
    residual: &dyn Fn(&[f64]) -> (DVector<f64>, DMatrix<f64>),
) -> (Vec<f64>, DMatrix<f64>) {
    newton_dims!(n, x, residual; 1 2 3 4 5 6 7 8 9 10)
}

fn invert_fixed<const M: usize>(
    x: &[f64],
    residual: &dyn Fn(&[f64]) -> (DVector<f64>, DMatrix<f64>),
) -> (Vec<f64>, DMatrix<f64>) {
    let mu = SVector::<f64, M>::from_column_slice(&x[..M]);
    let fixed = |xi: &SVector<f64, M>| {
        let (r, h) = residual(xi.as_slice());
        (
            SVector::<f64, M>::from_column_slice(r.as_slice()),
            SMatrix::<f64, M, M>::from_fn(|i, j| h[(i, j)]),
        )
    };
    match ep_core::legendre::invert(&mu, fixed) {
        Ok((xi, h)) => (
            xi.as_slice().to_vec(),
            DMatrix::from_fn(M, M, |i, j| h[(i, j)]),
        ),
        Err(_) => (vec![f64::NAN; M], DMatrix::from_element(M, M, f64::NAN)),
    }
}

/// `d xi / d x` (n × N, row-major) by the implicit-function theorem: `dxi/dmu = H^-1`,
/// `dxi/da = -H^-1 dmu/da`; NaN for a singular Hessian.
pub fn derivative(
    s: &Solve,
    n: usize,
    params: &[f64],
    x: &[f64],
    xi: &[f64],
    h: DMatrix<f64>,
) -> Vec<f64> {
    let big_n = x.len();
    let mut inputs = Vec::with_capacity(big_n + n);
    inputs.extend_from_slice(x);
    inputs.extend_from_slice(xi);
    let dmu_da = s.dmu_da.eval_vec(&inputs, params);
    let m = big_n - n;
    let rhs = DMatrix::from_fn(n, big_n, |i, l| {
        if l < n {
            if i == l {
                1.0
            } else {
                0.0
            }
        } else {
            -dmu_da[i * m + (l - n)]
        }
    });
    match h.lu().solve(&rhs) {
        Some(d) => (0..n)
            .flat_map(|i| (0..big_n).map(move |l| (i, l)))
            .map(|(i, l)| d[(i, l)])
            .collect(),
        None => vec![f64::NAN; n * big_n],
    }
}
