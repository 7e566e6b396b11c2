//! The discrete Euler–Poincaré (Lie–Poisson variational) integrator with the exponential
//! retraction ([`Method::LiePoissonVariational`]): implicit, order 2, symmetric, and a Poisson
//! map that stays on the coadjoint orbit.
//!
//! The discrete Lagrangian `h l(xi_k)` on the group element `f_k = exp(h xi_k)` gives the
//! discrete Euler–Poincaré equations (Marsden, Pekarsky, Shkoller, "Discrete Euler–Poincaré and
//! Lie–Poisson equations", Nonlinearity 12 (1999); Bou-Rabee, Marsden, "Hamilton–Pontryagin
//! integrators on Lie groups", Found. Comput. Math. 9 (2009), with `tau = exp`). With the
//! coadjoint action `X = A(h xi)` of docs/ARCHITECTURE.md's conventions they read
//!
//! ```text
//! M_k = phi(-X) m,   M_{k+1} = phi(X) m = exp(X) M_k,   m = dl/dxi (xi_k),
//! phi(X) = X / (1 - e^{-X})  (the transpose of dexp^{-1}),
//! ```
//!
//! so a step solves `m = psi(A(h xi(m))) M_k`, `psi(X) = (e^X - 1)/X`, for the momentum `m` of
//! the step's velocity (simplified Newton on the generated Jacobian: `I - h/2 (J(m) - A(xi(m)))`
//! is the derivative of the residual to `O(h^2)`), and then moves `M_k` by the exact coadjoint
//! action `exp(X)`. What it keeps: every Casimir to round-off (the update is a coadjoint
//! action), the Lie–Poisson structure (a variational, hence Poisson, map: the test
//! `lie_poisson_variational` checks `D Phi B(x) D Phi^T = B(Phi(x))`), so the energy error
//! stays bounded with no drift, and the momentum map of any symmetry of `l`. For the rigid body
//! it is the exponential-retraction analogue of Moser–Veselov.
//!
//! Advected quantities are refused: the Hamiltonian of a semidirect product is linear in `a`,
//! so it has no Lagrangian on `g ⋉ V*` to discretize.
//!
//! [`Method::LiePoissonVariational`]: crate::Method::LiePoissonVariational

use nalgebra::{SMatrix, SVector};

use super::lu::Lu;
use super::newton::{self, Monitor, NewtonSettings, Verdict};
use super::FixedStepper;
use crate::orbit_algebra::{taylor_action, OrbitAlgebra};
use crate::{Error, Stats, VectorField};

/// The stepper with its run's algebra and Newton settings.
pub(crate) struct LiePoissonVariational<const N: usize> {
    algebra: OrbitAlgebra<N>,
    newton: NewtonSettings,
    /// The Newton matrix's factorization, refactored in place every step.
    lu: Lu<f64, N>,
}

fn refuse(why: String) -> Error {
    Error::invalid("method", "lie-poisson-variational", why)
}

impl<const N: usize> LiePoissonVariational<N> {
    /// The stepper for `field`: a declared Lie–Poisson system on `g*` (no advected quantities).
    pub(crate) fn for_field<F: VectorField<N> + ?Sized>(
        field: &F,
        t0: f64,
        x0: &SVector<f64, N>,
        newton: NewtonSettings,
    ) -> Result<Self, Error> {
        let info = field.algebra_info().ok_or_else(|| {
            refuse(
                "the variational Lie–Poisson method steps by the coadjoint action of the \
                 system's Lie algebra: it needs a system declared with #[euler_poincare] and a \
                 regular Lagrangian (a first-order or hand-written system has no coadjoint \
                 generator); use gauss6 instead"
                    .to_string(),
            )
        })?;
        if !info.advected.is_empty() {
            return Err(refuse(format!(
                "{} has advected quantities; the discrete Euler–Poincaré principle needs a \
                 Lagrangian of the velocity alone (use rkmk4, which keeps the semidirect \
                 product's Casimirs, or gauss6)",
                info.name
            )));
        }
        let algebra = OrbitAlgebra::from_info(info, None)?;
        if field.algebra_generator(t0, x0).is_none() {
            return Err(refuse(format!("{} gives no generating element", info.name)));
        }
        Ok(LiePoissonVariational {
            algebra,
            newton,
            lu: Lu::empty(),
        })
    }
}

impl<const N: usize> FixedStepper<N> for LiePoissonVariational<N> {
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
        let action_at = |m: &SVector<f64, N>, stats: &mut Stats| -> Result<_, Error> {
            stats.evaluations += 1;
            let z = field.algebra_generator(t, m).ok_or_else(non_finite)?;
            Ok(alg.action_matrix(&(z * h)))
        };
        // Predictor: psi(X(M_k)) M_k, the midpoint momentum to O(h^2).
        let mut m = taylor_action(&action_at(x, stats)?, x, 1).ok_or_else(non_finite)?;
        let jac = newton::jacobian(field, t + 0.5 * h, &m, stats);
        let generator = action_at(&m, stats)?;
        let iteration = SMatrix::<f64, N, N>::identity() - (jac * h - generator) * 0.5;
        stats.factorizations += 1;
        if !self.lu.refactor(|i, j| iteration[(i, j)]) {
            return Err(Error::Singular {
                what: "Newton matrix of the variational Lie–Poisson step",
                t,
            });
        }
        let lu = &self.lu;
        let scale = x.amax().max(f64::MIN_POSITIVE);
        let mut monitor = Monitor::new(&self.newton);
        let mut converged = false;
        let mut residual = f64::INFINITY;
        for iteration in 1..=self.newton.max_iterations {
            let target = taylor_action(&action_at(&m, stats)?, x, 1).ok_or_else(non_finite)?;
            let delta = lu.solve(&(target - m));
            m += delta;
            stats.newton_iterations += 1;
            residual = delta.amax() / scale;
            stats.max_newton_iterations_per_step =
                stats.max_newton_iterations_per_step.max(iteration);
            match monitor.judge(residual) {
                Verdict::Continue => {}
                Verdict::Converged => {
                    converged = true;
                    break;
                }
                Verdict::Failed => {
                    return Err(Error::NewtonDidNotConverge {
                        t,
                        step,
                        h,
                        residual,
                        iterations: iteration,
                    })
                }
            }
        }
        if !converged {
            return Err(Error::NewtonDidNotConverge {
                t,
                step,
                h,
                residual,
                iterations: self.newton.max_iterations,
            });
        }
        let z = field.algebra_generator(t, &m).ok_or_else(non_finite)?;
        stats.evaluations += 1;
        let x1 = alg.exp_action(&(z * h)).ok_or_else(non_finite)? * x;
        Ok(x1 - x)
    }
}
