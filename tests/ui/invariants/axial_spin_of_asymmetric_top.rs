use ep_core::prelude::*;

/// The axial spin p3 is conserved by the Lagrange top (I1 = I2), not when I1 and I2 differ.
#[euler_poincare(
    algebra = so3,
    velocity = [w1, w2, w3],
    momentum = [p1, p2, p3],
    advected(gamma = [g1, g2, g3], rep = vector),
    lagrangian = 0.5 * (i1 * w1 * w1 + i2 * w2 * w2 + i3 * w3 * w3) - m * g * l * g3,
    conserved(axial_spin = p3),
)]
pub struct AsymmetricTop {
    pub i1: f64,
    pub i2: f64,
    pub i3: f64,
    pub m: f64,
    pub g: f64,
    pub l: f64,
}

fn main() {}
