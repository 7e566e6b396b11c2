use ep_core::prelude::*;

/// `fx` is not declared; `f` is.
#[euler_poincare(
    algebra = so3,
    velocity = [w1, w2, w3],
    momentum = [p1, p2, p3],
    advected(gamma = [g1, g2, g3], rep = vector),
    external(f(x, y, z)),
    lagrangian = 0.5 * (w1 * w1 + w2 * w2 + w3 * w3) + fx(g1, g2, g3),
)]
pub struct Top {
    pub k: f64,
}

fn main() {}
