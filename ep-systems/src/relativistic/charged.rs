//! The seed's charged spinning particle in an external field, in spacetime variables
//! `(z, p, S)`, with the velocity closed by the constraint `S^{mu nu} p_nu = 0`.
//!
//! See the [module docs](super) for the derivation and for why [`Equations::Corrected`] differs
//! from the seed's boxed equations ([`Equations::SeedTypeset`], kept only to show that it fails).

use ep_core::Error;
use ep_core::nalgebra::{SVector, Vector3, Vector4};

use super::fields::{self, ExternalField, field_at};
use super::observe::SpinObservables;
use super::real::Real;
use super::tensor::{
    M4, V4, add4, antisym, antisym_parts, boost_to, contract, four_velocity, from_vector, lower,
    lower_first, mat_mul, mat_vec, mdot, scale4, solve4, spin_vector, to_matrix, wedge,
};

/// Size of the state `(z^0..z^3, p^0..p^3, s^23, s^31, s^12, s^01, s^02, s^03)`.
pub const CHARGED_STATE: usize = 14;

/// Which form of the force and torque equations to integrate.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Equations {
    /// The equations that follow from the seed's Lagrangian (derived in the module docs):
    /// `dp/dtau = e F zdot + alpha grad(Phi)`, `dS/dtau = p ^ zdot + 2 alpha (F S + S F^T)`.
    Corrected,
    /// **Wrong, kept for the test that demonstrates it**: the seed's boxed equations read with
    /// the natural index order, `dp_sigma/dtau = zdot^a F_{sigma a} - ...` (no factor `e`) and
    /// `dS/dtau = p ^ zdot - 2 alpha (F S + S F^T)` (the spin turns as if `g -> -g`).
    SeedTypeset,
}

/// A charged spinning particle of mass `m`, charge `e`, gyromagnetic ratio `g` and spin
/// `lambda` (`S^{12} = +lambda` in the rest frame for spin along `+z`) in an external field.
///
/// State (14 components): the event `z^mu`, the momentum `p^mu = M(Phi) Lambda^mu_0`, and the
/// normalized spin tensor `s = S / lambda` in so(3,1) order `(s^23, s^31, s^12, s^01, s^02,
/// s^03)` (so the rest-frame spin direction is `(s^23, s^31, s^12)`, a unit vector). Storing
/// `S / lambda` keeps every component of order one for a physical `lambda ~ hbar/2`, so the
/// Newton tolerance and error norms of the integrators see the spin. The parameter `tau` is
/// fixed by the gauge `p . zdot = -M`, i.e. `u . zdot = -1` with `u = p / M`: proper time up to
/// `O(lambda^2)`.
#[derive(Debug, Clone, PartialEq)]
pub struct ChargedSpinningParticle<F> {
    mass: f64,
    charge: f64,
    g: f64,
    spin: f64,
    field: F,
    equations: Equations,
}

impl<F: ExternalField> ChargedSpinningParticle<F> {
    /// The particle with [`Equations::Corrected`]. Errors unless `mass > 0`, `spin >= 0` and all
    /// numbers are finite.
    pub fn new(mass: f64, charge: f64, g: f64, spin: f64, field: F) -> Result<Self, Error> {
        check_parameters(mass, charge, g, spin)?;
        Ok(ChargedSpinningParticle {
            mass,
            charge,
            g,
            spin,
            field,
            equations: Equations::Corrected,
        })
    }

    /// The same particle integrating the given form of the equations.
    pub fn with_equations(mut self, equations: Equations) -> Self {
        self.equations = equations;
        self
    }

    /// The form of the equations integrated.
    pub fn equations(&self) -> Equations {
        self.equations
    }

    /// `alpha = e g / (4 m)`, the coefficient of the spin-field coupling.
    pub fn alpha(&self) -> f64 {
        self.charge * self.g / (4.0 * self.mass)
    }

    /// The rest mass `m`.
    pub fn mass(&self) -> f64 {
        self.mass
    }

    /// The charge `e`.
    pub fn charge(&self) -> f64 {
        self.charge
    }

    /// The gyromagnetic ratio `g`.
    pub fn g(&self) -> f64 {
        self.g
    }

    /// The spin `lambda`.
    pub fn spin(&self) -> f64 {
        self.spin
    }

    /// The external field.
    pub fn field(&self) -> &F {
        &self.field
    }

