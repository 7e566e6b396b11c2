use ep_core::prelude::*;

/// A define that nothing uses is most likely a misspelt use: an error at its name.
#[euler_poincare(
    algebra = so3,
    velocity = [w1, w2, w3],
    momentum = [p1, p2, p3],
    define(kinetic = 0.5 * (w1 * w1 + w2 * w2 + w3 * w3), unused = w1),
    lagrangian = kinetic,
)]
pub struct Ball {
    pub i: f64,
}

fn main() {}
