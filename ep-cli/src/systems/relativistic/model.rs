//! What the four relativistic systems share as command-line systems: their fixed description
//! ([`About`]), the part that differs ([`Model`]), and the one [`CliSystem`] implementation
//! ([`Relativistic`]) that turns a model into a system of the `ep` program.

use super::params::Params;
use crate::errors::CliError;
use crate::system::{CliSystem, EquationFormat, RunDefaults, RunResult, RunSettings};

/// How a conserved quantity's deviation is judged.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Norm {
    /// Relative to `|q(0)|` (absolute when `q(0) = 0`).
    Initial,
    /// Absolutely: the quantity is a normalized constraint that vanishes identically.
    Absolute,
}

/// What a relativistic system says about itself, fixed at compile time.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct About {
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
    /// The conserved quantities and how their deviations are judged.
    pub invariants: &'static [(&'static str, Norm)],
    /// The default step budget (`--max-steps`): about ten seconds of this model's steps.
    pub max_steps: usize,
}

/// The part of a relativistic system that differs from one to the next.
pub trait Model: Clone + 'static {
    /// Its fixed description.
    const ABOUT: About;
    /// Its parameters.
    fn params(&self) -> &Params;
    /// The same system with `params` (whose names are known), or why the values are not
    /// allowed (a usage error naming the system).
    fn with_params(&self, params: Params) -> Result<Self, CliError>;
    /// State component names.
    fn state_names(&self) -> Vec<&'static str>;
    /// The components the picture's time series draws.
    fn plotted_state(&self) -> Vec<usize>;
    /// The state `ep simulate` starts from without `--state` (NaN where the parameters
    /// allow none; the run then reports why).
    fn default_state(&self) -> Vec<f64>;
    /// Default method, step and end time.
    fn run_defaults(&self) -> RunDefaults;
    /// The equations it integrates.
    fn equations(&self, format: EquationFormat) -> String;
    /// Integrate from `x0` in lab time.
    fn simulate(&self, x0: &[f64], settings: &RunSettings) -> Result<RunResult, CliError>;
}

/// A [`Model`] as a system of the `ep` program.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Relativistic<M>(pub M);

impl<M: Model> CliSystem for Relativistic<M> {
    fn name(&self) -> &'static str {
        M::ABOUT.name
    }

    fn description(&self) -> &'static str {
        M::ABOUT.description
    }

    fn algebra(&self) -> String {
        M::ABOUT.algebra.to_string()
    }

    fn state_names(&self) -> Vec<&'static str> {
        self.0.state_names()
    }

    fn state_label(&self) -> &'static str {
        M::ABOUT.state_label
    }

    fn invariant_names(&self) -> Vec<&'static str> {
        M::ABOUT.invariants.iter().map(|q| q.0).collect()
    }

    fn energy_definition(&self) -> Option<&'static str> {
        Some(M::ABOUT.energy_definition)
    }

    fn plotted_state(&self) -> Option<Vec<usize>> {
        Some(self.0.plotted_state())
    }

    fn default_max_steps(&self) -> usize {
        M::ABOUT.max_steps
    }

    fn parameters(&self) -> Vec<(&'static str, f64)> {
        self.0.params().pairs()
    }

    fn set_parameter(&mut self, name: &str, value: f64) -> Result<(), CliError> {
        let params = self.0.params().with(M::ABOUT.name, name, value)?;
        self.0 = self.0.with_params(params)?;
        Ok(())
    }

    fn default_state(&self) -> Vec<f64> {
        self.0.default_state()
    }

    fn run_defaults(&self) -> RunDefaults {
        self.0.run_defaults()
    }

    fn equations(&self, format: EquationFormat) -> String {
        self.0.equations(format)
    }

    fn simulate(&self, x0: &[f64], settings: &RunSettings) -> Result<RunResult, CliError> {
        self.0.simulate(x0, settings)
    }

    fn boxed_clone(&self) -> Box<dyn CliSystem> {
        Box::new(self.clone())
    }
}
