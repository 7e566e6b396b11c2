use ep_core::prelude::*;

/// An external function named like a field.
#[euler_poincare(
    algebra = so3,
    velocity = [w1, w2, w3],
    momentum = [p1, p2, p3],
    advected(gamma = [g1, g2, g3], rep = vector),
    external(k(x, y, z)),
    lagrangian = 0.5 * (w1 * w1 + w2 * w2 + w3 * w3) + k(g1, g2, g3),
)]
pub struct Top {
    pub k: f64,
}

fn main() {}
