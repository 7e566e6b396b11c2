//! Running a relativistic model in lab time ([`integrate()`], within the budgets of
//! [`recording`]) and turning the run into a [`RunResult`] ([`assemble`]): the recorded states
//! thinned to the stride asked for, energy and invariants judged as their [`Norm`] says, and
//! the spin-phase panel and note. A model's run hands over an [`Observed`]: its recorded states
//! and how to observe them.

use super::phase::{phase, PhaseSetup};
use crate::errors::CliError;
use crate::figure::Panel;
use crate::integrate::{self, MAX_STEPS_FOR_PANELS};
use crate::interface::{RunResult, RunSettings, Series};
use ep_core::diagnostics::series_deviation;
use ep_core::diagnostics::Deviation;
use ep_core::nalgebra::SVector;
use ep_core::{Stats, VectorField};
use ep_systems::relativistic::observe::{
    LabTimeField, SpinObservables, PRECESSION_NEWTON_TOLERANCE,
};

/// How a conserved quantity's deviation is judged.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Norm {
    /// Relative to `|q(0)|` (absolute when `q(0) = 0`).
    Initial,
    /// Absolutely: the quantity is a normalized constraint that vanishes identically.
    Absolute,
}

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

/// The energy of a state.
pub type EnergyFn<const N: usize> = Box<dyn Fn(&SVector<f64, N>) -> f64>;

/// The invariants of a state, in the order of the model's invariant names.
pub type InvariantsFn<const N: usize> = Box<dyn Fn(&SVector<f64, N>) -> Vec<f64>>;

/// What a model's run hands to [`assemble`]: the recorded states, the spin phase read off all
/// of them, and how to evaluate the energy and invariants of the states that are kept.
pub struct Observed<const N: usize> {
    /// The run.
    pub recorded: Recorded<N>,
    /// The spin-phase panel (when there is one) and its note.
    pub phase: (Option<Panel>, String),
    /// The energy.
    pub energy: EnergyFn<N>,
    /// The invariants.
    pub invariants: InvariantsFn<N>,
}

impl<const N: usize> Observed<N> {
    /// The run `recorded` of `sys`, with its spin phase as `setup` says (read through the
    /// model's own [`SpinObservables`], at every recorded state).
    pub fn new<S: SpinObservables<N>>(
        sys: &S,
        recorded: Recorded<N>,
        setup: &PhaseSetup,
        energy: EnergyFn<N>,
        invariants: InvariantsFn<N>,
    ) -> Self {
        let phase = phase(sys, &recorded.times, &recorded.states, setup);
        Observed {
            recorded,
            phase,
            energy,
            invariants,
        }
    }
}

/// Assemble the result: keep every `st.record_every / record`-th recorded state (and the last),
/// evaluate energy and invariants on them (named and judged as `quantities` say), and add the
/// phase panel (when pictures are asked for) and its note to `notes`.
pub fn assemble<const N: usize>(
    observed: Observed<N>,
    st: &RunSettings,
    record: usize,
    state_names: Vec<&'static str>,
    quantities: &[(&'static str, Norm)],
    mut notes: Vec<String>,
) -> RunResult {
    let Observed {
        recorded: rec,
        phase: (panel, note),
        energy,
        invariants,
    } = observed;
    let panels: Vec<Panel> = panel.filter(|_| st.panels).into_iter().collect();
    notes.push(note);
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
        events: Vec::new(),
        dense: None,
    }
}
