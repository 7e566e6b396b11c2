//! The seed's charged spinning particle in an external field, derived by `#[euler_poincare]`
//! from the seed's Lagrangian (eq. `L_int` / `Ltilde`) with the explicit group dependence:
//! first order on `poincare`, `group = [..]` the top four rows of `g = [Lambda z; 0 1]`.
//!
//! In body variables (`xi = g^-1 dg/dt = (w, v)`, `zdot = Lambda v`) the seed's Lagrangian is
//!
//! ```text
//! l = M(Phi) <e0, v> + lambda wj3 + e <A', v>,   A' = Lambda^-1 A(z),   <e0, v> = -v0,
//! M = m - alpha Phi,   alpha = e g / (4 m),   Phi = S'.F' = 2 lambda (Lambda^-1 F(z) Lambda)^1_2,
//! ```
//!
//! with the rest-frame spin `S'^{12} = +lambda` and `e <A', v> = e A(z).zdot`. For a homogeneous
//! field this is exactly [`ReducedChargedParticle`](crate::ReducedChargedParticle)'s Lagrangian
//! (there the advected `(F', A')`; here `F(z)` and `A(z)` through g), and the conventions are
//! those of [`relativistic`](crate::relativistic) (metric `diag(-1, 1, 1, 1)`, mixed tensor
//! `F^0_i = F^i_0 = E_i`, `F^i_j = eps_ijk B_k`). The macro derives the EP constraint
//! `K(g) xi = b(g)` with the torque `T_e^*L_g(dl/dg)`: its rotational rows are the seed's
//! torque equation, its translational rows the force equation, in the body frame. Gauge
//! `v0 = 1` (`u.zdot = -1`, the parameter of the hand-derived
//! [`ChargedSpinningParticle`](crate::relativistic::charged::ChargedSpinningParticle)) and `wj3 = 0`.
//!
//! State (the pinned layout with an empty momenta block, the first-order path has no momenta):
//! the 20 group entries row by row, `(Lambda^0_0 .. Lambda^0_3, z^0, Lambda^1_0, .., z^3)`; the
//! flow is `FirstOrderFlow<_, 20, 10, 0, 20>` ([`SeedFlow`]). Each field family is its own
//! struct, its parameters the field's.

use ep_core::FirstOrderFlow;
use ep_core::nalgebra::{Matrix4, SVector, Vector4};
use ep_core::prelude::*;

/// The flow of a derived seed particle: state = the group entries.
///
/// ```
/// use ep_core::nalgebra::{Matrix4, Vector4};
/// use ep_core::prelude::*;
/// use ep_systems::relativistic::seed_particle::{group_state, SeedFlow, SeedParticleUniform};
///
/// // At rest in B along z with the spin along B: no force, no torque, xi = P0 (v0 = 1).
/// let particle = SeedParticleUniform {
///     m: 1.0, lambda: 1e-3, e: 1.0, g_factor: 2.4,
///     ex: 0.0, ey: 0.0, ez: 0.0, bx: 0.0, by: 0.0, bz: 1.0,
/// };
/// let flow = SeedFlow::new(&particle)?;
/// let x0 = group_state(&Matrix4::identity(), &Vector4::zeros());
/// let xi = flow.velocity(&x0)?;
/// assert!((xi[6] - 1.0).abs() < 1e-15 && xi.iter().enumerate().all(|(i, v)| i == 6 || v.abs() < 1e-15));
/// let traj = Simulation::new(&flow, x0).method(Method::Gauss6).dt(0.1).t_end(1.0).run()?;
/// assert!((traj.last()[4] - 1.0).abs() < 1e-12); // z^0 = t
/// # Ok::<(), ep_core::Error>(())
/// ```
pub type SeedFlow<'a, S> = FirstOrderFlow<'a, S, 20, 10, 0, 20>;

/// The state of body frame `lambda_frame` at the event `z`.
pub fn group_state(lambda_frame: &Matrix4<f64>, z: &Vector4<f64>) -> SVector<f64, 20> {
    SVector::<f64, 20>::from_fn(|i, _| {
        let (row, col) = (i / 5, i % 5);
        if col == 4 {
            z[row]
        } else {
            lambda_frame[(row, col)]
        }
    })
}

/// The body frame `Lambda` and the event `z` of a state.
pub fn frame_and_event(x: &SVector<f64, 20>) -> (Matrix4<f64>, Vector4<f64>) {
    (
        Matrix4::from_fn(|r, c| x[5 * r + c]),
        Vector4::from_fn(|r, _| x[5 * r + 4]),
    )
}

