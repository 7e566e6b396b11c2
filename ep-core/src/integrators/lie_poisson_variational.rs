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
//! **Advected quantities** (a Lagrangian `l(xi, a) = k(xi) + l_a(a)` on `g ⋉ V*`, the heavy top's
//! `kinetic - potential`): the Hamiltonian of a semidirect product is linear in the momentum of
//! `a`, so it has no Lagrangian on `g ⋉ V` to discretize as a whole. The step is then the
//! discrete Euler–Poincaré equations with advection of the discrete Lagrangian
//! `h k(xi_k) + h/2 (l_a(a_k) + l_a(a_{k+1}))`, `a_{k+1} = exp(-h rho(xi_k)) a_k` (the potential by
//! the trapezoidal rule, as in the Lie group variational integrator of Lee, Leok and McClamroch,
//! "A Lie group variational integrator for the attitude dynamics of a rigid body with
//! applications to the 3D pendulum", Proc. IEEE CCA 2005, whose discrete kinetic term is the
//! Moser–Veselov one where this one takes the exponential): a half kick
//! `mu += h/2 b ◇ a`, `b = dl/da`, which is the exact flow of `l_a` and the coadjoint action of
//! the translation `exp(A(0, h/2 b))` (so `a` is unchanged and every Casimir of the semidirect
//! product is kept), the variational step of `k` moving `(mu, a)` together by `exp(A(h xi))`,
//! and another half kick at the new `a`. Each piece is a Poisson map of `g ⋉ V*` (the drift is
//! the reduction of a left-invariant symplectic map of `T*G`, the kicks exact flows), and the
//! composition is symmetric, so the method stays of order 2 with bounded energy error. The
//! split needs `b` to depend on `a` alone and `xi` on `mu` alone; a Lagrangian coupling them is
//! refused (checked at two probe states: see [`is_split`]). The half kick that ends a step is
//! the one that starts the next at the same `a`, so its `b` is evaluated once.
//!
//! [`Method::LiePoissonVariational`]: crate::Method::LiePoissonVariational

use super::FixedStepper;
use super::lu::Lu;
use super::newton::{self, Monitor, NewtonSettings, Verdict};
use crate::dim::{DefaultAllocator, Dim, DimAlloc, OMatrix, OVector, VectorFieldOf, dim_of};
use crate::orbit_algebra::{OrbitAlgebra, taylor_action};
use crate::{Error, Stats};

/// The stepper with its run's algebra and Newton settings.
pub(crate) struct LiePoissonVariational<D: Dim>
where
    DefaultAllocator: DimAlloc<D>,
{
    algebra: OrbitAlgebra<D>,
    newton: NewtonSettings,
    /// The Newton matrix's factorization, refactored in place every step.
    lu: Lu<f64, D>,
    /// Dimension of the algebra: the momenta are `x[..n]`, the advected quantities `x[n..]`.
    n: usize,
    /// Whether there are advected quantities (and so kicks).
    advected: bool,
    /// The kick's `(0, b(a))` at the advected quantities it was evaluated at (the state with its
    /// momenta zeroed).
    kick: Option<(OVector<f64, D>, OVector<f64, D>)>,
}

fn refuse(method: &'static str, why: String) -> Error {
    Error::invalid("method", method, why)
}

/// A pseudo-random perturbation of the components `range` of `x` (deterministic: a fixed
/// linear congruential sequence), of relative size about 0.3.
fn perturbed<D: Dim>(
    x: &OVector<f64, D>,
    range: std::ops::Range<usize>,
    seed: u64,
) -> OVector<f64, D>
where
    DefaultAllocator: DimAlloc<D>,
{
    let mut s = seed;
    OVector::<f64, D>::from_fn_generic(dim_of(x), nalgebra::U1, |i, _| {
        s = s
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        let r = (s >> 11) as f64 / (1u64 << 53) as f64 - 0.5;
        if range.contains(&i) {
            x[i] + 0.6 * r * x[i].abs().max(1.0)
        } else {
            x[i]
        }
    })
}

