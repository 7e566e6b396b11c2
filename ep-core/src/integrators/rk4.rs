//! Classical fourth-order Runge–Kutta.
//!
//! Explicit and cheap (four evaluations per step), but not structure preserving: energy and
//! Casimirs drift linearly in time. It is here as the baseline the geometric methods are measured
//! against, and because for short, smooth runs it is the fastest accurate choice.

use super::FixedStepper;
use crate::dim::{DefaultAllocator, Dim, DimAlloc, OVector, VectorFieldOf, zeros};
use crate::{Error, Stats};

const SIXTH: f64 = 1.0 / 6.0;

/// The RK4 stepper: its four stages and the stage input, buffers for the run.
#[derive(Debug, Clone)]
pub(crate) struct Rk4<D: Dim>
where
    DefaultAllocator: DimAlloc<D>,
{
    k: [OVector<f64, D>; 4],
    y: OVector<f64, D>,
}

impl<D: Dim> Rk4<D>
where
    DefaultAllocator: DimAlloc<D>,
{
    pub(crate) fn new(d: D) -> Self {
        Rk4 {
            k: std::array::from_fn(|_| zeros(d)),
            y: zeros(d),
        }
    }
}

/// `y = x + k * w`, componentwise (the rounding of the vector expression `x + k * w`).
#[inline(always)]
fn axpy<D: Dim>(y: &mut OVector<f64, D>, x: &OVector<f64, D>, k: &OVector<f64, D>, w: f64)
where
    DefaultAllocator: DimAlloc<D>,
{
    for i in 0..x.nrows() {
        y[i] = x[i] + k[i] * w;
    }
}

impl<D: Dim> FixedStepper<D> for Rk4<D>
where
    DefaultAllocator: DimAlloc<D>,
{
    #[inline(always)]
    fn step<F: VectorFieldOf<D> + ?Sized>(
        &mut self,
        field: &F,
        t: f64,
        h: f64,
        x: &OVector<f64, D>,
        _step: usize,
        stats: &mut Stats,
        increment: &mut OVector<f64, D>,
    ) -> Result<(), Error> {
        let half = 0.5 * h;
        let [k1, k2, k3, k4] = &mut self.k;
        let y = &mut self.y;
        field.derivative_into(t, x, k1);
        axpy(y, x, k1, half);
        field.derivative_into(t + half, y, k2);
        axpy(y, x, k2, half);
        field.derivative_into(t + half, y, k3);
        axpy(y, x, k3, h);
        field.derivative_into(t + h, y, k4);
        stats.evaluations += 4;
        // A multiplication, not `h / 6`: the last step's h differs, so the division could not be
        // hoisted out of the loop.
        let w = h * SIXTH;
        for i in 0..x.nrows() {
            increment[i] = (k1[i] + (k2[i] + k3[i]) * 2.0 + k4[i]) * w;
        }
        Ok(())
    }
}