/// The seed particle in a uniform field `E = (ex, ey, ez)`, `B = (bx, by, bz)`.
#[euler_poincare(
    algebra = poincare,
    group = [
        l00, l01, l02, l03, z0,
        l10, l11, l12, l13, z1,
        l20, l21, l22, l23, z2,
        l30, l31, l32, l33, z3,
    ],
    velocity = [wj1, wj2, wj3, wk1, wk2, wk3, v0, v1, v2, v3],
    momentum = [sj1, sj2, sj3, sk1, sk2, sk3, q0, q1, q2, q3],
    define(
        // The lab velocity zdot = Lambda v.
        zd0 = l00 * v0 + l01 * v1 + l02 * v2 + l03 * v3,
        zd1 = l10 * v0 + l11 * v1 + l12 * v2 + l13 * v3,
        zd2 = l20 * v0 + l21 * v1 + l22 * v2 + l23 * v3,
        zd3 = l30 * v0 + l31 * v1 + l32 * v2 + l33 * v3,
        // The field: F^0_i = F^i_0 = E_i, F^i_j = eps_ijk B_k, and A = -1/2 F z.
        fe1 = ex, fe2 = ey, fe3 = ez, fb1 = bx, fb2 = by, fb3 = bz,
        a0 = -(ex * z1 + ey * z2 + ez * z3) / 2,
        a1 = -(ex * z0 + z2 * bz - z3 * by) / 2,
        a2 = -(ey * z0 + z3 * bx - z1 * bz) / 2,
        a3 = -(ez * z0 + z1 * by - z2 * bx) / 2,
        // (Lambda^-1 F Lambda)^1_2 (Phi = 2 lambda f12): E.(Lambda^0_2 u1 - Lambda^0_1 u2) + B.(u1 x u2),
        // u_k the spatial part of Lambda's column k (Lambda^-1 = eta Lambda^T eta on the group).
        f12 = fe1 * (l02 * l11 - l01 * l12) + fe2 * (l02 * l21 - l01 * l22) + fe3 * (l02 * l31 - l01 * l32)
            + fb1 * (l21 * l32 - l31 * l22) + fb2 * (l31 * l12 - l11 * l32) + fb3 * (l11 * l22 - l21 * l12),
    ),
    lagrangian = -(m - e * g_factor / (4 * m) * 2 * lambda * f12) * v0 + lambda * wj3
        + e * (-a0 * zd0 + a1 * zd1 + a2 * zd2 + a3 * zd3),
    gauge(v0 = 1, wj3 = 0),
)]
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SeedParticleUniform {
    /// Rest mass.
    pub m: f64,
    /// Spin magnitude: `S^{12} = +lambda` in the rest frame.
    pub lambda: f64,
    /// Charge.
    pub e: f64,
    /// Gyromagnetic factor g (`alpha = e g / (4 m)`).
    pub g_factor: f64,
    /// Electric field.
    pub ex: f64,
    /// Electric field.
    pub ey: f64,
    /// Electric field.
    pub ez: f64,
    /// Magnetic field.
    pub bx: f64,
    /// Magnetic field.
    pub by: f64,
    /// Magnetic field.
    pub bz: f64,
}

/// The seed particle in a static magnetic quadrupole over a uniform background,
/// `B = b0 + grad (y, x, 0)` (the field of [`MagneticQuadrupole`](crate::relativistic::fields::MagneticQuadrupole)).
#[euler_poincare(
    algebra = poincare,
    group = [
        l00, l01, l02, l03, z0,
        l10, l11, l12, l13, z1,
        l20, l21, l22, l23, z2,
        l30, l31, l32, l33, z3,
    ],
    velocity = [wj1, wj2, wj3, wk1, wk2, wk3, v0, v1, v2, v3],
    momentum = [sj1, sj2, sj3, sk1, sk2, sk3, q0, q1, q2, q3],
    define(
        // The lab velocity zdot = Lambda v.
        zd1 = l10 * v0 + l11 * v1 + l12 * v2 + l13 * v3,
        zd2 = l20 * v0 + l21 * v1 + l22 * v2 + l23 * v3,
        zd3 = l30 * v0 + l31 * v1 + l32 * v2 + l33 * v3,
        // B = b0 + grad (y, x, 0); A = 1/2 b0 x x + grad (y^2 - x^2) / 2 e_z.
        fb1 = b0x + grad * z2, fb2 = b0y + grad * z1, fb3 = b0z,
        a1 = -(z2 * b0z - z3 * b0y) / 2,
        a2 = -(z3 * b0x - z1 * b0z) / 2,
        a3 = -(z1 * b0y - z2 * b0x) / 2 + grad * (z2 * z2 - z1 * z1) / 2,
        // (Lambda^-1 F Lambda)^1_2 (Phi = 2 lambda f12): E.(Lambda^0_2 u1 - Lambda^0_1 u2) + B.(u1 x u2),
        // u_k the spatial part of Lambda's column k (Lambda^-1 = eta Lambda^T eta on the group).
        f12 = fb1 * (l21 * l32 - l31 * l22) + fb2 * (l31 * l12 - l11 * l32) + fb3 * (l11 * l22 - l21 * l12),
    ),
    lagrangian = -(m - e * g_factor / (4 * m) * 2 * lambda * f12) * v0 + lambda * wj3
        + e * (a1 * zd1 + a2 * zd2 + a3 * zd3),
    gauge(v0 = 1, wj3 = 0),
)]
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SeedParticleQuadrupole {
    /// Rest mass.
    pub m: f64,
    /// Spin magnitude: `S^{12} = +lambda` in the rest frame.
    pub lambda: f64,
    /// Charge.
    pub e: f64,
    /// Gyromagnetic factor g (`alpha = e g / (4 m)`).
    pub g_factor: f64,
    /// Background field.
    pub b0x: f64,
    /// Background field.
    pub b0y: f64,
    /// Background field.
    pub b0z: f64,
    /// `dB_x/dy = dB_y/dx`.
    pub grad: f64,
}

