//! The `ep` program as a library: the systems of ep-systems behind one object-safe interface,
//! and each subcommand as a typed request, a typed result and the function between them
//! ([`commands`]), with no clap and no printing. The command line (feature `cli`, on by
//! default, which the `ep` binary needs) fills the requests from its flags; the Python package
//! (`ep-python`, with `default-features = false`, so without clap, plotters or indicatif)
//! fills the same requests from its keywords.
//!
//! ```text
//! let request = SimulateRequest::new(SystemChoice::Builtin("heavy-top".into()));
//! let sim = ep_cli::commands::simulate::run(&request)?;   // sim.run: times, states, invariants
//! ```
//!
//! The modules, each depending only on those listed before it (folders included: no folder
//! imports one that imports it back):
//!
//! - infrastructure: `console` (feature `cli`: stdout and stderr that cannot panic, the only
//!   printing), [`numbers`] (numbers in text), [`errors`] (exit status and one-line messages), [`values`] (parsers for the values
//!   the command line takes), [`figure`] (what a picture shows), [`progress`] (watching a long
//!   run), [`run_plan`] (what a library caller asks of a run beyond its settings: events,
//!   dense output, a watcher), [`interface`] (the object-safe [`CliSystem`](interface::CliSystem) every system is
//!   seen through, and the data it takes and gives), [`integrate`] (a run as its settings say,
//!   with its budgets);
//! - the adapters: [`energy_surface`] and [`poincare_section`] (the section of a generated
//!   system), [`nutation`] (the tops' space-frame picture), [`generated_system`] (the one
//!   `CliSystem` implementation for the systems `#[euler_poincare]` generated),
//!   [`declared_system`] (a system declared from text at run time, through the same adapter);
//! - [`systems`]: the list of systems (`systems::all`, `systems::find`), one file per family;
//! - [`output`]: output files, CSV, JSON, the standard panels of a run; with `cli` the SVG
//!   renderer and the progress bars;
//! - [`commands`]: the subcommands, one file each (request, result, run, renderings; with
//!   `cli` the front end that writes and prints);
//! - `cli` (feature `cli`): the clap definition and the dispatch, `cli::main_with_args`.

#[cfg(feature = "cli")]
#[macro_use]
pub mod console;

#[cfg(feature = "cli")]
pub mod cli;
pub mod commands;
pub mod declared_cli;
pub mod declared_system;
pub mod energy_surface;
pub mod errors;
pub mod figure;
pub mod generated_system;
pub mod integrate;
pub mod interface;
pub mod interrupt;
pub mod numbers;
pub mod nutation;
pub mod output;
pub mod poincare_section;
pub mod progress;
pub mod run_plan;
pub mod systems;
pub mod values;
