//! [`CliSystem`] for every generated system (the code `#[euler_poincare]` generated), once
//! and generically.
//!
//! [`Generated`] pairs a system value with its [`Spec`]: the command-line metadata the
//! declaration does not carry (kebab-case name, default state and run, families of
//! equilibria, extra pictures). Everything else (parameters, state names, invariants,
//! equations) comes from the generated [`EulerPoincare::info`], so it cannot drift from the
//! declaration. Integration is monomorphized for the concrete type and state size; only the
//! results cross into the dynamic [`RunResult`].
//!
//! To show a new generated system in the program, write its `static` [`Spec`] in a file of
//! [`crate::systems`] and box `Generated::new(system, &SPEC)`; a system declared from text at
//! run time gets its spec built then ([`Generated::with_owned_spec`], see
//! [`crate::declared_system`]).

use crate::errors::{unknown_name, CliError};
use crate::figure::Panel;
use crate::integrate::{
    check_recording, check_steps, fixed_steps, integrate_planned, MAX_STEPS_FOR_PANELS,
};
use crate::interface::{
    no_sensitivity, CliSystem, EquationFormat, EquilibriumChoice, FamilyInfo, Linearization,
    ParamDomain, RunDefaults, RunResult, RunSettings, SectionQuery, SectionResult,
    SensitivityResult, Series, StabilityChange, SweepQuery, SweepResult, SweepTarget,
};
use crate::poincare_section;
use crate::run_plan::{DenseRun, EventRecord, RunPlan};
use ep_core::diagnostics::series_deviation;
use ep_core::nalgebra::SVector;
use ep_core::stability::{self, Spectrum, NEUTRAL_TOLERANCE};
use ep_core::stability_scan::stability_changes_jacobian;
use ep_core::{Error, EulerPoincare, Trajectory};

/// How to build an equilibrium of a family: the state, or a message saying why there is none.
pub type EquilibriumFn<S, const N: usize> =
    fn(&S, &EquilibriumChoice) -> Result<SVector<f64, N>, String>;

/// System-specific pictures from a trajectory recorded at every step.
pub type PanelsFn<S, const N: usize> = fn(&S, &Trajectory<N>) -> Result<Vec<Panel>, Error>;

/// A run with its sensitivities (`ep sensitivity`): [`crate::integrate::sensitivity_of`] for
/// the system's parameter count.
pub type SensitivityFn<S, const N: usize> =
    fn(&S, SVector<f64, N>, &RunSettings, f64) -> Result<SensitivityResult, CliError>;

/// A condition on several parameters together: `Err` names them and says why.
pub type JointDomainFn<S> = fn(&S) -> Result<(), String>;

/// What the command line knows of a generated system beyond its declaration.
pub struct Spec<S, const N: usize> {
    /// Kebab-case name.
    pub name: &'static str,
    /// One line on what it is.
    pub description: &'static str,
    /// The algebra as printed, when the declaration's (`declared`) says too little.
    pub algebra: Option<&'static str>,
    /// What the state components are, for axis labels.
    pub state_label: &'static str,
    /// The initial state without `--state`.
    pub default_state: [f64; N],
    /// Default method, step, end time.
    pub defaults: RunDefaults,
    /// Built-in families of equilibria (the first is the default).
    pub families: &'static [FamilyInfo],
    /// The state of a family member.
    pub equilibrium: EquilibriumFn<S, N>,
    /// Extra pictures (empty for most systems).
    pub panels: Option<PanelsFn<S, N>>,
    /// The parameters whose domain is not every finite real (`--set` outside it is exit 2).
    pub domains: &'static [ParamDomain],
    /// A condition on several parameters together that the run needs, when there is one
    /// (e.g. Manakov's pair sums `j_a + j_b > 0`); the message names the parameters.
    pub joint_domain: Option<JointDomainFn<S>>,
    /// `ep sensitivity` for this system (`sensitivity_of::<S, N, P>` with `P` its field count).
    pub sensitivity: Option<SensitivityFn<S, N>>,
}

/// A generated system with its command-line [`Spec`].
pub struct Generated<S: 'static, const N: usize> {
    sys: S,
    spec: SpecRef<S, N>,
}

/// A [`Spec`]: a static table (the built-ins), or shared and freed with its last system (a
/// declaration made at run time, whose spec is built then).
enum SpecRef<S: 'static, const N: usize> {
    Static(&'static Spec<S, N>),
    Shared(std::sync::Arc<Spec<S, N>>),
}

impl<S, const N: usize> Clone for SpecRef<S, N> {
    fn clone(&self) -> Self {
        match self {
            SpecRef::Static(spec) => SpecRef::Static(spec),
            SpecRef::Shared(spec) => SpecRef::Shared(spec.clone()),
        }
    }
}

impl<S, const N: usize> std::ops::Deref for SpecRef<S, N> {
    type Target = Spec<S, N>;
    fn deref(&self) -> &Spec<S, N> {
        match self {
            SpecRef::Static(spec) => spec,
            SpecRef::Shared(spec) => spec,
        }
    }
}