/// The seed particle in an axial field gradient, `B = (-b1 x / 2, -b1 y / 2, b0 + b1 z)` (curl- and
/// divergence-free): the Stern–Gerlach field, whose force on a slow particle is `grad(mu.B)`.
#[euler_poincare(
    algebra = poincare,
    group = [
        l00, l01, l02, l03, z0,
        l10, l11, l12, l13, z1,
        l20, l21, l22, l23, z2,
        l30, l31, l32, l33, z3,
    ],
    velocity = [wj1, wj2, wj3, wk1, wk2, wk3, v0, v1, v2, v3],
    momentum = [sj1, sj2, sj3, sk1, sk2, sk3, q0, q1, q2, q3],
    define(
        // The lab velocity zdot = Lambda v.
        zd1 = l10 * v0 + l11 * v1 + l12 * v2 + l13 * v3,
        zd2 = l20 * v0 + l21 * v1 + l22 * v2 + l23 * v3,
        // B = (-b1 x / 2, -b1 y / 2, b0 + b1 z), curl- and divergence-free; A = B_z(z) (-y, x, 0) / 2.
        fb1 = -b1 * z1 / 2, fb2 = -b1 * z2 / 2, fb3 = b0 + b1 * z3,
        a1 = -fb3 * z2 / 2,
        a2 = fb3 * z1 / 2,
        // (Lambda^-1 F Lambda)^1_2 (Phi = 2 lambda f12): E.(Lambda^0_2 u1 - Lambda^0_1 u2) + B.(u1 x u2),
        // u_k the spatial part of Lambda's column k (Lambda^-1 = eta Lambda^T eta on the group).
        f12 = fb1 * (l21 * l32 - l31 * l22) + fb2 * (l31 * l12 - l11 * l32) + fb3 * (l11 * l22 - l21 * l12),
    ),
    lagrangian = -(m - e * g_factor / (4 * m) * 2 * lambda * f12) * v0 + lambda * wj3
        + e * (a1 * zd1 + a2 * zd2),
    gauge(v0 = 1, wj3 = 0),
)]
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SeedParticleGradient {
    /// Rest mass.
    pub m: f64,
    /// Spin magnitude: `S^{12} = +lambda` in the rest frame.
    pub lambda: f64,
    /// Charge.
    pub e: f64,
    /// Gyromagnetic factor g (`alpha = e g / (4 m)`).
    pub g_factor: f64,
    /// `B_z` at the origin.
    pub b0: f64,
    /// `dB_z/dz`.
    pub b1: f64,
}

