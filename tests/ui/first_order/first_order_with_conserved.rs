use ep_core::prelude::*;

/// Invariants of a first-order system live on the group, not in `conserved(...)`.
#[euler_poincare(
    algebra = poincare,
    velocity = [wj1, wj2, wj3, wk1, wk2, wk3, v0, v1, v2, v3],
    momentum = [sj1, sj2, sj3, sk1, sk2, sk3, q0, q1, q2, q3],
    lagrangian = -m * v0 + lambda * wj3,
    gauge(v0 = 1, wj3 = 0),
    conserved(spin = sj3),
)]
pub struct Particle {
    pub m: f64,
    pub lambda: f64,
}

fn main() {}
