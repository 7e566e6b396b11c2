//! Integrating a system as its [`RunSettings`] say, in one place for every system: the method,
//! step, tolerances and recording stride handed to [`Simulation`], the budgets a run must fit
//! before it starts, and the progress display.
//!
//! # Budgets
//!
//! Every run has bounded time and memory, decided before it starts where that is possible:
//!
//! - **steps**: at most `--max-steps` (by default the system's
//!   [`default_max_steps`](crate::interface::CliSystem::default_max_steps), about ten seconds of
//!   work). A fixed-step run needs
//!   `t_end / dt` steps, known in advance: more is refused before the run. An adaptive run's
//!   count is not known; ep-core stops it with [`Error::TooManySteps`] at the budget.
//! - **recorded states**: at most [`MAX_RECORDED`]. A fixed-step run records
//!   `t_end / dt / record-every`; an adaptive one at most `max-steps / record-every`; either
//!   beyond the budget is refused before the run, naming `--record-every`.
//! - **tolerances**: an adaptive method cannot deliver a relative accuracy below
//!   [`MIN_RTOL`] in double precision; asking for it would only exhaust the step budget.

use crate::errors::CliError;
use crate::interface::{RunSettings, SensitivityResult};
use crate::numbers::short;
use crate::progress::{Progress, Tracked};
use crate::run_plan::{RunPlan, WATCH_EVENT};
use ep_core::nalgebra::{SMatrix, SVector};
use ep_core::{Direction, Error, Event, ParamJacobian, Simulation, Trajectory, VectorField};

/// The most states a run may record (about 1 GB for a state of size 6 with its diagnostics);
/// beyond it the run is refused before it starts, asking for `--record-every`.
pub const MAX_RECORDED: f64 = 2e7;

/// The smallest relative tolerance an adaptive method is given: 10 machine epsilons, the limit
/// Hairer's DOPRI5 and DOP853 codes enforce (`rtol > 10 uround`), below which the error
/// estimate is round-off and the step size collapses.
pub const MIN_RTOL: f64 = 10.0 * f64::EPSILON;

/// Extra panels that need every step (the reconstruction of a top's attitude, the unwrapped
/// spin phase) are skipped or thinned for runs longer than this, with a note.
pub const MAX_STEPS_FOR_PANELS: f64 = 5e6;

/// The number of steps a fixed-step run takes (`t_end / dt`, the system's `default_dt` unless
/// `--dt` is given); 0 for an adaptive method, whose count is not known in advance.
pub fn fixed_steps(st: &RunSettings, default_dt: f64) -> f64 {
    if st.method.is_adaptive() {
        0.0
    } else {
        (st.t_end / st.dt.unwrap_or(default_dt)).ceil()
    }
}

/// Check the run against its step budget before it starts: `steps` (from [`fixed_steps`]; 0
/// for an adaptive method) against `--max-steps`, and an adaptive method's `rtol` against
/// [`MIN_RTOL`]. The refusal names the setting to change.
pub fn check_steps(steps: f64, st: &RunSettings) -> Result<(), CliError> {
    if st.method.is_adaptive() {
        if st.rtol < MIN_RTOL {
            return Err(CliError::usage(format!(
                "--rtol {} is below what double precision can deliver: rtol must be at least {MIN_RTOL:.1e} (10 machine epsilons)",
                short(st.rtol)
            )));
        }
    } else if steps > st.max_steps as f64 {
        let steps = if steps.is_finite() {
            format!("{steps:.3e}")
        } else {
            "more than 1e308".to_string()
        };
        return Err(CliError::usage(format!(
            "the run would take {steps} steps (t_end / dt), more than --max-steps {}; raise --max-steps, raise --dt or shorten --t-end",
            st.max_steps
        )));
    }
    Ok(())
}

