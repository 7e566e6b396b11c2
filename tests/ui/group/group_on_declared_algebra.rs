use ep_core::prelude::*;

/// A declared algebra has structure constants but no defining matrices: `group = [..]` needs
/// `group(names = [..], rep(..))` there.
#[euler_poincare(
    algebra(basis = [a, b], brackets = [[a, b] = b]),
    group = [g11, g12, g21, g22],
    velocity = [u, v],
    momentum = [pu, pv],
    lagrangian = 0.5 * (u * u + v * v) - k * g11,
)]
pub struct Affine {
    pub k: f64,
}

fn main() {}
