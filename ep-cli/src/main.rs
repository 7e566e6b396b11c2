//! The `ep` command-line program: see `ep --help`, and the `ep_cli` library for the logic.

use std::process::ExitCode;

fn main() -> ExitCode {
    ExitCode::from(ep_cli::cli::main_with_args(std::env::args_os()))
}
