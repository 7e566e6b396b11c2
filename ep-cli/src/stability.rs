//! `ep stability`: the spectrum of the linearization at a built-in equilibrium, or the
//! parameter value where a family of equilibria loses stability.
//!
//! Names given with `--set` or inside `--equilibrium` are looked up first among the system's
//! parameters, then among the family's (`spin`, `axis`, ...), so `--set spin=5` and
//! `--equilibrium upright,spin=5` mean the same.

use crate::args::StabilityArgs;
use crate::errors::{unknown_name, CliError};
use crate::numbers::short;
use crate::output::{self, assignments};
use crate::simulate::configured_system;
use crate::system::{
    CliSystem, EquilibriumChoice, FamilyInfo, Linearization, SweepQuery, SweepTarget,
};
use serde_json::{json, Value};
use std::fmt::Write as _;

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

/// Run `ep stability`.
pub fn run(args: &StabilityArgs) -> Result<(), CliError> {
    let mut sys = configured_system(&args.system, &[])?;
    let families = sys.families();
    let spec = args.equilibrium.clone().unwrap_or_default();
    let family: &'static FamilyInfo = match &spec.family {
        Some(name) => families
            .iter()
            .find(|f| f.name == name.as_str())
            .ok_or_else(|| {
                let names: Vec<&str> = families.iter().map(|f| f.name).collect();
                unknown_name("equilibrium", name, &names).context(sys.name())
            })?,
        None if args.state.is_some() => families.first().unwrap_or(&NO_FAMILY),
        None => families
            .first()
            .ok_or_else(|| CliError::usage(format!("{} has no built-in equilibria", sys.name())))?,
    };
    let mut values: Vec<f64> = family.params.iter().map(|p| p.default).collect();
    for (name, value) in args.set.iter().chain(spec.args.iter()) {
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
    if let Some(x) = &args.state {
        let lin = sys
            .linearize_state(&x.0)
            .map_err(|e| e.context(sys.name()))?;
        return report(sys.as_ref(), "the given state", &lin, None, args.json);
    }
    if let Some(sweep) = &args.sweep {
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
            rtol: args.rtol,
        };
        let result = sys.sweep(&at, &q).map_err(|e| e.context(sys.name()))?;
        let heading = describe_choice(&at, Some(&sweep.name));
        let mut sweep_json = serde_json::Map::new();
        sweep_json.insert("critical".into(), json!(result.critical));
        sweep_json.insert("parameter".into(), json!(sweep.name));
        sweep_json.insert("from".into(), json!(sweep.from));
        sweep_json.insert("to".into(), json!(sweep.to));
        sweep_json.insert("stable_side".into(), json!(result.stable_side));
        sweep_json.insert("unstable_side".into(), json!(result.unstable_side));
        sweep_json.insert("iterations".into(), json!(result.iterations));
        if args.json {
            return report(
                sys.as_ref(),
                &heading,
                &result.at_stable_side,
                Some(sweep_json),
                true,
            );
        }
        say!(
            "{}: {heading}, parameters {}",
            sys.name(),
            assignments(&without(&sys.parameters(), &sweep.name))
        );
        say!(
            "critical {} = {:.12} (spectrally stable at {}, unstable at {}; {} bisection steps)",
            sweep.name,
            result.critical,
            result.stable_side,
            result.unstable_side,
            result.iterations
        );
        say_raw!(
            "{}",
            eigen_text(
                &sys.state_names(),
                &result.at_stable_side,
                &format!(
                    "at the stable side, {} = {}",
                    sweep.name, result.stable_side
                )
            )
        );
        return Ok(());
    }
    let lin = sys.linearize(&at).map_err(|e| e.context(sys.name()))?;
    report(
        sys.as_ref(),
        &describe_choice(&at, None),
        &lin,
        None,
        args.json,
    )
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

/// Print a linearization (and a sweep's extra keys) as text or JSON.
fn report(
    sys: &dyn CliSystem,
    heading: &str,
    lin: &Linearization,
    sweep: Option<serde_json::Map<String, Value>>,
    as_json: bool,
) -> Result<(), CliError> {
    if as_json {
        let mut m = output::linearization_json(&sys.state_names(), lin);
        m.insert("system".into(), json!(sys.name()));
        m.insert("equilibrium".into(), json!(heading));
        m.insert(
            "parameters".into(),
            Value::Object(
                sys.parameters()
                    .into_iter()
                    .map(|(n, v)| (n.to_string(), json!(v)))
                    .collect(),
            ),
        );
        if let Some(s) = sweep {
            if let Some(c) = s.get("critical") {
                m.insert("critical".into(), c.clone());
            }
            m.insert("sweep".into(), Value::Object(s));
        }
        say!("{}", Value::Object(m));
    } else {
        say!(
            "{}: {heading}, parameters {}",
            sys.name(),
            assignments(&sys.parameters())
        );
        say_raw!("{}", eigen_text(&sys.state_names(), lin, "there"));
    }
    Ok(())
}
