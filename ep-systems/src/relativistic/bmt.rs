//! The Thomas–Bargmann–Michel–Telegdi equation with the Lorentz force: the reference the
//! seed's particle must reproduce at first order in `e`.
//!
//! In proper time `tau`, for the unit 4-velocity `u` and the spin 4-vector `W` (`W.u = 0`;
//! `W = (0, s)` in the rest frame):
//!
//! ```text
//! dz/dtau = u,   du/dtau = (e/m) F u,
//! dW/dtau = (g e / 2m) F W + (e / 2m) (g - 2) u (u . F W),
//! ```
//!
//! with `F` the mixed tensor `F^mu_nu` and `u . F W = u_mu F^mu_nu W^nu`. The last term is fixed
//! by `d(W.u)/dtau = 0`. In the rest frame `ds/dt = (g e / 2m) s x B = mu x B`. (Jackson,
//! *Classical Electrodynamics*, 3rd ed., eq. 11.162; the seed's boxed BMT equation is the same.)
//!
//! An electric dipole moment `d = eta e hbar / (4 m c)` ([`Bmt::with_edm`]) adds
//! `(eta e / 2m) (G W + u (u . G W))`, with `G` the dual field tensor in the convention
//! `G = F(E -> -B, B -> E)` ([`dual_tensor`]): the rest frame sees `ds/dt = d x E`, and in the
//! lab the rest-frame spin's precession vector gains `-(eta e / 2m) (E - gamma / (gamma + 1)
//! (beta . E) beta + beta x B)`, the pinned `omega_edm = -(eta q / 2m) (E/c + beta x B)` where
//! `beta . E = 0` (on the ring's design orbit).

use ep_core::Error;
use ep_core::nalgebra::{SVector, Vector3, Vector4};

use super::charged::check_parameters;
use super::fields::{self, ExternalField, tensor_at};
use super::observe::SpinObservables;
use super::real::Real;
use super::tensor::{V4, boost_to, dual_tensor, mat_vec, mdot};

/// Size of the state `(z^0..z^3, u^0..u^3, W^0..W^3)`.
pub const BMT_STATE: usize = 12;

/// A point particle with spin 4-vector obeying BMT, moved by the Lorentz force.
#[derive(Debug, Clone, PartialEq)]
pub struct Bmt<F> {
    mass: f64,
    charge: f64,
    g: f64,
    edm: f64,
    field: F,
}

impl<F: ExternalField> Bmt<F> {
    /// Errors unless `mass > 0` and all numbers are finite.
    pub fn new(mass: f64, charge: f64, g: f64, field: F) -> Result<Self, Error> {
        check_parameters(mass, charge, g, 0.0)?;
        Ok(Bmt {
            mass,
            charge,
            g,
            edm: 0.0,
            field,
        })
    }

    /// The particle with an electric dipole moment `d = eta e hbar / (4 m c)` (`eta`
    /// dimensionless, the analogue of `g` for the magnetic moment). Errors unless `eta` is
    /// finite.
    pub fn with_edm(mut self, eta: f64) -> Result<Self, Error> {
        if !eta.is_finite() {
            return Err(Error::invalid("edm eta", eta, "must be finite"));
        }
        self.edm = eta;
        Ok(self)
    }

    /// The rest mass.
    pub fn mass(&self) -> f64 {
        self.mass
    }

    /// The external field.
    pub fn field(&self) -> &F {
        &self.field
    }

    /// The state at `position` with 4-velocity of spatial part `proper_velocity` and unit
    /// rest-frame spin along `spin_direction`: `W = Lambda(u) (0, s)`.
    pub fn initial_state(
        &self,
        position: &Vector4<f64>,
        proper_velocity: &Vector3<f64>,
        spin_direction: &Vector3<f64>,
    ) -> Result<SVector<f64, BMT_STATE>, Error> {
        let (u, _) = super::charged::boosted_spin(position, proper_velocity, spin_direction)?;
        let s = spin_direction.normalize();
        let w = boost_to(&u) * Vector4::new(0.0, s[0], s[1], s[2]);
        Ok(Self::state(position, &u, &w))
    }

    /// The equations integrated, in LaTeX (for `ep equations`).
    pub fn equations_latex(&self) -> &'static str {
        r"\dot z^\mu = u^\mu,\quad \dot u^\mu = \tfrac{e}{m} F^\mu{}_\nu u^\nu,\quad \dot W^\mu = \tfrac{g e}{2m} F^\mu{}_\nu W^\nu + \tfrac{e}{2m}(g-2)\, u^\mu\, u_\rho F^\rho{}_\nu W^\nu"
    }

    /// The state `(z, u, W)` from its parts (not checked: `u` should be unit timelike and `W`
    /// orthogonal to it).
    pub fn state(z: &Vector4<f64>, u: &Vector4<f64>, w: &Vector4<f64>) -> SVector<f64, BMT_STATE> {
        let mut x = SVector::<f64, BMT_STATE>::zeros();
        for i in 0..4 {
            x[i] = z[i];
            x[4 + i] = u[i];
            x[8 + i] = w[i];
        }
        x
    }

    pub(crate) fn rhs<T: Real>(&self, x: &[T; BMT_STATE]) -> [T; BMT_STATE] {
        let z = [x[0], x[1], x[2], x[3]];
        let u = [x[4], x[5], x[6], x[7]];
        let w = [x[8], x[9], x[10], x[11]];
        let f = tensor_at(&self.field, &z);
        let (e, m, g) = (self.charge, self.mass, self.g);
        let fu = mat_vec(&f, &u);
        let fw = mat_vec(&f, &w);
        let ufw = mdot(&u, &fw);
        let mut out = [T::cst(0.0); BMT_STATE];
        for i in 0..4 {
            out[i] = u[i];
            out[4 + i] = fu[i].scale(e / m);
            out[8 + i] =
                fw[i].scale(g * e / (2.0 * m)) + (u[i] * ufw).scale(e * (g - 2.0) / (2.0 * m));
        }
        if self.edm != 0.0 {
            let gw = mat_vec(&dual_tensor(&f), &w);
            let ugw = mdot(&u, &gw);
            let k = self.edm * e / (2.0 * m);
            for i in 0..4 {
                out[8 + i] = out[8 + i] + (gw[i] + u[i] * ugw).scale(k);
            }
        }
        out
    }
}

fields::real_vector_field!(Bmt, BMT_STATE);

impl<F: ExternalField> SpinObservables<BMT_STATE> for Bmt<F> {
    fn four_velocity<T: Real>(&self, x: &[T; BMT_STATE]) -> V4<T> {
        [x[4], x[5], x[6], x[7]]
    }
    fn spin_vector<T: Real>(&self, x: &[T; BMT_STATE]) -> V4<T> {
        [x[8], x[9], x[10], x[11]]
    }
}
