//! `ep stability`: the spectrum of the linearization at a built-in equilibrium (or at a state
//! given as one), or the parameter value where a family of equilibria loses stability.
//!
//! Names given in the request's `set` or inside its `equilibrium` are looked up first among the
//! system's parameters, then among the family's (`spin`, `axis`, ...), so `--set spin=5` and
//! `--equilibrium upright,spin=5` mean the same. [`run`] gives a [`Stability`], which
//! [`Stability::text`] and [`Stability::json`] render.

use crate::commands::simulate::configured_system;
use crate::errors::{unknown_name, CliError};
use crate::interface::{
    CliSystem, EquilibriumChoice, FamilyInfo, Linearization, SweepQuery, SweepResult, SweepTarget,
};
use crate::numbers::{assignments, short};
use crate::output::json::{linearization_json, parameters};
use crate::values::{EquilibriumSpec, SweepSpec};
use serde_json::{json, Value};
use std::fmt::Write as _;

/// What to linearize: a system with its parameters, and an equilibrium (a family member, or a
/// given state), or a sweep of one parameter for where the family's stability changes.
#[derive(Debug, Clone, PartialEq)]
pub struct StabilityRequest {
    /// The system, as `ep list` names it.
    pub system: String,
    /// System or family parameters set by name, in order.
    pub set: Vec<(String, f64)>,
    /// The family and its parameters (`None`: the system's first family, its defaults).
    pub equilibrium: Option<EquilibriumSpec>,
    /// The parameter swept, and its interval.
    pub sweep: Option<SweepSpec>,
    /// A state to linearize at instead of a family member (it must be an equilibrium).
    pub state: Option<Vec<f64>>,
    /// Relative width of the final bisection bracket of a sweep.
    pub rtol: f64,
    /// Points a sweep samples (ends included) before bisecting every change between them.
    pub samples: usize,
}

/// What `ep stability` found.
pub struct Stability {
    /// The system, with the parameters of the analysis.
    pub system: Box<dyn CliSystem>,
    /// Which equilibrium, for people: `upright equilibrium (spin = 5)`, `the given state`.
    pub heading: String,
    /// The linearization, or the sweep.
    pub analysis: Analysis,
}

/// A linearization at one equilibrium, or a sweep.
pub enum Analysis {
    /// The linearization at the equilibrium.
    At(Linearization),
    /// Where stability changes along the sweep.
    Sweep {
        /// The sweep asked for.
        sweep: SweepSpec,
        /// What it found.
        result: SweepResult,
    },
}

/// Where a name given to `ep stability` belongs.
enum Owner {
    System,
    Family(usize),
}

/// Look `name` up among the system's parameters, then the family's.
fn owner(sys: &dyn CliSystem, family: &FamilyInfo, name: &str) -> Result<Owner, CliError> {
    let system: Vec<&str> = sys.parameters().into_iter().map(|(n, _)| n).collect();
    if system.contains(&name) {
        return Ok(Owner::System);
    }
    if let Some(i) = family.params.iter().position(|p| p.name == name) {
        return Ok(Owner::Family(i));
    }
    let mut valid = system;
    valid.extend(family.params.iter().map(|p| p.name));
    Err(unknown_name("parameter", name, &valid).context(format!(
        "{} ({} equilibrium)",
        sys.name(),
        family.name
    )))
}

/// Check a family parameter's value against its choices.
fn check_choice(family: &FamilyInfo, i: usize, value: f64) -> Result<(), CliError> {
    let p = &family.params[i];
    if p.choices.is_empty() || p.choices.contains(&value) {
        return Ok(());
    }
    let choices: Vec<String> = p.choices.iter().map(|c| short(*c)).collect();
    Err(CliError::usage(format!(
        "`{}` must be one of {}, got {}",
        p.name,
        choices.join(", "),
        short(value)
    )))
}

