//! The object-safe interface between the `ep` program and one system, [`CliSystem`], with the
//! plain data it takes and gives: run settings, run results, equilibria, sweeps, sections.
//!
//! The commands only ever see `Box<dyn CliSystem>` (from [`crate::systems::find`]): a name,
//! parameters, a state layout, equations, and the ability to integrate from a state or
//! linearize at a built-in equilibrium. They know nothing of `LiePoisson` or the state size, so
//! every kind of system plugs in behind the same trait:
//! [`Generated`](crate::generated_system::Generated) implements it once for every system the
//! macro generated, [`declared_system`](crate::declared_system) reuses that for a system
//! declared from text at run time, and the relativistic particles (whose state sizes and
//! diagnostics differ) implement it through their own adapter
//! ([`systems::relativistic`](crate::systems::relativistic)).

use crate::errors::CliError;
use crate::figure::Panel;
use crate::numbers::short;
use crate::progress::ProgressDisplay;
use crate::run_plan::{DenseRun, EventRecord, RunPlan};
use ep_core::diagnostics::Deviation;
use ep_core::{Method, Stats};

/// Defaults a system chooses for `ep simulate`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RunDefaults {
    /// The method.
    pub method: Method,
    /// The fixed step (the first step for an adaptive method is chosen automatically).
    pub dt: f64,
    /// The end time.
    pub t_end: f64,
}

/// The default of `--max-steps` for a system that states no other: a step of a generated system
/// costs 0.3 to 2 microseconds (heavy top, Dormand–Prince to Gauss6), so the budget is ten or
/// twenty seconds of work; a fixed-step run that needs more is refused at once.
pub const DEFAULT_MAX_STEPS: usize = 10_000_000;

impl RunDefaults {
    /// `method` with step `dt` to `t_end`.
    pub const fn new(method: Method, dt: f64, t_end: f64) -> Self {
        RunDefaults { method, dt, t_end }
    }
}

/// Where a system parameter's values make the run defined (every value is finite already:
/// the command line reads no other); parameters a system does not list are any finite real.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Domain {
    /// `> 0`: a moment of inertia, a mass (the Legendre map divides by it).
    Positive,
    /// `>= 0`: e.g. one entry of a mass tensor whose pair sums are what must not vanish.
    NonNegative,
}

/// A parameter's domain, with what the parameter is (for the message).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct ParamDomain {
    /// The parameter (a struct field).
    pub name: &'static str,
    /// Its domain.
    pub domain: Domain,
    /// What it is, e.g. `a principal moment of inertia`.
    pub what: &'static str,
}

impl ParamDomain {
    /// `name` must be `> 0`.
    pub const fn positive(name: &'static str, what: &'static str) -> Self {
        ParamDomain {
            name,
            domain: Domain::Positive,
            what,
        }
    }

    /// `name` must be `>= 0`.
    pub const fn non_negative(name: &'static str, what: &'static str) -> Self {
        ParamDomain {
            name,
            domain: Domain::NonNegative,
            what,
        }
    }

    /// A usage error naming the parameter unless `value` is in the domain.
    pub fn check(&self, value: f64) -> Result<(), String> {
        let (ok, bound) = match self.domain {
            Domain::Positive => (value > 0.0, "> 0"),
            Domain::NonNegative => (value >= 0.0, ">= 0"),
        };
        if ok && value.is_finite() {
            Ok(())
        } else {
            Err(format!(
                "{} = {} must be {bound} ({})",
                self.name,
                short(value),
                self.what
            ))
        }
    }
}

/// One parameter of a family of equilibria (not a field of the system).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FamilyParam {
    /// Its name, e.g. `spin`.
    pub name: &'static str,
    /// The value used when none is given.
    pub default: f64,
    /// The allowed values when the parameter is a choice (e.g. `axis` in 1, 2, 3); empty for
    /// a real parameter.
    pub choices: &'static [f64],
    /// What it means.
    pub help: &'static str,
}

/// A built-in family of (relative) equilibria.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FamilyInfo {
    /// Its name, e.g. `upright`.
    pub name: &'static str,
    /// What it is.
    pub help: &'static str,
    /// Its parameters.
    pub params: &'static [FamilyParam],
}

