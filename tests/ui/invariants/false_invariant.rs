use ep_core::prelude::*;

/// `p1^2` is not conserved by the heavy top: the proof fails and prints dI/dt.
#[euler_poincare(
    algebra = so3,
    velocity = [w1, w2, w3],
    momentum = [p1, p2, p3],
    advected(gamma = [g1, g2, g3], rep = vector),
    lagrangian = 0.5 * (i1 * w1 * w1 + i2 * w2 * w2 + i3 * w3 * w3) - m * g * (chi1 * g1 + chi2 * g2 + chi3 * g3),
    conserved(
        gravity_norm = g1 * g1 + g2 * g2 + g3 * g3,
        first_momentum_squared = p1 * p1,
    ),
)]
pub struct HeavyTop {
    pub i1: f64,
    pub i2: f64,
    pub i3: f64,
    pub m: f64,
    pub g: f64,
    pub chi1: f64,
    pub chi2: f64,
    pub chi3: f64,
}

fn main() {
    let top = HeavyTop { i1: 1.0, i2: 2.0, i3: 3.0, m: 1.0, g: 1.0, chi1: 0.0, chi2: 0.0, chi3: 1.0 };
    let _ = top.conserved(&SVector::<f64, 6>::zeros());
}
