//! The driver shared by the adaptive explicit methods ([`dopri5`](super::dopri5),
//! [`dop853`](super::dop853)): the first evaluation and initial step, the step-size floor,
//! the attempt limit, landing on `t_end`, accepting and rejecting, and recording. Each method
//! supplies only its trial step and its controller, as an [`EmbeddedPair`].
//!
//! The last step is clipped to land on `t_end` exactly (a step that would end within 1% of a
//! step short of `t_end` is stretched to it, as in Hairer's codes, so no sliver step is left
//! over). Step-size floor: a step below `10 eps max(|t|, |t0|, |t_end|)` cannot advance time by
//! more than a few ulps, so the run stops with [`Error::StepSizeTooSmall`] (a singularity, or a
//! tolerance the problem cannot meet in double precision). A trial step that is not finite
//! comes back with a NaN error, which every controller rejects with its largest reduction, so
//! an adaptive run reports the floor rather than a non-finite state.

use super::RunConfig;
use super::compensated::Compensated;
use super::controller::{self, Decision, Tolerances};
use super::finite::all_finite;
use super::observer::StepObserver;
use crate::dense::StepPolynomial;
use crate::dim::{DefaultAllocator, Dim, DimAlloc, OVector, VectorFieldOf};
use crate::trajectory::{Recorder, TrajectoryOf};
use crate::{Error, Stats};

/// Where a trial step starts and ends.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Step {
    /// The start time.
    pub(crate) t: f64,
    /// The step size.
    pub(crate) h: f64,
    /// The end time: `t + h`, or `t_end` exactly on the last step.
    pub(crate) t_new: f64,
}

/// One embedded Runge–Kutta pair with its step-size controller.
pub(crate) trait EmbeddedPair<D: Dim>
where
    DefaultAllocator: DimAlloc<D>,
{
    /// The order the initial-step heuristic assumes (`IORD` in Hairer's codes).
    const ORDER: u32;

    /// A trial `step` from `x` at `step.t`, `k1 = f(t, x)`: writes the new state (compensated)
    /// into `x1` and `f(t + h, x1)`, the next step's first stage, into `k_next` (read only when
    /// the step is accepted), and returns the error norm (1 = at tolerance; NaN or infinite
    /// when anything in the step was not finite). Counts its evaluations in `stats`.
    #[allow(clippy::too_many_arguments)]
    fn attempt<F: VectorFieldOf<D> + ?Sized>(
        &mut self,
        field: &F,
        step: Step,
        x: &Compensated<D>,
        k1: &OVector<f64, D>,
        x1: &mut Compensated<D>,
        k_next: &mut OVector<f64, D>,
        stats: &mut Stats,
    ) -> f64;

    /// Accept or reject a step of size `h` with error norm `err`, and the next step size.
    fn decide(&mut self, h: f64, err: f64) -> Decision;

    /// The method's continuous extension over an accepted `step` from `x0` (first stage `k1`)
    /// to `x1` (whose derivative is `k_next`). Called only for the step just accepted, so a
    /// method may reuse that attempt's stages (bit for bit the step's own); a run pays for the
    /// extension only on steps where an event changes sign or when dense output is stored;
    /// counts its evaluations in `stats`.
    #[allow(clippy::too_many_arguments)]
    fn dense<F: VectorFieldOf<D> + ?Sized>(
        &self,
        field: &F,
        step: Step,
        x0: &OVector<f64, D>,
        x1: &OVector<f64, D>,
        k1: &OVector<f64, D>,
        k_next: &OVector<f64, D>,
        stats: &mut Stats,
    ) -> StepPolynomial<D>;
}

/// The tolerances of a run.
pub(crate) fn tolerances<D: Dim>(cfg: &RunConfig<D>) -> Tolerances
where
    DefaultAllocator: DimAlloc<D>,
{
    Tolerances {
        rtol: cfg.rtol,
        atol: cfg.atol,
    }
}

/// Run `pair` over `[t0, t_end]`; `observer` sees every accepted step and may stop the run
/// early (a terminal event).
#[inline(always)]
pub(crate) fn run<P, F, O, D: Dim>(
    mut pair: P,
    field: &F,
    cfg: &RunConfig<D>,
    stats: &mut Stats,
    observer: &mut O,
) -> Result<TrajectoryOf<D>, Error>
where
    P: EmbeddedPair<D>,
    F: VectorFieldOf<D> + ?Sized,
    O: StepObserver<D>,
    DefaultAllocator: DimAlloc<D>,
{
    let mut rec = Recorder::new(
        cfg.method,
        cfg.record_every,
        cfg.max_recorded,
        cfg.t0,
        cfg.x0.clone(),
        None,
    )?;
    let span = cfg.t_end - cfg.t0;
    if span <= 0.0 {
        return Ok(rec.finish(*stats));
    }
    let mut x = Compensated::new(cfg.x0.clone());
    // The trial state and the trial's last stage: buffers swapped with `x` and `k1` when a step
    // is accepted, so that after the swap they hold the step's start (for the observer).
    let mut x_trial = x.clone();
    let mut t = cfg.t0;
    if O::ACTIVE {
        observer.start(t, x.value());
    }
    let mut k1 = cfg.x0.clone();
    field.derivative_into(t, x.value(), &mut k1);
    let mut k_next = k1.clone();
    stats.evaluations += 1;
    if !all_finite(&k1) {
        return Err(Error::NonFiniteState { t, step: 1 });
    }
    let mut h = match cfg.dt {
        Some(dt) => dt.min(span),
        None => controller::initial_step_of_order(
            field,
            t,
            x.value(),
            &k1,
            span,
            tolerances(cfg),
            P::ORDER,
            stats,
        ),
    };
    let floor_base = 10.0 * f64::EPSILON * cfg.t0.abs().max(cfg.t_end.abs());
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
        let t_new = if last { cfg.t_end } else { t + h_try };
        let step = Step { t, h: h_try, t_new };
        let err = pair.attempt(field, step, &x, &k1, &mut x_trial, &mut k_next, stats);
        match pair.decide(h_try, err) {
            Decision::Accept(h_new) => {
                std::mem::swap(&mut x, &mut x_trial);
                std::mem::swap(&mut k1, &mut k_next);
                stats.steps += 1;
                if O::ACTIVE {
                    // After the swap: the step went from (x_trial, k_next) to (x, k1).
                    let (x_prev, k1_prev, x1, k1_new) = (x_trial.value(), &k_next, x.value(), &k1);
                    let p = &pair;
                    let stop = observer.step(t, x_prev, t_new, x1, || {
                        p.dense(field, step, x_prev, x1, k1_prev, k1_new, stats)
                    })?;
                    if let Some((t_stop, x_stop)) = stop {
                        rec.offer(t_stop, &x_stop, true)?;
                        return Ok(rec.finish(*stats));
                    }
                }
                t = t_new;
                rec.offer(t, x.value(), last)?;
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