/// The seed particle in a linearly polarized plane wave, `E = amplitude cos(phase) pol`,
/// `B = dir x E`, `phase = omega (t - dir.x) + phase0` (the field of
/// [`PlaneWave`](crate::relativistic::fields::PlaneWave)); `dir` and `pol` must be orthogonal unit vectors.
#[euler_poincare(
    algebra = poincare,
    group = [
        l00, l01, l02, l03, z0,
        l10, l11, l12, l13, z1,
        l20, l21, l22, l23, z2,
        l30, l31, l32, l33, z3,
    ],
    velocity = [wj1, wj2, wj3, wk1, wk2, wk3, v0, v1, v2, v3],
    momentum = [sj1, sj2, sj3, sk1, sk2, sk3, q0, q1, q2, q3],
    define(
        // The lab velocity zdot = Lambda v.
        zd1 = l10 * v0 + l11 * v1 + l12 * v2 + l13 * v3,
        zd2 = l20 * v0 + l21 * v1 + l22 * v2 + l23 * v3,
        zd3 = l30 * v0 + l31 * v1 + l32 * v2 + l33 * v3,
        // E = amplitude cos(phase) pol, B = dir x E, phase = omega (t - dir.x) + phase0;
        // A = -(amplitude / omega) sin(phase) pol, A^0 = 0.
        phase = omega * (z0 - dir1 * z1 - dir2 * z2 - dir3 * z3) + phase0,
        wave = amplitude * phase.cos(),
        fe1 = wave * pol1, fe2 = wave * pol2, fe3 = wave * pol3,
        fb1 = dir2 * fe3 - dir3 * fe2, fb2 = dir3 * fe1 - dir1 * fe3, fb3 = dir1 * fe2 - dir2 * fe1,
        potential = -amplitude / omega * phase.sin(),
        // (Lambda^-1 F Lambda)^1_2 (Phi = 2 lambda f12): E.(Lambda^0_2 u1 - Lambda^0_1 u2) + B.(u1 x u2),
        // u_k the spatial part of Lambda's column k (Lambda^-1 = eta Lambda^T eta on the group).
        f12 = fe1 * (l02 * l11 - l01 * l12) + fe2 * (l02 * l21 - l01 * l22) + fe3 * (l02 * l31 - l01 * l32)
            + fb1 * (l21 * l32 - l31 * l22) + fb2 * (l31 * l12 - l11 * l32) + fb3 * (l11 * l22 - l21 * l12),
    ),
    lagrangian = -(m - e * g_factor / (4 * m) * 2 * lambda * f12) * v0 + lambda * wj3
        + e * (potential * (pol1 * zd1 + pol2 * zd2 + pol3 * zd3)),
    gauge(v0 = 1, wj3 = 0),
)]
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SeedParticlePlaneWave {
    /// Rest mass.
    pub m: f64,
    /// Spin magnitude: `S^{12} = +lambda` in the rest frame.
    pub lambda: f64,
    /// Charge.
    pub e: f64,
    /// Gyromagnetic factor g (`alpha = e g / (4 m)`).
    pub g_factor: f64,
    /// Peak electric field.
    pub amplitude: f64,
    /// Angular frequency.
    pub omega: f64,
    /// Unit propagation direction.
    pub dir1: f64,
    /// Unit propagation direction.
    pub dir2: f64,
    /// Unit propagation direction.
    pub dir3: f64,
    /// Unit polarization, orthogonal to `dir`.
    pub pol1: f64,
    /// Unit polarization, orthogonal to `dir`.
    pub pol2: f64,
    /// Unit polarization, orthogonal to `dir`.
    pub pol3: f64,
    /// Phase at the origin.
    pub phase0: f64,
}

/// A derived seed particle's flow with the observables the g-2 measurement reads
/// ([`SpinObservables`](crate::relativistic::observe::SpinObservables)): the four-velocity `Lambda e0`,
/// the spin direction `Lambda e3` (the body spin axis) and the lab time `z^0`.
pub struct SeedObserved<'a, S: ?Sized> {
    flow: SeedFlow<'a, S>,
}

impl<'a, S: ep_core::FirstOrder<20, 10> + ?Sized> SeedObserved<'a, S> {
    /// The observed flow of `particle`.
    pub fn new(particle: &'a S) -> Result<Self, ep_core::Error> {
        Ok(SeedObserved {
            flow: SeedFlow::new(particle)?,
        })
    }

    /// The underlying first-order flow.
    pub fn flow(&self) -> &SeedFlow<'a, S> {
        &self.flow
    }
}

impl<S: ep_core::FirstOrder<20, 10> + ?Sized> VectorField<20> for SeedObserved<'_, S> {
    fn derivative(&self, t: f64, x: &SVector<f64, 20>) -> SVector<f64, 20> {
        self.flow.derivative(t, x)
    }

    fn exact_jacobian(
        &self,
        t: f64,
        x: &SVector<f64, 20>,
    ) -> Option<ep_core::nalgebra::SMatrix<f64, 20, 20>> {
        self.flow.exact_jacobian(t, x)
    }
}

