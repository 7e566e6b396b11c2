//! The integrators behind [`Simulation`](crate::Simulation).
//!
//! Every integrator works on nalgebra static vectors and matrices (`SVector<f64, N>`,
//! `SMatrix<f64, N, N>`) and allocates nothing inside a step; only the trajectory's buffers grow.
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

use nalgebra::SVector;

use crate::dense::StepPolynomial;
use crate::{Error, Stats, VectorField};

/// Everything a run needs, validated by [`Simulation::run`](crate::Simulation::run) before any
/// integrator sees it.
#[derive(Debug, Clone, Copy)]
pub(crate) struct RunConfig<const N: usize> {
    pub(crate) method: crate::Method,
    pub(crate) x0: SVector<f64, N>,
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

/// One step of a fixed-step method: from `x` at time `t`, return the increment `x_{n+1} - x_n`
/// (the driver adds it with compensated summation). `step` is the 1-based index, for errors.
pub(crate) trait FixedStepper<const N: usize> {
    fn step<F: VectorField<N> + ?Sized>(
        &mut self,
        field: &F,
        t: f64,
        h: f64,
        x: &SVector<f64, N>,
        step: usize,
        stats: &mut Stats,
    ) -> Result<SVector<f64, N>, Error>;

    /// The interpolant of the step just taken from `(t, x0)` to `(t + h, x1)`: by default the
    /// cubic Hermite interpolant (two more evaluations of the field; called only on steps where
    /// an event changes sign, or when dense output is stored).
    fn dense<F: VectorField<N> + ?Sized>(
        &self,
        field: &F,
        t: f64,
        h: f64,
        x0: &SVector<f64, N>,
        x1: &SVector<f64, N>,
        stats: &mut Stats,
    ) -> StepPolynomial<N> {
        hermite_dense(field, t, h, x0, x1, stats)
    }
}

/// The cubic Hermite interpolant of a step, from the field at both ends (two evaluations).
pub(crate) fn hermite_dense<F: VectorField<N> + ?Sized, const N: usize>(
    field: &F,
    t: f64,
    h: f64,
    x0: &SVector<f64, N>,
    x1: &SVector<f64, N>,
    stats: &mut Stats,
) -> StepPolynomial<N> {
    let f0 = field.derivative(t, x0);
    let f1 = field.derivative(t + h, x1);
    stats.evaluations += 2;
    StepPolynomial::hermite(t, h, x0, x1, &f0, &f1)
}
