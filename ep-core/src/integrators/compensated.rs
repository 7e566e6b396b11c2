//! Compensated (Kahan) summation of the state update `x_{n+1} = x_n + increment`.
//!
//! Over a long run the increments are small compared to the state, so the plain sum
//! `x + increment` rounds away the low bits of every increment; the lost bits accumulate as a
//! random walk (and sometimes a systematic drift) that is larger than the integrator's own error
//! for the structure-preserving methods. Kahan's trick carries the rounding error of each
//! addition in a compensation vector and feeds it back into the next increment, so the
//! accumulated round-off stays at a few ulps of the state regardless of the number of steps.
//! Rust never reassociates floating-point arithmetic, so the compensation is not optimized away.

use super::finite::all_finite;
use crate::dim::{DefaultAllocator, Dim, DimAlloc, OVector, zeros};

/// A state carried together with the rounding error of its last update.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Compensated<D: Dim>
where
    DefaultAllocator: DimAlloc<D>,
{
    sum: OVector<f64, D>,
    compensation: OVector<f64, D>,
}

impl<const N: usize> Copy for Compensated<nalgebra::Const<N>> {}

impl<D: Dim> Compensated<D>
where
    DefaultAllocator: DimAlloc<D>,
{
    /// Start at `x` with no carried error.
    #[inline]
    pub(crate) fn new(x: OVector<f64, D>) -> Self {
        let compensation = zeros(x.shape_generic().0);
        Compensated {
            sum: x,
            compensation,
        }
    }

    /// The current state (the rounded sum).
    #[inline]
    pub(crate) fn value(&self) -> &OVector<f64, D> {
        &self.sum
    }

    /// `x += increment`, compensated.
    #[inline]
    pub(crate) fn add(&mut self, increment: &OVector<f64, D>) {
        for i in 0..self.sum.nrows() {
            let y = increment[i] - self.compensation[i];
            let t = self.sum[i] + y;
            self.compensation[i] = (t - self.sum[i]) - y;
            self.sum[i] = t;
        }
    }

    /// `self = base + increment`, compensated: [`add`](Self::add) on a copy of `base`, rounded
    /// identically, in one pass and without allocating.
    #[inline]
    pub(crate) fn set_sum(&mut self, base: &Compensated<D>, increment: &OVector<f64, D>) {
        for i in 0..self.sum.nrows() {
            let y = increment[i] - base.compensation[i];
            let t = base.sum[i] + y;
            self.compensation[i] = (t - base.sum[i]) - y;
            self.sum[i] = t;
        }
    }

    /// Whether every component of the state is finite.
    #[inline]
    pub(crate) fn is_finite(&self) -> bool {
        all_finite(&self.sum)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::SVector;

    /// Adding 0.1 ten million times: the plain sum is off by ~1e-9 (well known), the compensated
    /// one is the correctly rounded value of 10^7 * fl(0.1) to within an ulp.
    #[test]
    fn kahan_beats_plain_summation() {
        let inc = SVector::<f64, 1>::new(0.1);
        let mut plain = 0.0f64;
        let mut comp = Compensated::new(SVector::<f64, 1>::zeros());
        let n = 10_000_000;
        for _ in 0..n {
            plain += 0.1;
            comp.add(&inc);
        }
        // fl(0.1) * 1e7 in exact arithmetic is 1000000.0000000000555..., whose nearest double
        // is 1e6 exactly.
        let exact = 1.0e6;
        assert!(
            (plain - exact).abs() > 1e-6,
            "plain sum unexpectedly accurate: {plain}"
        );
        assert!((comp.value()[0] - exact).abs() <= f64::EPSILON * exact);
    }
}
