use ep_core::prelude::*;

/// so3 has its defining representation: no `rep(..)` to give.
#[euler_poincare(
    algebra = so3,
    group(names = [r11, r12, r13, r21, r22, r23, r31, r32, r33], rep(e1 = [[0, 0, 0], [0, 0, -1], [0, 1, 0]])),
    velocity = [w1, w2, w3],
    momentum = [p1, p2, p3],
    lagrangian = 0.5 * (w1 * w1 + w2 * w2 + w3 * w3) - k * r33,
)]
pub struct Top {
    pub k: f64,
}

fn main() {}
