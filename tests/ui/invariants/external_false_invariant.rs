use ep_core::prelude::*;

/// A potential f(Gamma) breaks the conservation of Pi_3: not conserved for every f.
#[euler_poincare(
    algebra = so3,
    velocity = [w1, w2, w3],
    momentum = [p1, p2, p3],
    advected(gamma = [g1, g2, g3], rep = vector),
    external(f(x, y, z)),
    lagrangian = 0.5 * (w1 * w1 + w2 * w2 + w3 * w3) + f(g1, g2, g3),
    conserved(axial = p3),
)]
pub struct Top {
    pub k: f64,
}

impl ExternalFunctions for Top {
    fn external(&self, _function: usize, _orders: &[u8], _args: &[f64]) -> f64 {
        0.0
    }
}

fn main() {}