/// Whether the generator `z = (xi, b)` splits, `xi` a function of the momenta alone and `b` of
/// the advected quantities alone, at `x0` and at two states perturbed in one block each: the
/// generated code computes each from what it depends on, so for a split Lagrangian the
/// untouched half is bit for bit the same.
fn is_split<F: VectorFieldOf<D> + ?Sized, D: Dim>(
    field: &F,
    t0: f64,
    x0: &OVector<f64, D>,
    n: usize,
) -> bool
where
    DefaultAllocator: DimAlloc<D>,
{
    let big_n = x0.nrows();
    let z = |x: &OVector<f64, D>| field.field_algebra_generator(t0, x);
    let (Some(z0), Some(zm), Some(za)) = (
        z(x0),
        z(&perturbed(x0, 0..n, 7)),
        z(&perturbed(x0, n..big_n, 11)),
    ) else {
        return false;
    };
    (n..big_n).all(|i| zm[i] == z0[i]) && (0..n).all(|i| za[i] == z0[i])
}

impl<D: Dim> LiePoissonVariational<D>
where
    DefaultAllocator: DimAlloc<D>,
{
    /// The stepper for `field`: a Lie–Poisson system with metadata on `g*` (no advected quantities).
    pub(crate) fn for_field<F: VectorFieldOf<D> + ?Sized>(
        method: &'static str,
        field: &F,
        t0: f64,
        x0: &OVector<f64, D>,
        newton: NewtonSettings,
    ) -> Result<Self, Error> {
        let info = field.field_algebra_info().ok_or_else(|| {
            refuse(
                method,
                "the variational Lie–Poisson method steps by the coadjoint action of the \
                 system's Lie algebra: it needs a system with a regular Lagrangian, generated by \
                 #[euler_poincare] or declared at run time (a first-order or hand-written system \
                 has no coadjoint generator); use gauss6 instead"
                    .to_string(),
            )
        })?;
        let algebra = OrbitAlgebra::from_info(info, None, dim_of(x0))?;
        if field.field_algebra_generator(t0, x0).is_none() {
            return Err(refuse(
                method,
                format!("{} gives no generating element", info.name),
            ));
        }
        let n = info.basis.len();
        let advected = !info.advected.is_empty();
        if advected && !is_split(field, t0, x0, n) {
            return Err(refuse(
                method,
                format!(
                    "{method} splits the Lagrangian of a system with advected quantities into \
                     k(velocity) + l_a(advected) (kinetic minus potential, as the heavy top's): \
                     in {} the velocity depends on the advected quantities or dl/da on the \
                     momenta; use rkmk4 or rkmk45 (which keep the semidirect product's \
                     Casimirs) or gauss6",
                    info.name
                ),
            ));
        }
        Ok(LiePoissonVariational {
            algebra,
            newton,
            lu: Lu::empty(dim_of(x0)),
            n,
            advected,
            kick: None,
        })
    }

    /// `x` moved by the half kick `exp(A(0, tau b(a)))`, which is `1 + A(0, tau b)`: the
    /// translations commute, `A(0, b)^2 = 0`.
    fn kicked<F: VectorFieldOf<D> + ?Sized>(
        &mut self,
        field: &F,
        t: f64,
        tau: f64,
        x: &OVector<f64, D>,
        stats: &mut Stats,
    ) -> Option<OVector<f64, D>> {
        let n = self.n;
        let key = OVector::<f64, D>::from_fn_generic(dim_of(x), nalgebra::U1, |i, _| {
            if i < n { 0.0 } else { x[i] }
        });
        let b = match self.kick {
            Some((ref at, ref b)) if *at == key => b.clone(),
            _ => {
                stats.evaluations += 1;
                let z = field.field_algebra_generator(t, x)?;
                let b = OVector::<f64, D>::from_fn_generic(dim_of(x), nalgebra::U1, |i, _| {
                    if i < n { 0.0 } else { z[i] }
                });
                self.kick = Some((key, b.clone()));
                b
            }
        };
        let kicked = x + self.algebra.action_matrix(&(b * tau)) * x;
        kicked.iter().all(|v| v.is_finite()).then_some(kicked)
    }
}

