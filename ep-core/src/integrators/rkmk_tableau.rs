//! Runge–Kutta–Munthe-Kaas for any explicit Butcher tableau: the stages in the algebra.
//!
//! RKMK writes the solution over a step as `x(t_n + s) = exp(Theta(s)) · x_n` (the action of
//! [`LieMode`]) and integrates the ODE in the algebra
//!
//! ```text
//! Theta' = dexp^{-1}_Theta (h z(exp(Theta) · x_n)),   Theta(0) = 0,
//! ```
//!
//! with the tableau `(a, b, c)` (Munthe-Kaas, "Runge–Kutta methods on Lie groups", BIT 38
//! (1998), and "High order Runge–Kutta methods on manifolds", Appl. Numer. Math. 29 (1999)):
//!
//! ```text
//! u_i = sum_{j<i} a_ij k_j,   k_i = dexpinv_p(u_i, h z(t + c_i h, exp(u_i) · x_n)),
//! Theta = sum_i b_i k_i,      x_{n+1} = exp(Theta) · x_n,
//! ```
//!
//! `dexpinv_p` the series of `dexp^{-1}` truncated after `ad^{p-1}` for a method of order `p`
//! ([`LieMode::dexp_inv`]). Because the algebra ODE is an ordinary ODE for `Theta`, every
//! property of the tableau carries over: its order, an embedded pair's error estimate
//! `sum_i e_i k_i` (an algebra element, measured in the state by its first-order action), and
//! a continuous extension `Theta(theta h) = sum_i b_i(theta) k_i`. The adaptive pairs built on
//! this are in [`rkmk_adaptive`](super::rkmk_adaptive).

use super::dopri5 as dp;
use super::lie_mode::{Increment, LieMode};
use crate::Stats;
use crate::dim::{DefaultAllocator, Dim, DimAlloc, OVector, VectorFieldOf, dim_of};

/// Stages `range` of an RKMK step from `(t, x)` with step `h`, written into `k` (the stages
/// before `range.start` given): `None` when a stage state is not finite or the field stops
/// giving its generator (an adaptive method rejects the step).
#[allow(clippy::too_many_arguments)]
pub(crate) fn stages<F: VectorFieldOf<D> + ?Sized, D: Dim, const S: usize>(
    mode: &LieMode<D>,
    a: &[[f64; S]; S],
    c: &[f64; S],
    order: usize,
    field: &F,
    t: f64,
    h: f64,
    x: &OVector<f64, D>,
    k: &mut [Increment<D>; S],
    range: std::ops::Range<usize>,
    stats: &mut Stats,
) -> Option<()>
where
    DefaultAllocator: DimAlloc<D>,
{
    for i in range {
        let u = Increment::combination(dim_of(x), &a[i][..i], &k[..i]);
        let at = mode.flow(&u, x)?;
        let rate = mode.rate(field, t + c[i] * h, h, &at, stats).ok()?;
        k[i] = mode.dexp_inv(order, &u, &rate);
    }
    Some(())
}

/// The Dormand–Prince 5(4) tableau of [`dopri5`](super::dopri5) as full arrays: 7 stages, the
/// last at the update (`a_7j = b_j`).
pub(crate) mod dopri5 {
    use super::dp;

    pub(crate) const STAGES: usize = 7;
    pub(crate) const C: [f64; STAGES] = [0.0, dp::C2, dp::C3, dp::C4, dp::C5, 1.0, 1.0];
    pub(crate) const B: [f64; STAGES] = [dp::B1, 0.0, dp::B3, dp::B4, dp::B5, dp::B6, 0.0];
    pub(crate) const A: [[f64; STAGES]; STAGES] = [
        [0.0; STAGES],
        [dp::A21, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0],
        [dp::A31, dp::A32, 0.0, 0.0, 0.0, 0.0, 0.0],
        [dp::A41, dp::A42, dp::A43, 0.0, 0.0, 0.0, 0.0],
        [dp::A51, dp::A52, dp::A53, dp::A54, 0.0, 0.0, 0.0],
        [dp::A61, dp::A62, dp::A63, dp::A64, dp::A65, 0.0, 0.0],
        B,
    ];
    /// 5th- minus 4th-order weights.
    pub(crate) const E: [f64; STAGES] = [dp::E1, 0.0, dp::E3, dp::E4, dp::E5, dp::E6, dp::E7];
    /// Shampine's continuous extension (DOPRI5's `CONTD5`).
    pub(crate) const D: [f64; STAGES] = [dp::D1, 0.0, dp::D3, dp::D4, dp::D5, dp::D6, dp::D7];
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The full arrays are the tableau: rows sum to the nodes, the weights to 1, the error
    /// weights to 0.
    #[test]
    fn dopri5_arrays_are_consistent() {
        use dopri5::*;
        for i in 0..STAGES {
            let row: f64 = A[i].iter().sum();
            assert!((row - C[i]).abs() < 1e-14, "row {i}");
        }
        assert!((B.iter().sum::<f64>() - 1.0).abs() < 1e-15);
        assert!(E.iter().sum::<f64>().abs() < 1e-15);
    }
}
