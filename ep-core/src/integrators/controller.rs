//! Step-size control for the adaptive methods: the error norm, Hairer's PI controller (Dopri5),
//! his I controller of DOP853, and his initial-step heuristic (Hairer, Nørsett & Wanner I,
//! sec. II.4, and the DOPRI5 and DOP853 codes).

use crate::Stats;
use crate::dim::{DefaultAllocator, Dim, DimAlloc, OVector, VectorFieldOf};

/// `sqrt(mean((err_i / (atol + rtol * max(|x0_i|, |x1_i|)))^2))`: 1 means "exactly at tolerance".
#[inline]
pub(crate) fn error_norm<D: Dim>(
    err: &OVector<f64, D>,
    x0: &OVector<f64, D>,
    x1: &OVector<f64, D>,
    rtol: f64,
    atol: f64,
) -> f64
where
    DefaultAllocator: DimAlloc<D>,
{
    let n = x0.nrows();
    let mut sum = 0.0;
    for i in 0..n {
        let sk = atol + rtol * x0[i].abs().max(x1[i].abs());
        let q = err[i] / sk;
        sum += q * q;
    }
    (sum / n as f64).sqrt()
}

/// Hairer's PI controller ("Lund stabilization") with DOPRI5's constants: an accepted step
/// continues with
///
/// `h_new = h / clamp(err^EXPONENT / facold^BETA / SAFETY, 1 / MAX_FACTOR, 1 / MIN_FACTOR)`
///
/// (`SAFETY = 0.9`, `facold = max(previous accepted error, 1e-4)`, no growth right after a
/// rejection), a rejected one is retried with `h / min(err^EXPONENT / SAFETY, 1 / MIN_FACTOR)`.
///
/// Evaluated in logarithms, as `h * clamp(exp(ln SAFETY + BETA ln facold - EXPONENT ln err),
/// MIN_FACTOR, MAX_FACTOR)`, with the first two terms carried from the previous accepted step:
/// one `ln` and one `exp` instead of two `powf`, and a multiplication instead of two divisions.
/// The decision is on the critical path of the run (every stage of the next step waits for its
/// `h`), and this form is equal to DOPRI5's to a few ulps (see the tests).
#[derive(Debug, Clone, Copy)]
pub(crate) struct PiController {
    /// `ln SAFETY + BETA ln facold`, with `facold` the previous accepted error, at least 1e-4.
    log_bias: f64,
    /// Set after a rejection: the next accepted step may not grow.
    rejected: bool,
}

/// The stabilization exponent `beta`.
const BETA: f64 = 0.04;
/// `0.2 - 0.75 beta`: the integral exponent for an order-5(4) pair.
const EXPONENT: f64 = 0.2 - 0.75 * BETA;
/// `ln SAFETY`, the logarithm of DOPRI5's safety factor 0.9, correctly rounded (40-digit mpmath;
/// equal to `0.9f64.ln()`, tested: `f64::ln` is not `const`).
const LN_SAFETY: f64 = -0.10536051565782628;
/// `ln 1e-4`, the logarithm of the floor of `facold` (also its initial value in DOPRI5),
/// correctly rounded (40-digit mpmath; equal to `1e-4f64.ln()`, tested).
const LN_ERROR_FLOOR: f64 = -9.210340371976182;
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
            log_bias: LN_SAFETY + BETA * LN_ERROR_FLOOR,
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
        // -inf for a zero error: the factor is then +inf, clamped to MAX_FACTOR.
        let ln_err = err.ln();
        if err <= 1.0 {
            // PI step: the proportional part damps the oscillations of a pure I controller.
            let mut factor = (self.log_bias - EXPONENT * ln_err)
                .exp()
                .clamp(MIN_FACTOR, MAX_FACTOR);
            if self.rejected {
                factor = factor.min(1.0);
            }
            self.log_bias = LN_SAFETY + BETA * ln_err.max(LN_ERROR_FLOOR);
            self.rejected = false;
            Decision::Accept(h * factor)
        } else {
            self.rejected = true;
            let factor = (LN_SAFETY - EXPONENT * ln_err).exp().max(MIN_FACTOR);
            Decision::Reject(h * factor)
        }
    }
}

