use ep_core::prelude::*;

/// rho(b) = 2 rho(a) represents the abelian algebra, but not faithfully.
#[euler_poincare(
    algebra(basis = [a, b]),
    group(names = [g11, g12, g21, g22], rep(a = [[1, 0], [0, 1]], b = [[2, 0], [0, 2]])),
    velocity = [u1, u2],
    momentum = [p1, p2],
    lagrangian = 0.5 * (u1 * u1 + u2 * u2) - k * g11,
)]
pub struct Scalings {
    pub k: f64,
}

fn main() {}
