//! The derivative of a system's right-hand side with respect to its parameters. **Pinned.**
//!
//! `#[euler_poincare]` implements [`ParamJacobian`] for every regular system it generates, with
//! `P` the number of the struct's `f64` fields and the columns in the fields' declaration order.
//! The entries are derived symbolically, through the Legendre map where it depends on the
//! parameters (`xi = mu / I` is differentiated as written; a velocity solved at run time is
//! differentiated by the implicit-function theorem, `dxi/dp = -H^-1 d(dl/dxi)/dp`), so they are
//! exact, not finite differences. They are what parameter sensitivities
//! ([`Simulation::run_with_param_sensitivity`](crate::Simulation::run_with_param_sensitivity)),
//! fits and linearizations need.

use nalgebra::{SMatrix, SVector};

/// `d rhs / d p` for the `P` parameters of a system on `R^N`. **Pinned.**
///
/// ```
/// use ep_core::prelude::*;
///
/// #[euler_poincare(
///     algebra = so3,
///     velocity = [w1, w2, w3],
///     momentum = [p1, p2, p3],
///     lagrangian = 0.5 * (i1 * w1 * w1 + i2 * w2 * w2 + i3 * w3 * w3),
/// )]
/// struct Body { i1: f64, i2: f64, i3: f64 }
///
/// let body = Body { i1: 1.0, i2: 2.0, i3: 3.0 };
/// let x = SVector::<f64, 3>::new(0.3, -0.2, 0.5);
/// // dp1/dt = p2 p3 (1/i3 - 1/i2), so d(dp1/dt)/d i3 = -p2 p3 / i3^2.
/// let dfdp: SMatrix<f64, 3, 3> = body.param_jacobian(&x);
/// assert!((dfdp[(0, 2)] - (0.2 * 0.5 / 9.0)).abs() < 1e-15);
/// assert_eq!(dfdp[(0, 0)], 0.0);
/// ```
pub trait ParamJacobian<const N: usize, const P: usize> {
    /// The exact `d rhs / d p` at `x`: row `k` is state component `k`, column `j` the `j`-th
    /// parameter (for generated systems: the `j`-th `f64` field).
    fn param_jacobian(&self, x: &SVector<f64, N>) -> SMatrix<f64, N, P>;
}
