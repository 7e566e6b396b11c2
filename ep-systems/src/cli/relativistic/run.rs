//! Running a relativistic model in lab time and turning the run into a [`RunResult`]: energy,
//! invariants judged as their [`Norm`] says, and the spin-phase panel.

use super::phase::{phase, PhaseSetup};
use super::Norm;
use crate::cli::declared::{deviation, MAX_RECORDED, MAX_STEPS_FOR_PANELS};
use crate::cli::errors::CliError;
use crate::cli::progress::{Progress, Tracked};
use crate::cli::system::{RunResult, RunSettings, Series};
use crate::relativistic::observe::{LabTimeField, SpinObservables, PRECESSION_NEWTON_TOLERANCE};
use ep_core::diagnostics::Deviation;
use ep_core::nalgebra::SVector;
use ep_core::{Error, Simulation, Stats, VectorField};

/// A finished integration in lab time: states with `z⁰` restored.
pub struct Recorded<const N: usize> {
    /// Lab times `t = z⁰ − z⁰(0)`.
    pub times: Vec<f64>,
    /// The model's states.
    pub states: Vec<SVector<f64, N>>,
    /// Cost.
    pub stats: Stats,
}

/// Integrate `sys` from `x0` in lab time over `[0, t_end]`, keeping every `record`-th step.
pub fn integrate<S, const N: usize>(
    sys: &S,
    x0: SVector<f64, N>,
    st: &RunSettings,
    default_dt: f64,
    record: usize,
) -> Result<Recorded<N>, Error>
where
    S: VectorField<N> + SpinObservables<N>,
{
    let k = sys.lab_time_index();
    let field = LabTimeField::new(sys, k);
    let dt = st.dt.or((!st.method.is_adaptive()).then_some(default_dt));
    fn configure<'a, F: VectorField<N> + ?Sized, const N: usize>(
        sim: Simulation<'a, F, N>,
        st: &RunSettings,
        dt: Option<f64>,
        record: usize,
    ) -> Simulation<'a, F, N> {
        let sim = sim
            .method(st.method)
            .t_end(st.t_end)
            .tolerance(st.rtol, st.atol)
            .newton_tolerance(PRECESSION_NEWTON_TOLERANCE)
            .record_every(record);
        match dt {
            Some(dt) => sim.dt(dt),
            None => sim,
        }
    }
    // y = x with y[k] = z⁰(0) held fixed; LabTimeField evaluates the model at x[k] = y[k] + t.
    let traj = if st.progress {
        let progress = Progress::new(0.0, st.t_end);
        let tracked = Tracked::new(&field, &progress);
        let result = configure(Simulation::new(&tracked, x0), st, dt, record).run();
        progress.finish();
        result
    } else {
        configure(Simulation::new(&field, x0), st, dt, record).run()
    }?;
    let states = traj
        .times()
        .iter()
        .zip(traj.states())
        .map(|(&t, y)| {
            let mut x = *y;
            x[k] += t;
            x
        })
        .collect();
    Ok(Recorded {
        times: traj.times().to_vec(),
        states,
        stats: *traj.stats(),
    })
}

/// How often a run records: every step when the phase picture is wanted and the run is not too
/// long (the unwrapped phase needs consecutive samples less than π apart), else as asked.
/// Refuses runs that would record more than [`MAX_RECORDED`] states.
pub fn recording(st: &RunSettings, dt: f64) -> Result<(usize, Vec<String>), CliError> {
    let steps = if st.method.is_adaptive() {
        0.0
    } else {
        (st.t_end / st.dt.unwrap_or(dt)).ceil()
    };
    if steps / st.record_every as f64 > MAX_RECORDED {
        return Err(CliError::usage(format!(
            "the run would record {steps:.3e} states (t_end / dt / record-every); raise --record-every or --dt"
        )));
    }
    let mut notes = Vec::new();
    if st.panels && steps > MAX_STEPS_FOR_PANELS {
        notes.push(format!(
            "the spin-phase picture uses every {}-th step of {steps:.3e}: the unwrapped phase may alias",
            st.record_every
        ));
        return Ok((st.record_every, notes));
    }
    Ok((if st.panels { 1 } else { st.record_every }, notes))
}

/// A series with its deviation judged as `norm` says.
pub fn series(name: &'static str, times: &[f64], values: Vec<f64>, norm: Norm) -> Series {
    let mut d = deviation(times, &values);
    if norm == Norm::Absolute {
        d = Deviation {
            relative: d.absolute,
            ..d
        };
    }
    Series {
        name,
        values,
        deviation: d,
    }
}

/// Assemble the result: keep every `st.record_every / record`-th recorded state (and the last),
/// evaluate energy and invariants on them, and add the phase panel and note.
#[allow(clippy::too_many_arguments)]
pub fn assemble<S: SpinObservables<N>, const N: usize>(
    sys: &S,
    rec: Recorded<N>,
    st: &RunSettings,
    record: usize,
    state_names: Vec<&'static str>,
    energy: impl Fn(&SVector<f64, N>) -> f64,
    quantities: &[(&'static str, Norm)],
    invariants: impl Fn(&SVector<f64, N>) -> Vec<f64>,
    setup: Option<PhaseSetup>,
    mut notes: Vec<String>,
) -> RunResult {
    let mut panels = Vec::new();
    if let Some(setup) = setup {
        let (panel, note) = phase(sys, &rec, &setup);
        panels.extend(panel.filter(|_| st.panels));
        notes.push(note);
    }
    let last = rec.times.len() - 1;
    let stride = (st.record_every / record).max(1);
    let keep: Vec<usize> = (0..rec.times.len())
        .filter(|&k| k % stride == 0 || k == last)
        .collect();
    let times: Vec<f64> = keep.iter().map(|&k| rec.times[k]).collect();
    let kept: Vec<&SVector<f64, N>> = keep.iter().map(|&k| &rec.states[k]).collect();
    let values: Vec<Vec<f64>> = kept.iter().map(|x| invariants(x)).collect();
    let invariants = quantities
        .iter()
        .enumerate()
        .map(|(i, &(name, norm))| {
            let v = values
                .iter()
                .map(|row| row.get(i).copied().unwrap_or(f64::NAN))
                .collect();
            series(name, &times, v, norm)
        })
        .collect();
    let energy_values = kept.iter().map(|x| energy(x)).collect();
    RunResult {
        method: st.method,
        state_names,
        states: kept.iter().flat_map(|x| x.iter().copied()).collect(),
        energy: Some(series("energy", &times, energy_values, Norm::Initial)),
        times,
        invariants,
        stats: rec.stats,
        panels,
        notes,
    }
}
