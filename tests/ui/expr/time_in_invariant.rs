use ep_core::prelude::*;

/// A conserved quantity cannot depend on time.
#[euler_poincare(
    algebra = so3,
    velocity = [w1, w2, w3],
    momentum = [p1, p2, p3],
    lagrangian = 0.5 * a * (w1 * w1 + w2 * w2 + w3 * w3),
    force = [0, 0, (om * t).cos()],
    conserved(tilted = p1 * p1 + p2 * p2 + t),
)]
pub struct Sphere {
    pub a: f64,
    pub om: f64,
}

fn main() {}
