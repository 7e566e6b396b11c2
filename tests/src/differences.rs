//! Central differences, the independent reference the tests check exact Jacobians against:
//! only the function itself is evaluated, never its derivative.

use ep_core::nalgebra::{SMatrix, SVector};
use ep_core::VectorField;

/// `(f(z + h e_k) - f(z - h e_k)) / (2h)`, the derivative of `f` (from `R^M` to `R^N`) along
/// coordinate `k` at `z`, with the step `h = step * max(|z_k|, 1)`. The quotient divides by
/// the difference of the two arguments as stored, so the rounding of `z_k ± h` is not an error.
pub fn central_column<const M: usize, const N: usize>(
    f: impl Fn(&SVector<f64, M>) -> SVector<f64, N>,
    z: &SVector<f64, M>,
    k: usize,
    step: f64,
) -> SVector<f64, N> {
    let h = step * z[k].abs().max(1.0);
    let (mut up, mut down) = (*z, *z);
    up[k] += h;
    down[k] -= h;
    (f(&up) - f(&down)) / (up[k] - down[k])
}

/// The central-difference Jacobian of the vector field `field` at `x` (at `t = 0`), column by
/// column with [`central_column`]'s step.
pub fn central_jacobian<F: VectorField<N> + ?Sized, const N: usize>(
    field: &F,
    x: &SVector<f64, N>,
    step: f64,
) -> SMatrix<f64, N, N> {
    let mut j = SMatrix::<f64, N, N>::zeros();
    for k in 0..N {
        let column = central_column(|y| field.derivative(0.0, y), x, k, step);
        j.set_column(k, &column);
    }
    j
}
