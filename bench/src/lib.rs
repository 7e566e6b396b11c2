//! Baselines for ep's integrator benchmarks (`benches/integrators.rs`).
//!
//! The benchmark's claim is that the [`Simulation`](ep_core::Simulation) machinery (validation,
//! dispatch, compensated summation, finiteness checks, recording) costs little on top of the
//! arithmetic, so it is measured against the plainest possible loop over the same right-hand
//! side.

pub mod work_precision;

use ep_core::nalgebra::SVector;
use ep_core::LiePoisson;

/// `steps` classical RK4 steps of size `h` from `x0`, with nothing else: no time grid, no
/// compensation, no checks, no recording. Returns the final state.
#[inline]
pub fn bare_rk4<S: LiePoisson<N>, const N: usize>(
    sys: &S,
    x0: SVector<f64, N>,
    h: f64,
    steps: usize,
) -> SVector<f64, N> {
    let mut x = x0;
    let half = 0.5 * h;
    for _ in 0..steps {
        let k1 = sys.rhs(&x);
        let k2 = sys.rhs(&(x + k1 * half));
        let k3 = sys.rhs(&(x + k2 * half));
        let k4 = sys.rhs(&(x + k3 * h));
        x += (k1 + (k2 + k3) * 2.0 + k4) * (h / 6.0);
    }
    x
}
