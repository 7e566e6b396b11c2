use ep_core::prelude::*;

/// `r11` is not conserved, not even for R on SO(3): the proof modulo the group relations fails.
#[euler_poincare(
    algebra = so3,
    group = [r11, r12, r13, r21, r22, r23, r31, r32, r33],
    velocity = [w1, w2, w3],
    momentum = [p1, p2, p3],
    lagrangian = 0.5 * (i1 * w1 * w1 + i2 * w2 * w2 + i3 * w3 * w3),
    conserved(corner = r11),
)]
pub struct Body {
    pub i1: f64,
    pub i2: f64,
    pub i3: f64,
}

fn main() {}
