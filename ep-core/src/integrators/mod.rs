//! The integrators behind [`Simulation`](crate::Simulation).
//!
//! Every integrator is generic over the state's dimension `D` ([`crate::dim`]): it works on
//! `OVector<f64, D>` and `OMatrix<f64, D, D>` (stack storage for a compiled system's
//! `Const<N>`, heap buffers allocated once per run for a run-time `Dyn`) and allocates nothing
//! inside a step: every stage writes into buffers the stepper owns. Only the trajectory's
//! buffers grow.
//! The simulation dispatches on the [`Method`](crate::Method) once, before the loop, so each step
//! loop is monomorphized for its method and its system.
//!
//! - `fixed`: the fixed-step driver (step count, exact `t_end`, recording, finiteness checks)
//!   shared by the explicit and implicit fixed-step methods;
//! - `rk4`: classical Runge–Kutta;
//! - `lie_poisson_variational`: the discrete Euler–Poincaré integrator (implicit, Poisson, on
//!   the coadjoint orbit; with advected quantities, half kicks around the variational step);
//! - `rkmk`: Runge–Kutta–Munthe-Kaas of order 4 on the coadjoint orbit, through
//!   [`orbit_algebra`](crate::orbit_algebra);
//! - `lie_mode`: what the explicit Lie-group methods move a state by (the coadjoint orbit, or
//!   `R^m × G` for a state with its group element), their rates and truncated `dexp^{-1}`;
//! - `rkmk_tableau` and `rkmk_adaptive`: RKMK for any explicit tableau, and the adaptive
//!   Dormand–Prince pairs in the algebra (`Rkmk45`, `Rkmk853`) on the shared adaptive driver;
//! - `commutator_free`: products of exponentials without commutators (`Cfree4`,
//!   `CrouchGrossman3`);
//! - `lie_poisson_variational4`: the triple jump of the variational method (order 4);
//! - `adaptive`: the driver shared by the adaptive explicit methods (first step, floor, landing
//!   on `t_end`, accept/reject, recording);
//! - `dopri5` and `controller`: adaptive Dormand–Prince 5(4) with Hairer's PI controller and
//!   initial-step heuristic;
//! - `dop853` and `dop853_tableau`: adaptive Dormand–Prince 8(5,3) (Hairer's DOP853) with its
//!   combined 5th/3rd-order error estimate and I controller;
//! - `gauss_tableau`: Gauss–Legendre coefficients and the eigen-decomposition of their matrix `A`;
//! - `collocation` and `newton`: the Gauss–Legendre steppers and their simplified Newton
//!   iteration;
//! - `lu`: small static LU factorizations (real and complex);
//! - `stages`: the explicit methods' stage sums, one pass over the nonzero tableau entries;
//! - `observer`: what the drivers report after each accepted step (events, dense output);
//! - `compensated`: Kahan summation of the state update, used by every method;
//! - `finite`: the branch-free finiteness check every method runs after each step.

pub(crate) mod adaptive;
pub(crate) mod collocation;
pub(crate) mod commutator_free;
pub(crate) mod compensated;
pub(crate) mod controller;
pub(crate) mod dop853;
pub(crate) mod dop853_tableau;
pub(crate) mod dopri5;
pub(crate) mod finite;
pub(crate) mod fixed;
pub(crate) mod gauss_tableau;
pub(crate) mod group_product;
pub(crate) mod lie_mode;
pub(crate) mod lie_poisson_variational;
pub(crate) mod lie_poisson_variational4;
pub(crate) mod lu;
pub(crate) mod newton;
pub(crate) mod observer;
pub(crate) mod rk4;
pub(crate) mod rkmk;
pub(crate) mod rkmk_adaptive;
pub(crate) mod rkmk_tableau;
pub(crate) mod stages;

use crate::dense::StepPolynomial;
use crate::dim::{DefaultAllocator, Dim, DimAlloc, OVector, VectorFieldOf};
use crate::{Error, Stats};

/// Everything a run needs, validated by [`Simulation::run`](crate::Simulation::run) before any
/// integrator sees it.
#[derive(Debug, Clone)]
pub(crate) struct RunConfig<D: Dim>
where
    DefaultAllocator: DimAlloc<D>,
{
    pub(crate) method: crate::Method,
    pub(crate) x0: OVector<f64, D>,
    pub(crate) t0: f64,
    pub(crate) t_end: f64,
    /// The fixed step, or the first step of an adaptive method (`None`: chosen automatically).
    pub(crate) dt: Option<f64>,
    pub(crate) rtol: f64,
    pub(crate) atol: f64,
    pub(crate) record_every: usize,
    pub(crate) max_steps: usize,
    pub(crate) max_recorded: usize,
    pub(crate) newton: newton::NewtonSettings,
}

/// One step of a fixed-step method: from `x` at time `t`, write the increment `x_{n+1} - x_n`
/// into `increment` (the driver adds it with compensated summation; the stepper keeps its own
/// stage buffers, so a step allocates nothing). `step` is the 1-based index, for errors.
pub(crate) trait FixedStepper<D: Dim>
where
    DefaultAllocator: DimAlloc<D>,
{
    #[allow(clippy::too_many_arguments)]
    fn step<F: VectorFieldOf<D> + ?Sized>(
        &mut self,
        field: &F,
        t: f64,
        h: f64,
        x: &OVector<f64, D>,
        step: usize,
        stats: &mut Stats,
        increment: &mut OVector<f64, D>,
    ) -> Result<(), Error>;

    /// The interpolant of the step just taken from `(t, x0)` to `(t + h, x1)`: by default the
    /// cubic Hermite interpolant (two more evaluations of the field; called only on steps where
    /// an event changes sign, or when dense output is stored).
    fn dense<F: VectorFieldOf<D> + ?Sized>(
        &self,
        field: &F,
        t: f64,
        h: f64,
        x0: &OVector<f64, D>,
        x1: &OVector<f64, D>,
        stats: &mut Stats,
    ) -> StepPolynomial<D> {
        hermite_dense(field, t, h, x0, x1, stats)
    }
}

/// The cubic Hermite interpolant of a step, from the field at both ends (two evaluations).
pub(crate) fn hermite_dense<F: VectorFieldOf<D> + ?Sized, D: Dim>(
    field: &F,
    t: f64,
    h: f64,
    x0: &OVector<f64, D>,
    x1: &OVector<f64, D>,
    stats: &mut Stats,
) -> StepPolynomial<D>
where
    DefaultAllocator: DimAlloc<D>,
{
    let mut f0 = x0.clone();
    let mut f1 = x1.clone();
    field.derivative_into(t, x0, &mut f0);
    field.derivative_into(t + h, x1, &mut f1);
    stats.evaluations += 2;
    StepPolynomial::hermite(t, h, x0, x1, &f0, &f1)
}
