use ep_core::prelude::*;

/// A constant that is NaN: `(-1).sqrt()`.
#[euler_poincare(
    algebra = so3,
    velocity = [w1, w2, w3],
    momentum = [p1, p2, p3],
    lagrangian = 0.5 * (w1 * w1 + w2 * w2 + w3 * w3) + (-1).sqrt() * w1,
)]
pub struct Top {}

fn main() {}
