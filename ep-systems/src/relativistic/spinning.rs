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

use ep_core::FirstOrderFlow;
use ep_core::nalgebra::{Matrix4, SMatrix, SVector, Vector4};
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
        FreeSpinningParticle {
            m: 1.0,
            lambda: 0.5,
        }
    }
}

/// Minkowski metric `diag(-1, 1, 1, 1)`.
pub fn metric() -> Matrix4<f64> {
    Matrix4::from_diagonal(&Vector4::new(-1.0, 1.0, 1.0, 1.0))
}

/// The Lorentz part `Lambda` and position `z` of a Poincaré group element (5×5 affine matrix).
pub fn split_group(g: &SMatrix<f64, 5, 5>) -> (Matrix4<f64>, Vector4<f64>) {
    (
        g.fixed_view::<4, 4>(0, 0).into_owned(),
        g.fixed_view::<4, 1>(0, 4).into_owned(),
    )
}

impl FreeSpinningParticle {
    /// The 4-momentum `p^mu = m Lambda^mu_0`.
    pub fn four_momentum(&self, lambda_frame: &Matrix4<f64>) -> Vector4<f64> {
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
        let p = self.four_momentum(&l);
        z * p.transpose() - p * z.transpose() + self.spin(&l)
    }
}

/// The charged spinning particle in a homogeneous external field, fully reduced (beyond the
/// seed, which finds only a partial reduction).
///
/// Write the potential of a homogeneous field as `A(z) = -1/2 F z + c`. The Poincaré group acts
/// linearly on `(F, c)` by `(Q, b).(F, c) = (Q F Q^-1, Q c + 1/2 Q F Q^-1 b)`, which makes the
/// Lagrangian exactly invariant, so it reduces fully with the advected quantity
/// `a = g^-1.(F, c) = (Lambda^-1 F Lambda, Lambda^-1 A(z))` in a 10-dimensional representation:
/// `xi.(F, c) = ([w, F], w c + 1/2 F v)` for `xi = (w, v)`. `F` is stored by its components on the
/// so(3,1) basis, `F = sum_k fj_k J_k + fk_k K_k`, i.e. `B_k = -fj_k`, `E_k = fk_k` (with the
/// mixed tensor `F^i_j = eps_ijk B_k`, `F^0_i = F^i_0 = E_i`), and `c` by its four components.
/// The matrices below are that action (generated from the definition; the macro checks at
/// compile time that they form a representation of poincare).
///
/// The reduced Lagrangian is first order:
///
/// ```text
/// l = M <e0, v> + lambda wj3 + e <c, v>,   M = m - alpha S0.F = m + e g lambda fj3 / (2 m),
/// ```
///
/// with `alpha = e g / (4 m)`, the rest-frame spin `S0^{12} = lambda` and `S0.F = 2 lambda B3 =
/// -2 lambda fj3`, so `M - m = -(g e / 2m) s.B`: the energy `-mu.B`. Gauge `v0 = 1, wj3 = 0`; it
/// degenerates where `p^2 + (e/2) S.F >= 0`, far from any physical field strength (the solve
/// reports it as `Error::GaugeDoesNotFixVelocity`).
#[euler_poincare(
    algebra = poincare,
    velocity = [wj1, wj2, wj3, wk1, wk2, wk3, v0, v1, v2, v3],
    momentum = [sj1, sj2, sj3, sk1, sk2, sk3, q0, q1, q2, q3],
    advected(field = [fj1, fj2, fj3, fk1, fk2, fk3, c0, c1, c2, c3], rep(
            J1 = [
                [0, 0, 0, 0, 0, 0, 0, 0, 0, 0],
                [0, 0, -1, 0, 0, 0, 0, 0, 0, 0],
                [0, 1, 0, 0, 0, 0, 0, 0, 0, 0],
                [0, 0, 0, 0, 0, 0, 0, 0, 0, 0],
                [0, 0, 0, 0, 0, -1, 0, 0, 0, 0],
                [0, 0, 0, 0, 1, 0, 0, 0, 0, 0],
                [0, 0, 0, 0, 0, 0, 0, 0, 0, 0],
                [0, 0, 0, 0, 0, 0, 0, 0, 0, 0],
                [0, 0, 0, 0, 0, 0, 0, 0, 0, -1],
                [0, 0, 0, 0, 0, 0, 0, 0, 1, 0],
            ],
            J2 = [
                [0, 0, 1, 0, 0, 0, 0, 0, 0, 0],
                [0, 0, 0, 0, 0, 0, 0, 0, 0, 0],
                [-1, 0, 0, 0, 0, 0, 0, 0, 0, 0],
                [0, 0, 0, 0, 0, 1, 0, 0, 0, 0],
                [0, 0, 0, 0, 0, 0, 0, 0, 0, 0],
                [0, 0, 0, -1, 0, 0, 0, 0, 0, 0],
                [0, 0, 0, 0, 0, 0, 0, 0, 0, 0],
                [0, 0, 0, 0, 0, 0, 0, 0, 0, 1],
                [0, 0, 0, 0, 0, 0, 0, 0, 0, 0],
                [0, 0, 0, 0, 0, 0, 0, -1, 0, 0],
            ],
            J3 = [
                [0, -1, 0, 0, 0, 0, 0, 0, 0, 0],
                [1, 0, 0, 0, 0, 0, 0, 0, 0, 0],
                [0, 0, 0, 0, 0, 0, 0, 0, 0, 0],
                [0, 0, 0, 0, -1, 0, 0, 0, 0, 0],
                [0, 0, 0, 1, 0, 0, 0, 0, 0, 0],
                [0, 0, 0, 0, 0, 0, 0, 0, 0, 0],
                [0, 0, 0, 0, 0, 0, 0, 0, 0, 0],
                [0, 0, 0, 0, 0, 0, 0, 0, -1, 0],
                [0, 0, 0, 0, 0, 0, 0, 1, 0, 0],
                [0, 0, 0, 0, 0, 0, 0, 0, 0, 0],
            ],
            K1 = [
                [0, 0, 0, 0, 0, 0, 0, 0, 0, 0],
                [0, 0, 0, 0, 0, 1, 0, 0, 0, 0],
                [0, 0, 0, 0, -1, 0, 0, 0, 0, 0],
                [0, 0, 0, 0, 0, 0, 0, 0, 0, 0],
                [0, 0, -1, 0, 0, 0, 0, 0, 0, 0],
                [0, 1, 0, 0, 0, 0, 0, 0, 0, 0],
                [0, 0, 0, 0, 0, 0, 0, 1, 0, 0],
                [0, 0, 0, 0, 0, 0, 1, 0, 0, 0],
                [0, 0, 0, 0, 0, 0, 0, 0, 0, 0],
                [0, 0, 0, 0, 0, 0, 0, 0, 0, 0],
            ],
            K2 = [
                [0, 0, 0, 0, 0, -1, 0, 0, 0, 0],
                [0, 0, 0, 0, 0, 0, 0, 0, 0, 0],
                [0, 0, 0, 1, 0, 0, 0, 0, 0, 0],
                [0, 0, 1, 0, 0, 0, 0, 0, 0, 0],
                [0, 0, 0, 0, 0, 0, 0, 0, 0, 0],
                [-1, 0, 0, 0, 0, 0, 0, 0, 0, 0],
                [0, 0, 0, 0, 0, 0, 0, 0, 1, 0],
                [0, 0, 0, 0, 0, 0, 0, 0, 0, 0],
                [0, 0, 0, 0, 0, 0, 1, 0, 0, 0],
                [0, 0, 0, 0, 0, 0, 0, 0, 0, 0],
            ],
            K3 = [
                [0, 0, 0, 0, 1, 0, 0, 0, 0, 0],
                [0, 0, 0, -1, 0, 0, 0, 0, 0, 0],
                [0, 0, 0, 0, 0, 0, 0, 0, 0, 0],
                [0, -1, 0, 0, 0, 0, 0, 0, 0, 0],
                [1, 0, 0, 0, 0, 0, 0, 0, 0, 0],
                [0, 0, 0, 0, 0, 0, 0, 0, 0, 0],
                [0, 0, 0, 0, 0, 0, 0, 0, 0, 1],
                [0, 0, 0, 0, 0, 0, 0, 0, 0, 0],
                [0, 0, 0, 0, 0, 0, 0, 0, 0, 0],
                [0, 0, 0, 0, 0, 0, 1, 0, 0, 0],
            ],
            P0 = [
                [0, 0, 0, 0, 0, 0, 0, 0, 0, 0],
                [0, 0, 0, 0, 0, 0, 0, 0, 0, 0],
                [0, 0, 0, 0, 0, 0, 0, 0, 0, 0],
                [0, 0, 0, 0, 0, 0, 0, 0, 0, 0],
                [0, 0, 0, 0, 0, 0, 0, 0, 0, 0],
                [0, 0, 0, 0, 0, 0, 0, 0, 0, 0],
                [0, 0, 0, 0, 0, 0, 0, 0, 0, 0],
                [0, 0, 0, 1/2, 0, 0, 0, 0, 0, 0],
                [0, 0, 0, 0, 1/2, 0, 0, 0, 0, 0],
                [0, 0, 0, 0, 0, 1/2, 0, 0, 0, 0],
            ],
            P1 = [
                [0, 0, 0, 0, 0, 0, 0, 0, 0, 0],
                [0, 0, 0, 0, 0, 0, 0, 0, 0, 0],
                [0, 0, 0, 0, 0, 0, 0, 0, 0, 0],
                [0, 0, 0, 0, 0, 0, 0, 0, 0, 0],
                [0, 0, 0, 0, 0, 0, 0, 0, 0, 0],
                [0, 0, 0, 0, 0, 0, 0, 0, 0, 0],
                [0, 0, 0, 1/2, 0, 0, 0, 0, 0, 0],
                [0, 0, 0, 0, 0, 0, 0, 0, 0, 0],
                [0, 0, 1/2, 0, 0, 0, 0, 0, 0, 0],
                [0, -1/2, 0, 0, 0, 0, 0, 0, 0, 0],
            ],
            P2 = [
                [0, 0, 0, 0, 0, 0, 0, 0, 0, 0],
                [0, 0, 0, 0, 0, 0, 0, 0, 0, 0],
                [0, 0, 0, 0, 0, 0, 0, 0, 0, 0],
                [0, 0, 0, 0, 0, 0, 0, 0, 0, 0],
                [0, 0, 0, 0, 0, 0, 0, 0, 0, 0],
                [0, 0, 0, 0, 0, 0, 0, 0, 0, 0],
                [0, 0, 0, 0, 1/2, 0, 0, 0, 0, 0],
                [0, 0, -1/2, 0, 0, 0, 0, 0, 0, 0],
                [0, 0, 0, 0, 0, 0, 0, 0, 0, 0],
                [1/2, 0, 0, 0, 0, 0, 0, 0, 0, 0],
            ],
            P3 = [
                [0, 0, 0, 0, 0, 0, 0, 0, 0, 0],
                [0, 0, 0, 0, 0, 0, 0, 0, 0, 0],
                [0, 0, 0, 0, 0, 0, 0, 0, 0, 0],
                [0, 0, 0, 0, 0, 0, 0, 0, 0, 0],
                [0, 0, 0, 0, 0, 0, 0, 0, 0, 0],
                [0, 0, 0, 0, 0, 0, 0, 0, 0, 0],
                [0, 0, 0, 0, 0, 1/2, 0, 0, 0, 0],
                [0, 1/2, 0, 0, 0, 0, 0, 0, 0, 0],
                [-1/2, 0, 0, 0, 0, 0, 0, 0, 0, 0],
                [0, 0, 0, 0, 0, 0, 0, 0, 0, 0],
            ]
    )),
    lagrangian = -(m + e * g_factor * lambda * fj3 / (2 * m)) * v0 + lambda * wj3
        + e * (-c0 * v0 + c1 * v1 + c2 * v2 + c3 * v3),
    gauge(v0 = 1, wj3 = 0),
)]
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ReducedChargedParticle {
    /// Rest mass.
    pub m: f64,
    /// Spin magnitude (`S^{12} = +lambda` in the rest frame).
    pub lambda: f64,
    /// Charge.
    pub e: f64,
    /// Gyromagnetic factor g (`alpha = e g / (4 m)`).
    pub g_factor: f64,
}