impl<S: EulerPoincare<N> + Clone + 'static, const N: usize> Generated<S, N> {
    /// Pair `sys` with its spec.
    pub fn new(sys: S, spec: &'static Spec<S, N>) -> Self {
        Generated {
            sys,
            spec: SpecRef::Static(spec),
        }
    }

    /// Pair `sys` with a spec built at run time, owned by the system (and its clones).
    pub fn with_owned_spec(sys: S, spec: Spec<S, N>) -> Self {
        Generated {
            sys,
            spec: SpecRef::Shared(std::sync::Arc::new(spec)),
        }
    }

    /// Set a parameter of `sys`, with the closest names on a typo, and refuse a value outside
    /// the parameter's domain or one that breaks the joint domain, naming the parameter (the
    /// caller adds the system's name).
    fn set_on(&self, sys: &mut S, name: &str, value: f64) -> Result<(), CliError> {
        sys.set_parameter(name, value).map_err(|e| match e {
            Error::UnknownParameter { .. } => {
                unknown_name("parameter", name, sys.info().parameters)
            }
            other => CliError::from(other),
        })?;
        if let Some(d) = self.spec.domains.iter().find(|d| d.name == name) {
            d.check(value).map_err(CliError::usage)?;
        }
        if let Some(joint) = self.spec.joint_domain {
            joint(sys).map_err(CliError::usage)?;
        }
        Ok(())
    }

    /// The state of a family member for `sys` (a usage error when there is none).
    fn equilibrium(&self, sys: &S, at: &EquilibriumChoice) -> Result<SVector<f64, N>, CliError> {
        (self.spec.equilibrium)(sys, at).map_err(CliError::usage)
    }

    /// The linearization at `x` ([`Linearization::of`]).
    fn linearization(x: &SVector<f64, N>, spectrum: Spectrum) -> Result<Linearization, CliError> {
        Linearization::of(
            x.as_slice(),
            spectrum,
            "; use smaller equilibrium values (e.g. spin) or parameters",
        )
    }
}