/// The settings of one run, already validated (by the command line's parsers or the Python
/// package's argument checks).
#[derive(Debug, Clone, PartialEq)]
pub struct RunSettings {
    /// The method.
    pub method: Method,
    /// The step (`None`: the system's default for a fixed-step method, automatic for an
    /// adaptive one).
    pub dt: Option<f64>,
    /// The end time.
    pub t_end: f64,
    /// Relative tolerance (adaptive methods).
    pub rtol: f64,
    /// Absolute tolerance (adaptive methods).
    pub atol: f64,
    /// Keep every k-th step.
    pub record_every: usize,
    /// Most steps the run may take (`--max-steps`).
    pub max_steps: usize,
    /// Compute the system's extra plot panels (they may need every step internally).
    pub panels: bool,
    /// How to show progress when the run takes long (`None`: not at all).
    pub progress: Option<ProgressDisplay>,
}

/// The algebra's name `base` with the semidirect factor of each advected quantity
/// (`so3 ⋉ R^3`), as `ep list` and the JSON name a system's algebra.
pub fn with_advected(base: String, info: &ep_core::SystemInfo) -> String {
    info.advected
        .iter()
        .fold(base, |acc, a| format!("{acc} ⋉ R^{}", a.components.len()))
}

/// A recorded quantity along a run and its largest deviation from the initial value.
#[derive(Debug, Clone, PartialEq)]
pub struct Series {
    /// Its name (`energy`, or an invariant's declared name).
    pub name: &'static str,
    /// One value per recorded time.
    pub values: Vec<f64>,
    /// `max |q(t) - q(0)|` over the recorded states, absolute and relative to `|q(0)|`.
    pub deviation: Deviation,
}

impl Series {
    /// The series of each named invariant from the values at the recorded `times`
    /// (`conserved[k][i]`: invariant `i` at time `k`; a missing value is NaN).
    pub fn invariants(
        names: &[&'static str],
        conserved: &[Vec<f64>],
        times: &[f64],
    ) -> Vec<Series> {
        names
            .iter()
            .enumerate()
            .map(|(i, &name)| {
                let values: Vec<f64> = conserved
                    .iter()
                    .map(|c| c.get(i).copied().unwrap_or(f64::NAN))
                    .collect();
                Series {
                    name,
                    deviation: ep_core::diagnostics::series_deviation(times, &values),
                    values,
                }
            })
            .collect()
    }
}

/// What a run produced, without the state size in its type.
#[derive(Debug, Clone, PartialEq)]
pub struct RunResult {
    /// The method used.
    pub method: Method,
    /// State component names.
    pub state_names: Vec<&'static str>,
    /// The recorded times.
    pub times: Vec<f64>,
    /// The recorded states, row after row (`state_names.len()` values per time).
    pub states: Vec<f64>,
    /// The energy, when the system has one.
    pub energy: Option<Series>,
    /// Whether the energy is conserved (`false` for a forced system, whose energy changes at
    /// the power of its force: its deviation is then the work done, not an error).
    pub energy_conserved: bool,
    /// The declared invariants.
    pub invariants: Vec<Series>,
    /// Cost of the run.
    pub stats: Stats,
    /// System-specific pictures (e.g. a top's nutation curve), when requested.
    pub panels: Vec<Panel>,
    /// Remarks for the user (stderr), e.g. a picture that was skipped.
    pub notes: Vec<String>,
    /// The events located (a run with a [`RunPlan`] asking for them), in time order.
    pub events: Vec<EventRecord>,
    /// The dense output (a run with a [`RunPlan`] asking for it).
    pub dense: Option<DenseRun>,
}

impl RunResult {
    /// The number of state components.
    pub fn dim(&self) -> usize {
        self.state_names.len()
    }

    /// The `k`-th recorded state.
    pub fn state(&self, k: usize) -> &[f64] {
        let n = self.dim();
        &self.states[k * n..(k + 1) * n]
    }

