//! Running a relativistic model in lab time and turning the run into a [`RunResult`]: energy,
//! invariants judged as their [`Norm`] says, and the spin-phase panel.

use super::model::Norm;
use super::phase::{phase, PhaseSetup};
use crate::errors::CliError;
use crate::integrate::{self, MAX_STEPS_FOR_PANELS};
use crate::system::{RunResult, RunSettings, Series};
use ep_core::diagnostics::series_deviation;
use ep_core::diagnostics::Deviation;
use ep_core::nalgebra::SVector;
use ep_core::{Stats, VectorField};
use ep_systems::relativistic::observe::{
    LabTimeField, SpinObservables, PRECESSION_NEWTON_TOLERANCE,
};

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
) -> Result<Recorded<N>, CliError>
where
    S: VectorField<N> + SpinObservables<N>,
{
    let k = sys.lab_time_index();
    // y = x with y[k] = z⁰(0) held fixed; LabTimeField evaluates the model at x[k] = y[k] + t.
    let field = LabTimeField::new(sys, k);
    let traj = integrate::integrate(
        &field,
        x0,
        st,
        default_dt,
        record,
        Some(PRECESSION_NEWTON_TOLERANCE),
    )?;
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
/// Refuses runs beyond the step and recording budgets ([`integrate::check_steps`],
/// [`integrate::check_recording`]).
pub fn recording(st: &RunSettings, dt: f64) -> Result<(usize, Vec<String>), CliError> {
    let steps = integrate::fixed_steps(st, dt);
    integrate::check_steps(steps, st)?;
    let mut notes = Vec::new();
    let record = if st.panels && steps > MAX_STEPS_FOR_PANELS {
        notes.push(format!(
            "the spin-phase picture uses every {}-th step of {steps:.3e}: the unwrapped phase may alias",
            st.record_every
        ));
        st.record_every
    } else if st.panels {
        1
    } else {
        st.record_every
    };
    integrate::check_recording(steps, st, record)?;
    Ok((record, notes))
}

/// A series with its deviation judged as `norm` says.
pub fn series(name: &'static str, times: &[f64], values: Vec<f64>, norm: Norm) -> Series {
    let mut d = series_deviation(times, &values);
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
        let (panel, note) = phase(sys, &rec.times, &rec.states, &setup);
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
        energy_conserved: true,
        times,
        invariants,
        stats: rec.stats,
        panels,
        notes,
    }
}
