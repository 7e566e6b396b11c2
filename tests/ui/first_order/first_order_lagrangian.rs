use ep_core::prelude::*;

/// A Lagrangian linear in the velocity is first order: its EP equation is a constraint.
#[euler_poincare(
    algebra = so3,
    velocity = [w1, w2, w3],
    momentum = [p1, p2, p3],
    lagrangian = lambda * w3,
)]
pub struct Spinner {
    pub lambda: f64,
}

fn main() {}
