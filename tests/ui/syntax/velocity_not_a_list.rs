use ep_core::prelude::*;

/// `velocity` takes a bracketed list of names.
#[euler_poincare(
    algebra = so3,
    velocity = w1,
    momentum = [p1, p2, p3],
    lagrangian = 0.5 * i1 * w1 * w1,
)]
pub struct RigidBody {
    pub i1: f64,
}

fn main() {}
