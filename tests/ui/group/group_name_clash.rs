use ep_core::prelude::*;

/// A group entry named like the struct's field `m`.
#[euler_poincare(
    algebra = so3,
    group = [r11, r12, r13, r21, r22, r23, m, r32, r33],
    velocity = [w1, w2, w3],
    momentum = [p1, p2, p3],
    lagrangian = 0.5 * (w1 * w1 + w2 * w2 + w3 * w3) - m * r33,
)]
pub struct Top {
    pub m: f64,
}

fn main() {}
