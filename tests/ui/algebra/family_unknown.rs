use ep_core::prelude::*;

/// `su(N)` is not a built-in family.
#[euler_poincare(
    algebra = su(2),
    velocity = [w1, w2, w3],
    momentum = [p1, p2, p3],
    lagrangian = 0.5 * (i1 * w1 * w1 + i2 * w2 * w2 + i3 * w3 * w3),
)]
pub struct RigidBody {
    pub i1: f64,
    pub i2: f64,
    pub i3: f64,
}

fn main() {}