impl<S: EulerPoincare<N> + Clone + 'static, const N: usize> CliSystem for Generated<S, N> {
    fn name(&self) -> &'static str {
        self.spec.name
    }

    fn description(&self) -> &'static str {
        self.spec.description
    }

    fn algebra(&self) -> String {
        let info = self.sys.info();
        let base = match (self.spec.algebra, info.algebra) {
            (Some(a), _) => a.to_string(),
            (None, "so3") => "so(3)".to_string(),
            (None, "se3") => "se(3)".to_string(),
            (None, "so31") => "so(3,1)".to_string(),
            (None, "poincare") => "poincaré".to_string(),
            (None, other) => format!("{other} ({}-dimensional)", info.basis.len()),
        };
        crate::interface::with_advected(base, info)
    }

    fn state_names(&self) -> Vec<&'static str> {
        self.sys.info().state.to_vec()
    }

    fn state_label(&self) -> &'static str {
        self.spec.state_label
    }

    fn invariant_names(&self) -> Vec<&'static str> {
        self.sys.conserved_names().to_vec()
    }

    fn parameters(&self) -> Vec<(&'static str, f64)> {
        self.sys.parameters()
    }

    fn set_parameter(&mut self, name: &str, value: f64) -> Result<(), CliError> {
        let mut sys = self.sys.clone();
        self.set_on(&mut sys, name, value)
            .map_err(|e| e.context(self.spec.name))?;
        self.sys = sys;
        Ok(())
    }

    fn default_state(&self) -> Vec<f64> {
        self.spec.default_state.to_vec()
    }

    fn run_defaults(&self) -> RunDefaults {
        self.spec.defaults
    }

    fn equations(&self, format: EquationFormat) -> String {
        match format {
            EquationFormat::Unicode => self.sys.info().equations_unicode.to_string(),
            EquationFormat::Latex => self.sys.equations_latex().to_string(),
        }
    }

    fn sensitivity(&self, x0: &[f64], st: &RunSettings) -> Result<SensitivityResult, CliError> {
        let Some(run) = self.spec.sensitivity else {
            return Err(no_sensitivity(self.spec.name));
        };
        if x0.len() != N {
            return Err(CliError::usage(format!(
                "{}: the state has {} components, expected {N}",
                self.spec.name,
                x0.len()
            )));
        }
        check_steps(fixed_steps(st, self.spec.defaults.dt), st)?;
        run(
            &self.sys,
            SVector::<f64, N>::from_column_slice(x0),
            st,
            self.spec.defaults.dt,
        )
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
        if x0.len() != N {
            return Err(CliError::usage(format!(
                "{}: the state has {} components, expected {N}",
                self.spec.name,
                x0.len()
            )));
        }
        let x0 = SVector::<f64, N>::from_column_slice(x0);
        let steps = fixed_steps(st, self.spec.defaults.dt);
        check_steps(steps, st)?;
        let mut notes = Vec::new();
        let want_panels = st.panels && self.spec.panels.is_some();
        let full_panels = want_panels && steps <= MAX_STEPS_FOR_PANELS;
        if want_panels && !full_panels {
            notes.push(format!(
                "skipped the {} picture: it reconstructs the attitude from every step, and this run has {steps:.3e}",
                self.spec.name
            ));
        }
        // Panels that reconstruct the group motion need every step; record them all and
        // keep every k-th afterwards, which is exactly what `record_every(k)` would keep.
        let record = if full_panels { 1 } else { st.record_every };
        check_recording(steps, st, record)?;
        let traj = integrate_planned(&self.sys, x0, st, self.spec.defaults.dt, record, None, plan)?;
        let panels = match (full_panels, self.spec.panels) {
            (true, Some(f)) => f(&self.sys, &traj)?,
            _ => Vec::new(),
        };
        let last = traj.len() - 1;
        let keep: Vec<usize> = (0..traj.len())
            .filter(|&k| k % (st.record_every / record) == 0 || k == last)
            .collect();
        let times: Vec<f64> = keep.iter().map(|&k| traj.times()[k]).collect();
        let kept: Vec<&SVector<f64, N>> = keep.iter().map(|&k| &traj.states()[k]).collect();
        let energy: Vec<f64> = kept.iter().map(|x| self.sys.energy(x)).collect();
        let conserved: Vec<Vec<f64>> = kept.iter().map(|x| self.sys.conserved(x)).collect();
        let invariants = Series::invariants(self.sys.conserved_names(), &conserved, &times);
        Ok(RunResult {
            method: st.method,
            state_names: self.state_names(),
            states: kept.iter().flat_map(|x| x.iter().copied()).collect(),
            energy: Some(Series {
                name: "energy",
                deviation: series_deviation(&times, &energy),
                values: energy,
            }),
            energy_conserved: !self.sys.has_force(),
            times,
            invariants,
            stats: *traj.stats(),
            panels,
            notes,
            events: EventRecord::of(&traj),
            dense: plan.dense.then(|| DenseRun::of(traj)),
        })
    }

    fn families(&self) -> &'static [FamilyInfo] {
        self.spec.families
    }

    fn linearize(&self, at: &EquilibriumChoice) -> Result<Linearization, CliError> {
        let x = self.equilibrium(&self.sys, at)?;
        Self::linearization(&x, stability::spectrum(&self.sys, &x)?)
    }

    fn linearize_state(&self, x: &[f64]) -> Result<Linearization, CliError> {
        if x.len() != N {
            return Err(CliError::usage(format!(
                "{}: the state has {} components, expected {N}",
                self.spec.name,
                x.len()
            )));
        }
        let x = SVector::<f64, N>::from_column_slice(x);
        Self::linearization(&x, stability::spectrum(&self.sys, &x)?)
    }

    fn sweep(&self, at: &EquilibriumChoice, q: &SweepQuery) -> Result<SweepResult, CliError> {
        let member = |p: f64| -> Result<(S, SVector<f64, N>), CliError> {
            let mut sys = self.sys.clone();
            let mut at = at.clone();
            match &q.target {
                SweepTarget::System(name) => self.set_on(&mut sys, name, p)?,
                SweepTarget::Family(i) => at.args[*i] = p,
            }
            let x = self.equilibrium(&sys, &at)?;
            Ok((sys, x))
        };
        // Both ends first, so that a family with no member there is a usage error, not a
        // failure in the middle of the bisection.
        member(q.from)?;
        member(q.to)?;
        let transitions = stability_changes_jacobian(
            |p| {
                let (sys, x) =
                    member(p).map_err(|e| Error::invalid("equilibrium", p, e.message()))?;
                stability::equilibrium_jacobian(&sys, &x)
            },
            q.from,
            q.to,
            q.samples,
            q.rtol,
            NEUTRAL_TOLERANCE,
        )?;
        // The spectrum at a critical value itself is on a knife's edge; the stable end of each
        // final bracket shows what is about to be lost.
        let changes = transitions
            .into_iter()
            .map(|t| {
                let (sys, x) = member(t.stable_side)?;
                Ok(StabilityChange {
                    critical: t.critical,
                    stable_side: t.stable_side,
                    unstable_side: t.unstable_side,
                    iterations: t.iterations,
                    at_stable_side: Self::linearization(&x, stability::spectrum(&sys, &x)?)?,
                })
            })
            .collect::<Result<Vec<_>, CliError>>()?;
        Ok(SweepResult {
            changes,
            samples: q.samples,
        })
    }

    fn energy_conserved(&self) -> bool {
        !self.sys.has_force()
    }

    fn section(&self, q: &SectionQuery) -> Result<SectionResult, CliError> {
        if self.sys.has_force() {
            return Err(CliError::usage(
                "the system is forced: its declared force changes the energy, so its orbits share no energy surface and a Poincaré section would show no invariant picture",
            ));
        }
        poincare_section::section(
            &self.sys,
            ep_core::dim::Const::<N>,
            self.spec.name,
            q,
            self.spec.defaults.dt,
            self.spec.defaults.t_end,
        )
    }

    fn system_info(&self) -> Option<&'static ep_core::SystemInfo> {
        Some(self.sys.info())
    }

    fn boxed_clone(&self) -> Box<dyn CliSystem> {
        Box::new(Generated {
            sys: self.sys.clone(),
            spec: self.spec.clone(),
        })
    }
}
