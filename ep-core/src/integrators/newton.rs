//! The pieces of the simplified Newton iteration: its settings, the Jacobian (exact, or forward
//! differences as the slow path), and the convergence monitor.
//!
//! *Simplified* Newton freezes the Jacobian at the step's start, so each step costs one Jacobian
//! and one factorization per eigenvalue class, then only evaluations and triangular solves per
//! iteration. It converges linearly with a rate of order `h^2 |J'|`, which is tiny for the step
//! sizes these methods are used with, so a handful of iterations reach machine precision.
//!
//! Quadratic invariants are preserved by the *exact* solution of the stage equations; an
//! iterate accurate to 1e-10 would leak 1e-10 per step into them. So the iteration runs until
//! the increment is a few ulps of the state, or until it stops decreasing once it is at the
//! round-off floor, and anything else (growth, a non-finite value, the iteration cap) is an
//! error. A slightly inaccurate step is never silently accepted.

use crate::Stats;
use crate::dim::{DefaultAllocator, Dim, DimAlloc, OMatrix, OVector, VectorFieldOf};

/// Settings of the Newton iteration on the stage equations.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct NewtonSettings {
    /// Converged when `max |ΔZ| <= tolerance * max(|x|_inf, |Z|_inf)`.
    pub(crate) tolerance: f64,
    /// Give up (with an error) after this many iterations in one step.
    pub(crate) max_iterations: usize,
}

/// Default relative tolerance: four ulps of the state's largest component.
pub(crate) const DEFAULT_TOLERANCE: f64 = 4.0 * f64::EPSILON;

/// Default iteration cap. Well-posed steps need 2-10 iterations; the cap only bounds the time a
/// hopeless step (far too large for the stiffness of the field) takes to fail.
pub(crate) const DEFAULT_MAX_ITERATIONS: usize = 100;

impl Default for NewtonSettings {
    fn default() -> Self {
        NewtonSettings {
            tolerance: DEFAULT_TOLERANCE,
            max_iterations: DEFAULT_MAX_ITERATIONS,
        }
    }
}

/// The Jacobian `df/dx` at `(t, x)`: the field's exact one, or forward differences
/// `(f(x + δ_k e_k) - f(x)) / δ_k` with `δ_k = sqrt(eps * max(1e-5, |x_k|))` (Hairer's choice),
/// which costs `N + 1` evaluations and is accurate to about `sqrt(eps)`. The inexact Jacobian
/// only slows Newton's convergence; the converged solution is the same.
#[inline]
pub(crate) fn jacobian_into<F: VectorFieldOf<D> + ?Sized, D: Dim>(
    field: &F,
    t: f64,
    x: &OVector<f64, D>,
    j: &mut OMatrix<f64, D, D>,
    stats: &mut Stats,
) where
    DefaultAllocator: DimAlloc<D>,
{
    stats.jacobian_evaluations += 1;
    if field.exact_jacobian_into(t, x, j) {
        return;
    }
    finite_difference_jacobian(field, t, x, j, stats)
}

/// [`jacobian_into`] into a new matrix.
#[inline]
pub(crate) fn jacobian<F: VectorFieldOf<D> + ?Sized, D: Dim>(
    field: &F,
    t: f64,
    x: &OVector<f64, D>,
    stats: &mut Stats,
) -> OMatrix<f64, D, D>
where
    DefaultAllocator: DimAlloc<D>,
{
    let d = x.shape_generic().0;
    let mut j = OMatrix::<f64, D, D>::zeros_generic(d, d);
    jacobian_into(field, t, x, &mut j, stats);
    j
}

