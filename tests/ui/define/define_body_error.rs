use ep_core::prelude::*;

/// An unknown name inside a define is reported at the define's tokens.
#[euler_poincare(
    algebra = so3,
    velocity = [w1, w2, w3],
    momentum = [p1, p2, p3],
    define(kinetic = 0.5 * i * (w1 * w1 + w2 * w2 + w4 * w3)),
    lagrangian = kinetic,
)]
pub struct Ball {
    pub i: f64,
}

fn main() {}
