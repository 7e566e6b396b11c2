//! Hand-written free rigid body and heavy top, with exact Jacobians.
//!
//! Equations (Holm, *Geometric Mechanics* II; docs/ARCHITECTURE.md): `Omega_i = Pi_i / I_i`,
//! `dPi/dt = Pi x Omega + m g Gamma x chi`, `dGamma/dt = Gamma x Omega`.

use ep_core::nalgebra::{SMatrix, SVector, Vector3};
use ep_core::LiePoisson;

fn cross(a: &Vector3<f64>, b: &Vector3<f64>) -> Vector3<f64> {
    a.cross(b)
}

/// The matrix of `v -> a x v`.
fn hat(a: &Vector3<f64>) -> SMatrix<f64, 3, 3> {
    SMatrix::<f64, 3, 3>::new(0.0, -a[2], a[1], a[2], 0.0, -a[0], -a[1], a[0], 0.0)
}

/// Free rigid body, principal inertia `(i1, i2, i3)`. State `Pi`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RigidBody {
    pub i1: f64,
    pub i2: f64,
    pub i3: f64,
}

impl RigidBody {
    /// The Hairer–Lubich–Wanner benchmark body, I = (2, 1, 2/3) (GNI, sec. IV.1 and VII.5).
    pub fn hlw() -> Self {
        RigidBody {
            i1: 2.0,
            i2: 1.0,
            i3: 2.0 / 3.0,
        }
    }

    /// The HLW benchmark initial state Pi0 = (cos 1.1, 0, sin 1.1).
    pub fn hlw_initial_state() -> SVector<f64, 3> {
        SVector::<f64, 3>::new(1.1f64.cos(), 0.0, 1.1f64.sin())
    }

    fn omega(&self, p: &Vector3<f64>) -> Vector3<f64> {
        Vector3::new(p[0] / self.i1, p[1] / self.i2, p[2] / self.i3)
    }
}

impl LiePoisson<3> for RigidBody {
    fn rhs(&self, x: &SVector<f64, 3>) -> SVector<f64, 3> {
        cross(x, &self.omega(x))
    }

    fn jacobian(&self, x: &SVector<f64, 3>) -> SMatrix<f64, 3, 3> {
        // d(Pi x Omega) = dPi x Omega + Pi x dOmega = -hat(Omega) dPi + hat(Pi) diag(1/I) dPi
        let w = self.omega(x);
        let inv = SMatrix::<f64, 3, 3>::from_diagonal(&Vector3::new(
            1.0 / self.i1,
            1.0 / self.i2,
            1.0 / self.i3,
        ));
        -hat(&w) + hat(x) * inv
    }

    fn energy(&self, x: &SVector<f64, 3>) -> f64 {
        0.5 * (x[0] * x[0] / self.i1 + x[1] * x[1] / self.i2 + x[2] * x[2] / self.i3)
    }

    fn conserved(&self, x: &SVector<f64, 3>) -> Vec<f64> {
        vec![x.norm_squared()]
    }

    fn conserved_names(&self) -> &'static [&'static str] {
        &["casimir"]
    }

    fn velocity(&self, x: &SVector<f64, 3>) -> Vec<f64> {
        self.omega(x).iter().copied().collect()
    }

    fn equations_latex(&self) -> &'static str {
        r"\dot{\Pi} = \Pi \times \Omega"
    }
}

/// Heavy top, principal inertia `(i1, i2, i3)`, centre of mass `chi` in the body frame,
/// weight `m g`. State `(Pi, Gamma)`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HeavyTop {
    pub i1: f64,
    pub i2: f64,
    pub i3: f64,
    pub m: f64,
    pub g: f64,
    pub chi1: f64,
    pub chi2: f64,
    pub chi3: f64,
}

impl HeavyTop {
    /// The top of `reference.json` ("heavy_top"): I = (1, 1.5, 2.5), chi = (0.1, 0.2, 0.9), m g = 1.
    pub fn reference() -> Self {
        HeavyTop {
            i1: 1.0,
            i2: 1.5,
            i3: 2.5,
            m: 1.0,
            g: 1.0,
            chi1: 0.1,
            chi2: 0.2,
            chi3: 0.9,
        }
    }

    fn chi(&self) -> Vector3<f64> {
        Vector3::new(self.chi1, self.chi2, self.chi3)
    }

    fn split(x: &SVector<f64, 6>) -> (Vector3<f64>, Vector3<f64>) {
        (
            x.fixed_rows::<3>(0).into_owned(),
            x.fixed_rows::<3>(3).into_owned(),
        )
    }

    fn omega(&self, p: &Vector3<f64>) -> Vector3<f64> {
        Vector3::new(p[0] / self.i1, p[1] / self.i2, p[2] / self.i3)
    }
}

impl LiePoisson<6> for HeavyTop {
    fn rhs(&self, x: &SVector<f64, 6>) -> SVector<f64, 6> {
        let (p, gam) = Self::split(x);
        let w = self.omega(&p);
        let dp = cross(&p, &w) + self.m * self.g * cross(&gam, &self.chi());
        let dg = cross(&gam, &w);
        SVector::<f64, 6>::new(dp[0], dp[1], dp[2], dg[0], dg[1], dg[2])
    }

