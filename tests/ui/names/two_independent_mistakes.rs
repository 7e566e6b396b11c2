use ep_core::prelude::*;

/// Two independent mistakes: a velocity name and a momentum name each used twice. The macro
/// reports both, each at its own tokens (and the string path the same two, in the same order).
#[euler_poincare(
    algebra = so3,
    velocity = [w1, w2, w2],
    momentum = [p1, p1, p3],
    lagrangian = 0.5 * (i1 * w1 * w1 + i2 * w2 * w2),
)]
pub struct RigidBody {
    pub i1: f64,
    pub i2: f64,
}

fn main() {}
