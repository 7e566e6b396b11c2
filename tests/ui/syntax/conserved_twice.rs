use ep_core::prelude::*;

/// All invariants go in one `conserved(..)`.
#[euler_poincare(
    algebra = so3,
    velocity = [w1, w2, w3],
    momentum = [p1, p2, p3],
    lagrangian = 0.5 * (i1 * w1 * w1 + i2 * w2 * w2 + i3 * w3 * w3),
    conserved(casimir = p1 * p1 + p2 * p2 + p3 * p3),
    conserved(energy = p1 * p1 / i1 + p2 * p2 / i2 + p3 * p3 / i3),
)]
pub struct RigidBody {
    pub i1: f64,
    pub i2: f64,
    pub i3: f64,
}

fn main() {}
