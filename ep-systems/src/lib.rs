//! Physical systems for ep, each declared with `#[euler_poincare]` where the theory allows.
//! The `ep` command-line program that simulates them is the crate `ep-cli`.
//!
//! - [`FreeRigidBody`]: Euler's equations on so(3);
//! - [`HeavyTop`]: the heavy top on so(3) ⋉ R^3 with gravity advected;
//! - [`HeavyTopInSpace`]: the same top with the attitude R in the state (`group = [..]`);
//! - [`GravityGradientBody`]: a rigid body in a gravity gradient, `V(R)` through the attitude;
//! - [`Kirchhoff`]: a rigid body in ideal fluid on se(3).

pub mod dipole_in_field;
pub mod field_map;
pub mod forced;
pub mod gravity_gradient;
pub mod kirchhoff;
pub mod relativistic;
pub mod rigid_body;
pub mod so4;
pub mod tops;

pub use forced::{DampedSpacecraft, FrictionTop};
pub use gravity_gradient::GravityGradientBody;
pub use kirchhoff::Kirchhoff;
pub use relativistic::spinning::{FreeSpinningParticle, ReducedChargedParticle};
pub use rigid_body::FreeRigidBody;
pub use so4::{ManakovTop, RigidBodySo4};
pub use tops::{HeavyTop, HeavyTopInSpace, KovalevskayaTop, LagrangeTop};
