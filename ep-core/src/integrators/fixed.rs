//! The fixed-step driver shared by RK4 and the Gauss–Legendre methods.
//!
//! Time grid: `n` steps, `t_k = t0 + k*h` computed by multiplication (no accumulated sum, so the
//! grid does not drift), and the last step shortened so that it lands on `t_end` exactly and
//! never overshoots it. When `(t_end - t0)/h` is within `1e-10` (relative) of an integer, that
//! integer is the step count, so `t_end = 100, h = 0.1` takes 1000 full steps rather than 1000
//! steps and a sliver.

use super::compensated::Compensated;
use super::observer::StepObserver;
use super::{FixedStepper, RunConfig};
use crate::dim::{DefaultAllocator, Dim, DimAlloc, VectorFieldOf};
use crate::trajectory::{Recorder, TrajectoryOf};
use crate::{Error, Stats};

/// Relative distance from an integer within which `(t_end - t0)/h` counts as that integer.
const SNAP: f64 = 1e-10;

/// The number of steps of size (at most) `h` from `t0` to `t_end`, or `TooManySteps`.
pub(crate) fn step_count(t0: f64, t_end: f64, h: f64, max_steps: usize) -> Result<usize, Error> {
    if t_end <= t0 {
        return Ok(0);
    }
    let ratio = (t_end - t0) / h;
    // Checked in floating point first, so a huge ratio cannot saturate the cast below.
    if ratio.is_nan() || ratio > max_steps as f64 + 1.0 {
        return Err(Error::TooManySteps { t: t0, max_steps });
    }
    let nearest = ratio.round();
    // Capped at a quarter step so that a snapped count can never put t_{n-1} past t_end.
    let snap = (SNAP * ratio.max(1.0)).min(0.25);
    let n = if (ratio - nearest).abs() <= snap {
        nearest
    } else {
        ratio.ceil()
    };
    let n = (n as usize).max(1);
    if n > max_steps {
        return Err(Error::TooManySteps { t: t0, max_steps });
    }
    Ok(n)
}

/// Run a fixed-step method over `[t0, t_end]` and record the trajectory; `observer` sees every
/// step and may stop the run early (a terminal event).
pub(crate) fn run<F, S, O, D: Dim>(
    field: &F,
    stepper: &mut S,
    cfg: &RunConfig<D>,
    h: f64,
    stats: &mut Stats,
    observer: &mut O,
) -> Result<TrajectoryOf<D>, Error>
where
    F: VectorFieldOf<D> + ?Sized,
    S: FixedStepper<D>,
    O: StepObserver<D>,
    DefaultAllocator: DimAlloc<D>,
{
    let n = step_count(cfg.t0, cfg.t_end, h, cfg.max_steps)?;
    let mut rec = Recorder::new(
        cfg.method,
        cfg.record_every,
        cfg.max_recorded,
        cfg.t0,
        cfg.x0.clone(),
        Some(n),
    )?;
    let mut x = Compensated::new(cfg.x0.clone());
    // The step's increment, and the state before it (for the observer): buffers for the run.
    let mut increment = cfg.x0.clone();
    let mut x_prev = cfg.x0.clone();
    let mut t = cfg.t0;
    if O::ACTIVE {
        observer.start(t, x.value());
    }
    for k in 1..=n {
        let last = k == n;
        let (t_next, hk) = if last {
            (cfg.t_end, cfg.t_end - t)
        } else {
            (cfg.t0 + k as f64 * h, h)
        };
        if O::ACTIVE {
            x_prev.copy_from(x.value());
        }
        stepper.step(field, t, hk, x.value(), k, stats, &mut increment)?;
        x.add(&increment);
        if !x.is_finite() {
            return Err(Error::NonFiniteState { t, step: k });
        }
        stats.steps = k;
        if O::ACTIVE {
            let x1 = x.value();
            let s: &S = stepper;
            let stop = observer.step(t, &x_prev, t_next, x1, || {
                s.dense(field, t, hk, &x_prev, x1, stats)
            })?;
            if let Some((t_stop, x_stop)) = stop {
                rec.offer(t_stop, &x_stop, true)?;
                return Ok(rec.finish(*stats));
            }
        }
        rec.offer(t_next, x.value(), last)?;
        t = t_next;
    }
    Ok(rec.finish(*stats))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn counts_snap_to_integers_and_round_up_otherwise() {
        assert_eq!(step_count(0.0, 100.0, 0.1, usize::MAX), Ok(1000));
        assert_eq!(step_count(0.0, 1.0, 0.3, usize::MAX), Ok(4));
        assert_eq!(step_count(0.0, 0.05, 0.1, usize::MAX), Ok(1));
        assert_eq!(step_count(2.0, 2.0, 0.1, usize::MAX), Ok(0));
        assert_eq!(step_count(0.0, 1e-12, 0.1, usize::MAX), Ok(1));
        assert!(matches!(
            step_count(0.0, 1.0, 1e-300, 1000),
            Err(Error::TooManySteps { .. })
        ));
        assert!(matches!(
            step_count(0.0, 1.0, 1e-3, 999),
            Err(Error::TooManySteps { .. })
        ));
        assert_eq!(step_count(0.0, 1.0, 1e-3, 1000), Ok(1000));
    }
}
