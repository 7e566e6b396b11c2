//! The seed's alternative spin-field coupling `L_int = alpha sqrt(-zdot^2) S_{mu nu} F^{mu nu}`
//! (instead of `-(alpha/m) (p.zdot) S.F`), varied in spacetime coordinates.
//!
//! With `L = m u.zdot + e A.zdot + alpha sqrt(-zdot^2) Phi + L_spin`, `u = Lambda e_0`,
//! `Phi = S_{mu nu} F^{mu nu}`, the Euler–Lagrange equations are, in proper time
//! (`sqrt(-zdot^2) = 1`) and with the kinetic momentum `P = m u - alpha Phi zdot`:
//!
//! ```text
//! dP/dtau = e F zdot + alpha grad(Phi),
//! dS/dtau = P ^ zdot + 2 alpha (F S + S F^T)          (m u ^ zdot = P ^ zdot),
//! ```
//!
//! the same force and torque as the corrected seed equations with `p -> P` (the variation of the
//! `Lambda` dependence of `Phi` is identical; the square root only changes the momentum). What
//! changes is the constraint: the identity of the model is `S u = 0` with
//! `u = (P + alpha Phi zdot) / m`, i.e. `S P = -alpha Phi S zdot`. Taken literally this fixes the
//! spin-plane part of the velocity as `-P_S / (alpha Phi)`: the velocity is then a fast
//! (zitterbewegung) degree of freedom, singular where `Phi = 0` (for instance in the g-2
//! geometry, spin in the orbit plane). On the physical, slowly varying branch the hidden
//! velocity is `O(e lambda F / m^2)`, so `S P = O(e^2)`, and to the order the seed's claim
//! concerns (first order in `e`) the supplementary condition is `S P = 0`. That is what this
//! model integrates: `zdot = kappa P + w` with `d(S P)/dtau = 0` (a 4x4 solve as for the seed's
//! particle) and `kappa` fixed by `zdot^2 = -1`. `P^2` is not conserved here (there is no mass
//! function in the Lagrangian; `|P| ~ m - alpha Phi` only approximately), unlike `p^2 = -M^2` of
//! the seed's form: the "mass redefinition" the seed credits its preferred Lagrangian with.

use ep_core::Error;
use ep_core::nalgebra::{SVector, Vector3, Vector4};

use super::charged::{
    CHARGED_STATE, check_parameters, momentum_direction, momentum_state, spin_of, unpack,
};
use super::fields::{self, ExternalField, field_at};
use super::observe::SpinObservables;
use super::real::Real;
use super::tensor::{
    ETA, M4, V4, antisym_parts, contract, lower, lower_first, mat_mul, mat_vec, mdot, solve4, wedge,
};

/// Size of the state `(z, P, s = S / lambda)`, laid out as for
/// [`ChargedSpinningParticle`](super::charged::ChargedSpinningParticle).
pub const ALTERNATIVE_STATE: usize = CHARGED_STATE;

/// The spinning particle with the alternative coupling `alpha sqrt(-zdot^2) S.F`, closed at
/// first order by `S P = 0`, in proper time.
#[derive(Debug, Clone, PartialEq)]
pub struct AlternativeSpinningParticle<F> {
    mass: f64,
    charge: f64,
    g: f64,
    spin: f64,
    field: F,
}

impl<F: ExternalField> AlternativeSpinningParticle<F> {
    /// Errors unless `mass > 0`, `spin >= 0` and all numbers are finite.
    pub fn new(mass: f64, charge: f64, g: f64, spin: f64, field: F) -> Result<Self, Error> {
        check_parameters(mass, charge, g, spin)?;
        Ok(AlternativeSpinningParticle {
            mass,
            charge,
            g,
            spin,
            field,
        })
    }

    /// `alpha = e g / (4 m)`.
    pub fn alpha(&self) -> f64 {
        self.charge * self.g / (4.0 * self.mass)
    }

    /// The state with kinetic momentum `P = (m - alpha Phi) u` (the value of
    /// `m u - alpha Phi zdot` for `zdot = u`), otherwise as
    /// [`ChargedSpinningParticle::initial_state`](super::charged::ChargedSpinningParticle::initial_state).
    pub fn initial_state(
        &self,
        position: &Vector4<f64>,
        proper_velocity: &Vector3<f64>,
        spin_direction: &Vector3<f64>,
    ) -> Result<SVector<f64, ALTERNATIVE_STATE>, Error> {
        momentum_state(
            self.mass,
            self.alpha() * self.spin,
            &self.field,
            position,
            proper_velocity,
            spin_direction,
        )
    }

