use ep_core::prelude::*;

/// A define may not reuse a declared name (here a field).
#[euler_poincare(
    algebra = so3,
    velocity = [w1, w2, w3],
    momentum = [p1, p2, p3],
    define(i = w1 * w1 + w2 * w2 + w3 * w3),
    lagrangian = 0.5 * i,
)]
pub struct Ball {
    pub i: f64,
}

fn main() {}
