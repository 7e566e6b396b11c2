//! The `ep` program itself (feature `cli`): [`main_with_args`] parses the command line
//! ([`args`], clap), turns the subcommand's flags into its typed request, hands it to the
//! command's front end in [`crate::commands`], and turns any failure into one line on stderr
//! and an exit status. `src/main.rs` only calls [`main_with_args`].

pub mod args;

use std::ffi::OsString;
use std::path::Path;

use args::{Cli, Command};
use clap::{CommandFactory, FromArgMatches};

use crate::commands::{
    demo, equations, export, g2, list, merge, section, sensitivity, simulate, stability,
};
use crate::errors::CliError;

/// The clap command, with the list of equilibria in `ep stability --help`.
///
/// Every flag that takes a value takes one that starts with `-`, so a negative number is a
/// value (`--momentum-offset -0.002`, `--radial-amplitude -1e-3`): clap would otherwise read it
/// as a short flag and refuse it as unexpected (its `allow_negative_numbers` misses exponents).
/// Set here on every flag of every command, so a flag added later cannot forget it.
pub fn command() -> clap::Command {
    values_may_start_with_a_hyphen(
        Cli::command().mut_subcommand("stability", |c| c.after_help(list::families_help())),
    )
}

/// `cmd` and its subcommands with `allow_hyphen_values` on every flag that takes a value.
fn values_may_start_with_a_hyphen(cmd: clap::Command) -> clap::Command {
    let flags: Vec<clap::Id> = cmd
        .get_arguments()
        .filter(|a| a.get_action().takes_values() && !a.is_positional())
        .map(|a| a.get_id().clone())
        .collect();
    let subcommands: Vec<String> = cmd
        .get_subcommands()
        .map(|s| s.get_name().to_string())
        .collect();
    let cmd = flags
        .into_iter()
        .fold(cmd, |c, id| c.mut_arg(id, |a| a.allow_hyphen_values(true)));
    subcommands.iter().fold(cmd, |c, name| {
        c.mut_subcommand(name, values_may_start_with_a_hyphen)
    })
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
        None => demo::main(&demo::DemoRequest::default(), Path::new("ep-out")),
        Some(Command::Demo(a)) => demo::main(&a.request(), &a.out_dir),
        Some(Command::List(a)) => {
            list::main(&a.request(), a.json);
            Ok(())
        }
        Some(Command::Equations(a)) => equations::main(&a.request(), a.format()),
        Some(Command::Simulate(a)) => simulate::main(&a.request(quiet)?, &a.outputs(), quiet),
        Some(Command::Stability(a)) => stability::main(&a.request(), a.json),
        Some(Command::Sensitivity(a)) => sensitivity::main(&a.request()),
        Some(Command::G2(a)) => {
            let request = a.request();
            // A beam that keeps a checkpoint stops cleanly on SIGTERM/SIGINT (exit status 3).
            let checkpointed = request
                .ring
                .as_ref()
                .and_then(|r| r.beam.as_ref())
                .is_some_and(|b| b.checkpoint.is_some());
            if checkpointed {
                crate::interrupt::install();
            }
            g2::main(&request, &a.outputs())
        }
        Some(Command::Section(a)) => section::main(&a.request(), &a.outputs()),
        Some(Command::Merge(a)) => merge::main(&a.request()),
        Some(Command::Export(a)) => export::main(&a.request()),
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
