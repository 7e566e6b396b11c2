use ep_core::prelude::*;

/// Pivot friction keeps |gamma|^2 but not the spin about the vertical, p . gamma: the proof
/// along the forced flow fails and says so.
#[euler_poincare(
    algebra = so3,
    velocity = [w1, w2, w3],
    momentum = [p1, p2, p3],
    advected(gamma = [g1, g2, g3], rep = vector),
    lagrangian = 0.5 * (i1 * w1 * w1 + i2 * w2 * w2 + i3 * w3 * w3) - mg * g3,
    force = [-k * w1, -k * w2, -k * w3],
    conserved(
        gravity_norm = g1 * g1 + g2 * g2 + g3 * g3,
        spin_along_gravity = p1 * g1 + p2 * g2 + p3 * g3,
    ),
)]
pub struct FrictionTop {
    pub i1: f64,
    pub i2: f64,
    pub i3: f64,
    pub mg: f64,
    pub k: f64,
}

fn main() {
    let top = FrictionTop { i1: 1.0, i2: 2.0, i3: 3.0, mg: 1.0, k: 0.1 };
    let _ = top.conserved(&SVector::<f64, 6>::zeros());
}
