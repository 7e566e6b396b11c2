use ep_core::prelude::*;

/// An exponent beyond MAX_EXPONENT (once `2.powi(i32::MAX)` silently gave a zero rhs).
#[euler_poincare(
    algebra = so3,
    velocity = [w1, w2, w3],
    momentum = [p1, p2, p3],
    lagrangian = 0.5 * (w1 * w1 + w2 * w2 + w3 * w3) + 2.powi(2147483647) * w1,
)]
pub struct Top {}

fn main() {}
