//! Integrating a system as the command line's [`RunSettings`] say, in one place for every
//! system: the method, step, tolerances and recording stride handed to [`Simulation`], the
//! budgets a run must fit before it starts, and the progress bar.

use crate::errors::CliError;
use crate::progress::{Progress, Tracked};
use crate::system::RunSettings;
use ep_core::nalgebra::SVector;
use ep_core::{Error, Simulation, Trajectory, VectorField};

/// The most states a run may record (about 1 GB for a state of size 6 with its diagnostics);
/// beyond it the run is refused before it starts, asking for `--record-every`.
pub const MAX_RECORDED: f64 = 2e7;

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

/// Refuse, before it starts, a run of `steps` steps that would record more than
/// [`MAX_RECORDED`] states.
pub fn check_recording(steps: f64, st: &RunSettings) -> Result<(), CliError> {
    if steps / st.record_every as f64 > MAX_RECORDED {
        return Err(CliError::usage(format!(
            "the run would record {steps:.3e} states (t_end / dt / record-every); raise --record-every or --dt"
        )));
    }
    Ok(())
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
            .record_every(self.record_every);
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
/// implicit methods when the system needs its own; through the progress bar when asked.
pub fn integrate<F: VectorField<N>, const N: usize>(
    field: &F,
    x0: SVector<f64, N>,
    st: &RunSettings,
    default_dt: f64,
    record_every: usize,
    newton_tolerance: Option<f64>,
) -> Result<Trajectory<N>, Error> {
    let setup = Setup {
        st,
        dt: st.dt.or((!st.method.is_adaptive()).then_some(default_dt)),
        record_every,
        newton_tolerance,
    };
    if st.progress {
        let progress = Progress::new(0.0, st.t_end);
        let tracked = Tracked::new(field, &progress);
        let result = setup.apply(Simulation::new(&tracked, x0)).run();
        progress.finish();
        result
    } else {
        setup.apply(Simulation::new(field, x0)).run()
    }
}
