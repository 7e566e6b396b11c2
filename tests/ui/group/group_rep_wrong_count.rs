use ep_core::prelude::*;

/// aff(1) in its 2x2 affine representation: g = [[s, t], [0, 1]] has two entries to name.
#[euler_poincare(
    algebra(basis = [a, b], brackets = [[a, b] = b]),
    group(names = [s, t, u], rep(a = [[1, 0], [0, 0]], b = [[0, 1], [0, 0]])),
    velocity = [u1, u2],
    momentum = [p1, p2],
    lagrangian = 0.5 * (u1 * u1 + u2 * u2) - k * t,
)]
pub struct Affine {
    pub k: f64,
}

fn main() {}
