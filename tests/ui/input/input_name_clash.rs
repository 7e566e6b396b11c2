use ep_core::prelude::*;

/// The input `k` has the name of a field.
#[euler_poincare(
    algebra = so3,
    velocity = [w1, w2, w3],
    momentum = [p1, p2, p3],
    input = [u, k],
    lagrangian = 0.5 * (a * (w1 * w1 + w2 * w2) + c * w3 * w3),
    force = [u, 0, -k * w3],
)]
pub struct Spacecraft {
    pub a: f64,
    pub c: f64,
    pub k: f64,
}

fn main() {}