impl<S: ep_core::FirstOrder<20, 10> + ?Sized> crate::relativistic::observe::SpinObservables<20>
    for SeedObserved<'_, S>
{
    fn lab_time_index(&self) -> usize {
        4
    }

    fn four_velocity<T: crate::relativistic::real::Real>(&self, x: &[T; 20]) -> [T; 4] {
        std::array::from_fn(|r| x[5 * r])
    }

    fn spin_vector<T: crate::relativistic::real::Real>(&self, x: &[T; 20]) -> [T; 4] {
        std::array::from_fn(|r| x[5 * r + 3])
    }
}

/// The hand-derived model's spacetime state `(z, p, S / lambda)` (layout of
/// [`ChargedSpinningParticle`](crate::relativistic::charged::ChargedSpinningParticle)) of a derived
/// state: `z`, `p = M Lambda e0` with `M = m - alpha S.F(z)` from `hand`'s field and spin, and
/// `S / lambda = Lambda e1 ^ Lambda e2` in so(3,1) order `(23, 31, 12, 01, 02, 03)`.
pub fn spacetime_state<F: crate::relativistic::fields::ExternalField>(
    hand: &crate::relativistic::charged::ChargedSpinningParticle<F>,
    x: &SVector<f64, 20>,
) -> SVector<f64, 14> {
    let (l, z) = frame_and_event(x);
    let s = |mu: usize, nu: usize| l[(mu, 1)] * l[(nu, 2)] - l[(mu, 2)] * l[(nu, 1)];
    let spin = [s(2, 3), s(3, 1), s(1, 2), s(0, 1), s(0, 2), s(0, 3)];
    let mut h = SVector::<f64, 14>::zeros();
    for i in 0..4 {
        h[i] = z[i];
    }
    for (i, v) in spin.iter().enumerate() {
        h[8 + i] = *v;
    }
    let mass = hand.dynamical_mass(&h);
    for i in 0..4 {
        h[4 + i] = mass * l[(i, 0)];
    }
    h
}

/// The derived state of a spacetime state `(z, p, S / lambda)` (inverse of [`spacetime_state`]
/// up to the spin phase, which the derived model's gauge leaves free): `Lambda = (u, e1, e2, e3)`
/// with `u = p / |p|`, `e1` a unit vector of the spin plane, `e2 = -s eta e1` (so that
/// `s = e1 ^ e2`) and `e3 = W`, the spin 4-vector of `s` relative to `u`. Errors unless the
/// result is a Lorentz transformation to `1e-9` (`p` future timelike, `s` a unit simple
/// bivector orthogonal to `p`).
pub fn group_state_of_spacetime(x: &SVector<f64, 14>) -> Result<SVector<f64, 20>, ep_core::Error> {
    use crate::relativistic::tensor::{antisym, spin_vector};
    let eta = Vector4::new(-1.0, 1.0, 1.0, 1.0);
    let dot = |a: &Vector4<f64>, b: &Vector4<f64>| a.component_mul(&eta).dot(b);
    let p = Vector4::new(x[4], x[5], x[6], x[7]);
    let invalid =
        |why: &str| ep_core::Error::invalid("spacetime state", "(z, p, S/λ)", why.to_string());
    let norm = -dot(&p, &p);
    if !(p[0] > 0.0 && norm > 0.0) {
        return Err(invalid("p must be future timelike"));
    }
    let u = p / norm.sqrt();
    let s = antisym(&[x[8], x[9], x[10]], &[x[11], x[12], x[13]]);
    let s_eta = Matrix4::from_fn(|r, c| s[r][c] * eta[c]);
    // A vector of the spin plane: the image under s eta of the basis vector it moves most.
    let w = (0..4)
        .map(|k| s_eta.column(k).into_owned())
        .max_by(|a, b| dot(a, a).total_cmp(&dot(b, b)))
        .unwrap_or_else(Vector4::zeros);
    let plane_norm = dot(&w, &w);
    if plane_norm.is_nan() || plane_norm <= 0.0 {
        return Err(invalid("the spin tensor must be nonzero"));
    }
    let e1 = w / plane_norm.sqrt();
    let e2 = -(s_eta * e1);
    let uu: [f64; 4] = std::array::from_fn(|i| u[i]);
    let e3 = Vector4::from(spin_vector(&uu, &s));
    let l = Matrix4::from_columns(&[u, e1, e2, e3]);
    let defect =
        (l.transpose() * Matrix4::from_diagonal(&eta) * l - Matrix4::from_diagonal(&eta)).amax();
    if defect.is_nan() || defect >= 1e-9 {
        return Err(invalid(&format!(
            "(p, S) must give a Lorentz frame: S/λ a unit simple bivector orthogonal to p (defect {defect:.3e})"
        )));
    }
    Ok(group_state(&l, &Vector4::new(x[0], x[1], x[2], x[3])))
}