/// Run the request: resolve the family and every name, then linearize or sweep.
pub fn run(request: &StabilityRequest) -> Result<Stability, CliError> {
    let mut sys = configured_system(&request.system, &[])?;
    let families = sys.families();
    let spec = request.equilibrium.clone().unwrap_or_default();
    let family: &'static FamilyInfo = match &spec.family {
        Some(name) => families
            .iter()
            .find(|f| f.name == name.as_str())
            .ok_or_else(|| {
                let names: Vec<&str> = families.iter().map(|f| f.name).collect();
                unknown_name("equilibrium", name, &names).context(sys.name())
            })?,
        None if request.state.is_some() => families.first().unwrap_or(&NO_FAMILY),
        None => families
            .first()
            .ok_or_else(|| CliError::usage(format!("{} has no built-in equilibria", sys.name())))?,
    };
    let mut values: Vec<f64> = family.params.iter().map(|p| p.default).collect();
    for (name, value) in request.set.iter().chain(spec.args.iter()) {
        match owner(sys.as_ref(), family, name)? {
            Owner::System => sys.set_parameter(name, *value)?,
            Owner::Family(i) => {
                check_choice(family, i, *value)?;
                values[i] = *value;
            }
        }
    }
    let at = EquilibriumChoice {
        family,
        args: values,
    };
    if let Some(x) = &request.state {
        let lin = sys.linearize_state(x).map_err(|e| e.context(sys.name()))?;
        return Ok(Stability {
            system: sys,
            heading: "the given state".to_string(),
            analysis: Analysis::At(lin),
        });
    }
    if let Some(sweep) = &request.sweep {
        let target = match owner(sys.as_ref(), family, &sweep.name)? {
            Owner::System => SweepTarget::System(sweep.name.clone()),
            Owner::Family(i) if !family.params[i].choices.is_empty() => {
                return Err(CliError::usage(format!(
                    "`{}` takes discrete values and cannot be swept",
                    sweep.name
                )));
            }
            Owner::Family(i) => SweepTarget::Family(i),
        };
        let q = SweepQuery {
            target,
            name: sweep.name.clone(),
            from: sweep.from,
            to: sweep.to,
            rtol: request.rtol,
            samples: request.samples,
        };
        let result = sys.sweep(&at, &q).map_err(|e| e.context(sys.name()))?;
        return Ok(Stability {
            heading: describe_choice(&at, Some(&sweep.name)),
            system: sys,
            analysis: Analysis::Sweep {
                sweep: sweep.clone(),
                result,
            },
        });
    }
    let lin = sys.linearize(&at).map_err(|e| e.context(sys.name()))?;
    Ok(Stability {
        system: sys,
        heading: describe_choice(&at, None),
        analysis: Analysis::At(lin),
    })
}

impl Stability {
    /// The analysis for people.
    pub fn text(&self) -> String {
        let sys = self.system.as_ref();
        let heading = &self.heading;
        match &self.analysis {
            Analysis::At(lin) => format!(
                "{}: {heading}, parameters {}\n{}",
                sys.name(),
                assignments(&sys.parameters()),
                eigen_text(&sys.state_names(), lin, "there")
            ),
            Analysis::Sweep { sweep, result } => {
                let changes: Vec<String> = result
                    .changes
                    .iter()
                    .map(|c| {
                        format!(
                            "critical {} = {:.12} (spectrally stable at {}, unstable at {}; {} bisection steps)\n{}",
                            sweep.name,
                            c.critical,
                            c.stable_side,
                            c.unstable_side,
                            c.iterations,
                            eigen_text(
                                &sys.state_names(),
                                &c.at_stable_side,
                                &format!("at the stable side, {} = {}", sweep.name, c.stable_side)
                            )
                        )
                    })
                    .collect();
                format!(
                    "{}: {heading}, parameters {}\n{} change{} of stability on [{}, {}] ({} points sampled)\n{}",
                    sys.name(),
                    assignments(&without(&sys.parameters(), &sweep.name)),
                    changes.len(),
                    if changes.len() == 1 { "" } else { "s" },
                    sweep.from,
                    sweep.to,
                    result.samples,
                    changes.join("\n")
                )
            }
        }
    }

