use ep_core::prelude::*;

/// Generic parameters are not supported.
#[euler_poincare(
    algebra = so3,
    velocity = [w1, w2, w3],
    momentum = [p1, p2, p3],
    lagrangian = 0.5 * (i1 * w1 * w1 + i2 * w2 * w2 + i3 * w3 * w3),
)]
pub struct RigidBody<T> {
    pub i1: T,
    pub i2: T,
    pub i3: T,
}

fn main() {}