    /// The final state.
    pub fn final_state(&self) -> &[f64] {
        self.state(self.times.len() - 1)
    }
}

/// What `ep sensitivity` reports: the final state of a run and its derivatives with respect to
/// the initial state and the parameters (rows: state components; columns: initial state
/// components, or parameters in the order of [`CliSystem::parameters`]).
#[derive(Debug, Clone, PartialEq)]
pub struct SensitivityResult {
    /// `x(T)`.
    pub final_state: Vec<f64>,
    /// `dx(T)/dx0`, row by row.
    pub dx_dx0: Vec<Vec<f64>>,
    /// `dx(T)/dp`, row by row.
    pub dx_dp: Vec<Vec<f64>>,
    /// Cost of the run.
    pub stats: Stats,
}

/// The usage error of a system without a generated parameter Jacobian.
pub fn no_sensitivity(system: &str) -> CliError {
    CliError::usage(format!(
        "{system} has no generated parameter Jacobian, so `ep sensitivity` cannot run it; \
         the systems declared with #[euler_poincare] can (see `ep list`)"
    ))
}

/// Which equilibrium to linearize at, with every family parameter resolved.
#[derive(Debug, Clone, PartialEq)]
pub struct EquilibriumChoice {
    /// The family.
    pub family: &'static FamilyInfo,
    /// A value for every parameter of the family, in its order.
    pub args: Vec<f64>,
}

impl EquilibriumChoice {
    /// The value of the family parameter `name` (NaN if it has none, which cannot happen for
    /// a choice built by the command line).
    pub fn get(&self, name: &str) -> f64 {
        self.family
            .params
            .iter()
            .position(|p| p.name == name)
            .and_then(|k| self.args.get(k).copied())
            .unwrap_or(f64::NAN)
    }
}

/// What is swept in a stability sweep.
#[derive(Debug, Clone, PartialEq)]
pub enum SweepTarget {
    /// A parameter of the system (a struct field).
    System(String),
    /// A parameter of the equilibrium family, by index in [`FamilyInfo::params`].
    Family(usize),
}

/// A sweep over `[from, to]` for the parameter where stability changes.
#[derive(Debug, Clone, PartialEq)]
pub struct SweepQuery {
    /// What is swept.
    pub target: SweepTarget,
    /// Its name as the user wrote it.
    pub name: String,
    /// One end.
    pub from: f64,
    /// The other end.
    pub to: f64,
    /// Relative width of the final bisection bracket.
    pub rtol: f64,
    /// Points sampled on `[from, to]` (ends included) before bisecting every change between
    /// neighbours (see [`ep_core::stability_scan`]).
    pub samples: usize,
}

/// The linearization at one equilibrium.
#[derive(Debug, Clone, PartialEq)]
pub struct Linearization {
    /// The equilibrium state.
    pub state: Vec<f64>,
    /// Eigenvalues `(re, im)`, by decreasing real part.
    pub eigenvalues: Vec<(f64, f64)>,
    /// `|J|_F`, the scale real parts are judged against.
    pub jacobian_norm: f64,
    /// No real part above the neutral tolerance times `|J|_F`.
    pub spectrally_stable: bool,
}

impl Linearization {
    /// The linearization at `state` from its `spectrum`, or a numerical error when the Jacobian
    /// or its spectrum is not finite (an equilibrium so large that the Jacobian overflows): no
    /// verdict from inf/NaN. `advice` ends the message (what the user may change).
    pub fn of(
        state: &[f64],
        spectrum: ep_core::stability::Spectrum,
        advice: &str,
    ) -> Result<Linearization, CliError> {
        let finite = spectrum.jacobian_norm.is_finite()
            && spectrum
                .eigenvalues
                .iter()
                .all(|z| z.re.is_finite() && z.im.is_finite());
        if !finite {
            return Err(CliError::numerical(format!(
                "the Jacobian at the equilibrium is not finite in double precision (|J|_F = {:e}), so there is no stability verdict{advice}",
                spectrum.jacobian_norm
            )));
        }
        Ok(Linearization {
            state: state.to_vec(),
            spectrally_stable: spectrum.is_spectrally_stable(),
            eigenvalues: spectrum.eigenvalues.iter().map(|z| (z.re, z.im)).collect(),
            jacobian_norm: spectrum.jacobian_norm,
        })
    }
}

/// Every change of stability along a sweep, in the order met from `from` to `to`.
#[derive(Debug, Clone, PartialEq)]
pub struct SweepResult {
    /// The changes (at least one).
    pub changes: Vec<StabilityChange>,
    /// The points sampled to find them, ends included.
    pub samples: usize,
}

/// One change of stability along a sweep.
#[derive(Debug, Clone, PartialEq)]
pub struct StabilityChange {
    /// The critical value (midpoint of the final bracket).
    pub critical: f64,
    /// The bracket end at which the family is spectrally stable.
    pub stable_side: f64,
    /// The end at which it is unstable.
    pub unstable_side: f64,
    /// Bisection steps.
    pub iterations: usize,
    /// The linearization at the stable end of the final bracket.
    pub at_stable_side: Linearization,
}

/// Which crossings of the section's plane count.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Crossing {
    /// The plane's coordinate increasing through its value.
    Rising,
    /// Decreasing through it.
    Falling,
    /// Either way.
    Both,
}

