//! Dormand–Prince 5(4), adaptive, as in Hairer's DOPRI5: 7 stages with FSAL (the last stage of
//! an accepted step is the first of the next, so a step costs 6 evaluations), local
//! extrapolation (the 5th-order solution is propagated, the embedded 4th-order one only
//! estimates the error), and the PI controller of [`controller`](super::controller).
//!
//! The last step is clipped to land on `t_end` exactly (a step that would end within 1% of a
//! step short of `t_end` is stretched to it, as in DOPRI5, so no sliver step is left over).
//!
//! Step-size floor: a step below `10 eps max(|t|, |t_end|)` cannot advance time by more than a
//! few ulps, so the run stops with [`Error::StepSizeTooSmall`] (a singularity, or a tolerance
//! the problem cannot meet in double precision). A trial step whose state overflows is rejected
//! and retried smaller, so an adaptive run reports the floor rather than a non-finite state.

use nalgebra::SVector;

use super::compensated::Compensated;
use super::controller::{self, Decision, PiController, Tolerances};
use super::fixed::all_finite;
use super::RunConfig;
use crate::trajectory::Recorder;
use crate::{Error, Stats, Trajectory, VectorField};

// Butcher tableau (Dormand & Prince 1980; Hairer, Nørsett & Wanner I, Table II.5.2).
const C2: f64 = 1.0 / 5.0;
const C3: f64 = 3.0 / 10.0;
const C4: f64 = 4.0 / 5.0;
const C5: f64 = 8.0 / 9.0;
const A21: f64 = 1.0 / 5.0;
const A31: f64 = 3.0 / 40.0;
const A32: f64 = 9.0 / 40.0;
const A41: f64 = 44.0 / 45.0;
const A42: f64 = -56.0 / 15.0;
const A43: f64 = 32.0 / 9.0;
const A51: f64 = 19372.0 / 6561.0;
const A52: f64 = -25360.0 / 2187.0;
const A53: f64 = 64448.0 / 6561.0;
const A54: f64 = -212.0 / 729.0;
const A61: f64 = 9017.0 / 3168.0;
const A62: f64 = -355.0 / 33.0;
const A63: f64 = 46732.0 / 5247.0;
const A64: f64 = 49.0 / 176.0;
const A65: f64 = -5103.0 / 18656.0;
// 5th-order weights (= the 7th stage's row, which makes FSAL work).
const B1: f64 = 35.0 / 384.0;
const B3: f64 = 500.0 / 1113.0;
const B4: f64 = 125.0 / 192.0;
const B5: f64 = -2187.0 / 6784.0;
const B6: f64 = 11.0 / 84.0;
// Error weights: 5th- minus 4th-order weights.
const E1: f64 = 71.0 / 57600.0;
const E3: f64 = -71.0 / 16695.0;
const E4: f64 = 71.0 / 1920.0;
const E5: f64 = -17253.0 / 339200.0;
const E6: f64 = 22.0 / 525.0;
const E7: f64 = -1.0 / 40.0;

/// One trial step: the new state (compensated), the last stage `f(t + h, x1)` and the error
/// vector.
struct Trial<const N: usize> {
    x1: Compensated<N>,
    k7: SVector<f64, N>,
    err: SVector<f64, N>,
}

#[inline(always)]
fn trial<F: VectorField<N> + ?Sized, const N: usize>(
    field: &F,
    t: f64,
    h: f64,
    x: &Compensated<N>,
    k1: &SVector<f64, N>,
) -> Trial<N> {
    let x0 = x.value();
    let k2 = field.derivative(t + C2 * h, &(x0 + k1 * (h * A21)));
    let k3 = field.derivative(t + C3 * h, &(x0 + (k1 * A31 + k2 * A32) * h));
    let k4 = field.derivative(t + C4 * h, &(x0 + (k1 * A41 + k2 * A42 + k3 * A43) * h));
    let k5 = field.derivative(
        t + C5 * h,
        &(x0 + (k1 * A51 + k2 * A52 + k3 * A53 + k4 * A54) * h),
    );
    let k6 = field.derivative(
        t + h,
        &(x0 + (k1 * A61 + k2 * A62 + k3 * A63 + k4 * A64 + k5 * A65) * h),
    );
    let increment = (k1 * B1 + k3 * B3 + k4 * B4 + k5 * B5 + k6 * B6) * h;
    let mut x1 = *x;
    x1.add(&increment);
    let k7 = field.derivative(t + h, x1.value());
    let err = (k1 * E1 + k3 * E3 + k4 * E4 + k5 * E5 + k6 * E6 + k7 * E7) * h;
    Trial { x1, k7, err }
}

/// Run Dopri5 over `[t0, t_end]`.
pub(crate) fn run<F: VectorField<N> + ?Sized, const N: usize>(
    field: &F,
    cfg: &RunConfig<N>,
    stats: &mut Stats,
) -> Result<Trajectory<N>, Error> {
    let tol = Tolerances {
        rtol: cfg.rtol,
        atol: cfg.atol,
    };
    let mut rec = Recorder::new(cfg.method, cfg.record_every, cfg.t0, cfg.x0, None);
    let span = cfg.t_end - cfg.t0;
    if span <= 0.0 {
        return Ok(rec.finish(*stats));
    }
    let mut x = Compensated::new(cfg.x0);
    let mut t = cfg.t0;
    let mut k1 = field.derivative(t, x.value());
    stats.evaluations += 1;
    if !all_finite(&k1) {
        return Err(Error::NonFiniteState { t, step: 1 });
    }
    let mut h = match cfg.dt {
        Some(dt) => dt.min(span),
        None => controller::initial_step(field, t, x.value(), &k1, span, tol, stats),
    };
    let floor_base = 10.0 * f64::EPSILON * cfg.t0.abs().max(cfg.t_end.abs());
    let mut controller = PiController::new();
    let mut attempts = 0usize;
    loop {
        let min = floor_base
            .max(10.0 * f64::EPSILON * t.abs())
            .max(f64::MIN_POSITIVE);
        if h.is_nan() || h < min {
            return Err(Error::StepSizeTooSmall { t, h, min });
        }
        if attempts >= cfg.max_steps {
            return Err(Error::TooManySteps {
                t,
                max_steps: cfg.max_steps,
            });
        }
        attempts += 1;
        // Stretch or clip the step to land on t_end exactly.
        let last = t + 1.01 * h >= cfg.t_end;
        let h_try = if last { cfg.t_end - t } else { h };
        let tr = trial(field, t, h_try, &x, &k1);
        stats.evaluations += 6;
        let err = controller::error_norm(&tr.err, x.value(), tr.x1.value(), tol.rtol, tol.atol);
        let finite = err.is_finite() && tr.x1.is_finite() && all_finite(&tr.k7);
        match controller.decide(h_try, if finite { err } else { f64::NAN }) {
            Decision::Accept(h_new) => {
                x = tr.x1;
                k1 = tr.k7;
                stats.steps += 1;
                let step = stats.steps;
                if !x.is_finite() {
                    return Err(Error::NonFiniteState { t, step });
                }
                t = if last { cfg.t_end } else { t + h_try };
                rec.offer(t, x.value(), last);
                if last {
                    return Ok(rec.finish(*stats));
                }
                h = h_new.min(span);
            }
            Decision::Reject(h_new) => {
                stats.rejections += 1;
                h = h_new;
            }
        }
    }
}