impl<D: Dim> FixedStepper<D> for LiePoissonVariational<D>
where
    DefaultAllocator: DimAlloc<D>,
{
    fn step<F: VectorFieldOf<D> + ?Sized>(
        &mut self,
        field: &F,
        t: f64,
        h: f64,
        x: &OVector<f64, D>,
        step: usize,
        stats: &mut Stats,
        increment: &mut OVector<f64, D>,
    ) -> Result<(), Error> {
        *increment = self.advance(field, t, h, x, step, stats)? - x;
        Ok(())
    }
}

impl<D: Dim> LiePoissonVariational<D>
where
    DefaultAllocator: DimAlloc<D>,
{
    /// One step from `x`: the new state.
    pub(crate) fn advance<F: VectorFieldOf<D> + ?Sized>(
        &mut self,
        field: &F,
        t: f64,
        h: f64,
        x: &OVector<f64, D>,
        step: usize,
        stats: &mut Stats,
    ) -> Result<OVector<f64, D>, Error> {
        if !self.advected {
            return self.drift(field, t, h, x, step, stats);
        }
        let non_finite = || Error::NonFiniteState { t, step };
        let half = 0.5 * h;
        let x_a = self
            .kicked(field, t, half, x, stats)
            .ok_or_else(non_finite)?;
        let x_b = self.drift(field, t, h, &x_a, step, stats)?;
        self.kicked(field, t + h, half, &x_b, stats)
            .ok_or_else(non_finite)
    }

    /// The variational step of the velocity's Lagrangian from `x` (the whole of a step without
    /// advected quantities): the new state.
    fn drift<F: VectorFieldOf<D> + ?Sized>(
        &mut self,
        field: &F,
        t: f64,
        h: f64,
        x: &OVector<f64, D>,
        step: usize,
        stats: &mut Stats,
    ) -> Result<OVector<f64, D>, Error> {
        let alg = &self.algebra;
        let (n, advected) = (self.n, self.advected);
        let non_finite = || Error::NonFiniteState { t, step };
        // The velocity part (xi(m), 0) of the generator: with advected quantities, the kicks
        // account for b.
        let velocity = |m: &OVector<f64, D>, stats: &mut Stats| -> Result<_, Error> {
            stats.evaluations += 1;
            let z = field.field_algebra_generator(t, m).ok_or_else(non_finite)?;
            Ok(if advected {
                OVector::<f64, D>::from_fn_generic(dim_of(&z), nalgebra::U1, |i, _| {
                    if i < n { z[i] } else { 0.0 }
                })
            } else {
                z
            })
        };
        let action_at = |m: &OVector<f64, D>, stats: &mut Stats| -> Result<_, Error> {
            Ok(alg.action_matrix(&(velocity(m, stats)? * h)))
        };
        // Predictor: psi(X(M_k)) M_k, the midpoint momentum to O(h^2).
        let mut m = taylor_action(&action_at(x, stats)?, x, 1).ok_or_else(non_finite)?;
        let mut jac = newton::jacobian(field, t + 0.5 * h, &m, stats);
        if advected {
            // The drift's field has no b ◇ a: drop its derivative in a from the momenta's rows.
            for r in 0..n {
                for c in n..x.nrows() {
                    jac[(r, c)] = 0.0;
                }
            }
        }
        let generator = action_at(&m, stats)?;
        let d = dim_of(x);
        let iteration = OMatrix::<f64, D, D>::identity_generic(d, d) - (jac * h - generator) * 0.5;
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
            let rhs = target - &m;
            let mut delta = rhs.clone();
            lu.solve_into(&rhs, &mut delta);
            m += &delta;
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
                    });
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
        let z = velocity(&m, stats)?;
        Ok(alg.exp_action(&(z * h)).ok_or_else(non_finite)? * x)
    }
}
