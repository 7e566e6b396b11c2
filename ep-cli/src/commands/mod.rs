//! The subcommands of the `ep` program, one file each, as a library: each file holds the
//! command's typed request (plain data, no clap), its typed result, the function that computes
//! one from the other (no printing), and the renderings of the result as text and JSON that
//! `ep` prints. The command line (`crate::cli`, feature `cli`) fills the requests from its
//! flags; the Python package fills the same requests from its keywords, so both run the same
//! code to the same numbers and errors.
//!
//! With the feature `cli`, each file also has the command's front end (`main`): it opens the
//! output files, runs the request, writes the files and prints, through the infrastructure of
//! [`crate::output`] and `crate::console`.
//!
//! - [`list`]: every system with its parameters and equilibria (`ep list`, `ep.systems()`);
//! - [`equations`]: a system's derived equations (`ep equations`, `ep.equations`);
//! - [`simulate`]: one run (`ep simulate`, `ep.simulate`);
//! - [`stability`]: the linearization at an equilibrium, or a sweep for where it changes;
//! - [`sensitivity`]: a run with `dx(T)/dx0` and `dx(T)/dp`;
//! - [`section`]: a Poincaré section;
//! - [`g2`]: the g-2 measurement, uniform field, storage ring, beams and scans (`ep.g2`);
//! - [`export`]: a system's equations as C source (`ep export`, `ep.casadi`);
//! - [`merge`]: the partial results of beam shards combined;
//! - [`demo`]: the demonstration `ep` runs without a subcommand.

pub mod demo;
pub mod equations;
pub mod export;
pub mod g2;
pub mod list;
pub mod merge;
pub mod section;
pub mod sensitivity;
pub mod simulate;
pub mod stability;
