//! Physical systems for ep, each declared with `#[euler_poincare]`, and the logic of the `ep`
//! command-line program.
//!
//! - [`FreeRigidBody`]: Euler's equations on so(3);
//! - [`HeavyTop`]: the heavy top on so(3) ⋉ R^3 with gravity advected;
//! - [`Kirchhoff`]: a rigid body in ideal fluid on se(3).

pub mod cli;
pub mod demo;
pub mod kirchhoff;
pub mod relativistic;
pub mod rigid_body;
pub mod so4;
pub mod spinning;
pub mod tops;

pub use kirchhoff::Kirchhoff;
pub use rigid_body::FreeRigidBody;
pub use so4::{ManakovTop, RigidBodySo4};
pub use spinning::{FreeSpinningParticle, ReducedChargedParticle};
pub use tops::{HeavyTop, KovalevskayaTop, LagrangeTop};
