//! Putting a state on a level set of the energy and the invariants, for `ep section`: a
//! Poincaré section is only a picture of the dynamics when every orbit in it has the same
//! energy and the same Casimirs (otherwise points of different leaves overlap).
//!
//! The level set `{x : c_j(x) = target_j}` (energy, each declared invariant, the section's
//! plane) is reached by Gauss–Newton with minimum-norm steps
//! `dx = -J^T (J J^T)^-1 r`, the constraint gradients `J` by central differences of the
//! generated functions. The differences only steer the iteration: convergence is judged on the
//! residual `r` itself, evaluated exactly, so the state ends on the level set to round-off
//! whatever the difference error.

use ep_core::nalgebra::{DMatrix, DVector};

/// At most this many Gauss–Newton steps; a start that needs more is given up (the caller
/// draws another).
pub const MAX_ITERATIONS: usize = 60;

/// Why a projection failed.
#[derive(Debug, Clone, PartialEq)]
pub enum ProjectionFailure {
    /// The constraint gradients are (numerically) dependent here: no unique direction.
    Singular,
    /// The residual did not reach the tolerance in [`MAX_ITERATIONS`] steps.
    NotConverged {
        /// The largest scaled residual reached.
        residual: f64,
    },
    /// A constraint was not finite at a trial state.
    NonFinite,
}

/// The constraints' values at `x`, minus their targets, each divided by its scale
/// `max(1, |target|)` so that one tolerance fits all.
fn residual(
    constraints: &dyn Fn(&[f64]) -> Vec<f64>,
    x: &[f64],
    targets: &[f64],
) -> Option<DVector<f64>> {
    let values = constraints(x);
    if values.len() != targets.len() || values.iter().any(|v| !v.is_finite()) {
        return None;
    }
    Some(DVector::from_iterator(
        targets.len(),
        values
            .iter()
            .zip(targets)
            .map(|(v, t)| (v - t) / t.abs().max(1.0)),
    ))
}

/// Move `x` onto `constraints(x) = targets` (scaled residual below `tolerance` in every
/// component), taking the nearest point Gauss–Newton finds. `constraints` returns one value per
/// target.
pub fn project(
    constraints: &dyn Fn(&[f64]) -> Vec<f64>,
    x: &[f64],
    targets: &[f64],
    tolerance: f64,
) -> Result<Vec<f64>, ProjectionFailure> {
    let n = x.len();
    let m = targets.len();
    let mut x = x.to_vec();
    let mut best = f64::INFINITY;
    for _ in 0..MAX_ITERATIONS {
        let r = residual(constraints, &x, targets).ok_or(ProjectionFailure::NonFinite)?;
        let size = r.amax();
        best = best.min(size);
        if size <= tolerance {
            return Ok(x);
        }
        let mut jac = DMatrix::<f64>::zeros(m, n);
        for i in 0..n {
            let h = 1e-6 * x[i].abs().max(1.0);
            let mut plus = x.clone();
            let mut minus = x.clone();
            plus[i] += h;
            minus[i] -= h;
            let rp = residual(constraints, &plus, targets).ok_or(ProjectionFailure::NonFinite)?;
            let rm = residual(constraints, &minus, targets).ok_or(ProjectionFailure::NonFinite)?;
            jac.set_column(i, &((rp - rm) / (2.0 * h)));
        }
        let gram = &jac * jac.transpose();
        let y = gram.lu().solve(&r).ok_or(ProjectionFailure::Singular)?;
        let step = jac.transpose() * y;
        if !step.iter().all(|s| s.is_finite()) {
            return Err(ProjectionFailure::Singular);
        }
        for (xi, si) in x.iter_mut().zip(step.iter()) {
            *xi -= si;
        }
    }
    Err(ProjectionFailure::NotConverged { residual: best })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn lands_on_a_sphere_and_a_plane() {
        // |x|^2 = 4 and x_3 = 1: the circle of radius sqrt(3) at height 1.
        let c = |x: &[f64]| vec![x.iter().map(|v| v * v).sum::<f64>(), x[2]];
        let x = project(&c, &[1.0, 0.5, 0.3], &[4.0, 1.0], 1e-14).unwrap();
        assert!((x[0] * x[0] + x[1] * x[1] - 3.0).abs() < 1e-13);
        assert!((x[2] - 1.0).abs() < 1e-14);
        // The minimum-norm steps keep the direction in the plane: (1, 0.5) scaled.
        assert!((x[1] / x[0] - 0.5).abs() < 1e-9);
    }

    #[test]
    fn an_unreachable_level_is_reported() {
        // |x|^2 = -1 has no solution.
        let c = |x: &[f64]| vec![x.iter().map(|v| v * v).sum::<f64>()];
        assert!(project(&c, &[1.0, 2.0], &[-1.0], 1e-14).is_err());
    }
}
