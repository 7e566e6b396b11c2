//! The systems of the `ep` program, one file per family of systems: each holds the command-line
//! description of its systems (a [`Spec`](crate::declared_system::Spec) for a declared system,
//! or a [`Model`](relativistic::model::Model)), their equilibria and extra pictures, and a
//! function that returns each system as a `Box<dyn CliSystem>`.
//!
//! To add a system: one new file here (say `pendulum.rs` with `pub fn pendulum() -> Box<dyn
//! CliSystem>`), its `pub mod` line below, and its line in [`crate::registry`].

pub mod forced;
pub mod gravity_gradient;
pub mod kirchhoff;
pub mod relativistic;
pub mod rigid_body;
pub mod rotation;
pub mod so4;
pub mod tops;