    /// The state at event `position` with 4-velocity of spatial part `proper_velocity`
    /// (`gamma beta`), rest-frame spin along `spin_direction` (normalized here), and momentum
    /// `p = M(Phi) u` with `M = m - alpha S.F` at that event. Errors on non-finite input, a zero
    /// spin direction, or `M <= 0`.
    pub fn initial_state(
        &self,
        position: &Vector4<f64>,
        proper_velocity: &Vector3<f64>,
        spin_direction: &Vector3<f64>,
    ) -> Result<SVector<f64, CHARGED_STATE>, Error> {
        momentum_state(
            self.mass,
            self.alpha() * self.spin,
            &self.field,
            position,
            proper_velocity,
            spin_direction,
        )
    }

    /// `M = m - alpha S_{mu nu} F^{mu nu}(z)` at a state.
    pub fn dynamical_mass(&self, x: &SVector<f64, CHARGED_STATE>) -> f64 {
        let a: [f64; CHARGED_STATE] = std::array::from_fn(|i| x[i]);
        let (z, _, shat) = unpack(&a);
        let field = field_at(&self.field, &z);
        self.mass - self.alpha() * self.spin * contract(&shat, &field.f)
    }

    /// The physical spin tensor `S^{mu nu} = lambda s^{mu nu}`.
    pub fn spin_tensor(&self, x: &SVector<f64, CHARGED_STATE>) -> ep_core::nalgebra::Matrix4<f64> {
        let a: [f64; CHARGED_STATE] = std::array::from_fn(|i| x[i]);
        to_matrix(&unpack(&a).2) * self.spin
    }

    /// The two constraints the closure keeps, as relative residuals:
    /// `|S^{mu nu} p_nu| / (|S| |p|)` and `|p^2 + M^2| / M^2` (Euclidean norms of components).
    pub fn constraint_residuals(&self, x: &SVector<f64, CHARGED_STATE>) -> (f64, f64) {
        let a: [f64; CHARGED_STATE] = std::array::from_fn(|i| x[i]);
        let (_, p, shat) = unpack(&a);
        let sp = mat_vec(&shat, &lower(&p));
        let norm = |v: &[f64]| v.iter().map(|x| x * x).sum::<f64>().sqrt();
        let s_norm = norm(&shat.iter().flatten().copied().collect::<Vec<_>>());
        let sp_rel = norm(&sp) / (s_norm * norm(&p));
        let mm = self.dynamical_mass(x);
        ((sp_rel), ((mdot(&p, &p) + mm * mm) / (mm * mm)).abs())
    }

    /// The right-hand side, generic so that dual numbers give the exact Jacobian.
    pub(crate) fn rhs<T: Real>(&self, x: &[T; CHARGED_STATE]) -> [T; CHARGED_STATE] {
        let (z, p, shat) = unpack(x);
        let field = field_at(&self.field, &z);
        let (lam, alpha) = (self.spin, self.alpha());
        let (qf, torque_sign) = match self.equations {
            Equations::Corrected => (self.charge, 1.0),
            Equations::SeedTypeset => (1.0, -1.0),
        };
        let f = &field.f;
        // Phi = lambda S.F and its covariant gradient d_sigma Phi = lambda s_{mu nu} d_sigma F^{mu nu}.
        let phi = contract(&shat, f);
        let mm = T::cst(self.mass) - phi.scale(alpha * lam);
        let dphi: V4<T> = if field.uniform {
            [T::cst(0.0); 4]
        } else {
            std::array::from_fn(|s| contract(&shat, &field.df[s]))
        };
        // Torque term T = 2 alpha (F S + S F^T) = 2 alpha (F S - (F S)^T), per unit lambda.
        let fs = mat_mul(f, &shat);
        let torque: M4<T> = std::array::from_fn(|r| {
            std::array::from_fn(|c| (fs[r][c] - fs[c][r]).scale(2.0 * alpha * torque_sign))
        });
        // Closure: zdot = p / M + lambda w with d/dtau (S p) = 0, i.e.
        // (-p^2 + e S eta F) w = -T eta p - (e/M) S eta F p - alpha S eta grad(Phi);
        // on the constraints w.p = 0, so p.zdot = p^2/M = -M. (beta = 1/M rather than -M/p^2:
        // the latter makes the size of p a non-neutral direction of the linearization.)
        let p2 = mdot(&p, &p);
        let beta = T::cst(1.0) / mm;
        let s_eta_f = mat_mul(&shat, &lower_first(f));
        let a: M4<T> = std::array::from_fn(|r| {
            std::array::from_fn(|c| {
                let v = s_eta_f[r][c].scale(qf * lam);
                if r == c { v - p2 } else { v }
            })
        });
        let tp = mat_vec(&torque, &lower(&p));
        let sfp = mat_vec(&s_eta_f, &p);
        let sg = mat_vec(&shat, &dphi);
        let b: V4<T> =
            std::array::from_fn(|i| -tp[i] - (beta * sfp[i]).scale(qf) - sg[i].scale(alpha * lam));
        let w = solve4(&a, &b).unwrap_or([T::cst(f64::NAN); 4]);
        let zdot = add4(&scale4(beta, &p), &scale4(T::cst(lam), &w));
        let fz = mat_vec(f, &zdot);
        let pdot: V4<T> = std::array::from_fn(|i| {
            fz[i].scale(qf) + dphi[i].scale(alpha * lam * super::tensor::ETA[i])
        });
        // dS/dtau = p ^ zdot + T = lambda (p ^ w + T/lambda): p ^ p = 0 is dropped exactly,
        // which avoids cancelling O(|p|^2) against O(lambda).
        let pw = wedge(&p, &w);
        let sdot: M4<T> = std::array::from_fn(|r| std::array::from_fn(|c| pw[r][c] + torque[r][c]));
        let (j, k) = antisym_parts(&sdot);
        [
            zdot[0], zdot[1], zdot[2], zdot[3], pdot[0], pdot[1], pdot[2], pdot[3], j[0], j[1],
            j[2], k[0], k[1], k[2],
        ]
    }

