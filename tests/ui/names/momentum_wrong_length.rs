use ep_core::prelude::*;

/// se3 has dimension 6.
#[euler_poincare(
    algebra = se3,
    velocity = [w1, w2, w3, v1, v2, v3],
    momentum = [p1, p2, p3],
    lagrangian = 0.5 * (i1 * w1 * w1 + i2 * w2 * w2 + i3 * w3 * w3 + v1 * v1 + v2 * v2 + v3 * v3),
)]
pub struct RigidBody {
    pub i1: f64,
    pub i2: f64,
    pub i3: f64,
}

fn main() {}
