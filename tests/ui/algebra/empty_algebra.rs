use ep_core::prelude::*;

/// An algebra needs a basis.
#[euler_poincare(
    algebra(basis = [], brackets = []),
    velocity = [],
    momentum = [],
    lagrangian = 0,
)]
pub struct Nothing {}

fn main() {}
