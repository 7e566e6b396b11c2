use ep_core::prelude::*;

/// A tuple struct has no field names.
#[euler_poincare(
    algebra = so3,
    velocity = [w1, w2, w3],
    momentum = [p1, p2, p3],
    lagrangian = 0.5 * (w1 * w1 + w2 * w2 + w3 * w3),
)]
pub struct RigidBody(pub f64, pub f64);

fn main() {}
