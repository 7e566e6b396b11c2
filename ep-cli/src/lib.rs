//! The `ep` command-line program: `src/main.rs` only calls [`main_with_args`].
//!
//! The modules, each depending only on those listed before it:
//!
//! - [`console`] (stdout and stderr that cannot panic), [`numbers`] (numbers in text), [`errors`] (exit status and one-line
//!   messages), [`values`] (parsers for the command line's values), [`args`] (the command
//!   line, clap derive);
//! - [`figure`] (what a picture shows), [`system`] (the object-safe
//!   [`CliSystem`](system::CliSystem) every system is seen through), [`progress`] (indicatif),
//!   [`integrate`] (a run as the settings say, with its budgets), [`output`] (CSV, JSON,
//!   files), [`plot`] (SVG);
//! - [`declared_system`] (the one `CliSystem` implementation for `#[euler_poincare]` systems),
//!   [`nutation`] (the tops' space-frame picture), [`systems`] (one file per family of
//!   systems), [`registry`] (the list of systems);
//! - [`energy_surface`] (a state onto a level set of the energy and invariants) and
//!   [`poincare_section`] (the section of a declared system), below [`declared_system`];
//! - the subcommands [`list`], [`equations`], [`simulate`], [`stability`], [`section`], [`g2`] and the
//!   [demonstration](demo); this file dispatches to them.

#[macro_use]
pub mod console;

pub mod args;
pub mod beam_json;
pub mod declared_system;
pub mod demo;
pub mod energy_surface;
pub mod equations;
pub mod errors;
pub mod figure;
pub mod g2;
pub mod g2_ring;
pub mod g2_scan;
pub mod integrate;
pub mod list;
pub mod merge;
pub mod numbers;
pub mod nutation;
pub mod output;
pub mod plot;
pub mod poincare_section;
pub mod progress;
pub mod registry;
pub mod runtime_system;
pub mod section;
pub mod sensitivity;
pub mod simulate;
pub mod stability;
pub mod system;
pub mod systems;
pub mod values;

use std::ffi::OsString;

use args::{Cli, Command, DemoArgs};
use clap::{CommandFactory, FromArgMatches};
use errors::CliError;

/// The clap command, with the list of equilibria in `ep stability --help`.
pub fn command() -> clap::Command {
    Cli::command().mut_subcommand("stability", |c| c.after_help(list::families_help()))
}

/// A clap error as one line: its `error:` line and any `tip:`.
fn clap_error(e: &clap::Error) -> CliError {
    let text = e.render().to_string();
    let mut parts: Vec<String> = Vec::new();
    let mut in_error = false;
    for line in text.lines() {
        let trimmed = line.trim();
        if let Some(rest) = trimmed.strip_prefix("error: ") {
            parts.push(rest.to_string());
            in_error = true;
        } else if trimmed.starts_with("tip: ") {
            parts.push(trimmed.to_string());
            in_error = false;
        } else if in_error && line.starts_with(' ') && !trimmed.is_empty() {
            // Continuation of the error, e.g. the missing arguments' names.
            if let Some(last) = parts.last_mut() {
                last.push(' ');
                last.push_str(trimmed);
            }
        } else {
            in_error = false;
        }
    }
    if parts.is_empty() {
        parts.push(
            text.lines()
                .next()
                .unwrap_or("invalid arguments")
                .to_string(),
        );
    }
    CliError::usage(format!("{} (see ep --help)", parts.join("; ")))
}

/// Parse the arguments and run; `Ok` also for `--help` and `--version`.
pub fn run<I, T>(args: I) -> Result<(), CliError>
where
    I: IntoIterator<Item = T>,
    T: Into<OsString> + Clone,
{
    let matches = match command().try_get_matches_from(args) {
        Ok(m) => m,
        Err(e) if !e.use_stderr() => {
            // --help, --version: clap's text on stdout.
            say_raw!("{}", e.render());
            return Ok(());
        }
        Err(e) => return Err(clap_error(&e)),
    };
    let cli = Cli::from_arg_matches(&matches).map_err(|e| clap_error(&e))?;
    let quiet = cli.quiet;
    match &cli.command {
        None => demo::run(
            &DemoArgs {
                out_dir: "ep-out".into(),
            },
            quiet,
        ),
        Some(Command::Demo(a)) => demo::run(a, quiet),
        Some(Command::List(a)) => list::run(a),
        Some(Command::Equations(a)) => equations::run(a),
        Some(Command::Simulate(a)) => simulate::run(a, quiet),
        Some(Command::Stability(a)) => stability::run(a),
        Some(Command::Sensitivity(a)) => sensitivity::run(a),
        Some(Command::G2(a)) => g2::run(a),
        Some(Command::Section(a)) => section::run(a),
        Some(Command::Merge(a)) => merge::run(a),
    }
}

/// Run with `args` (the program name first) and return the exit status, after printing any
/// error as one line on stderr.
pub fn main_with_args<I, T>(args: I) -> u8
where
    I: IntoIterator<Item = T>,
    T: Into<OsString> + Clone,
{
    match run(args) {
        Ok(()) => 0,
        Err(e) => {
            note!("ep: {}", e.message());
            e.exit_code()
        }
    }
}