/// A Poincaré section to compute: many orbits on one level set of the energy and the
/// invariants, and their crossings of the plane `x[plane] = value`.
#[derive(Debug, Clone, PartialEq)]
pub struct SectionQuery {
    /// The state component that defines the plane, by index in the state.
    pub plane: usize,
    /// The plane's value.
    pub value: f64,
    /// Which crossings count.
    pub crossing: Crossing,
    /// The crossings to collect in all.
    pub count: usize,
    /// The orbits (initial conditions) they are spread over.
    pub orbits: usize,
    /// The energy surface (`None`: the energy of the base state).
    pub energy: Option<f64>,
    /// The base state the initial conditions scatter about (it fixes the invariants).
    pub base: Vec<f64>,
    /// Relative size of the scatter about the base state.
    pub spread: f64,
    /// The seed of the scatter.
    pub seed: u64,
    /// The longest time one orbit is followed.
    pub t_max: f64,
    /// Method, step and tolerances (`t_end` unused).
    pub settings: RunSettings,
}

/// One crossing.
#[derive(Debug, Clone, PartialEq)]
pub struct SectionPoint {
    /// The orbit it belongs to (0-based).
    pub orbit: usize,
    /// The located time.
    pub t: f64,
    /// The state there.
    pub state: Vec<f64>,
}

/// What a section produced.
#[derive(Debug, Clone, PartialEq)]
pub struct SectionResult {
    /// The energy surface.
    pub energy: f64,
    /// The invariants' values shared by every orbit, with their names.
    pub invariants: Vec<(&'static str, f64)>,
    /// The crossings, orbit by orbit, in time order within each.
    pub points: Vec<SectionPoint>,
    /// The largest `|h(x) - energy| / max(1, |energy|)` over the crossings: how well the
    /// method kept the surface.
    pub energy_drift: f64,
    /// Orbits that ended (after `t_max`) with fewer crossings than their share.
    pub short_orbits: usize,
    /// Cost of all runs together.
    pub stats: Stats,
}

/// How the equations are printed.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum EquationFormat {
    /// Readable Unicode.
    Unicode,
    /// LaTeX.
    Latex,
}

