//! The free relativistic spinning particle on the Poincaré group: the Lorentzian analog of the
//! heavy top (seed, section 3.3).
//!
//! Configuration `g = (Lambda, z)`, the body frame and the position; body velocity
//! `xi = g^-1 dg/dt = (Omega, v)` with `Omega = Lambda^-1 dLambda/dt` in so(3,1) (components
//! `wj` on the rotations `J`, `wk` on the boosts `K`) and `v = Lambda^-1 dz/dt`. The seed's
//! Lagrangian `L_0 = p^m zdot_m + (i/2) lambda Tr(M_12 Lambda^-1 dLambda/dt)` with
//! `p = m Lambda e_0` is left-invariant; in body coordinates it is
//!
//! ```text
//! l(xi) = m <e0, v> + lambda w_J3 = -m v0 + lambda wj3      (metric diag(-1, 1, 1, 1)),
//! ```
//!
//! linear in the velocity: a first-order Lagrangian. Its momentum is constant,
//! `mu = (0, 0, lambda, 0, 0, 0, -m, 0, 0, 0)`, and the EP equation `ad*_xi mu = 0` is the
//! constraint `K xi = 0` whose kernel (dimension 2: time translation along the body's own time
//! axis and rotation about its spin axis) is the gauge freedom; the gauge `v0 = 1, wj3 = 0`
//! (proper time, no spin phase) leaves `xi = P0`: `dLambda/dt = 0`, `dz/dt = Lambda e0`. So the
//! worldline is straight, the momentum `p = m Lambda e0` and the spin
//! `S = lambda Lambda (e1 ∧ e2) Lambda^T` are conserved separately, `S^{mu nu} p_nu = 0`, and
//! so is the total angular momentum `z ∧ p + S`, exactly as the seed finds.

use ep_core::nalgebra::{Matrix4, SMatrix, Vector4};
use ep_core::prelude::*;

/// The free spinning particle of mass `m` and spin `lambda` (`S^{12} = +lambda` in the rest
/// frame), declared from the seed's `L_0` on the built-in `poincare` algebra.
///
/// ```
/// use ep_core::nalgebra::SMatrix;
/// use ep_core::prelude::*;
/// use ep_core::{first_order, FirstOrderFlow};
/// use ep_systems::FreeSpinningParticle;
///
/// let particle = FreeSpinningParticle { m: 1.0, lambda: 0.5 };
/// // The constraint K xi = 0 has the two-dimensional gauge kernel.
/// assert_eq!(first_order::kernel_dimension(&particle, &SVector::<f64, 0>::zeros()), 2);
/// let flow = FirstOrderFlow::<_, 0, 10, 5, 25>::new(&particle)?;
/// let g0 = SMatrix::<f64, 5, 5>::identity();
/// let x0 = flow.join(&SVector::<f64, 0>::zeros(), &g0);
/// let traj = Simulation::new(&flow, x0).method(Method::Gauss4).dt(0.1).t_end(1.0).run()?;
/// let (_, g1) = flow.split(traj.last());
/// assert!((g1[(0, 4)] - 1.0).abs() < 1e-12); // at rest: z^0 = t
/// # Ok::<(), ep_core::Error>(())
/// ```
#[euler_poincare(
    algebra = poincare,
    velocity = [wj1, wj2, wj3, wk1, wk2, wk3, v0, v1, v2, v3],
    momentum = [sj1, sj2, sj3, sk1, sk2, sk3, q0, q1, q2, q3],
    lagrangian = -m * v0 + lambda * wj3,
    gauge(v0 = 1, wj3 = 0),
)]
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FreeSpinningParticle {
    /// Rest mass.
    pub m: f64,
    /// Spin magnitude: `S^{12} = +lambda` in the rest frame.
    pub lambda: f64,
}

impl Default for FreeSpinningParticle {
    fn default() -> Self {
        FreeSpinningParticle { m: 1.0, lambda: 0.5 }
    }
}

/// Minkowski metric `diag(-1, 1, 1, 1)`.
pub fn metric() -> Matrix4<f64> {
    Matrix4::from_diagonal(&Vector4::new(-1.0, 1.0, 1.0, 1.0))
}

/// The Lorentz part `Lambda` and position `z` of a Poincaré group element (5×5 affine matrix).
pub fn split_group(g: &SMatrix<f64, 5, 5>) -> (Matrix4<f64>, Vector4<f64>) {
    (g.fixed_view::<4, 4>(0, 0).into_owned(), g.fixed_view::<4, 1>(0, 4).into_owned())
}

impl FreeSpinningParticle {
    /// The 4-momentum `p^mu = m Lambda^mu_0`.
    pub fn momentum(&self, lambda_frame: &Matrix4<f64>) -> Vector4<f64> {
        self.m * lambda_frame.column(0).into_owned()
    }

    /// The spin tensor `S^{mu nu} = lambda (Lambda e1 ∧ Lambda e2)^{mu nu}` (contravariant):
    /// `S^{12} = +lambda` in the rest frame.
    pub fn spin(&self, lambda_frame: &Matrix4<f64>) -> Matrix4<f64> {
        let e1 = lambda_frame.column(1).into_owned();
        let e2 = lambda_frame.column(2).into_owned();
        self.lambda * (e1 * e2.transpose() - e2 * e1.transpose())
    }

    /// The total angular momentum `J^{mu nu} = z^mu p^nu - z^nu p^mu + S^{mu nu}`.
    pub fn total_angular_momentum(&self, g: &SMatrix<f64, 5, 5>) -> Matrix4<f64> {
        let (l, z) = split_group(g);
        let p = self.momentum(&l);
        z * p.transpose() - p * z.transpose() + self.spin(&l)
    }
}
