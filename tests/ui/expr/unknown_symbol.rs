use ep_core::prelude::*;

/// A typo in the Lagrangian; the stub impl keeps `main` free of follow-up errors.
#[euler_poincare(
    algebra = so3,
    velocity = [w1, w2, w3],
    momentum = [p1, p2, p3],
    lagrangian = 0.5 * (i1 * w1 * w1 + i2 * w2 * w2 + i3 * ww3 * w3),
)]
pub struct RigidBody {
    pub i1: f64,
    pub i2: f64,
    pub i3: f64,
}

fn main() {
    let body = RigidBody { i1: 1.0, i2: 2.0, i3: 3.0 };
    let x = SVector::<f64, 3>::new(1.0, 0.0, 0.0);
    let _ = body.rhs(&x);
}
