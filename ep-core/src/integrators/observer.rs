//! What a driver reports after each accepted step, for events and stored dense output.
//!
//! The drivers are generic over a [`StepObserver`]; a run without events or dense output uses
//! [`Unobserved`], whose `ACTIVE = false` removes every trace of the observation from the
//! monomorphized step loop (no copy of the previous state, no interpolant, no call).

use nalgebra::SVector;

use crate::dense::StepPolynomial;
use crate::Error;

/// Where an observer stops the run: the time and the state of a terminal event.
pub(crate) type Stop<const N: usize> = Option<(f64, SVector<f64, N>)>;

/// Watches the accepted steps of a run.
pub(crate) trait StepObserver<const N: usize> {
    /// Whether the driver must call the observer at all.
    const ACTIVE: bool;

    /// The run starts at `(t0, x0)`.
    fn start(&mut self, t0: f64, x0: &SVector<f64, N>);

    /// An accepted step from `(t0, x0)` to `(t1, x1)`; `dense` builds the step's interpolant
    /// (which can cost evaluations of the field, so it is called only when needed). Returns the
    /// point where a terminal event stops the run, if one does in this step.
    fn step<D: FnMut() -> StepPolynomial<N>>(
        &mut self,
        t0: f64,
        x0: &SVector<f64, N>,
        t1: f64,
        x1: &SVector<f64, N>,
        dense: D,
    ) -> Result<Stop<N>, Error>;
}

/// The observer of a plain run: nothing to do.
pub(crate) struct Unobserved;

impl<const N: usize> StepObserver<N> for Unobserved {
    const ACTIVE: bool = false;

    #[inline(always)]
    fn start(&mut self, _t0: f64, _x0: &SVector<f64, N>) {}

    #[inline(always)]
    fn step<D: FnMut() -> StepPolynomial<N>>(
        &mut self,
        _t0: f64,
        _x0: &SVector<f64, N>,
        _t1: f64,
        _x1: &SVector<f64, N>,
        _dense: D,
    ) -> Result<Stop<N>, Error> {
        Ok(None)
    }
}