/// One system as the `ep` program sees it. Object safe; see the [module docs](self).
pub trait CliSystem {
    /// The kebab-case name (`heavy-top`).
    fn name(&self) -> &'static str;
    /// One line on what it is.
    fn description(&self) -> &'static str;
    /// The Lie algebra (and advected spaces) as text, e.g. `so(3) ⋉ R^3`.
    fn algebra(&self) -> String;
    /// State component names in docs/ARCHITECTURE.md order (momenta, then advected quantities).
    fn state_names(&self) -> Vec<&'static str>;
    /// What the state's components are, with symbols, for axis labels.
    fn state_label(&self) -> &'static str;
    /// Names of the conserved quantities besides the energy.
    fn invariant_names(&self) -> Vec<&'static str>;
    /// The parameters (struct fields) with their current values.
    fn parameters(&self) -> Vec<(&'static str, f64)>;
    /// Set a parameter; a usage error with the closest names for an unknown one.
    fn set_parameter(&mut self, name: &str, value: f64) -> Result<(), CliError>;
    /// The initial state `ep simulate` uses without `--state`.
    fn default_state(&self) -> Vec<f64>;
    /// Default method, step and end time.
    fn run_defaults(&self) -> RunDefaults;
    /// The derived equations.
    fn equations(&self, format: EquationFormat) -> String;
    /// Integrate from `x0` (already checked to have the right length).
    fn simulate(&self, x0: &[f64], settings: &RunSettings) -> Result<RunResult, CliError>;
    /// [`simulate`](Self::simulate) with what `plan` asks besides: events, dense output, a
    /// watcher that may stop the run early (see [`crate::run_plan`]). A system whose state is
    /// not the integrated one (the relativistic particles, run in lab time) refuses a plan
    /// that asks for anything.
    fn simulate_planned(
        &self,
        x0: &[f64],
        settings: &RunSettings,
        plan: &RunPlan<'_>,
    ) -> Result<RunResult, CliError> {
        if plan.is_plain() {
            self.simulate(x0, settings)
        } else {
            Err(CliError::usage(format!(
                "{} cannot run with events, dense output or a watcher: its reported state is not the integrated one",
                self.name()
            )))
        }
    }
    /// Integrate from `x0` carrying `dx/dx0` and `dx/dp` along (`ep sensitivity`); a usage
    /// error for systems without a generated parameter Jacobian.
    fn sensitivity(
        &self,
        _x0: &[f64],
        _settings: &RunSettings,
    ) -> Result<SensitivityResult, CliError> {
        Err(no_sensitivity(self.name()))
    }
    /// Whether the energy is a conserved quantity: `false` for a system with a declared force,
    /// whose energy changes at the power `<f, xi>` (the summary, `ep list` and the picture then
    /// say so instead of reporting the change as a conservation error).
    fn energy_conserved(&self) -> bool {
        true
    }
    /// What `energy` means when it is not the Hamiltonian `<mu, xi> - l` of a generated
    /// system (the relativistic particles report their lab energy), for `ep list`.
    fn energy_definition(&self) -> Option<&'static str> {
        None
    }
    /// The state components the picture's time series draws (`None`: all). Large states
    /// (a Poincaré group element) and the lab time `z0` would drown the rest.
    fn plotted_state(&self) -> Option<Vec<usize>> {
        None
    }
    /// The step budget `ep simulate` uses without `--max-steps`: about ten seconds of this
    /// system's steps.
    fn default_max_steps(&self) -> usize {
        DEFAULT_MAX_STEPS
    }
    /// The built-in families of equilibria; the first is the default.
    fn families(&self) -> &'static [FamilyInfo] {
        &[]
    }
    /// The linearization at an equilibrium of one of [`families`](Self::families).
    fn linearize(&self, _at: &EquilibriumChoice) -> Result<Linearization, CliError> {
        Err(CliError::usage(format!(
            "{} has no built-in equilibria",
            self.name()
        )))
    }
    /// The linearization at a state the user gives as an equilibrium.
    fn linearize_state(&self, _x: &[f64]) -> Result<Linearization, CliError> {
        Err(CliError::usage(format!(
            "{} has no linear stability analysis",
            self.name()
        )))
    }
    /// Where a family loses stability as one parameter runs over an interval.
    fn sweep(&self, _at: &EquilibriumChoice, _sweep: &SweepQuery) -> Result<SweepResult, CliError> {
        Err(CliError::usage(format!(
            "{} has no built-in equilibria",
            self.name()
        )))
    }
    /// A Poincaré section (see [`SectionQuery`]); systems without a generated energy and
    /// invariants have none.
    fn section(&self, _query: &SectionQuery) -> Result<SectionResult, CliError> {
        Err(CliError::usage(format!(
            "{} has no Poincaré sections in ep: they need the generated energy and invariants of a declared system",
            self.name()
        )))
    }
    /// The metadata `#[euler_poincare]` recorded (a generated or declared system), whose
    /// declaration text `ep export` derives the C from; `None` for a hand-written model.
    fn system_info(&self) -> Option<&'static ep_core::SystemInfo> {
        None
    }
    /// A copy behind a new box (the list of systems hands out fresh ones; sweeps vary copies).
    fn boxed_clone(&self) -> Box<dyn CliSystem>;
}
