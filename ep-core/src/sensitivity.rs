//! Sensitivities of a run: `dx(t_end)/dx0` and `dx(t_end)/dp` beside the trajectory.
//!
//! The run is the plain run (same steps, same trajectory, bit for bit); an observer carries the
//! derivative of each step's discrete map along (`sensitivity/step_derivative.rs`), with the exact Jacobian
//! of the field (the generated one for `#[euler_poincare]` systems) and, for parameters, the
//! generated [`ParamJacobian`]. For the Gauss–Legendre methods the stage values are the
//! integrator's converged stages (read back from its collocation polynomial, or the midpoint
//! `(x0 + x1) / 2`), and the linearized stage equations are solved for their derivatives, so
//! the result is the derivative of the numerical solution map and agrees with differences of
//! whole runs to the Newton tolerance. For the adaptive methods the accepted step sizes are
//! held fixed (internal differentiation): the dependence of the step-size choice on `x0` is
//! left out, which changes the result by about the local error tolerance.
//!
//! Cost per step: one Jacobian per stage (explicit methods also re-evaluate their stages) and,
//! for Gauss–Legendre, one LU of an `sN x sN` matrix with `N + P` right-hand sides.

mod step_derivative;
mod tableaus;

use nalgebra::{Const, SMatrix};

use crate::dense::StepPolynomial;
use crate::dim::{DefaultAllocator, Dim, DimAlloc, OMatrix, OVector, VectorFieldOf};
use crate::erased_field::ErasedField;
use crate::integrators::observer::{StepObserver, Stop};
use crate::simulation::SimulationOf;
use crate::trajectory::TrajectoryOf;
use crate::{Error, ParamJacobian, Stats, Trajectory};
pub(crate) use step_derivative::TangentAlloc;
use step_derivative::{Forcing, StepAt, Tangent};
use tableaus::Tableau;

/// `Ok` when `method`'s steps have a derivative here (a Runge–Kutta tableau), else the
/// [`Error::InvalidSetting`] the sensitivity runs give.
pub(crate) fn check_method(method: crate::Method) -> Result<(), Error> {
    tableaus::of(method).map(|_| ())
}

/// A run with its sensitivities to the initial state and the parameters; see
/// [`Simulation::run_with_param_sensitivity`](crate::SimulationOf::run_with_param_sensitivity).
#[derive(Debug, Clone)]
pub struct ParamSensitivity<const N: usize, const P: usize> {
    /// The trajectory, identical to that of [`Simulation::run`](crate::SimulationOf::run).
    pub trajectory: Trajectory<N>,
    /// `dx(t_end) / dx0`.
    pub dx_dx0: SMatrix<f64, N, N>,
    /// `dx(t_end) / dp`, columns in the order of [`ParamJacobian`]'s (the struct's fields).
    pub dx_dp: SMatrix<f64, N, P>,
}

/// The observer that carries the tangent along the accepted steps.
struct TangentObserver<'f, F: ?Sized, D: Dim, const P: usize>
where
    DefaultAllocator: TangentAlloc<D, P>,
{
    field: &'f F,
    tableau: Tableau,
    forcing: Forcing<'f, D, P>,
    tangent: Tangent<D, P>,
    stats: Stats,
}

impl<F: VectorFieldOf<D> + ?Sized, D: Dim, const P: usize> StepObserver<D>
    for TangentObserver<'_, F, D, P>
where
    DefaultAllocator: TangentAlloc<D, P>,
{
    const ACTIVE: bool = true;

    fn start(&mut self, _t0: f64, _x0: &OVector<f64, D>) {}

    fn step<Q: FnMut() -> StepPolynomial<D>>(
        &mut self,
        t0: f64,
        x0: &OVector<f64, D>,
        t1: f64,
        x1: &OVector<f64, D>,
        mut dense: Q,
    ) -> Result<Stop<D>, Error> {
        let h = t1 - t0;
        let stages: Option<Vec<OVector<f64, D>>> = if !self.tableau.implicit {
            None
        } else if self.tableau.c.len() == 1 {
            // The midpoint rule's one stage: x1 = x0 + h f(Y) and Y - x0 = (h/2) f(Y).
            Some(vec![(x0 + x1) * 0.5])
        } else {
            // The collocation polynomial passes through the converged stages.
            let poly = dense();
            Some(
                self.tableau
                    .c
                    .iter()
                    .map(|&c| poly.at(t0 + c * h))
                    .collect(),
            )
        };
        let at = StepAt {
            t: t0,
            h,
            x0,
            stages: stages.as_deref(),
        };
        self.tangent = step_derivative::advance(
            self.field,
            &self.tableau,
            self.forcing,
            &at,
            &self.tangent,
            &mut self.stats,
        )?;
        Ok(None)
    }
}

