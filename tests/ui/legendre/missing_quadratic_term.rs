use ep_core::prelude::*;

/// `w3` does not appear in the kinetic energy: the Legendre map is singular along it.
#[euler_poincare(
    algebra = so3,
    velocity = [w1, w2, w3],
    momentum = [p1, p2, p3],
    lagrangian = 0.5 * (i1 * w1 * w1 + i2 * w2 * w2),
)]
pub struct FlatBody {
    pub i1: f64,
    pub i2: f64,
}

fn main() {}
