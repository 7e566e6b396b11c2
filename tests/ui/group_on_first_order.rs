use ep_core::prelude::*;

/// Group dependence on the first-order path is not supported yet.
#[euler_poincare(
    algebra = so3,
    group = [r11, r12, r13, r21, r22, r23, r31, r32, r33],
    velocity = [w1, w2, w3],
    momentum = [p1, p2, p3],
    lagrangian = s * w3 - k * r33,
    gauge(w1 = 0, w2 = 0),
)]
pub struct Spin {
    pub s: f64,
    pub k: f64,
}

fn main() {}
