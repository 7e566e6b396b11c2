use ep_core::prelude::*;

/// A constant that is -inf: `(0 * w1).ln()`.
#[euler_poincare(
    algebra = so3,
    velocity = [w1, w2, w3],
    momentum = [p1, p2, p3],
    lagrangian = 0.5 * (w1 * w1 + w2 * w2 + w3 * w3) + (0 * w1).ln(),
)]
pub struct Top {}

fn main() {}