    /// The equations integrated, in LaTeX (for `ep equations`).
    pub fn equations_latex(&self) -> &'static str {
        match self.equations {
            Equations::Corrected => CORRECTED_LATEX,
            Equations::SeedTypeset => TYPESET_LATEX,
        }
    }
}

const CORRECTED_LATEX: &str = r"\dot p^\sigma = e F^\sigma{}_\nu \dot z^\nu - \alpha\,(u\cdot\dot z)\,\partial^\sigma (S_{\mu\nu}F^{\mu\nu}),\quad \dot S^{\mu\nu} = p^\mu \dot z^\nu - p^\nu \dot z^\mu - 2\alpha\,(u\cdot\dot z)\,(F^\mu{}_\rho S^{\rho\nu} + S^{\mu\rho} F^\nu{}_\rho),\quad S^{\mu\nu}p_\nu = 0,\ p\cdot\dot z = -M,\ M = m - \alpha S_{\mu\nu}F^{\mu\nu},\ \alpha = \tfrac{eg}{4m}";

const TYPESET_LATEX: &str = r"\text{(seed, typeset; wrong)}\quad \dot p_\sigma = \dot z^\alpha F_{\sigma\alpha} - \alpha \tfrac{p_\alpha \dot z^\alpha}{M} \partial_\sigma F^{\mu\nu} S_{\mu\nu},\quad \dot S_{\mu\nu} = p_\mu \dot z_\nu - p_\nu \dot z_\mu - 2\alpha \tfrac{p\cdot\dot z}{M} (S_{\mu\sigma} F^\sigma{}_\nu - S_{\nu\sigma} F^\sigma{}_\mu)";

pub(crate) fn check_parameters(mass: f64, charge: f64, g: f64, spin: f64) -> Result<(), Error> {
    if !(mass.is_finite() && mass > 0.0) {
        return Err(Error::invalid("mass", mass, "must be finite and > 0"));
    }
    if !charge.is_finite() {
        return Err(Error::invalid("charge", charge, "must be finite"));
    }
    if !g.is_finite() {
        return Err(Error::invalid("g", g, "must be finite"));
    }
    if !(spin.is_finite() && spin >= 0.0) {
        return Err(Error::invalid("spin", spin, "must be finite and >= 0"));
    }
    Ok(())
}

