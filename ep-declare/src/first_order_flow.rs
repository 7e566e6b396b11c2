//! The flow of a first-order declaration on plain slices: `ep_core::FirstOrderFlowOf` at `Dyn`
//! sizes over the declaration's [`RunTimeFirstOrder`], made once when the declaration is made,
//! for any configuration length, algebra and group. It runs the gauge solve and the flow that a
//! compiled `ep_core::FirstOrderFlow` runs (one generic implementation in ep-core), so a
//! declaration agrees with its `#[euler_poincare]` twin bit for bit.
//!
//! Each evaluation copies the state into a vector of the run-time size and the gauge solve makes
//! its own buffers (a few vectors and `D × D` matrices per call); nothing is kept between
//! calls, so the flow is shared by threads without locks.

use std::fmt;
use std::sync::Arc;

use ep_core::dim::VectorFieldOf;
use ep_core::nalgebra::{DMatrix, DVector, Dyn};
use ep_core::{Error, FirstOrderFlowOf};

use crate::declared_first_order::{FirstOrderParts, RunTimeFirstOrder};

/// A first-order declaration's flow evaluated on slices of the flow's state length.
pub struct SliceFlow {
    flow: FirstOrderFlowOf<Arc<RunTimeFirstOrder>, Dyn, Dyn, Dyn, Dyn>,
}

impl fmt::Debug for SliceFlow {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let (a, d, g, n) = self.flow.shape();
        write!(f, "SliceFlow {{ A: {a}, D: {d}, G: {g}, N: {n} }}")
    }
}

impl SliceFlow {
    /// The flow of `parts`; an error if its algebra and group do not fit together.
    pub fn new(parts: FirstOrderParts) -> Result<SliceFlow, Error> {
        let flow = FirstOrderFlowOf::new(Arc::new(RunTimeFirstOrder::new(parts)))?;
        Ok(SliceFlow { flow })
    }

    /// `(A, D, G)`: configuration length, algebra dimension, size of the group matrix carried.
    pub fn shape(&self) -> (usize, usize, usize) {
        let (a, d, g, _) = self.flow.shape();
        (a, d, g)
    }

    /// `dx/dt` into `out` (NaN where the gauge solve fails).
    pub fn rhs(&self, x: &[f64], out: &mut [f64]) {
        let x = DVector::from_column_slice(x);
        let mut dx = DVector::zeros(x.len());
        self.flow.derivative_into(0.0, &x, &mut dx);
        out.copy_from_slice(dx.as_slice());
    }

    /// The exact Jacobian into `out`, column-major `N × N`.
    pub fn jacobian_column_major(&self, x: &[f64], out: &mut [f64]) {
        let x = DVector::from_column_slice(x);
        let n = x.len();
        let mut j = DMatrix::zeros(n, n);
        if self.flow.exact_jacobian_into(0.0, &x, &mut j) {
            out.copy_from_slice(j.as_slice());
        } else {
            out.fill(f64::NAN);
        }
    }

    /// The velocity `xi(a)` (NaN where the gauge solve fails).
    pub fn velocity(&self, x: &[f64]) -> Vec<f64> {
        match self.flow.velocity(&DVector::from_column_slice(x)) {
            Ok(xi) => xi.as_slice().to_vec(),
            Err(_) => vec![f64::NAN; self.shape().1],
        }
    }

    /// `h = <mu(a), xi(a)> - l(xi(a), a)` (NaN where the gauge solve fails).
    pub fn energy(&self, x: &[f64]) -> f64 {
        let x = DVector::from_column_slice(x);
        match self.flow.velocity(&x) {
            Ok(xi) => {
                let a = &x.as_slice()[..self.shape().0];
                self.flow.system().energy(a, xi.as_slice())
            }
            Err(_) => f64::NAN,
        }
    }
}
