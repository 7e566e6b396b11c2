//! The built `ep` binary, run as a user runs it: every subcommand on every system, the
//! relativistic models, the storage ring, sections, sensitivities, forced systems, run-time
//! declarations, the error messages, and a table of extreme and malformed values. One module
//! per topic, in one test binary, so the test harness is linked once for all of them.

mod atomic_files;
mod checkpoint;
mod commands;
mod declaration;
mod errors;
mod export;
mod extremes;
mod forced;
mod g2;
mod large_declarations;
mod negative_values;
mod relativistic;
mod ring;
mod ring_lattice;
mod section;
mod sensitivity;
mod support;
