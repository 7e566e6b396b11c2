//! A relativistic particle as a table ([`Spec`]) and the one [`CliSystem`] implementation for
//! every table ([`Relativistic`]), as the generated systems have their
//! [`Spec`](crate::generated_system::Spec) and [`Generated`](crate::generated_system::Generated).
//!
//! A model file (`bmt.rs`, `charged.rs`, `free.rs`, `reduced.rs`) holds one `static` [`Spec`]:
//! what the particle says about itself (name, algebra, parameters with their defaults, state
//! and invariant names) and the few functions that are its physics (the parameter check, the
//! default state and run, the equations, the state check, the run). Everything the four share
//! (the parameter table, the state size check, the step and recording budgets, the thinning
//! of the recorded states, energy and invariant series, the spin-phase panel) is done here and
//! in [`run`](super::run) once. To add a particle: a new file with its `static SPEC`, and its
//! line in [`all`](super::all).

use ep_core::nalgebra::SVector;

use super::params::{sized, Params};
use super::run::{assemble, recording, Norm, Observed};
use crate::errors::CliError;
use crate::interface::{CliSystem, EquationFormat, RunDefaults, RunResult, RunSettings};

/// A model's run from a checked state: the integration (the settings, the default step, the
/// recording stride) and how its recorded states are observed.
pub type RunFn<const N: usize> =
    fn(&Params, SVector<f64, N>, &RunSettings, f64, usize) -> Result<Observed<N>, CliError>;

/// One relativistic particle as the `ep` program shows it, with a state of `N` components.
pub struct Spec<const N: usize> {
    /// The command-line name.
    pub name: &'static str,
    /// One line on what it is.
    pub description: &'static str,
    /// The algebra (or why there is none), as `ep list` prints it.
    pub algebra: &'static str,
    /// What the state's components are, for axis labels.
    pub state_label: &'static str,
    /// What `energy` means for it.
    pub energy_definition: &'static str,
    /// The parameters' names (the model's field names)...
    pub parameters: &'static [&'static str],
    /// ...and their default values.
    pub defaults: &'static [f64],
    /// The state components' names.
    pub state_names: fn() -> Vec<&'static str>,
    /// The components the picture's time series draws (large states and the lab time would
    /// drown the rest).
    pub plotted: fn() -> Vec<usize>,
    /// The conserved quantities besides the energy and how their deviations are judged.
    pub invariants: &'static [(&'static str, Norm)],
    /// The default step budget (`--max-steps`): about ten seconds of this model's steps.
    pub max_steps: usize,
    /// Why a parameter table is not allowed, if it is not (the adapter adds the name).
    pub check: fn(&Params) -> Result<(), CliError>,
    /// The state `ep simulate` starts from without `--state` (NaN where the parameters allow
    /// none; the state check then says why).
    pub default_state: fn(&Params) -> Vec<f64>,
    /// Default method, step and end time.
    pub run_defaults: fn(&Params) -> RunDefaults,
    /// The equations it integrates.
    pub equations: fn(&Params, EquationFormat) -> String,
    /// Why a state cannot start a run, if it cannot (before the budgets are checked).
    pub check_state: fn(&Params, &SVector<f64, N>) -> Result<(), CliError>,
    /// The run, in lab time.
    pub run: RunFn<N>,
}

/// A relativistic [`Spec`] with its current parameters: a system of the `ep` program.
#[derive(Clone)]
pub struct Relativistic<const N: usize> {
    spec: &'static Spec<N>,
    params: Params,
}

impl<const N: usize> Relativistic<N> {
    /// The particle with its default parameters.
    pub fn new(spec: &'static Spec<N>) -> Self {
        Relativistic {
            spec,
            params: Params::new(spec.parameters, spec.defaults),
        }
    }

    /// The particle with its default parameters, boxed.
    pub fn boxed(spec: &'static Spec<N>) -> Box<dyn CliSystem> {
        Box::new(Self::new(spec))
    }
}

impl<const N: usize> CliSystem for Relativistic<N> {
    fn name(&self) -> &'static str {
        self.spec.name
    }

    fn description(&self) -> &'static str {
        self.spec.description
    }

    fn algebra(&self) -> String {
        self.spec.algebra.to_string()
    }

    fn state_names(&self) -> Vec<&'static str> {
        (self.spec.state_names)()
    }

    fn state_label(&self) -> &'static str {
        self.spec.state_label
    }

    fn invariant_names(&self) -> Vec<&'static str> {
        self.spec.invariants.iter().map(|q| q.0).collect()
    }

    fn energy_definition(&self) -> Option<&'static str> {
        Some(self.spec.energy_definition)
    }

    fn plotted_state(&self) -> Option<Vec<usize>> {
        Some((self.spec.plotted)())
    }

    fn default_max_steps(&self) -> usize {
        self.spec.max_steps
    }

    fn parameters(&self) -> Vec<(&'static str, f64)> {
        self.params.pairs()
    }

    fn set_parameter(&mut self, name: &str, value: f64) -> Result<(), CliError> {
        let params = self.params.with(self.spec.name, name, value)?;
        (self.spec.check)(&params).map_err(|e| e.context(self.spec.name))?;
        self.params = params;
        Ok(())
    }

    fn default_state(&self) -> Vec<f64> {
        (self.spec.default_state)(&self.params)
    }

    fn run_defaults(&self) -> RunDefaults {
        (self.spec.run_defaults)(&self.params)
    }

    fn equations(&self, format: EquationFormat) -> String {
        (self.spec.equations)(&self.params, format)
    }

    fn simulate(&self, x0: &[f64], st: &RunSettings) -> Result<RunResult, CliError> {
        let x0 = sized::<N>(x0)?;
        (self.spec.check_state)(&self.params, &x0)?;
        let dt = self.run_defaults().dt;
        let (record, notes) = recording(st, dt)?;
        let observed = (self.spec.run)(&self.params, x0, st, dt, record)?;
        Ok(assemble(
            observed,
            st,
            record,
            self.state_names(),
            self.spec.invariants,
            notes,
        ))
    }

    fn boxed_clone(&self) -> Box<dyn CliSystem> {
        Box::new(self.clone())
    }
}
