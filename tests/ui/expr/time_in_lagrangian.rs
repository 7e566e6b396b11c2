use ep_core::prelude::*;

/// A Lagrangian that depends on time is not supported: only forces may read `t`.
#[euler_poincare(
    algebra = so3,
    velocity = [w1, w2, w3],
    momentum = [p1, p2, p3],
    lagrangian = 0.5 * (a * (w1 * w1 + w2 * w2) + c * t * w3 * w3),
    force = [0, 0, (om * t).cos()],
)]
pub struct Spacecraft {
    pub a: f64,
    pub c: f64,
    pub om: f64,
}

fn main() {}
