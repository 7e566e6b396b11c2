//! `ep list`: what there is to explore, every system with its algebra, state, parameters (with
//! defaults), invariants, equilibria and default run ([`SystemSummary`]), as text or JSON; the
//! Python package's `ep.systems()` reads the same summaries: `run(&ListRequest)` gives one
//! [`SystemSummary`] per system, `text` and `json` what `ep list` prints of them.

use crate::interface::{CliSystem, FamilyInfo, RunDefaults};
use crate::numbers::{assignments, short};
use crate::systems;
use serde_json::{json, Value};
use std::fmt::Write as _;

/// `ep list` takes nothing: every system is listed, with its default parameters.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct ListRequest;

/// What `ep list` shows of one system.
#[derive(Debug, Clone, PartialEq)]
pub struct SystemSummary {
    /// The kebab-case name.
    pub name: &'static str,
    /// One line on what it is.
    pub description: &'static str,
    /// The algebra (and advected spaces) as text.
    pub algebra: String,
    /// The state components' names.
    pub state_names: Vec<&'static str>,
    /// The parameters with their default values.
    pub parameters: Vec<(&'static str, f64)>,
    /// The conserved quantities besides the energy.
    pub invariants: Vec<&'static str>,
    /// What `energy` means when it is not the Hamiltonian of a generated system.
    pub energy_definition: Option<&'static str>,
    /// Whether the energy is conserved (not for a forced system).
    pub energy_conserved: bool,
    /// The built-in families of equilibria.
    pub families: &'static [FamilyInfo],
    /// The initial state without `--state`.
    pub default_state: Vec<f64>,
    /// Default method, step and end time.
    pub defaults: RunDefaults,
}

impl SystemSummary {
    /// The summary of `sys` as it is (its current parameters).
    pub fn of(sys: &dyn CliSystem) -> Self {
        SystemSummary {
            name: sys.name(),
            description: sys.description(),
            algebra: sys.algebra(),
            state_names: sys.state_names(),
            parameters: sys.parameters(),
            invariants: sys.invariant_names(),
            energy_definition: sys.energy_definition(),
            energy_conserved: sys.energy_conserved(),
            families: sys.families(),
            default_state: sys.default_state(),
            defaults: sys.run_defaults(),
        }
    }

    /// The block of text `ep list` prints.
    pub fn text(&self) -> String {
        let mut out = String::new();
        let d = self.defaults;
        let names = &self.state_names;
        let mut invariants = Vec::new();
        if self.energy_conserved {
            invariants.push("energy");
        }
        invariants.extend(self.invariants.iter().copied());
        let families: Vec<String> = self.families.iter().map(family_text).collect();
        let _ = writeln!(out, "{} - {}", self.name, self.description);
        let _ = writeln!(out, "  algebra     {}", self.algebra);
        let state = format!("state ({})", names.len());
        let _ = writeln!(out, "  {state:<12}{}", names.join(" "));
        let _ = writeln!(out, "  parameters  {}", assignments(&self.parameters));
        let conserved = if invariants.is_empty() {
            "none".to_string()
        } else {
            invariants.join(", ")
        };
        let _ = writeln!(out, "  conserved   {conserved}");
        if !self.energy_conserved {
            let _ = writeln!(
                out,
                "  energy      not conserved: changes at the power <f, xi> of the declared force"
            );
        }
        if let Some(energy) = self.energy_definition {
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

    /// The JSON object `ep list --json` prints for the system.
    pub fn json(&self) -> Value {
        let d = self.defaults;
        json!({
            "name": self.name,
            "description": self.description,
            "algebra": self.algebra,
            "state_size": self.state_names.len(),
            "state_names": self.state_names,
            "parameters": self.parameters.iter().map(|(n, v)| (n.to_string(), json!(v))).collect::<serde_json::Map<_, _>>(),
            "invariants": self.invariants,
            "energy_definition": self.energy_definition,
            "energy_conserved": self.energy_conserved,
            "equilibria": self.families.iter().map(|f| json!({
                "name": f.name,
                "help": f.help,
                "parameters": f.params.iter().map(|p| (p.name.to_string(), json!(p.default))).collect::<serde_json::Map<_, _>>(),
            })).collect::<Vec<_>>(),
            "default_state": self.default_state,
            "defaults": { "method": d.method.name(), "dt": d.dt, "t_end": d.t_end },
        })
    }
}

/// Every system, in `ep list`'s order, with its default parameters.
pub fn run(_: &ListRequest) -> Vec<SystemSummary> {
    systems::all()
        .iter()
        .map(|s| SystemSummary::of(s.as_ref()))
        .collect()
}

/// The text `ep list` prints: one block per system, a blank line between them.
pub fn text(systems: &[SystemSummary]) -> String {
    let blocks: Vec<String> = systems.iter().map(SystemSummary::text).collect();
    blocks.join("\n")
}

/// The JSON `ep list --json` prints: `{"systems": [..]}`.
pub fn json(systems: &[SystemSummary]) -> Value {
    let all: Vec<Value> = systems.iter().map(SystemSummary::json).collect();
    json!({ "systems": all })
}

/// `ep list [--json]`: print [`text`] or [`json()`].
#[cfg(feature = "cli")]
pub fn main(request: &ListRequest, as_json: bool) {
    let systems = run(request);
    if as_json {
        say!("{}", json(&systems));
    } else {
        say_raw!("{}", text(&systems));
    }
}

/// `upright(spin=5)` for people.
pub fn family_text(f: &FamilyInfo) -> String {
    let params: Vec<String> = f
        .params
        .iter()
        .map(|p| format!("{}={}", p.name, short(p.default)))
        .collect();
    format!("{}({})", f.name, params.join(", "))
}

/// The equilibria of every system, for `ep stability --help`.
pub fn families_help() -> String {
    let mut out = String::from(
        "Equilibria (--equilibrium FAMILY[,NAME=VALUE]...; family parameters may also be given with --set):\n",
    );
    for sys in systems::all() {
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
