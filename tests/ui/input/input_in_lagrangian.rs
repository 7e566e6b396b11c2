use ep_core::prelude::*;

/// An input is read by forces only, not by the Lagrangian.
#[euler_poincare(
    algebra = so3,
    velocity = [w1, w2, w3],
    momentum = [p1, p2, p3],
    input = [u],
    lagrangian = 0.5 * a * (w1 * w1 + w2 * w2 + w3 * w3) + u * w1,
    force = [u, 0, 0],
)]
pub struct Sphere {
    pub a: f64,
}

fn main() {}
