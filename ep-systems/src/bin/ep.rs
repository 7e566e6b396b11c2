//! The `ep` command-line program.

use std::process::ExitCode;

fn main() -> ExitCode {
    match ep_systems::demo::run_demo(100.0) {
        Ok(rows) => {
            println!("ep: the heavy top (I = (1, 1.5, 2.5), chi = (0.1, 0.2, 0.9), m g = 1) to t = 100");
            print!("{}", ep_systems::demo::format_table(&rows));
            ExitCode::SUCCESS
        }
        Err(e) => {
            eprintln!("ep: {e}");
            ExitCode::from(1)
        }
    }
}
