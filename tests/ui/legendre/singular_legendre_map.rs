use ep_core::prelude::*;

/// `(w1 + w2)^2` gives a Hessian of rank 2 in (w1, w2, w3): the Legendre map cannot be inverted.
#[euler_poincare(
    algebra = so3,
    velocity = [w1, w2, w3],
    momentum = [p1, p2, p3],
    lagrangian = 0.5 * a * (w1 + w2) * (w1 + w2) + 0.5 * b * w3 * w3,
)]
pub struct Degenerate {
    pub a: f64,
    pub b: f64,
}

fn main() {}
