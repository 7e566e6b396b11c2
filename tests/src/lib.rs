//! Support code for ep's integration tests: hand-written oracle systems and the reference data.
//!
//! The oracles are written out by hand from the textbook equations (body frame, docs/ARCHITECTURE.md
//! conventions), independently of the `#[euler_poincare]` macro, so that the generated systems
//! can be checked against them; they also drive the integrator tests.

pub mod alloc_count;
pub mod at_size;
pub mod declarations;
pub mod differences;
pub mod elliptic;
pub mod fuzz;
pub mod lie_algebras;
pub mod oracles;
pub mod orthogonal;
pub mod reference;
pub mod twins;
