//! Discrete step maps with exact derivatives, for optimal control and estimation:
//! `x_next = phi(x, u, p)`, one step of a fixed-step method of size `h` from `t = 0`, with
//! `A = d phi / dx`, `B = d phi / du` and `P = d phi / dp`.
//!
//! Nothing is differentiated here: a step map is a one-step run whose tangent is carried by
//! the sensitivity code (`sensitivity.rs`, the derivative of the discrete map itself: for the
//! Gauss–Legendre methods the linearized stage equations at the integrator's converged
//! stages), so `x_next` is the plain run's step bit for bit and `A` is what
//! [`Simulation::run_with_sensitivity`] returns for that step. `P` is the tangent forced by
//! the parameter Jacobian; for a controlled system the input `u` is held over the step (zero
//! order hold) and `B` is the tangent forced by the input Jacobian `dF/du`.

use nalgebra::{SMatrix, SVector};

use crate::control::{ClosedLoop, ControlLaw, ControlParamJacobian, ControlSystem};
use crate::{Error, Method, ParamJacobian, Simulation, VectorField};

/// One step's value and derivatives: `x_next`, `A = dx_next/dx` (`N × N`), `B =
/// dx_next/du` (`N × U`), `P = dx_next/dp` (`N × P`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StepJacobians<const N: usize, const U: usize, const P: usize> {
    /// `phi(x, u, p)`.
    pub x_next: SVector<f64, N>,
    /// `d phi / dx`.
    pub a: SMatrix<f64, N, N>,
    /// `d phi / du` (no columns for an autonomous system).
    pub b: SMatrix<f64, N, U>,
    /// `d phi / dp`, columns in the order of the system's parameters (its struct's fields).
    pub p: SMatrix<f64, N, P>,
}

/// One step of `method` with size `h` of `system`, as a map of the state (and the inputs).
///
/// ```
/// use ep_core::prelude::*;
/// use ep_core::{FnField, StepMap};
/// // dx/dt = -2x: one implicit-midpoint step is x (1 - h) / (1 + h), so A = (1 - h) / (1 + h).
/// let decay = FnField::new(|_t, x: &SVector<f64, 1>| x * -2.0)
///     .with_jacobian(|_t, _x: &SVector<f64, 1>| SMatrix::<f64, 1, 1>::new(-2.0));
/// let map = StepMap::new(&decay, Method::ImplicitMidpoint, 0.1)?;
/// let (x1, a) = map.derivative(&SVector::<f64, 1>::new(3.0))?;
/// assert!((a[(0, 0)] - 0.9 / 1.1).abs() < 1e-15);
/// assert!((x1[0] - 3.0 * 0.9 / 1.1).abs() < 1e-14);
/// # Ok::<(), ep_core::Error>(())
/// ```
#[derive(Debug, Clone, Copy)]
pub struct StepMap<'s, S: ?Sized, const N: usize> {
    system: &'s S,
    method: Method,
    h: f64,
}

impl<'s, S: ?Sized, const N: usize> StepMap<'s, S, N> {
    /// The step map of `system`: [`Error::InvalidSetting`] for a step that is not finite and
    /// positive, an adaptive method (it chooses its own steps, so it has no fixed-step map)
    /// or a method whose step has no derivative in ep (the coadjoint-orbit methods).
    pub fn new(system: &'s S, method: Method, h: f64) -> Result<Self, Error> {
        if !(h.is_finite() && h > 0.0) {
            return Err(Error::invalid("h", h, "the step must be finite and > 0"));
        }
        if matches!(method, Method::Dopri5 | Method::Dop853) {
            return Err(Error::invalid(
                "method",
                method.name(),
                "a step map takes one step of the given size, and this method chooses its own \
                 step sizes: use rk4, implicit-midpoint, gauss4 or gauss6",
            ));
        }
        crate::sensitivity::check_method(method)?;
        Ok(StepMap { system, method, h })
    }

    /// The step size.
    pub fn h(&self) -> f64 {
        self.h
    }

    /// The method.
    pub fn method(&self) -> Method {
        self.method
    }
}

