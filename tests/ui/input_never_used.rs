use ep_core::prelude::*;

/// `u2` is declared as an input but no force component reads it.
#[euler_poincare(
    algebra = so3,
    velocity = [w1, w2, w3],
    momentum = [p1, p2, p3],
    input = [u1, u2],
    lagrangian = 0.5 * (a * (w1 * w1 + w2 * w2) + c * w3 * w3),
    force = [u1, 0, -k * w3],
)]
pub struct Spacecraft {
    pub a: f64,
    pub c: f64,
    pub k: f64,
}

fn main() {}
