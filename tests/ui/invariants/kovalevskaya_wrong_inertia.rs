use ep_core::prelude::*;

/// Kovalevskaya's quartic integral needs I = (2, 2, 1); with I3 = 1.1 it is not conserved, and
/// the exact zero test rejects it (the integral: S. Kowalevski, Acta Math. 12 (1889) 177–232).
#[euler_poincare(
    algebra = so3,
    velocity = [w1, w2, w3],
    momentum = [p1, p2, p3],
    advected(gamma = [g1, g2, g3], rep = vector),
    lagrangian = 0.5 * (2 * w1 * w1 + 2 * w2 * w2 + 1.1 * w3 * w3) - m * g * l * g1,
    conserved(
        kovalevskaya = (p1 * p1 / 4 - p2 * p2 / 4 - m * g * l * g1).powi(2)
            + (p1 * p2 / 2 - m * g * l * g2).powi(2),
    ),
)]
pub struct AlmostKovalevskaya {
    pub m: f64,
    pub g: f64,
    pub l: f64,
}

fn main() {}