impl<S: VectorField<N> + ?Sized, const N: usize> StepMap<'_, S, N> {
    fn simulation(&self, x: &SVector<f64, N>) -> Simulation<'_, S, N> {
        Simulation::new(self.system, *x)
            .method(self.method)
            .dt(self.h)
            .t_end(self.h)
    }

    /// `phi(x)`: one step from `x`.
    pub fn step(&self, x: &SVector<f64, N>) -> Result<SVector<f64, N>, Error> {
        Ok(*self.simulation(x).run()?.last())
    }

    /// `phi(x)` and `A = d phi / dx`.
    pub fn derivative(
        &self,
        x: &SVector<f64, N>,
    ) -> Result<(SVector<f64, N>, SMatrix<f64, N, N>), Error> {
        let (traj, a) = self.simulation(x).run_with_sensitivity()?;
        Ok((*traj.last(), a))
    }

    /// `phi(x)`, `A` and `P = d phi / dp` (with `B` empty: the system has no inputs).
    pub fn jacobians<const P: usize>(
        &self,
        x: &SVector<f64, N>,
    ) -> Result<StepJacobians<N, 0, P>, Error>
    where
        S: ParamJacobian<N, P>,
    {
        let run = self.simulation(x).run_with_param_sensitivity::<P>()?;
        Ok(StepJacobians {
            x_next: *run.trajectory.last(),
            a: run.dx_dx0,
            b: SMatrix::zeros(),
            p: run.dx_dp,
        })
    }
}

/// The input `u` held over the step.
#[derive(Debug, Clone, Copy)]
struct Hold<const U: usize>(SVector<f64, U>);

impl<const N: usize, const U: usize> ControlLaw<N, U> for Hold<U> {
    fn input(&self, _t: f64, _x: &SVector<f64, N>) -> SVector<f64, U> {
        self.0
    }

    /// A held input does not depend on the state, so the closed loop's Jacobian is the
    /// system's exact one (not finite differences).
    fn state_jacobian(&self, _t: f64, _x: &SVector<f64, N>) -> Option<SMatrix<f64, U, N>> {
        Some(SMatrix::zeros())
    }
}

impl<S: ?Sized, const N: usize> StepMap<'_, S, N> {
    /// `phi(x, u)` of a controlled system: one step with `u` held.
    pub fn step_controlled<const U: usize>(
        &self,
        x: &SVector<f64, N>,
        u: &SVector<f64, U>,
    ) -> Result<SVector<f64, N>, Error>
    where
        S: ControlSystem<N, U>,
    {
        let closed = ClosedLoop::new(self.system, Hold(*u));
        let run = Simulation::new(&closed, *x)
            .method(self.method)
            .dt(self.h)
            .t_end(self.h)
            .run()?;
        Ok(*run.last())
    }

    /// `phi(x, u)`, `A`, `B` and `P` of a controlled system, `u` held over the step: `B` is
    /// the tangent forced by `dF/du`, `P` the one forced by `dF/dp`, both along the same step.
    pub fn jacobians_controlled<const U: usize, const P: usize>(
        &self,
        x: &SVector<f64, N>,
        u: &SVector<f64, U>,
    ) -> Result<StepJacobians<N, U, P>, Error>
    where
        S: ControlSystem<N, U> + ControlParamJacobian<N, U, P>,
    {
        let closed = ClosedLoop::new(self.system, Hold(*u));
        let sim = Simulation::new(&closed, *x)
            .method(self.method)
            .dt(self.h)
            .t_end(self.h);
        let system = self.system;
        let held = *u;
        let by_input = |t: f64, y: &SVector<f64, N>| system.input_jacobian(t, y, &held);
        let (traj, with_b) = sim.run_tangent::<U>(&by_input)?;
        let by_parameter = |t: f64, y: &SVector<f64, N>| system.param_jacobian(t, y, &held);
        let (_, with_p) = sim.run_tangent::<P>(&by_parameter)?;
        Ok(StepJacobians {
            x_next: *traj.last(),
            a: with_b.phi,
            b: with_b.psi,
            p: with_p.psi,
        })
    }
}
