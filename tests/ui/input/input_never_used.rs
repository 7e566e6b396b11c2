use ep_core::prelude::*;

/// `u2` is declared as an input but no force component reads it.
#[euler_poincare(
    algebra = so3,
    velocity = [w1, w2, w3],
    momentum = [p1, p2, p3],
    input = [u1, u2],
    lagrangian = 0.5 * (a * (w1 * w1 + w2 * w2) + c * w3 * w3),
    force = [u1, 0, -k * w3],
)]
pub struct Spacecraft {
    pub a: f64,
    pub c: f64,
    pub k: f64,
}

fn main() {
    // The rejected declaration still gets `ControlSystem<3, 2>` stubs: only the error above.
    let sc = Spacecraft { a: 1.0, c: 2.0, k: 0.1 };
    let _ = sc.input_jacobian(0.0, &SVector::<f64, 3>::zeros(), &SVector::<f64, 2>::zeros());
}
