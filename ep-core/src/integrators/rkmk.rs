//! Runge–Kutta–Munthe-Kaas of order 4 on the coadjoint orbit ([`Method::Rkmk4`]).
//!
//! The flow is `dx/dt = A(z(x)) x` with `z = (xi, dl/da)` the system's
//! [`coadjoint_generator`](crate::LiePoisson::coadjoint_generator) and `A` the coadjoint action
//! ([`OrbitAlgebra`]). RKMK writes `x(t_n + s) = exp(A(Theta(s))) x_n` and integrates
//! `Theta' = dexp^{-1}_Theta (h z(exp(A(Theta)) x_n))` with the classical RK4 tableau in the
//! algebra (Munthe-Kaas, "Runge–Kutta methods on Lie groups", BIT 38 (1998); Iserles,
//! Munthe-Kaas, Nørsett, Zanna, "Lie-group methods", Acta Numerica 9 (2000), §4.2):
//!
//! ```text
//! k1 = h z(x_n)
//! u2 = k1/2,  k2 = dexpinv(u2, h z(exp(u2) x_n))
//! u3 = k2/2,  k3 = dexpinv(u3, h z(exp(u3) x_n))
//! u4 = k3,    k4 = dexpinv(u4, h z(exp(u4) x_n))
//! Theta = (k1 + 2 k2 + 2 k3 + k4)/6,   x_{n+1} = exp(A(Theta)) x_n
//! ```
//!
//! Every stage and the update are coadjoint actions, so `x_{n+1}` lies on the orbit of `x_n` and
//! every Casimir is kept to round-off, for any algebra; the energy is not kept exactly (its error
//! is `O(h^4)` over a fixed interval).
//!
//! [`Method::Rkmk4`]: crate::Method::Rkmk4

use nalgebra::SVector;

use super::FixedStepper;
use crate::orbit_algebra::OrbitAlgebra;
use crate::{Error, Stats, VectorField};

const SIXTH: f64 = 1.0 / 6.0;

/// The RKMK4 stepper with its run's precomputed algebra.
#[derive(Debug, Clone)]
pub(crate) struct Rkmk4<const N: usize> {
    algebra: OrbitAlgebra<N>,
}

/// Why a field cannot be stepped by its coadjoint action.
fn no_generator(why: &str) -> Error {
    Error::invalid(
        "method",
        "rkmk4",
        format!(
            "rkmk4 steps by the coadjoint action of the system's Lie algebra, and {why}: it needs a \
             system declared with #[euler_poincare] and a regular Lagrangian (a first-order or \
             hand-written system has no coadjoint generator); use gauss6 or rk4 instead"
        ),
    )
}

impl<const N: usize> Rkmk4<N> {
    /// The stepper for `field`, or [`Error::InvalidSetting`] (`method`) when the field is not a
    /// declared Lie–Poisson system or its state has components the algebra does not move.
    pub(crate) fn for_field<F: VectorField<N> + ?Sized>(
        field: &F,
        t0: f64,
        x0: &SVector<f64, N>,
    ) -> Result<Self, Error> {
        let info = field
            .algebra_info()
            .ok_or_else(|| no_generator("this system does not describe its algebra"))?;
        let algebra = OrbitAlgebra::from_info(info, None)?;
        if field.algebra_generator(t0, x0).is_none() {
            return Err(no_generator(
                "this system has no generating algebra element",
            ));
        }
        Ok(Rkmk4 { algebra })
    }

    fn generator<F: VectorField<N> + ?Sized>(
        field: &F,
        t: f64,
        x: &SVector<f64, N>,
        stats: &mut Stats,
    ) -> Result<SVector<f64, N>, Error> {
        stats.evaluations += 1;
        field
            .algebra_generator(t, x)
            .ok_or_else(|| no_generator("this system stopped giving a generating element"))
    }
}

impl<const N: usize> FixedStepper<N> for Rkmk4<N> {
    fn step<F: VectorField<N> + ?Sized>(
        &mut self,
        field: &F,
        t: f64,
        h: f64,
        x: &SVector<f64, N>,
        step: usize,
        stats: &mut Stats,
    ) -> Result<SVector<f64, N>, Error> {
        let alg = &self.algebra;
        let non_finite = || Error::NonFiniteState { t, step };
        let half = 0.5 * h;
        // The stages need exp(A(u)) x only; the update is the full exponential.
        let flow = |u: &SVector<f64, N>| alg.exp_times(u, x).ok_or_else(non_finite);
        let k1 = Self::generator(field, t, x, stats)? * h;
        let u2 = k1 * 0.5;
        let k2 = alg.dexp_inv(
            &u2,
            &(Self::generator(field, t + half, &flow(&u2)?, stats)? * h),
        );
        let u3 = k2 * 0.5;
        let k3 = alg.dexp_inv(
            &u3,
            &(Self::generator(field, t + half, &flow(&u3)?, stats)? * h),
        );
        let u4 = k3;
        let k4 = alg.dexp_inv(
            &u4,
            &(Self::generator(field, t + h, &flow(&u4)?, stats)? * h),
        );
        let theta = (k1 + (k2 + k3) * 2.0 + k4) * SIXTH;
        Ok(alg.exp_action(&theta).ok_or_else(non_finite)? * x - x)
    }
}
