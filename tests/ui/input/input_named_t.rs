use ep_core::prelude::*;

/// `t` is the time; an input cannot take its name.
#[euler_poincare(
    algebra = so3,
    velocity = [w1, w2, w3],
    momentum = [p1, p2, p3],
    input = [t],
    lagrangian = 0.5 * a * (w1 * w1 + w2 * w2 + w3 * w3),
    force = [t, 0, 0],
)]
pub struct Sphere {
    pub a: f64,
}

fn main() {}
