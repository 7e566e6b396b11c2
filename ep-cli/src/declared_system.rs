//! Declared systems: a system declared from text at run time (`ep simulate --declaration
//! FILE.ep`, the Python package's `ep.declare`), an [`ep_declare::Declaration`] as a
//! [`CliSystem`] ([`DeclaredCli`], run at its run-time state size, whatever it is). A
//! first-order declaration
//! runs the same way: its [`DeclaredSystem`] is its `ep_core::FirstOrderFlow` (state: configuration,
//! then the group matrix the flow carries).
//!
//! The file format is the attribute text itself (the inside of `#[euler_poincare(...)]`,
//! `//` comments allowed), with optional lines
//!
//! ```text
//! param NAME = VALUE
//! state = [V1, V2, ...]
//! ```
//!
//! giving parameter values and a default initial state. Those lines are blanked before the
//! text is declared, so the positions in error messages are the file's own. `--set NAME=VALUE`
//! overrides a `param` line, `--state` the `state` line.

use std::collections::BTreeMap;

use crate::declared_cli::DeclaredCli;
use crate::errors::CliError;
use crate::interface::CliSystem;
use crate::values;
use ep_declare::{Declaration, DeclaredSystem};

pub use crate::declared_cli::DECLARED_NAME;

/// A declaration as a boxed [`CliSystem`], of any state size.
pub fn from_declaration(declaration: Declaration) -> Result<Box<dyn CliSystem>, CliError> {
    from_declaration_with_state(declaration, None)
}

/// As [`from_declaration`], with the default initial state `state` (zeros without one).
pub fn from_declaration_with_state(
    declaration: Declaration,
    state: Option<&[f64]>,
) -> Result<Box<dyn CliSystem>, CliError> {
    let n = declaration.dimension();
    if let Some(x) = state {
        if x.len() != n {
            return Err(CliError::usage(format!(
                "the declaration's `state` has {} values, but its state has {n} components ({})",
                x.len(),
                declaration.state_names().join(", ")
            )));
        }
    }
    let sys = DeclaredSystem::new(&declaration)?;
    Ok(Box::new(DeclaredCli::new(sys, state)))
}

/// A declaration file read: the attribute text (with the `param` and `state` lines blanked),
/// the parameter values and the default state.
#[derive(Debug, Clone, PartialEq)]
pub struct DeclarationFile {
    /// The attribute text, line numbers as in the file.
    pub text: String,
    /// `param NAME = VALUE` lines.
    pub params: BTreeMap<String, f64>,
    /// `state = [..]`, if given.
    pub state: Option<Vec<f64>>,
}

/// Split a declaration file's `content` (named `path` in messages) into its parts.
pub fn read_declaration_file(path: &str, content: &str) -> Result<DeclarationFile, CliError> {
    let mut text = String::with_capacity(content.len());
    let mut params = BTreeMap::new();
    let mut state = None;
    for (k, line) in content.lines().enumerate() {
        let at = |msg: String| CliError::usage(format!("{path}: line {}: {msg}", k + 1));
        let trimmed = line.trim_start();
        if let Some(rest) = trimmed.strip_prefix("param ") {
            let (name, value) = values::assignment(rest).map_err(at)?;
            if params.insert(name.clone(), value).is_some() {
                return Err(at(format!("the parameter `{name}` is given twice")));
            }
            text.push('\n');
        } else if let Some(rest) = state_line(trimmed) {
            let inner = rest
                .trim()
                .strip_prefix('[')
                .and_then(|r| r.strip_suffix(']'))
                .ok_or_else(|| at("expected `state = [V1, V2, ...]`".to_string()))?;
            let values: Result<Vec<f64>, String> = inner
                .split(',')
                .map(str::trim)
                .filter(|s| !s.is_empty())
                .map(values::number)
                .collect();
            if state.replace(values.map_err(at)?).is_some() {
                return Err(at("`state` is given twice".to_string()));
            }
            text.push('\n');
        } else {
            text.push_str(line);
            text.push('\n');
        }
    }
    Ok(DeclarationFile {
        text,
        params,
        state,
    })
}

/// The part after `state =` of a `state = [..]` line.
fn state_line(line: &str) -> Option<&str> {
    let rest = line.strip_prefix("state")?;
    rest.trim_start().strip_prefix('=')
}

/// The system of the declaration file at `path`, with `set` overriding its `param` lines;
/// a bad declaration is one usage error `PATH: line L, column C: message`.
pub fn load_declaration(
    path: &std::path::Path,
    set: &[(String, f64)],
) -> Result<Box<dyn CliSystem>, CliError> {
    let shown = path.display().to_string();
    let content = std::fs::read_to_string(path)
        .map_err(|e| CliError::usage(format!("--declaration {shown}: cannot read it: {e}")))?;
    let mut file = read_declaration_file(&shown, &content)?;
    for (name, value) in set {
        file.params.insert(name.clone(), *value);
    }
    let declaration = ep_declare::declare(&file.text, &file.params)
        .map_err(|e| CliError::usage(format!("{shown}: {e}")))?;
    from_declaration_with_state(declaration, file.state.as_deref())
}
