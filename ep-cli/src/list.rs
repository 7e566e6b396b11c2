//! `ep list`: what there is to explore.

use crate::args::ListArgs;
use crate::errors::CliError;
use crate::numbers::short;
use crate::output::assignments;
use crate::registry;
use crate::system::{CliSystem, FamilyInfo};
use serde_json::{json, Value};
use std::fmt::Write as _;

/// `upright(spin=5)` for people.
pub fn family_text(f: &FamilyInfo) -> String {
    let params: Vec<String> = f
        .params
        .iter()
        .map(|p| format!("{}={}", p.name, short(p.default)))
        .collect();
    format!("{}({})", f.name, params.join(", "))
}

/// One system as a block of text.
pub fn describe(sys: &dyn CliSystem) -> String {
    let mut out = String::new();
    let d = sys.run_defaults();
    let names = sys.state_names();
    let mut invariants = Vec::new();
    if sys.energy_conserved() {
        invariants.push("energy");
    }
    invariants.extend(sys.invariant_names());
    let families: Vec<String> = sys.families().iter().map(family_text).collect();
    let _ = writeln!(out, "{} - {}", sys.name(), sys.description());
    let _ = writeln!(out, "  algebra     {}", sys.algebra());
    let state = format!("state ({})", names.len());
    let _ = writeln!(out, "  {state:<12}{}", names.join(" "));
    let _ = writeln!(out, "  parameters  {}", assignments(&sys.parameters()));
    let conserved = if invariants.is_empty() {
        "none".to_string()
    } else {
        invariants.join(", ")
    };
    let _ = writeln!(out, "  conserved   {conserved}");
    if !sys.energy_conserved() {
        let _ = writeln!(
            out,
            "  energy      not conserved: changes at the power <f, xi> of the declared force"
        );
    }
    if let Some(energy) = sys.energy_definition() {
        let _ = writeln!(out, "  energy      {energy}");
    }
    let _ = writeln!(
        out,
        "  equilibria  {}",
        if families.is_empty() {
            "none".to_string()
        } else {
            families.join(", ")
        }
    );
    let _ = writeln!(
        out,
        "  defaults    {}, dt = {}, t_end = {}",
        d.method,
        short(d.dt),
        short(d.t_end)
    );
    out
}

/// One system as JSON.
fn describe_json(sys: &dyn CliSystem) -> Value {
    let d = sys.run_defaults();
    json!({
        "name": sys.name(),
        "description": sys.description(),
        "algebra": sys.algebra(),
        "state_size": sys.state_names().len(),
        "state_names": sys.state_names(),
        "parameters": sys.parameters().into_iter().map(|(n, v)| (n.to_string(), json!(v))).collect::<serde_json::Map<_, _>>(),
        "invariants": sys.invariant_names(),
        "energy_definition": sys.energy_definition(),
        "energy_conserved": sys.energy_conserved(),
        "equilibria": sys.families().iter().map(|f| json!({
            "name": f.name,
            "help": f.help,
            "parameters": f.params.iter().map(|p| (p.name.to_string(), json!(p.default))).collect::<serde_json::Map<_, _>>(),
        })).collect::<Vec<_>>(),
        "default_state": sys.default_state(),
        "defaults": { "method": d.method.name(), "dt": d.dt, "t_end": d.t_end },
    })
}

/// Run `ep list`.
pub fn run(args: &ListArgs) -> Result<(), CliError> {
    let systems = registry::all();
    if args.json {
        let all: Vec<Value> = systems.iter().map(|s| describe_json(s.as_ref())).collect();
        say!("{}", json!({ "systems": all }));
    } else {
        let blocks: Vec<String> = systems.iter().map(|s| describe(s.as_ref())).collect();
        say_raw!("{}", blocks.join("\n"));
    }
    Ok(())
}

/// The equilibria of every system, for `ep stability --help`.
pub fn families_help() -> String {
    let mut out = String::from(
        "Equilibria (--equilibrium FAMILY[,NAME=VALUE]...; family parameters may also be given with --set):\n",
    );
    for sys in registry::all() {
        for f in sys.families() {
            let _ = writeln!(
                out,
                "  {:<17} {:<32} {}",
                sys.name(),
                family_text(f),
                f.help
            );
        }
    }
    out.push_str(
        "\nA sweep (--sweep NAME=FROM..TO) varies one system or family parameter, the others fixed, and\n\
         bisects for the value where the largest real part of the spectrum leaves zero (relative to\n\
         |J|; see ep_core::stability). Exactly one end must be unstable.\n\n\
         Example, the sleeping top (critical spin 2 sqrt(i1 m g l) / i3 = 4):\n  \
         ep stability lagrange-top --set i1=1 --set i3=0.5 --set m=1 --set g=1 --set l=1 --sweep spin=0..10",
    );
    out
}
