use ep_core::prelude::*;

/// Two force components for three momentum components.
#[euler_poincare(
    algebra = so3,
    velocity = [w1, w2, w3],
    momentum = [p1, p2, p3],
    lagrangian = 0.5 * (a * (w1 * w1 + w2 * w2) + c * w3 * w3),
    force = [-k * w1, -k * w2],
)]
pub struct Spacecraft {
    pub a: f64,
    pub c: f64,
    pub k: f64,
}

fn main() {
    let sc = Spacecraft { a: 1.0, c: 2.0, k: 0.1 };
    let _ = sc.rhs(&SVector::<f64, 3>::zeros());
    let _ = sc.param_jacobian(&SVector::<f64, 3>::zeros());
}