#[cold]
#[inline(never)]
fn finite_difference_jacobian<F: VectorFieldOf<D> + ?Sized, D: Dim>(
    field: &F,
    t: f64,
    x: &OVector<f64, D>,
    j: &mut OMatrix<f64, D, D>,
    stats: &mut Stats,
) where
    DefaultAllocator: DimAlloc<D>,
{
    let n = x.nrows();
    stats.finite_difference_jacobians += 1;
    stats.evaluations += n + 1;
    let mut f0 = x.clone();
    field.derivative_into(t, x, &mut f0);
    let mut xp = x.clone();
    let mut fp = x.clone();
    for k in 0..n {
        let delta = (f64::EPSILON * x[k].abs().max(1e-5)).sqrt();
        xp.copy_from(x);
        xp[k] += delta;
        // The step actually taken, after rounding x_k + delta.
        let dk = xp[k] - x[k];
        field.derivative_into(t, &xp, &mut fp);
        for i in 0..n {
            j[(i, k)] = (fp[i] - f0[i]) / dk;
        }
    }
}

/// What the monitor concludes after an iteration.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Verdict {
    /// Keep iterating.
    Continue,
    /// The iterate is the solution to round-off.
    Converged,
    /// The iteration is not converging; the step fails.
    Failed,
}

/// Watches the scaled increments `δ_k` of one step's iteration.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Monitor {
    tolerance: f64,
    /// Increments at or below this that stop decreasing are round-off noise: accept.
    floor: f64,
    previous: f64,
    growths: u32,
}

impl Monitor {
    pub(crate) fn new(settings: &NewtonSettings) -> Self {
        Monitor {
            tolerance: settings.tolerance,
            floor: (64.0 * settings.tolerance).max(256.0 * f64::EPSILON),
            previous: f64::INFINITY,
            growths: 0,
        }
    }

    /// Judge the scaled increment `delta` of the latest iteration.
    #[inline]
    pub(crate) fn judge(&mut self, delta: f64) -> Verdict {
        if !delta.is_finite() {
            return Verdict::Failed;
        }
        if delta <= self.tolerance {
            return Verdict::Converged;
        }
        if delta >= self.previous {
            // Not decreasing: round-off stagnation if tiny, divergence otherwise (one bump is
            // tolerated, two in a row are not).
            if delta <= self.floor {
                return Verdict::Converged;
            }
            self.growths += 1;
            if self.growths >= 2 {
                return Verdict::Failed;
            }
        } else {
            self.growths = 0;
        }
        self.previous = delta;
        Verdict::Continue
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::FnField;
    use nalgebra::{SMatrix, SVector};

    #[test]
    fn monitor_accepts_convergence_and_stagnation_rejects_growth() {
        let s = NewtonSettings::default();
        let mut m = Monitor::new(&s);
        assert_eq!(m.judge(1e-3), Verdict::Continue);
        assert_eq!(m.judge(1e-8), Verdict::Continue);
        assert_eq!(m.judge(1e-16), Verdict::Converged);

        let mut m = Monitor::new(&s);
        assert_eq!(m.judge(1e-12), Verdict::Continue);
        assert_eq!(m.judge(3e-15), Verdict::Continue);
        assert_eq!(m.judge(4e-15), Verdict::Converged); // stagnated at the floor

        let mut m = Monitor::new(&s);
        assert_eq!(m.judge(1e-3), Verdict::Continue);
        assert_eq!(m.judge(2e-3), Verdict::Continue);
        assert_eq!(m.judge(5e-3), Verdict::Failed);
        assert_eq!(Monitor::new(&s).judge(f64::NAN), Verdict::Failed);
    }

    #[test]
    fn finite_differences_approximate_the_jacobian() {
        let f =
            FnField::new(|_t, x: &SVector<f64, 2>| SVector::<f64, 2>::new(x[0] * x[1], x[0].sin()));
        let x = SVector::<f64, 2>::new(0.7, -1.3);
        let mut stats = Stats::default();
        let j = jacobian(&f, 0.0, &x, &mut stats);
        let exact = SMatrix::<f64, 2, 2>::new(x[1], x[0], x[0].cos(), 0.0);
        assert!((j - exact).amax() < 1e-7, "{j} vs {exact}");
        assert_eq!(stats.finite_difference_jacobians, 1);
        assert_eq!(stats.evaluations, 3);
    }
}