    /// The analysis as one JSON object: the linearization (`eigenvalues` as `[re, im]`), the
    /// system, the equilibrium and the parameters; for a sweep at the stable end of the final
    /// bracket, with `critical` and `sweep`.
    pub fn json(&self) -> Value {
        let sys = self.system.as_ref();
        let (lin, sweep) = match &self.analysis {
            Analysis::At(lin) => (lin, None),
            Analysis::Sweep { sweep, result } => {
                // The first change's numbers at the top of `sweep`, as when a sweep found one
                // change; all of them, in order, in `changes`.
                let first = &result.changes[0];
                let mut m = serde_json::Map::new();
                m.insert("critical".into(), json!(first.critical));
                m.insert("parameter".into(), json!(sweep.name));
                m.insert("from".into(), json!(sweep.from));
                m.insert("to".into(), json!(sweep.to));
                m.insert("stable_side".into(), json!(first.stable_side));
                m.insert("unstable_side".into(), json!(first.unstable_side));
                m.insert("iterations".into(), json!(first.iterations));
                m.insert("samples".into(), json!(result.samples));
                let changes: Vec<Value> = result
                    .changes
                    .iter()
                    .map(|c| {
                        json!({
                            "critical": c.critical,
                            "stable_side": c.stable_side,
                            "unstable_side": c.unstable_side,
                            "iterations": c.iterations,
                        })
                    })
                    .collect();
                m.insert("changes".into(), Value::Array(changes));
                (&first.at_stable_side, Some(m))
            }
        };
        let mut m = linearization_json(&sys.state_names(), lin);
        m.insert("system".into(), json!(sys.name()));
        m.insert("equilibrium".into(), json!(self.heading));
        m.insert("parameters".into(), parameters(sys));
        if let Some(s) = sweep {
            if let Some(c) = s.get("critical") {
                m.insert("critical".into(), c.clone());
            }
            m.insert("sweep".into(), Value::Object(s));
        }
        Value::Object(m)
    }
}

/// `ep stability`: print [`Stability::text`] or [`Stability::json`].
#[cfg(feature = "cli")]
pub fn main(request: &StabilityRequest, as_json: bool) -> Result<(), CliError> {
    let stability = run(request)?;
    if as_json {
        say!("{}", stability.json());
    } else {
        say_raw!("{}", stability.text());
    }
    Ok(())
}

/// Used only to label a `--state` linearization of a system without families.
static NO_FAMILY: FamilyInfo = FamilyInfo {
    name: "state",
    help: "",
    params: &[],
};

/// The parameters without the swept one (its value is the result).
fn without(pairs: &[(&'static str, f64)], name: &str) -> Vec<(&'static str, f64)> {
    pairs.iter().copied().filter(|(n, _)| *n != name).collect()
}

/// `upright equilibrium (spin = 5)`, or with `spin` swept.
fn describe_choice(at: &EquilibriumChoice, swept: Option<&str>) -> String {
    let params: Vec<String> = at
        .family
        .params
        .iter()
        .zip(&at.args)
        .map(|(p, v)| {
            if Some(p.name) == swept {
                format!("{} swept", p.name)
            } else {
                format!("{} = {}", p.name, short(*v))
            }
        })
        .collect();
    if params.is_empty() {
        format!("{} equilibrium", at.family.name)
    } else {
        format!("{} equilibrium ({})", at.family.name, params.join(", "))
    }
}

/// The eigenvalues for people.
fn eigen_text(names: &[&str], lin: &Linearization, when: &str) -> String {
    let mut out = String::new();
    let pairs: Vec<(&str, f64)> = names
        .iter()
        .copied()
        .zip(lin.state.iter().copied())
        .collect();
    let _ = writeln!(out, "equilibrium  {}", assignments(&pairs));
    let _ = writeln!(
        out,
        "eigenvalues of the linearization {when} (|J|_F = {}):",
        short(lin.jacobian_norm)
    );
    for (re, im) in &lin.eigenvalues {
        let _ = writeln!(out, "  {re:>+24.15e} {im:>+24.15e} i");
    }
    let largest = lin
        .eigenvalues
        .iter()
        .map(|e| e.0)
        .fold(f64::NEG_INFINITY, f64::max);
    let verdict = if lin.spectrally_stable {
        "spectrally stable (every real part is zero to the neutral tolerance)".to_string()
    } else {
        format!("unstable: growth rate {largest:.6e}")
    };
    let _ = writeln!(out, "verdict      {verdict}");
    out
}
