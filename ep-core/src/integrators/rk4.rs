//! Classical fourth-order Runge–Kutta.
//!
//! Explicit and cheap (four evaluations per step), but not structure preserving: energy and
//! Casimirs drift linearly in time. It is here as the baseline the geometric methods are measured
//! against, and because for short, smooth runs it is the fastest accurate choice.

use nalgebra::SVector;

use super::FixedStepper;
use crate::{Error, Stats, VectorField};

const SIXTH: f64 = 1.0 / 6.0;

/// The RK4 stepper; it carries no state between steps.
#[derive(Debug, Clone, Copy, Default)]
pub(crate) struct Rk4;

impl<const N: usize> FixedStepper<N> for Rk4 {
    #[inline(always)]
    fn step<F: VectorField<N> + ?Sized>(
        &mut self,
        field: &F,
        t: f64,
        h: f64,
        x: &SVector<f64, N>,
        _step: usize,
        stats: &mut Stats,
    ) -> Result<SVector<f64, N>, Error> {
        let half = 0.5 * h;
        let k1 = field.derivative(t, x);
        let k2 = field.derivative(t + half, &(x + k1 * half));
        let k3 = field.derivative(t + half, &(x + k2 * half));
        let k4 = field.derivative(t + h, &(x + k3 * h));
        stats.evaluations += 4;
        // A multiplication, not `h / 6`: the last step's h differs, so the division could not be
        // hoisted out of the loop.
        Ok((k1 + (k2 + k3) * 2.0 + k4) * (h * SIXTH))
    }
}
