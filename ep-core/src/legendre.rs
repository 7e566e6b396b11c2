//! The run-time inversion of the Legendre map `mu = dl/dxi(xi, a)` for the Lagrangians whose
//! inverse has no closed form (`#[euler_poincare]` emits a call to [`invert`] for them).
//!
//! Newton's method from `xi = 0` alone fails where the Hessian vanishes or `l` is singular at
//! rest (`l = (w1⁴ + w2⁴ + w3⁴)/4`, `l = |w|²/2 + 1/w1`, `l = |w|²/2 + √w1`), although the
//! inverse exists elsewhere. So [`invert`] runs a damped Newton iteration (the step halved until
//! the residual decreases: a descent method for `|dl/dxi - mu|`) from several starts: `xi = 0`,
//! `xi = mu` (the inverse of the quadratic part `|xi|²/2`, right in scale for the usual
//! normalizations), and `xi = mu / |mu|^(2/3)` (right in scale for quartic and stiffer
//! Lagrangians). The first start that converges wins.
//!
//! How a failure surfaces: [`invert`] returns [`Error::LegendreInversion`]. The generated `rhs`,
//! `energy` and `velocity` cannot return a `Result`, so for them the velocity is NaN, which the
//! integrators stop with `Error::NonFiniteState` at the first step that meets it; calling
//! [`invert`] at that state with the system's Legendre map names the cause.

use nalgebra::{SMatrix, SVector};

use crate::Error;
use crate::integrators::lu::Lu;

/// Newton iterations allowed per start.
pub const MAX_ITERATIONS: usize = 100;
/// Step halvings allowed per iteration.
const MAX_HALVINGS: usize = 40;

/// The velocity `xi` with `dl/dxi(xi) = mu` and the Hessian there, from `residual(xi) =
/// (dl/dxi(xi) - mu, d²l/dxi²(xi))`; [`Error::LegendreInversion`] if no start converges.
pub fn invert<const N: usize>(
    mu: &SVector<f64, N>,
    residual: impl Fn(&SVector<f64, N>) -> (SVector<f64, N>, SMatrix<f64, N, N>),
) -> Result<(SVector<f64, N>, SMatrix<f64, N, N>), Error> {
    let norm = mu.amax();
    let starts = [
        SVector::<f64, N>::zeros(),
        *mu,
        if norm > 0.0 {
            mu / norm.powf(2.0 / 3.0)
        } else {
            *mu
        },
    ];
    let mut best = f64::INFINITY;
    for start in starts {
        match damped_newton(start, &residual) {
            Ok(found) => return Ok(found),
            Err(r) => best = best.min(r),
        }
    }
    Err(Error::LegendreInversion { residual: best })
}

/// Damped Newton from `xi`; `Err(best residual)` if it stalls, meets a singular Hessian or a
/// non-finite value, or runs out of iterations.
fn damped_newton<const N: usize>(
    mut xi: SVector<f64, N>,
    residual: &impl Fn(&SVector<f64, N>) -> (SVector<f64, N>, SMatrix<f64, N, N>),
) -> Result<(SVector<f64, N>, SMatrix<f64, N, N>), f64> {
    let (mut r, mut h) = residual(&xi);
    for _ in 0..MAX_ITERATIONS {
        let size = r.amax();
        if !size.is_finite() || !h.iter().all(|v| v.is_finite()) {
            return Err(f64::INFINITY);
        }
        if size == 0.0 {
            return Ok((xi, h));
        }
        let mut lu = Lu::<f64, nalgebra::Const<N>>::empty(nalgebra::Const::<N>);
        if !lu.refactor(|i, j| h[(i, j)]) {
            return Err(size);
        }
        let mut step = r;
        lu.solve_into(&r, &mut step);
        let mut t = 1.0;
        let mut accepted = None;
        for _ in 0..MAX_HALVINGS {
            let candidate = xi - step * t;
            let (rc, hc) = residual(&candidate);
            if rc.iter().all(|v| v.is_finite()) && rc.amax() < size {
                accepted = Some((candidate, rc, hc));
                break;
            }
            t *= 0.5;
        }
        let Some((next, rn, hn)) = accepted else {
            // No decrease along the Newton direction: converged to rounding if the step is
            // negligible, otherwise stalled.
            return if step.amax() <= 8.0 * f64::EPSILON * xi.amax() {
                Ok((xi, h))
            } else {
                Err(size)
            };
        };
        let moved = (next - xi).amax();
        xi = next;
        r = rn;
        h = hn;
        if moved <= 4.0 * f64::EPSILON * xi.amax() {
            return Ok((xi, h));
        }
    }
    Err(r.amax())
}

#[cfg(test)]
mod tests {
    use super::*;

    /// `l = (w1⁴ + w2⁴ + w3⁴)/4`: `mu = w³` componentwise, so `w = cbrt(mu)` (closed form).
    #[test]
    fn quartic_lagrangian_from_a_vanishing_hessian_at_rest() {
        let mu = SVector::<f64, 3>::new(8.0, -0.001, 27.0);
        let (xi, _) = invert(&mu, |xi| {
            let r = xi.map(|w| w * w * w) - mu;
            let h = SMatrix::<f64, 3, 3>::from_diagonal(&xi.map(|w| 3.0 * w * w));
            (r, h)
        })
        .unwrap();
        let expected = mu.map(f64::cbrt);
        assert!(
            (xi - expected).amax() <= 1e-12 * expected.amax(),
            "{xi} vs {expected}"
        );
    }

    /// `mu = w + 1/(2 sqrt w)` has no solution below its minimum 3/4^(1/3) ≈ 1.19: an error, not
    /// a wrong velocity.
    #[test]
    fn no_solution_is_an_error() {
        let mu = SVector::<f64, 1>::new(1.0);
        let out = invert(&mu, |xi| {
            let w = xi[0];
            let r = SVector::<f64, 1>::new(w + 0.5 / w.sqrt() - mu[0]);
            let h = SMatrix::<f64, 1, 1>::new(1.0 - 0.25 * w.powf(-1.5));
            (r, h)
        });
        assert!(
            matches!(out, Err(Error::LegendreInversion { .. })),
            "{out:?}"
        );
    }
}