/// Refuse, before it starts, a run that would record more than [`MAX_RECORDED`] states when it
/// keeps every `record`-th step: `steps / record` for a fixed-step run, up to
/// `max-steps / record` for an adaptive one.
pub fn check_recording(steps: f64, st: &RunSettings, record: usize) -> Result<(), CliError> {
    let record = record.max(1) as f64;
    if st.method.is_adaptive() {
        let most = st.max_steps as f64 / record;
        if most > MAX_RECORDED {
            return Err(CliError::usage(format!(
                "an adaptive run may record up to --max-steps / record-every = {most:.3e} states, more than the budget of {MAX_RECORDED:e}; raise --record-every or lower --max-steps"
            )));
        }
    } else if steps / record > MAX_RECORDED {
        return Err(CliError::usage(format!(
            "the run would record {steps:.3e} states (t_end / dt / record-every); raise --record-every or --dt"
        )));
    }
    Ok(())
}

/// An integration failure as the command line reports it: a step budget that ran out names
/// `--max-steps` (and what else would help); everything else is ep-core's message.
fn run_error(e: Error) -> CliError {
    match e {
        Error::TooManySteps { .. } => CliError::numerical(format!(
            "{e}; raise --max-steps, loosen --rtol/--atol or shorten --t-end"
        )),
        // ep-core's own recording budget (256 MiB of states by default, whatever N is): the
        // command line's way to keep fewer states is `--record-every`.
        Error::RecordingBudgetExceeded { .. } => CliError::usage(format!(
            "{e}; on the command line: raise --record-every, or shorten --t-end"
        )),
        other => CliError::from(other),
    }
}

/// What a run asks of a [`Simulation`] besides its field and initial state.
#[derive(Debug, Clone, Copy)]
struct Setup<'a> {
    st: &'a RunSettings,
    dt: Option<f64>,
    record_every: usize,
    newton_tolerance: Option<f64>,
}

impl Setup<'_> {
    /// `sim` with the method, end time, tolerances, step and recording stride of this run.
    fn apply<'f, F: VectorField<N> + ?Sized, const N: usize>(
        &self,
        sim: Simulation<'f, F, N>,
    ) -> Simulation<'f, F, N> {
        let mut sim = sim
            .method(self.st.method)
            .t_end(self.st.t_end)
            .tolerance(self.st.rtol, self.st.atol)
            .record_every(self.record_every)
            .max_steps(self.st.max_steps);
        // The recording budget is ep-core's default (`Simulation::max_recorded`, 256 MiB of
        // states), on top of `check_recording`'s refusal before the run.
        if let Some(dt) = self.dt {
            sim = sim.dt(dt);
        }
        if let Some(tol) = self.newton_tolerance {
            sim = sim.newton_tolerance(tol);
        }
        sim
    }
}

/// Integrate `field` from `x0` over `[0, st.t_end]`, keeping every `record_every`-th step,
/// with `default_dt` for a fixed-step method without `--dt` and `newton_tolerance` for the
/// implicit methods when the system needs its own; through the progress display when there is
/// one.
pub fn integrate<F: VectorField<N>, const N: usize>(
    field: &F,
    x0: SVector<f64, N>,
    st: &RunSettings,
    default_dt: f64,
    record_every: usize,
    newton_tolerance: Option<f64>,
) -> Result<Trajectory<N>, CliError> {
    let setup = Setup {
        st,
        dt: st.dt.or((!st.method.is_adaptive()).then_some(default_dt)),
        record_every,
        newton_tolerance,
    };
    if let Some(display) = st.progress {
        let progress = Progress::new(0.0, st.t_end, Some(display));
        let tracked = Tracked::new(field, &progress);
        let result = setup.apply(Simulation::new(&tracked, x0)).run();
        progress.finish();
        result.map_err(run_error)
    } else {
        setup
            .apply(Simulation::new(field, x0))
            .run()
            .map_err(run_error)
    }
}

