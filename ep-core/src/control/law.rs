//! Control laws `u = k(t, x)`: what closes a [`ControlSystem`](super::ControlSystem)'s loop.

use nalgebra::{SMatrix, SVector};

/// An input given as a function of time and state: a feedback law or a schedule.
///
/// Every closure `Fn(f64, &SVector<f64, N>) -> SVector<f64, U>` is one (without a Jacobian).
/// A law that knows its exact `dk/dx` returns it from [`state_jacobian`](Self::state_jacobian);
/// the closed loop then has an exact Jacobian `dF/dx + dF/du dk/dx` too.
pub trait ControlLaw<const N: usize, const U: usize> {
    /// The input `u = k(t, x)`.
    fn input(&self, t: f64, x: &SVector<f64, N>) -> SVector<f64, U>;
    /// The exact `dk/dx`, if the law has one (`None`, the default, otherwise).
    fn state_jacobian(&self, _t: f64, _x: &SVector<f64, N>) -> Option<SMatrix<f64, U, N>> {
        None
    }
}

impl<F, const N: usize, const U: usize> ControlLaw<N, U> for F
where
    F: Fn(f64, &SVector<f64, N>) -> SVector<f64, U>,
{
    fn input(&self, t: f64, x: &SVector<f64, N>) -> SVector<f64, U> {
        self(t, x)
    }
}

/// The law of a system without inputs (`U = 0`), whose force reads only the time `t`.
#[derive(Debug, Clone, Copy, Default)]
pub struct NoInput;

impl<const N: usize> ControlLaw<N, 0> for NoInput {
    fn input(&self, _t: f64, _x: &SVector<f64, N>) -> SVector<f64, 0> {
        SVector::<f64, 0>::zeros()
    }

    fn state_jacobian(&self, _t: f64, _x: &SVector<f64, N>) -> Option<SMatrix<f64, 0, N>> {
        Some(SMatrix::<f64, 0, N>::zeros())
    }
}

/// The linear feedback `u = u_ref - K (x - x_ref)` about a reference state (an LQR gain about an
/// equilibrium, say), with its exact Jacobian `-K`.
///
/// ```
/// use ep_core::control::{ControlLaw, LinearFeedback};
/// use ep_core::nalgebra::{SMatrix, SVector};
/// let law = LinearFeedback::new(SMatrix::<f64, 1, 2>::new(2.0, 0.0))
///     .about(SVector::<f64, 2>::new(1.0, 0.0), SVector::<f64, 1>::new(0.5));
/// let u = law.input(0.0, &SVector::<f64, 2>::new(3.0, 7.0));
/// assert_eq!(u[0], 0.5 - 2.0 * (3.0 - 1.0));
/// ```
#[derive(Debug, Clone, Copy)]
pub struct LinearFeedback<const N: usize, const U: usize> {
    gain: SMatrix<f64, U, N>,
    reference: SVector<f64, N>,
    input_at_reference: SVector<f64, U>,
}

impl<const N: usize, const U: usize> LinearFeedback<N, U> {
    /// `u = -K x`.
    pub fn new(gain: SMatrix<f64, U, N>) -> Self {
        LinearFeedback {
            gain,
            reference: SVector::zeros(),
            input_at_reference: SVector::zeros(),
        }
    }

    /// `u = u_ref - K (x - x_ref)`.
    pub fn about(self, reference: SVector<f64, N>, input_at_reference: SVector<f64, U>) -> Self {
        LinearFeedback {
            reference,
            input_at_reference,
            ..self
        }
    }

    /// The gain `K`.
    pub fn gain(&self) -> &SMatrix<f64, U, N> {
        &self.gain
    }
}

impl<const N: usize, const U: usize> ControlLaw<N, U> for LinearFeedback<N, U> {
    fn input(&self, _t: f64, x: &SVector<f64, N>) -> SVector<f64, U> {
        self.input_at_reference - self.gain * (x - self.reference)
    }

    fn state_jacobian(&self, _t: f64, _x: &SVector<f64, N>) -> Option<SMatrix<f64, U, N>> {
        Some(-self.gain)
    }
}