    /// `|S^{mu nu} P_nu| / (|S| |P|)`.
    pub fn constraint_residual(&self, x: &SVector<f64, ALTERNATIVE_STATE>) -> f64 {
        let a: [f64; ALTERNATIVE_STATE] = std::array::from_fn(|i| x[i]);
        let (_, p, shat) = unpack(&a);
        let sp = mat_vec(&shat, &lower(&p));
        let norm = |v: &mut dyn Iterator<Item = f64>| v.map(|x| x * x).sum::<f64>().sqrt();
        norm(&mut sp.iter().copied())
            / (norm(&mut shat.iter().flatten().copied()) * norm(&mut p.iter().copied()))
    }

    pub(crate) fn rhs<T: Real>(&self, x: &[T; ALTERNATIVE_STATE]) -> [T; ALTERNATIVE_STATE] {
        let (z, p, shat) = unpack(x);
        let field = field_at(&self.field, &z);
        let (lam, alpha, e) = (self.spin, self.alpha(), self.charge);
        let f = &field.f;
        let dphi: V4<T> = if field.uniform {
            [T::cst(0.0); 4]
        } else {
            std::array::from_fn(|s| contract(&shat, &field.df[s]))
        };
        let fs = mat_mul(f, &shat);
        let torque: M4<T> = std::array::from_fn(|r| {
            std::array::from_fn(|c| (fs[r][c] - fs[c][r]).scale(2.0 * alpha))
        });
        // zdot = kappa P + lambda (w0 + kappa w1), from d(S P)/dtau = 0:
        // (-P^2 + e S eta F) w = -T eta P - kappa e S eta F P - alpha S eta grad(Phi).
        let p2 = mdot(&p, &p);
        let s_eta_f = mat_mul(&shat, &lower_first(f));
        let a: M4<T> = std::array::from_fn(|r| {
            std::array::from_fn(|c| {
                let v = s_eta_f[r][c].scale(e * lam);
                if r == c { v - p2 } else { v }
            })
        });
        let tp = mat_vec(&torque, &lower(&p));
        let sg = mat_vec(&shat, &dphi);
        let sfp = mat_vec(&s_eta_f, &p);
        let b0: V4<T> = std::array::from_fn(|i| -tp[i] - sg[i].scale(alpha * lam));
        let b1: V4<T> = std::array::from_fn(|i| -sfp[i].scale(e));
        let nan = [T::cst(f64::NAN); 4];
        let w0 = solve4(&a, &b0).unwrap_or(nan);
        let w1 = solve4(&a, &b1).unwrap_or(nan);
        // zdot = kappa a + b with zdot^2 = -1: kappa = (a.b + sqrt((a.b)^2 + A (b.b + 1))) / A,
        // A = -a.a > 0.
        let av: V4<T> = std::array::from_fn(|i| p[i] + w1[i].scale(lam));
        let bv: V4<T> = std::array::from_fn(|i| w0[i].scale(lam));
        let big_a = -mdot(&av, &av);
        let ab = mdot(&av, &bv);
        let kappa = (ab + (ab * ab + big_a * (mdot(&bv, &bv) + T::cst(1.0))).sqrt()) / big_a;
        let zdot: V4<T> = std::array::from_fn(|i| kappa * av[i] + bv[i]);
        let fz = mat_vec(f, &zdot);
        let pdot: V4<T> =
            std::array::from_fn(|i| fz[i].scale(e) + dphi[i].scale(alpha * lam * ETA[i]));
        let wsum: V4<T> = std::array::from_fn(|i| w0[i] + kappa * w1[i]);
        let pw = wedge(&p, &wsum);
        let sdot: M4<T> = std::array::from_fn(|r| std::array::from_fn(|c| pw[r][c] + torque[r][c]));
        let (j, k) = antisym_parts(&sdot);
        [
            zdot[0], zdot[1], zdot[2], zdot[3], pdot[0], pdot[1], pdot[2], pdot[3], j[0], j[1],
            j[2], k[0], k[1], k[2],
        ]
    }
}

fields::real_vector_field!(AlternativeSpinningParticle, ALTERNATIVE_STATE);

impl<F: ExternalField> SpinObservables<ALTERNATIVE_STATE> for AlternativeSpinningParticle<F> {
    fn four_velocity<T: Real>(&self, x: &[T; ALTERNATIVE_STATE]) -> V4<T> {
        momentum_direction(x)
    }
    fn spin_vector<T: Real>(&self, x: &[T; ALTERNATIVE_STATE]) -> V4<T> {
        spin_of(x)
    }
}
