//! [`DeclaredCli`]: a run-time declaration as a [`CliSystem`], run at its run-time state size
//! (`Dyn`: ep-core's integrators are generic over the dimension), so a declaration of any size
//! runs, with no list of sizes and no per-size copy of the integrators in the program.
//!
//! It mirrors what [`Generated`](crate::generated_system::Generated) does for a compiled
//! system, without the parts a declaration has no source for (families of equilibria, pictures,
//! parameter sensitivities).

use ep_core::diagnostics::series_deviation;
use ep_core::dim::{Dyn, OVector};
use ep_core::nalgebra::DVector;
use ep_core::stability::{self, Spectrum};
use ep_core::Error;
use ep_declare::DeclaredSystem;

use crate::errors::{unknown_name, CliError};
use crate::integrate::{check_recording, check_steps, fixed_steps, integrate_planned};
use crate::interface::{
    no_sensitivity, CliSystem, EquationFormat, Linearization, RunDefaults, RunResult, RunSettings,
    SectionQuery, SectionResult, SensitivityResult, Series,
};
use crate::poincare_section::{self, Sectioned};
use crate::run_plan::{DenseRun, EventRecord, RunPlan};

/// The name a declared system is shown under.
pub const DECLARED_NAME: &str = "declared";

/// A declared system with its default initial state.
#[derive(Clone, Debug)]
pub struct DeclaredCli {
    sys: DeclaredSystem,
    default_state: Vec<f64>,
    defaults: RunDefaults,
}

impl DeclaredCli {
    /// `sys` with the default state `state` (zeros without one; its length is checked by the
    /// caller).
    pub fn new(sys: DeclaredSystem, state: Option<&[f64]>) -> Self {
        let n = sys.dimension();
        DeclaredCli {
            default_state: state.map_or_else(|| vec![0.0; n], <[f64]>::to_vec),
            sys,
            defaults: RunDefaults::new(ep_core::Method::Gauss6, 0.01, 10.0),
        }
    }

    /// `x` as a state, or a usage error for a wrong length.
    fn state(&self, x: &[f64]) -> Result<DVector<f64>, CliError> {
        let n = self.sys.dimension();
        if x.len() != n {
            return Err(CliError::usage(format!(
                "{DECLARED_NAME}: the state has {} components, expected {n}",
                x.len()
            )));
        }
        Ok(DVector::from_column_slice(x))
    }
}

impl Sectioned<Dyn> for DeclaredSystem {
    fn energy_at(&self, x: &OVector<f64, Dyn>) -> f64 {
        self.energy(x)
    }
    fn conserved_at(&self, x: &OVector<f64, Dyn>) -> Vec<f64> {
        self.conserved(x)
    }
    fn invariant_names(&self) -> &'static [&'static str] {
        self.conserved_names()
    }
    fn state_names(&self) -> &'static [&'static str] {
        self.info().state
    }
}

/// The linearization at `x` (no advice: a declaration's equilibrium is the user's own).
fn linearization(x: &DVector<f64>, spectrum: Spectrum) -> Result<Linearization, CliError> {
    Linearization::of(x.as_slice(), spectrum, "")
}

impl CliSystem for DeclaredCli {
    fn name(&self) -> &'static str {
        DECLARED_NAME
    }

    fn description(&self) -> &'static str {
        "a system declared at run time (ep simulate --declaration)"
    }

    fn algebra(&self) -> String {
        let info = self.sys.info();
        let base = format!("{} ({}-dimensional)", info.algebra, info.basis.len());
        crate::interface::with_advected(base, info)
    }

    fn state_names(&self) -> Vec<&'static str> {
        self.sys.info().state.to_vec()
    }

    fn state_label(&self) -> &'static str {
        "the declared state"
    }

    fn invariant_names(&self) -> Vec<&'static str> {
        self.sys.conserved_names().to_vec()
    }

    fn parameters(&self) -> Vec<(&'static str, f64)> {
        self.sys.parameters()
    }

    fn set_parameter(&mut self, name: &str, value: f64) -> Result<(), CliError> {
        self.sys.set_parameter(name, value).map_err(|e| match e {
            Error::UnknownParameter { .. } => {
                unknown_name("parameter", name, self.sys.info().parameters)
            }
            other => CliError::from(other),
        })
    }

    fn default_state(&self) -> Vec<f64> {
        self.default_state.clone()
    }

    fn run_defaults(&self) -> RunDefaults {
        self.defaults
    }

    fn equations(&self, format: EquationFormat) -> String {
        match format {
            EquationFormat::Unicode => self.sys.info().equations_unicode.to_string(),
            EquationFormat::Latex => self.sys.equations_latex().to_string(),
        }
    }

    fn sensitivity(&self, _x0: &[f64], _st: &RunSettings) -> Result<SensitivityResult, CliError> {
        Err(no_sensitivity(DECLARED_NAME))
    }

    fn simulate(&self, x0: &[f64], st: &RunSettings) -> Result<RunResult, CliError> {
        self.simulate_planned(x0, st, &RunPlan::default())
    }

    fn simulate_planned(
        &self,
        x0: &[f64],
        st: &RunSettings,
        plan: &RunPlan<'_>,
    ) -> Result<RunResult, CliError> {
        let x0 = self.state(x0)?;
        let steps = fixed_steps(st, self.defaults.dt);
        check_steps(steps, st)?;
        check_recording(steps, st, st.record_every)?;
        let traj = integrate_planned(
            &self.sys,
            x0,
            st,
            self.defaults.dt,
            st.record_every,
            None,
            plan,
        )?;
        let times = traj.times().to_vec();
        let energy: Vec<f64> = traj.states().iter().map(|x| self.sys.energy(x)).collect();
        let conserved: Vec<Vec<f64>> = traj
            .states()
            .iter()
            .map(|x| self.sys.conserved(x))
            .collect();
        let invariants = Series::invariants(self.sys.conserved_names(), &conserved, &times);
        Ok(RunResult {
            method: st.method,
            state_names: self.state_names(),
            states: traj
                .states()
                .iter()
                .flat_map(|x| x.iter().copied())
                .collect(),
            energy: Some(Series {
                name: "energy",
                deviation: series_deviation(&times, &energy),
                values: energy,
            }),
            energy_conserved: !self.sys.has_force(),
            times,
            invariants,
            stats: *traj.stats(),
            panels: Vec::new(),
            notes: Vec::new(),
            events: EventRecord::of(&traj),
            dense: plan.dense.then(|| DenseRun::of(traj)),
        })
    }

    fn energy_conserved(&self) -> bool {
        !self.sys.has_force()
    }

    fn linearize_state(&self, x: &[f64]) -> Result<Linearization, CliError> {
        let x = self.state(x)?;
        linearization(&x, stability::field_spectrum(&self.sys, 0.0, &x)?)
    }

    fn section(&self, q: &SectionQuery) -> Result<SectionResult, CliError> {
        if self.sys.has_force() {
            return Err(CliError::usage(
                "the system is forced: its declared force changes the energy, so its orbits share no energy surface and a Poincaré section would show no invariant picture",
            ));
        }
        poincare_section::section(
            &self.sys,
            Dyn(self.sys.dimension()),
            DECLARED_NAME,
            q,
            self.defaults.dt,
            self.defaults.t_end,
        )
    }

    fn boxed_clone(&self) -> Box<dyn CliSystem> {
        Box::new(self.clone())
    }
}
