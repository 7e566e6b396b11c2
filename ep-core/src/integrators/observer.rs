//! What a driver reports after each accepted step, for events and stored dense output.
//!
//! The drivers are generic over a [`StepObserver`]; a run without events or dense output uses
//! [`Unobserved`], whose `ACTIVE = false` removes every trace of the observation from the
//! monomorphized step loop (no copy of the previous state, no interpolant, no call).

use crate::Error;
use crate::dense::StepPolynomial;
use crate::dim::{DefaultAllocator, Dim, DimAlloc, OVector};

/// Where an observer stops the run: the time and the state of a terminal event.
pub(crate) type Stop<D> = Option<(f64, OVector<f64, D>)>;

/// Watches the accepted steps of a run.
pub(crate) trait StepObserver<D: Dim>
where
    DefaultAllocator: DimAlloc<D>,
{
    /// Whether the driver must call the observer at all.
    const ACTIVE: bool;

    /// The run starts at `(t0, x0)`.
    fn start(&mut self, t0: f64, x0: &OVector<f64, D>);

    /// An accepted step from `(t0, x0)` to `(t1, x1)`; `dense` builds the step's interpolant
    /// (which can cost evaluations of the field, so it is called only when needed). Returns the
    /// point where a terminal event stops the run, if one does in this step.
    fn step<P: FnMut() -> StepPolynomial<D>>(
        &mut self,
        t0: f64,
        x0: &OVector<f64, D>,
        t1: f64,
        x1: &OVector<f64, D>,
        dense: P,
    ) -> Result<Stop<D>, Error>;
}

/// The observer of a plain run: nothing to do.
pub(crate) struct Unobserved;

impl<D: Dim> StepObserver<D> for Unobserved
where
    DefaultAllocator: DimAlloc<D>,
{
    const ACTIVE: bool = false;

    #[inline(always)]
    fn start(&mut self, _t0: f64, _x0: &OVector<f64, D>) {}

    #[inline(always)]
    fn step<P: FnMut() -> StepPolynomial<D>>(
        &mut self,
        _t0: f64,
        _x0: &OVector<f64, D>,
        _t1: f64,
        _x1: &OVector<f64, D>,
        _dense: P,
    ) -> Result<Stop<D>, Error> {
        Ok(None)
    }
}
