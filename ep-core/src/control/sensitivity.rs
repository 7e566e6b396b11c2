//! Parameter sensitivities of a closed loop: `dx(t_end)/dp` with `df/dp` taken at the input the
//! law gives, `dF/dp(t, x, k(t, x))` (the law itself does not depend on the parameters).

use super::closed_loop::ClosedLoop;
use super::law::ControlLaw;
use super::system::{ControlParamJacobian, ControlSystem};
use crate::{Error, ParamSensitivity, Simulation};
use nalgebra::SVector;

impl<S, L, const N: usize, const U: usize> Simulation<'_, ClosedLoop<'_, S, L, U>, N>
where
    S: ControlSystem<N, U> + ?Sized,
    L: ControlLaw<N, U>,
{
    /// [`run_with_param_sensitivity`](Simulation::run_with_param_sensitivity) for a system driven
    /// by a law: `dx(t_end)/dx0` and `dx(t_end)/dp` for the system's `P` parameters
    /// ([`ControlParamJacobian`]), same steps and trajectory as a plain run.
    ///
    /// ```
    /// use ep_core::prelude::*;
    /// use ep_core::control::{ClosedLoop, NoInput};
    ///
    /// // dp/dt = c cos(t) on a sphere: p1(T) = p1(0) + c sin(T), so dp1(T)/dc = sin(T).
    /// #[euler_poincare(
    ///     algebra = so3,
    ///     velocity = [w1, w2, w3],
    ///     momentum = [p1, p2, p3],
    ///     lagrangian = 0.5 * i * (w1 * w1 + w2 * w2 + w3 * w3),
    ///     force = [c * t.cos(), 0, 0],
    /// )]
    /// struct Pushed { i: f64, c: f64 }
    ///
    /// let sys = Pushed { i: 2.0, c: 0.3 };
    /// let closed = ClosedLoop::new(&sys, NoInput);
    /// let x0 = SVector::<f64, 3>::new(0.1, 0.2, 0.3);
    /// let run = Simulation::new(&closed, x0)
    ///     .method(Method::Gauss6)
    ///     .dt(0.01)
    ///     .t_end(2.0)
    ///     .run_with_closed_loop_param_sensitivity::<2>()?;
    /// assert!((run.dx_dp[(0, 1)] - 2.0f64.sin()).abs() < 1e-12);
    /// assert_eq!(run.dx_dp[(0, 0)], 0.0);
    /// # Ok::<(), ep_core::Error>(())
    /// ```
    pub fn run_with_closed_loop_param_sensitivity<const P: usize>(
        &self,
    ) -> Result<ParamSensitivity<N, P>, Error>
    where
        S: ControlParamJacobian<N, U, P>,
    {
        let closed = self.field;
        let forcing = |t: f64, x: &SVector<f64, N>| {
            closed
                .system()
                .param_jacobian(t, x, &closed.law().input(t, x))
        };
        let (trajectory, tangent) = self.run_tangent(&forcing)?;
        Ok(ParamSensitivity {
            trajectory,
            dx_dx0: tangent.phi,
            dx_dp: tangent.psi,
        })
    }
}