    fn jacobian(&self, x: &SVector<f64, 6>) -> SMatrix<f64, 6, 6> {
        let (p, gam) = Self::split(x);
        let w = self.omega(&p);
        let inv = SMatrix::<f64, 3, 3>::from_diagonal(&Vector3::new(
            1.0 / self.i1,
            1.0 / self.i2,
            1.0 / self.i3,
        ));
        let mut j = SMatrix::<f64, 6, 6>::zeros();
        j.fixed_view_mut::<3, 3>(0, 0)
            .copy_from(&(-hat(&w) + hat(&p) * inv));
        j.fixed_view_mut::<3, 3>(0, 3)
            .copy_from(&(-self.m * self.g * hat(&self.chi())));
        j.fixed_view_mut::<3, 3>(3, 0).copy_from(&(hat(&gam) * inv));
        j.fixed_view_mut::<3, 3>(3, 3).copy_from(&(-hat(&w)));
        j
    }

    fn energy(&self, x: &SVector<f64, 6>) -> f64 {
        let (p, gam) = Self::split(x);
        0.5 * (p[0] * p[0] / self.i1 + p[1] * p[1] / self.i2 + p[2] * p[2] / self.i3)
            + self.m * self.g * gam.dot(&self.chi())
    }

    fn conserved(&self, x: &SVector<f64, 6>) -> Vec<f64> {
        let (p, gam) = Self::split(x);
        vec![gam.norm_squared(), p.dot(&gam)]
    }

    fn conserved_names(&self) -> &'static [&'static str] {
        &["gravity_norm", "spin_along_gravity"]
    }

    fn velocity(&self, x: &SVector<f64, 6>) -> Vec<f64> {
        let (p, _) = Self::split(x);
        self.omega(&p).iter().copied().collect()
    }

    fn equations_latex(&self) -> &'static str {
        r"\dot{\Pi} = \Pi \times \Omega + m g \, \Gamma \times \chi, \quad \dot{\Gamma} = \Gamma \times \Omega"
    }
}

/// Kirchhoff's equations for a rigid body in ideal fluid (Lamb, *Hydrodynamics*, §126; Holm,
/// Marsden & Ratiu 1998), diagonal added-mass and inertia: `Omega_i = Pi_i / I_i`,
/// `v_i = P_i / m_i`, `dPi/dt = Pi × Omega + P × v`, `dP/dt = P × Omega`. State `(Pi, P)`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Kirchhoff {
    pub i1: f64,
    pub i2: f64,
    pub i3: f64,
    pub m1: f64,
    pub m2: f64,
    pub m3: f64,
}

impl Kirchhoff {
    fn split(
        &self,
        x: &SVector<f64, 6>,
    ) -> (Vector3<f64>, Vector3<f64>, Vector3<f64>, Vector3<f64>) {
        let pi = Vector3::new(x[0], x[1], x[2]);
        let p = Vector3::new(x[3], x[4], x[5]);
        let w = Vector3::new(pi[0] / self.i1, pi[1] / self.i2, pi[2] / self.i3);
        let v = Vector3::new(p[0] / self.m1, p[1] / self.m2, p[2] / self.m3);
        (pi, p, w, v)
    }
}

impl LiePoisson<6> for Kirchhoff {
    fn rhs(&self, x: &SVector<f64, 6>) -> SVector<f64, 6> {
        let (pi, p, w, v) = self.split(x);
        let dpi = pi.cross(&w) + p.cross(&v);
        let dp = p.cross(&w);
        SVector::<f64, 6>::new(dpi[0], dpi[1], dpi[2], dp[0], dp[1], dp[2])
    }

    fn jacobian(&self, x: &SVector<f64, 6>) -> SMatrix<f64, 6, 6> {
        let (pi, p, w, v) = self.split(x);
        let ii = SMatrix::<f64, 3, 3>::from_diagonal(&Vector3::new(
            1.0 / self.i1,
            1.0 / self.i2,
            1.0 / self.i3,
        ));
        let mi = SMatrix::<f64, 3, 3>::from_diagonal(&Vector3::new(
            1.0 / self.m1,
            1.0 / self.m2,
            1.0 / self.m3,
        ));
        let mut j = SMatrix::<f64, 6, 6>::zeros();
        j.fixed_view_mut::<3, 3>(0, 0)
            .copy_from(&(-hat(&w) + hat(&pi) * ii));
        j.fixed_view_mut::<3, 3>(0, 3)
            .copy_from(&(-hat(&v) + hat(&p) * mi));
        j.fixed_view_mut::<3, 3>(3, 0).copy_from(&(hat(&p) * ii));
        j.fixed_view_mut::<3, 3>(3, 3).copy_from(&(-hat(&w)));
        j
    }

    fn energy(&self, x: &SVector<f64, 6>) -> f64 {
        let (pi, p, w, v) = self.split(x);
        0.5 * (pi.dot(&w) + p.dot(&v))
    }

    fn conserved(&self, x: &SVector<f64, 6>) -> Vec<f64> {
        let (pi, p, _, _) = self.split(x);
        vec![p.norm_squared(), pi.dot(&p)]
    }

    fn conserved_names(&self) -> &'static [&'static str] {
        &["impulse_norm", "impulse_dot_momentum"]
    }

    fn velocity(&self, x: &SVector<f64, 6>) -> Vec<f64> {
        let (_, _, w, v) = self.split(x);
        vec![w[0], w[1], w[2], v[0], v[1], v[2]]
    }

    fn equations_latex(&self) -> &'static str {
        r"\dot\Pi = \Pi \times \Omega + P \times v, \quad \dot P = P \times \Omega"
    }
}
