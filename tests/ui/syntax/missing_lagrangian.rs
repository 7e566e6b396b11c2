use ep_core::prelude::*;

/// No `lagrangian = ..`.
#[euler_poincare(
    algebra = so3,
    velocity = [w1, w2, w3],
    momentum = [p1, p2, p3],
)]
pub struct RigidBody {
    pub i1: f64,
    pub i2: f64,
    pub i3: f64,
}

fn main() {}
