//! Step-size control for the adaptive method: the error norm, Hairer's PI controller and his
//! initial-step heuristic (Hairer, Nørsett & Wanner I, sec. II.4, and the DOPRI5 code).

use nalgebra::SVector;

use crate::{Stats, VectorField};

/// `sqrt(mean((err_i / (atol + rtol * max(|x0_i|, |x1_i|)))^2))`: 1 means "exactly at tolerance".
#[inline]
pub(crate) fn error_norm<const N: usize>(
    err: &SVector<f64, N>,
    x0: &SVector<f64, N>,
    x1: &SVector<f64, N>,
    rtol: f64,
    atol: f64,
) -> f64 {
    let mut sum = 0.0;
    for i in 0..N {
        let sk = atol + rtol * x0[i].abs().max(x1[i].abs());
        let q = err[i] / sk;
        sum += q * q;
    }
    (sum / N as f64).sqrt()
}

/// Hairer's PI controller ("Lund stabilization") with DOPRI5's constants.
#[derive(Debug, Clone, Copy)]
pub(crate) struct PiController {
    /// The previous accepted error, `facold` in DOPRI5.
    previous_error: f64,
    /// Set after a rejection: the next accepted step may not grow.
    rejected: bool,
}

/// The stabilization exponent `beta`.
const BETA: f64 = 0.04;
/// `0.2 - 0.75 beta`: the integral exponent for an order-5(4) pair.
const EXPONENT: f64 = 0.2 - 0.75 * BETA;
/// Safety factor.
const SAFETY: f64 = 0.9;
/// The step shrinks at most by 1/5 ...
const MIN_FACTOR: f64 = 0.2;
/// ... and grows at most by 10 per step.
const MAX_FACTOR: f64 = 10.0;

/// What the controller decided about a step.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) enum Decision {
    /// Accept the step; continue with this step size.
    Accept(f64),
    /// Reject the step; retry with this step size.
    Reject(f64),
}

impl PiController {
    pub(crate) fn new() -> Self {
        PiController {
            previous_error: 1e-4,
            rejected: false,
        }
    }

    /// Decide on a step of size `h` with error norm `err` (non-finite errors are rejections
    /// with the largest reduction, so an overflowing trial step is retried smaller).
    #[inline]
    pub(crate) fn decide(&mut self, h: f64, err: f64) -> Decision {
        if !err.is_finite() {
            self.rejected = true;
            return Decision::Reject(h * MIN_FACTOR);
        }
        let fac11 = err.powf(EXPONENT);
        if err <= 1.0 {
            // PI step: the proportional part damps the oscillations of a pure I controller.
            let fac = fac11 / self.previous_error.powf(BETA);
            let fac = (fac / SAFETY).clamp(1.0 / MAX_FACTOR, 1.0 / MIN_FACTOR);
            let mut h_new = h / fac;
            if self.rejected {
                h_new = h_new.min(h);
            }
            self.previous_error = err.max(1e-4);
            self.rejected = false;
            Decision::Accept(h_new)
        } else {
            self.rejected = true;
            Decision::Reject(h / (fac11 / SAFETY).min(1.0 / MIN_FACTOR))
        }
    }
}

/// Relative and absolute tolerance of an adaptive run.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Tolerances {
    pub(crate) rtol: f64,
    pub(crate) atol: f64,
}

/// The order the initial-step heuristic assumes (that of Dopri5's error estimator plus one).
const ORDER: f64 = 5.0;

/// Hairer's initial step size: an explicit Euler step of size `h0 = 0.01 |x0| / |f0|`
/// estimates the second derivative, and `h = (0.01 / max(|f'|, |f|))^(1/order)`, at most
/// `100 h0` and `h_max`. Costs one evaluation (`f0` is given).
pub(crate) fn initial_step<F: VectorField<N> + ?Sized, const N: usize>(
    field: &F,
    t0: f64,
    x0: &SVector<f64, N>,
    f0: &SVector<f64, N>,
    h_max: f64,
    tol: Tolerances,
    stats: &mut Stats,
) -> f64 {
    let sk = |i: usize| tol.atol + tol.rtol * x0[i].abs();
    let mut dnf = 0.0;
    let mut dny = 0.0;
    for i in 0..N {
        dnf += (f0[i] / sk(i)).powi(2);
        dny += (x0[i] / sk(i)).powi(2);
    }
    let mut h = if dnf <= 1e-10 || dny <= 1e-10 {
        1e-6
    } else {
        (dny / dnf).sqrt() * 0.01
    };
    h = h.min(h_max);
    let x1 = x0 + f0 * h;
    let f1 = field.derivative(t0 + h, &x1);
    stats.evaluations += 1;
    let mut der2 = 0.0;
    for i in 0..N {
        der2 += ((f1[i] - f0[i]) / sk(i)).powi(2);
    }
    let der2 = der2.sqrt() / h;
    let der12 = der2.abs().max(dnf.sqrt());
    let h1 = if der12 <= 1e-15 || !der12.is_finite() {
        (h * 1e-3).max(1e-6)
    } else {
        (0.01 / der12).powf(1.0 / ORDER)
    };
    (100.0 * h).min(h1).min(h_max)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn controller_grows_bounded_and_shrinks_on_rejection() {
        let mut c = PiController::new();
        // A tiny error: growth capped at MAX_FACTOR.
        assert_eq!(c.decide(1.0, 1e-20), Decision::Accept(10.0));
        // A huge error: shrink capped at MIN_FACTOR.
        assert_eq!(c.decide(1.0, 1e20), Decision::Reject(0.2));
        // After a rejection the step may not grow.
        match c.decide(0.2, 1e-6) {
            Decision::Accept(h) => assert!(h <= 0.2),
            d => panic!("{d:?}"),
        }
        assert!(matches!(c.decide(1.0, f64::NAN), Decision::Reject(h) if h == 0.2));
    }

    #[test]
    fn error_norm_is_one_at_tolerance() {
        let x = SVector::<f64, 2>::new(1.0, -2.0);
        let err = SVector::<f64, 2>::new(1e-6 + 1e-6 * 1.0, 1e-6 + 1e-6 * 2.0);
        assert!((error_norm(&err, &x, &x, 1e-6, 1e-6) - 1.0).abs() < 1e-12);
    }
}