/// The 4-velocity and the normalized spin tensor `s = Lambda s_rest Lambda^T` of a particle
/// with rest-frame spin direction `spin_direction`, boosted to `proper_velocity`.
pub(crate) fn boosted_spin(
    position: &Vector4<f64>,
    proper_velocity: &Vector3<f64>,
    spin_direction: &Vector3<f64>,
) -> Result<(Vector4<f64>, M4<f64>), Error> {
    if position
        .iter()
        .chain(proper_velocity.iter())
        .any(|v| !v.is_finite())
    {
        return Err(Error::invalid(
            "initial state",
            format!("{position:?}, {proper_velocity:?}"),
            "must be finite",
        ));
    }
    let s = spin_direction.try_normalize(1e-300).ok_or_else(|| {
        Error::invalid(
            "spin_direction",
            format!("{spin_direction:?}"),
            "must be nonzero and finite",
        )
    })?;
    let u = four_velocity(proper_velocity);
    let b = boost_to(&u);
    let rest = to_matrix(&antisym(&[s[0], s[1], s[2]], &[0.0; 3]));
    let sb = b * rest * b.transpose();
    Ok((
        u,
        std::array::from_fn(|r| std::array::from_fn(|c| sb[(r, c)])),
    ))
}

/// `(z, p, s)` into the flat state.
pub(crate) fn pack(z: &Vector4<f64>, p: &Vector4<f64>, s: &M4<f64>) -> SVector<f64, CHARGED_STATE> {
    let (j, k) = antisym_parts(s);
    SVector::<f64, CHARGED_STATE>::from_column_slice(&[
        z[0], z[1], z[2], z[3], p[0], p[1], p[2], p[3], j[0], j[1], j[2], k[0], k[1], k[2],
    ])
}

/// The flat state as `(z, p, s)`.
#[inline(always)]
pub(crate) fn unpack<T: Real>(x: &[T; CHARGED_STATE]) -> (V4<T>, V4<T>, M4<T>) {
    (
        [x[0], x[1], x[2], x[3]],
        [x[4], x[5], x[6], x[7]],
        antisym(&[x[8], x[9], x[10]], &[x[11], x[12], x[13]]),
    )
}

fields::real_vector_field!(ChargedSpinningParticle, CHARGED_STATE);

/// The state `(z, M u, S/lambda)` of the spacetime models (this one and the seed's alternative
/// coupling) at event `position`, 4-velocity of spatial part `proper_velocity`, rest-frame spin
/// along `spin_direction`, with `M = m - alpha lambda S.F` at that event (`alpha_lambda` is
/// `alpha lambda`). Errors on non-finite input, a zero spin direction, or `M <= 0`.
pub(crate) fn momentum_state<F: ExternalField>(
    mass: f64,
    alpha_lambda: f64,
    field: &F,
    position: &Vector4<f64>,
    proper_velocity: &Vector3<f64>,
    spin_direction: &Vector3<f64>,
) -> Result<SVector<f64, CHARGED_STATE>, Error> {
    let (u, shat) = boosted_spin(position, proper_velocity, spin_direction)?;
    let at = field_at(field, &from_vector::<f64>(position));
    let mm = mass - alpha_lambda * contract(&shat, &at.f);
    if !(mm > 0.0 && mm.is_finite()) {
        return Err(Error::invalid(
            "mass",
            mm,
            "M = m - alpha S.F must be positive: the field is too strong for this spin",
        ));
    }
    Ok(pack(position, &(u * mm), &shat))
}

/// `u = p / sqrt(-p^2)` from a state of the spacetime models (this one and the seed's
/// alternative coupling, which share the layout).
pub(crate) fn momentum_direction<T: Real>(x: &[T; CHARGED_STATE]) -> V4<T> {
    let p = [x[4], x[5], x[6], x[7]];
    let n = (-mdot(&p, &p)).sqrt();
    std::array::from_fn(|i| p[i] / n)
}

/// The spin 4-vector `W` of the spin tensor relative to [`momentum_direction`].
pub(crate) fn spin_of<T: Real>(x: &[T; CHARGED_STATE]) -> V4<T> {
    spin_vector(&momentum_direction(x), &unpack(x).2)
}

impl<F: ExternalField> SpinObservables<CHARGED_STATE> for ChargedSpinningParticle<F> {
    /// `u = p / sqrt(-p^2)`.
    fn four_velocity<T: Real>(&self, x: &[T; CHARGED_STATE]) -> V4<T> {
        momentum_direction(x)
    }

    fn spin_vector<T: Real>(&self, x: &[T; CHARGED_STATE]) -> V4<T> {
        spin_of(x)
    }
}
