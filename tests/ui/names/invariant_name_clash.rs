use ep_core::prelude::*;

/// An invariant named like an advected component.
#[euler_poincare(
    algebra = so3,
    velocity = [w1, w2, w3],
    momentum = [p1, p2, p3],
    advected(gamma = [g1, g2, g3], rep = vector),
    lagrangian = 0.5 * (i1 * w1 * w1 + i2 * w2 * w2 + i3 * w3 * w3) - m * g * chi3 * g3,
    conserved(g1 = p1 * g1 + p2 * g2 + p3 * g3),
)]
pub struct HeavyTop {
    pub i1: f64,
    pub i2: f64,
    pub i3: f64,
    pub m: f64,
    pub g: f64,
    pub chi3: f64,
}

fn main() {}