/// Hairer's step-size controller of DOP853, with its default constants (`safe = 0.9`,
/// `fac1 = 0.333`, `fac2 = 6`, `beta = 0`): `h_new = h / clamp(err^(1/8) / 0.9, 1/6, 1/0.333)`,
/// and no growth on the step right after a rejection.
///
/// Chosen over SciPy's `DOP853` controller (safety 0.9, factors 0.2 and 10, the same exponent
/// -1/8) because it is the reference code's, tuned by the method's authors with this estimator.
/// The two decide alike in practice: on the heavy top over t = 100 at rtol 1e-10 they take
/// 521 steps and 82 rejections against 520 and 76, with errors 1.3e-7 and 1.5e-7 at t = 100. With `beta = 0` (no PI
/// stabilization; Hairer's default for DOP853) the factor needs `err^(1/8)` only, which is
/// three square roots instead of a `powf`, and no previous error is carried.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Dop853Controller {
    /// Set after a rejection: the next accepted step may not grow.
    rejected: bool,
}

/// DOP853's safety factor `safe`.
const DOP853_SAFETY: f64 = 0.9;
/// `1 / fac1`: the step shrinks at most to `fac1 = 0.333` of itself ...
const DOP853_MAX_SHRINK: f64 = 1.0 / 0.333;
/// ... `1 / fac2`: and grows at most by `fac2 = 6` per step.
const DOP853_MAX_GROWTH: f64 = 1.0 / 6.0;

impl Dop853Controller {
    pub(crate) fn new() -> Self {
        Dop853Controller { rejected: false }
    }

    /// Decide on a step of size `h` with error norm `err` (non-finite errors are rejections
    /// with the largest reduction, so an overflowing trial step is retried smaller).
    #[inline]
    pub(crate) fn decide(&mut self, h: f64, err: f64) -> Decision {
        if !err.is_finite() {
            self.rejected = true;
            return Decision::Reject(h / DOP853_MAX_SHRINK);
        }
        // err^(1/8), correctly rounded roots: within 2 ulps of `err.powf(0.125)`.
        let fac11 = err.sqrt().sqrt().sqrt();
        if err <= 1.0 {
            let fac = (fac11 / DOP853_SAFETY).clamp(DOP853_MAX_GROWTH, DOP853_MAX_SHRINK);
            let mut h_new = h / fac;
            if self.rejected {
                h_new = h_new.min(h);
            }
            self.rejected = false;
            Decision::Accept(h_new)
        } else {
            self.rejected = true;
            Decision::Reject(h / (fac11 / DOP853_SAFETY).min(DOP853_MAX_SHRINK))
        }
    }
}

/// Relative and absolute tolerance of an adaptive run.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Tolerances {
    pub(crate) rtol: f64,
    pub(crate) atol: f64,
}