impl Default for ReducedChargedParticle {
    fn default() -> Self {
        ReducedChargedParticle {
            m: 1.0,
            lambda: 0.5,
            e: 1.0,
            g_factor: 2.4,
        }
    }
}

/// The so(3,1) basis matrices `J1, J2, J3, K1, K2, K3` (docs/ARCHITECTURE.md), built directly.
pub fn lorentz_basis() -> [Matrix4<f64>; 6] {
    let mut basis = [Matrix4::<f64>::zeros(); 6];
    for i in 0..3 {
        let (j, k) = ((i + 1) % 3, (i + 2) % 3);
        // (J_i)_{jk} = -eps_ijk on the spatial block
        basis[i][(j + 1, k + 1)] = -1.0;
        basis[i][(k + 1, j + 1)] = 1.0;
        basis[3 + i][(0, i + 1)] = 1.0;
        basis[3 + i][(i + 1, 0)] = 1.0;
    }
    basis
}

/// The mixed field tensor `F^mu_nu` of electric field `e` and magnetic field `b`.
pub fn field_tensor(e: [f64; 3], b: [f64; 3]) -> Matrix4<f64> {
    let basis = lorentz_basis();
    let mut f = Matrix4::<f64>::zeros();
    for k in 0..3 {
        f += basis[3 + k] * e[k] - basis[k] * b[k];
    }
    f
}

