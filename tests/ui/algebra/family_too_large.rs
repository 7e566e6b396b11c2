use ep_core::prelude::*;

/// `so(N)` is built in for N ≤ MAX_BUILTIN_N = 20.
#[euler_poincare(
    algebra = so(64),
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
