use ep_core::prelude::*;

/// [a, b] = b, but these matrices commute.
#[euler_poincare(
    algebra(basis = [a, b], brackets = [[a, b] = b]),
    group(names = [g11, g12, g21, g22], rep(a = [[1, 0], [0, 0]], b = [[0, 0], [0, 1]])),
    velocity = [u1, u2],
    momentum = [p1, p2],
    lagrangian = 0.5 * (u1 * u1 + u2 * u2) - k * g11,
)]
pub struct Affine {
    pub k: f64,
}

fn main() {}