/// Components `(fj, fk)` of a field tensor on the so(3,1) basis (inverse of [`field_tensor`]'s
/// linear map): `F = sum fj_k J_k + fk_k K_k`.
pub fn field_components(f: &Matrix4<f64>) -> [f64; 6] {
    [
        f[(3, 2)],
        f[(1, 3)],
        f[(2, 1)],
        f[(0, 1)],
        f[(0, 2)],
        f[(0, 3)],
    ]
}

/// [`ReducedChargedParticle`]'s flow with the observables the g-2 measurement reads: the
/// four-velocity `Lambda e0` and the spin direction `Lambda e3` (the body spin axis:
/// `S^{12} = +lambda` in the rest frame), taken from the group part of the state.
pub struct ReducedFlow<'a> {
    flow: FirstOrderFlow<'a, ReducedChargedParticle, 10, 10, 5, 35>,
}

/// Index of the group matrix entry `(row, col)` in a [`ReducedFlow`] state.
const fn group_index(row: usize, col: usize) -> usize {
    10 + row * 5 + col
}

impl<'a> ReducedFlow<'a> {
    /// The flow of `particle`.
    pub fn new(particle: &'a ReducedChargedParticle) -> Result<Self, ep_core::Error> {
        Ok(ReducedFlow {
            flow: FirstOrderFlow::new(particle)?,
        })
    }

