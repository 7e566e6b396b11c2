//! The `ep` command-line program: see `ep --help`, and `ep_systems::cli` for the logic.

use std::process::ExitCode;

fn main() -> ExitCode {
    ExitCode::from(ep_systems::cli::main_with_args(std::env::args_os()))
}
