use ep_core::prelude::*;

/// The attribute goes on a struct.
#[euler_poincare(
    algebra = so3,
    velocity = [w1, w2, w3],
    momentum = [p1, p2, p3],
    lagrangian = 0.5 * (i1 * w1 * w1 + i2 * w2 * w2 + i3 * w3 * w3),
)]
pub enum RigidBody {
    Spinning,
}

fn main() {}