    /// The underlying first-order flow.
    pub fn flow(&self) -> &FirstOrderFlow<'a, ReducedChargedParticle, 10, 10, 5, 35> {
        &self.flow
    }

    /// The state for body frame `lambda_frame` at position `z` in the uniform field `f`
    /// (mixed tensor), with the gauge `c = 0`: `a = (Lambda^-1 F Lambda, -1/2 Lambda^-1 F z)`.
    pub fn initial_state(
        &self,
        f: &Matrix4<f64>,
        lambda_frame: &Matrix4<f64>,
        z: &Vector4<f64>,
    ) -> Result<SVector<f64, 35>, ep_core::Error> {
        let inv = lambda_frame
            .try_inverse()
            .ok_or_else(|| ep_core::Error::invalid("frame", "Lambda", "must be invertible"))?;
        let fb = inv * f * lambda_frame;
        let cb = inv * (-0.5 * f * z);
        let comps = field_components(&fb);
        let a = SVector::<f64, 10>::from_fn(|i, _| if i < 6 { comps[i] } else { cb[i - 6] });
        let mut g = SMatrix::<f64, 5, 5>::identity();
        g.fixed_view_mut::<4, 4>(0, 0).copy_from(lambda_frame);
        g.fixed_view_mut::<4, 1>(0, 4).copy_from(z);
        let x = self.flow.join(&a, &g);
        self.flow.velocity(&x)?;
        Ok(x)
    }
}

impl VectorField<35> for ReducedFlow<'_> {
    fn derivative(&self, t: f64, x: &SVector<f64, 35>) -> SVector<f64, 35> {
        self.flow.derivative(t, x)
    }

    fn exact_jacobian(&self, t: f64, x: &SVector<f64, 35>) -> Option<SMatrix<f64, 35, 35>> {
        self.flow.exact_jacobian(t, x)
    }
}

impl crate::relativistic::observe::SpinObservables<35> for ReducedFlow<'_> {
    fn lab_time_index(&self) -> usize {
        group_index(0, 4)
    }

    fn four_velocity<T: crate::relativistic::real::Real>(&self, x: &[T; 35]) -> [T; 4] {
        std::array::from_fn(|r| x[group_index(r, 0)])
    }

    fn spin_vector<T: crate::relativistic::real::Real>(&self, x: &[T; 35]) -> [T; 4] {
        std::array::from_fn(|r| x[group_index(r, 3)])
    }
}