impl<F: VectorFieldOf<D> + ?Sized, D: Dim> SimulationOf<'_, F, D>
where
    DefaultAllocator: DimAlloc<D>,
{
    /// Run, and return beside the trajectory `dx(t_end)/dx0`, the derivative of the numerical
    /// solution with respect to the initial state. **Pinned.**
    ///
    /// Computed from the discrete variational equation with the field's exact Jacobian (finite
    /// differences if it has none); for the implicit methods it is the derivative of the
    /// discrete map itself, so it matches differences of whole runs. Dense output and events
    /// are not watched in this run. Errors: those of [`run`](Self::run), and
    /// [`Error::Singular`] if a linearized stage system cannot be solved.
    ///
    /// ```
    /// use ep_core::prelude::*;
    /// use ep_core::FnField;
    /// // dx/dt = -2x: x(t) = x0 e^{-2t}, so dx(1)/dx0 = e^{-2}.
    /// let decay = FnField::new(|_t, x: &SVector<f64, 1>| x * -2.0)
    ///     .with_jacobian(|_t, _x: &SVector<f64, 1>| SMatrix::<f64, 1, 1>::new(-2.0));
    /// let (traj, dx_dx0) = Simulation::new(&decay, SVector::<f64, 1>::new(3.0))
    ///     .method(Method::Gauss6)
    ///     .dt(0.05)
    ///     .t_end(1.0)
    ///     .run_with_sensitivity()?;
    /// // The exact flow's derivative, to the method's error (20 steps of order 6) ...
    /// assert!((dx_dx0[(0, 0)] - (-2.0f64).exp()).abs() < 1e-9);
    /// // ... and exactly the discrete map's: for a linear field x(T) = dx(T)/dx0 x0.
    /// assert!((dx_dx0[(0, 0)] - traj.last()[0] / 3.0).abs() < 1e-15);
    /// # Ok::<(), ep_core::Error>(())
    /// ```
    #[allow(clippy::type_complexity)]
    pub fn run_with_sensitivity(&self) -> Result<(TrajectoryOf<D>, OMatrix<f64, D, D>), Error>
    where
        DefaultAllocator: nalgebra::allocator::Allocator<D, Const<0>>,
    {
        let no_parameters = |_: f64, x: &OVector<f64, D>| {
            OMatrix::<f64, D, Const<0>>::zeros_generic(x.shape_generic().0, Const::<0>)
        };
        let (traj, tangent) = self.run_tangent(&no_parameters)?;
        Ok((traj, tangent.phi))
    }

    /// The run with the tangent `[dx/dx0 | dx/dp]` carried along, `forcing(t, x)` being `df/dp`.
    pub(crate) fn run_tangent<const P: usize>(
        &self,
        forcing: Forcing<'_, D, P>,
    ) -> Result<(TrajectoryOf<D>, Tangent<D, P>), Error>
    where
        DefaultAllocator: TangentAlloc<D, P>,
    {
        let d = self.state_dim();
        let mut tangent = Tangent::zeros(d);
        tangent.phi.fill_with_identity();
        // Behind `dyn`, as in `run_watched`: the observer's type, and with it every integrator's
        // tangent variant, then depends on the dimension alone.
        let erased = ErasedField(self.field);
        let field: &dyn VectorFieldOf<D> = &erased;
        let mut observer = TangentObserver {
            field,
            tableau: tableaus::of(self.method)?,
            forcing,
            tangent,
            stats: Stats::default(),
        };
        let traj = self.run_watched(&mut observer)?;
        Ok((traj, observer.tangent))
    }
}

impl<F: VectorFieldOf<Const<N>> + ?Sized, const N: usize> SimulationOf<'_, F, Const<N>> {
    /// Run, and return beside the trajectory `dx(t_end)/dx0` and `dx(t_end)/dp`, the derivative
    /// with respect to the system's parameters (the columns of its [`ParamJacobian`]; for a
    /// generated system, its `f64` fields in declaration order). Same method as
    /// [`run_with_sensitivity`](Self::run_with_sensitivity), with `df/dp` forcing the tangent.
    pub fn run_with_param_sensitivity<const P: usize>(
        &self,
    ) -> Result<ParamSensitivity<N, P>, Error>
    where
        F: ParamJacobian<N, P>,
    {
        let field = self.field;
        let forcing = |_: f64, x: &OVector<f64, Const<N>>| field.param_jacobian(x);
        let (trajectory, tangent) = self.run_tangent(&forcing)?;
        Ok(ParamSensitivity {
            trajectory,
            dx_dx0: tangent.phi,
            dx_dp: tangent.psi,
        })
    }
}
