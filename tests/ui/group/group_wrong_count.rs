use ep_core::prelude::*;

/// se3's g is 4x4 affine: its top three rows have 12 entries, not 9.
#[euler_poincare(
    algebra = se3,
    group = [r11, r12, r13, r21, r22, r23, r31, r32, r33],
    velocity = [w1, w2, w3, v1, v2, v3],
    momentum = [p1, p2, p3, q1, q2, q3],
    lagrangian = 0.5 * (w1 * w1 + w2 * w2 + w3 * w3 + v1 * v1 + v2 * v2 + v3 * v3) - k * r33,
)]
pub struct Body {
    pub k: f64,
}

fn main() {}