/// [`integrate`] with what `plan` asks besides (see [`crate::run_plan`]): its events located
/// (each [`ep_core::Event`] of this state size calling the plan's slice function), every
/// step's interpolant kept when it asks for dense output, and its watcher as one more
/// terminal event whose function is `-1` while the watcher says go on and `+1` once it says
/// stop, so the run ends within the step where the watcher first refused. Observing a run
/// does not change its steps: the states are those of the plain run, bit for bit.
pub fn integrate_planned<F: VectorField<N>, const N: usize>(
    field: &F,
    x0: SVector<f64, N>,
    st: &RunSettings,
    default_dt: f64,
    record_every: usize,
    newton_tolerance: Option<f64>,
    plan: &RunPlan<'_>,
) -> Result<Trajectory<N>, CliError> {
    if plan.is_plain() {
        return integrate(field, x0, st, default_dt, record_every, newton_tolerance);
    }
    let setup = Setup {
        st,
        dt: st.dt.or((!st.method.is_adaptive()).then_some(default_dt)),
        record_every,
        newton_tolerance,
    };
    if let Some(display) = st.progress {
        let progress = Progress::new(0.0, st.t_end, Some(display));
        let tracked = Tracked::new(field, &progress);
        let result = run_planned(setup.apply(Simulation::new(&tracked, x0)), plan);
        progress.finish();
        result.map_err(run_error)
    } else {
        run_planned(setup.apply(Simulation::new(field, x0)), plan).map_err(run_error)
    }
}

/// `sim` run with `plan`'s events, dense output and watcher.
fn run_planned<F: VectorField<N> + ?Sized, const N: usize>(
    sim: Simulation<'_, F, N>,
    plan: &RunPlan<'_>,
) -> Result<Trajectory<N>, Error> {
    let sim = sim.dense_output(plan.dense);
    let mut events: Vec<Event<'_, N>> = plan
        .events
        .iter()
        .map(|e| {
            let event = Event::new(e.name, move |t, x: &SVector<f64, N>| (e.g)(t, x.as_slice()));
            let event = match e.direction {
                Direction::Rising => event.rising(),
                Direction::Falling => event.falling(),
                Direction::Both => event,
            };
            if e.terminal {
                event.terminal()
            } else {
                event
            }
        })
        .collect();
    if let Some(watch) = plan.watch {
        let stop = move |t: f64, _: &SVector<f64, N>| if watch(t) { -1.0 } else { 1.0 };
        events.push(Event::new(WATCH_EVENT, stop).rising().terminal());
    }
    let mut events = events.into_iter();
    match events.next() {
        None => sim.run(),
        Some(first) => events.fold(sim.event(first), |s, e| s.event(e)).run(),
    }
}

/// Rows of a matrix.
fn rows<const R: usize, const C: usize>(m: &SMatrix<f64, R, C>) -> Vec<Vec<f64>> {
    (0..R)
        .map(|r| (0..C).map(|c| m[(r, c)]).collect())
        .collect()
}

/// Integrate `system` from `x0` with `dx/dx0` and `dx/dp` carried along
/// (`Simulation::run_with_param_sensitivity`), `default_dt` for a fixed-step method without
/// `--dt`. Only the final state is kept.
pub fn sensitivity_of<S, const N: usize, const P: usize>(
    system: &S,
    x0: SVector<f64, N>,
    st: &RunSettings,
    default_dt: f64,
) -> Result<SensitivityResult, CliError>
where
    S: VectorField<N> + ParamJacobian<N, P>,
{
    let setup = Setup {
        st,
        dt: st.dt.or((!st.method.is_adaptive()).then_some(default_dt)),
        record_every: usize::MAX,
        newton_tolerance: None,
    };
    let s = setup
        .apply(Simulation::new(system, x0))
        .run_with_param_sensitivity::<P>()
        .map_err(run_error)?;
    Ok(SensitivityResult {
        final_state: s.trajectory.last().iter().copied().collect(),
        dx_dx0: rows(&s.dx_dx0),
        dx_dp: rows(&s.dx_dp),
        stats: *s.trajectory.stats(),
    })
}