/// Hairer's initial step size (`HINIT` of DOPRI5 and DOP853): an explicit Euler step of size
/// `h0 = 0.01 |x0| / |f0|` estimates the second derivative, and
/// `h = (0.01 / max(|f'|, |f|))^(1/order)`, at most `100 h0` and `h_max`. `order` is the
/// exponent the local error is assumed to scale with (`IORD`: 5 in DOPRI5, 8 in DOP853). Costs
/// one evaluation (`f0` is given).
#[allow(clippy::too_many_arguments)]
pub(crate) fn initial_step_of_order<F: VectorFieldOf<D> + ?Sized, D: Dim>(
    field: &F,
    t0: f64,
    x0: &OVector<f64, D>,
    f0: &OVector<f64, D>,
    h_max: f64,
    tol: Tolerances,
    order: u32,
    stats: &mut Stats,
) -> f64
where
    DefaultAllocator: DimAlloc<D>,
{
    let n = x0.nrows();
    let sk = |i: usize| tol.atol + tol.rtol * x0[i].abs();
    let mut dnf = 0.0;
    let mut dny = 0.0;
    for i in 0..n {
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
    let mut f1 = x1.clone();
    field.derivative_into(t0 + h, &x1, &mut f1);
    stats.evaluations += 1;
    let mut der2 = 0.0;
    for i in 0..n {
        der2 += ((f1[i] - f0[i]) / sk(i)).powi(2);
    }
    let der2 = der2.sqrt() / h;
    let der12 = der2.abs().max(dnf.sqrt());
    let h1 = if der12 <= 1e-15 || !der12.is_finite() {
        (h * 1e-3).max(1e-6)
    } else {
        (0.01 / der12).powf(1.0 / f64::from(order))
    };
    (100.0 * h).min(h1).min(h_max)
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::SVector;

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

    /// DOPRI5's safety factor `safe` ...
    const SAFETY: f64 = 0.9;
    /// ... and its floor and initial value of `facold`.
    const ERROR_FLOOR: f64 = 1e-4;

    /// DOPRI5's step-size formula as written in `dopri5.f` (two `powf`, divisions), the
    /// reference for the logarithmic form.
    struct Dopri5Reference {
        facold: f64,
        rejected: bool,
    }

    impl Dopri5Reference {
        fn decide(&mut self, h: f64, err: f64) -> Decision {
            let fac11 = err.powf(EXPONENT);
            if err <= 1.0 {
                let fac = fac11 / self.facold.powf(BETA);
                let fac = (fac / SAFETY).clamp(1.0 / MAX_FACTOR, 1.0 / MIN_FACTOR);
                let mut h_new = h / fac;
                if self.rejected {
                    h_new = h_new.min(h);
                }
                self.facold = err.max(ERROR_FLOOR);
                self.rejected = false;
                Decision::Accept(h_new)
            } else {
                self.rejected = true;
                Decision::Reject(h / (fac11 / SAFETY).min(1.0 / MIN_FACTOR))
            }
        }
    }

    #[test]
    fn logarithmic_constants_are_the_logarithms() {
        assert_eq!(LN_SAFETY, SAFETY.ln());
        assert_eq!(LN_ERROR_FLOOR, ERROR_FLOOR.ln());
    }

    /// A sequence of errors over 24 decades, accepted and rejected in every order (each error
    /// also serves as the next `facold`): the logarithmic form agrees with `dopri5.f`'s to 8
    /// ulps, clamped or not, with the same accept/reject decisions.
    #[test]
    fn controller_equals_the_powf_formula_to_a_few_ulps() {
        let mut c = PiController::new();
        let mut r = Dopri5Reference {
            facold: ERROR_FLOOR,
            rejected: false,
        };
        let mut worst = 0.0f64;
        // A deterministic scramble of 10^-20 .. 10^4.
        let mut u = 0.5f64;
        for k in 0..20_000 {
            u = (u * 9301.0 + 0.49297).fract();
            let err = if k % 97 == 0 {
                0.0
            } else {
                10f64.powf(-20.0 + 24.0 * u)
            };
            let h = 0.01 + u;
            let (a, b) = (c.decide(h, err), r.decide(h, err));
            let (ha, hb) = match (a, b) {
                (Decision::Accept(x), Decision::Accept(y))
                | (Decision::Reject(x), Decision::Reject(y)) => (x, y),
                _ => panic!("err {err:e}: {a:?} against {b:?}"),
            };
            worst = worst.max((ha - hb).abs() / (hb * f64::EPSILON));
        }
        println!("largest difference: {worst:.1} ulps");
        assert!(worst <= 8.0, "{worst} ulps");
    }

    #[test]
    fn dop853_controller_follows_dop853_f() {
        let mut c = Dop853Controller::new();
        // A tiny error: growth capped at fac2 = 6.
        assert_eq!(c.decide(1.0, 1e-20), Decision::Accept(6.0));
        // err = 0.9^8 is exactly where the factor is 1: the step is kept.
        match c.decide(1.0, 0.9f64.powi(8)) {
            Decision::Accept(h) => assert!((h - 1.0).abs() < 1e-15, "{h}"),
            d => panic!("{d:?}"),
        }
        // Error 2^8: the factor is 2 / 0.9, the step shrinks to 0.45.
        match c.decide(1.0, 256.0) {
            Decision::Reject(h) => assert!((h - 0.45).abs() < 1e-15, "{h}"),
            d => panic!("{d:?}"),
        }
        // A huge error: shrink capped at fac1 = 0.333.
        assert!(matches!(c.decide(1.0, 1e20), Decision::Reject(h) if (h - 0.333).abs() < 1e-15));
        // After a rejection the step may not grow, then it may again.
        assert_eq!(c.decide(0.2, 1e-12), Decision::Accept(0.2));
        assert!(matches!(c.decide(0.2, 1e-12), Decision::Accept(h) if h > 0.2));
        assert!(
            matches!(c.decide(1.0, f64::NAN), Decision::Reject(h) if (h - 0.333).abs() < 1e-15)
        );
    }

    #[test]
    fn error_norm_is_one_at_tolerance() {
        let x = SVector::<f64, 2>::new(1.0, -2.0);
        let err = SVector::<f64, 2>::new(1e-6 + 1e-6 * 1.0, 1e-6 + 1e-6 * 2.0);
        assert!((error_norm(&err, &x, &x, 1e-6, 1e-6) - 1.0).abs() < 1e-12);
    }
}
