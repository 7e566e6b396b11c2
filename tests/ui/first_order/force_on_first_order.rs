use ep_core::prelude::*;

/// A Lagrangian linear in the velocity has no momentum equation to push.
#[euler_poincare(
    algebra = so3,
    velocity = [w1, w2, w3],
    momentum = [p1, p2, p3],
    advected(gamma = [g1, g2, g3], rep = vector),
    lagrangian = g1 * w1 + g2 * w2 + g3 * w3,
    force = [w1, 0, 0],
    gauge(w3 = 1),
)]
pub struct Linear {}

fn main() {}
