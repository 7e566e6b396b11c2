//! The [`Simulation`] builder: one place that validates every setting and then hands a
//! monomorphized step loop to the chosen integrator.

use std::time::Instant;

use nalgebra::Const;

use crate::dim::{DefaultAllocator, Dim, DimAlloc, OVector, VectorFieldOf, dim_of};
use crate::erased_field::ErasedField;
use crate::events::{EventOf, EventWatcher};
use crate::integrators::collocation::Collocation;
use crate::integrators::commutator_free::{CFREE4, CROUCH_GROSSMAN3, ProductOfExponentials};
use crate::integrators::gauss_tableau::GaussTableau;
use crate::integrators::lie_poisson_variational::LiePoissonVariational;
use crate::integrators::lie_poisson_variational4::LiePoissonVariational4;
use crate::integrators::newton::{DEFAULT_MAX_ITERATIONS, DEFAULT_TOLERANCE, NewtonSettings};
use crate::integrators::observer::{StepObserver, Unobserved};
use crate::integrators::rk4::Rk4;
use crate::integrators::rkmk::Rkmk4;
use crate::integrators::rkmk_adaptive;
use crate::integrators::{RunConfig, dop853, dopri5, fixed};
use crate::trajectory::TrajectoryOf;
use crate::{Error, Method, Stats};

/// Default relative tolerance of the adaptive method.
pub const DEFAULT_RTOL: f64 = 1e-8;
/// Default absolute tolerance of the adaptive method.
pub const DEFAULT_ATOL: f64 = 1e-10;
/// Default step budget: the cap on the number of steps (attempted steps for the adaptive
/// methods), so that a mistaken `dt` or a stiff problem fails within seconds instead of running
/// for hours. Raise it with [`Simulation::max_steps`].
pub const DEFAULT_MAX_STEPS: usize = 10_000_000;
/// Default recording budget in bytes: a trajectory keeps at most this much (`8 (N + 1)` bytes
/// per recorded state: the time and the state), i.e. [`default_max_recorded`] states. Raise it
/// with [`Simulation::max_recorded`].
pub const DEFAULT_RECORDING_BYTES: usize = 256 << 20;
/// The smallest relative tolerance an adaptive method accepts, `10 eps` (about `2.2e-15`): each
/// step rounds at the level of `eps` relative, so a smaller `rtol` cannot be delivered in double
/// precision, and asking for it only shrinks the steps until the step floor or the step budget
/// stops the run.
pub const MIN_RTOL: f64 = 10.0 * f64::EPSILON;

/// The default recording budget in states for an `N`-dimensional state:
/// [`DEFAULT_RECORDING_BYTES`] / `(8 (N + 1))` (8.4 million states for `N = 3`).
pub const fn default_max_recorded(n: usize) -> usize {
    DEFAULT_RECORDING_BYTES / (8 * (n + 1))
}

/// Integrate a [`VectorField`](crate::VectorField) from an initial state. **Pinned.**
///
/// Settings are checked when [`run`](Simulation::run) is called, all at once, and any that is
/// out of its domain is an [`Error::InvalidSetting`]; nothing panics on user input.
///
/// # Budgets: every run is bounded in time and memory
///
/// - **Steps**: at most [`max_steps`](Simulation::max_steps) steps ([`DEFAULT_MAX_STEPS`],
///   10^7; attempted steps, rejections included, for the adaptive methods), else
///   [`Error::TooManySteps`]. A fixed-step run knows its count `(t_end - t0) / dt` and fails
///   before the first step.
/// - **Memory**: at most [`max_recorded`](Simulation::max_recorded) recorded states
///   ([`default_max_recorded`]`(N)`, i.e. [`DEFAULT_RECORDING_BYTES`] = 256 MiB of states and
///   times), else [`Error::RecordingBudgetExceeded`]. A fixed-step run knows how many states it
///   will keep and fails before the first step; an adaptive run fails when the budget is full.
///   The buffers never grow past the budget. Keep fewer states with
///   [`record_every`](Simulation::record_every).
/// - **Tolerances** an adaptive method cannot deliver are rejected up front: `rtol` must be at
///   least [`MIN_RTOL`] (`10 eps`).
///
/// ```
/// use ep_core::prelude::*;
/// use ep_core::FnField;
///
/// let osc = FnField::new(|_t, x: &SVector<f64, 2>| SVector::<f64, 2>::new(x[1], -x[0]));
/// let x0 = SVector::<f64, 2>::new(1.0, 0.0);
/// // 10^6 steps would keep 10^6 + 1 states: over a budget of 1000, refused before any work.
/// let sim = Simulation::new(&osc, x0).method(Method::Rk4).dt(1e-6).t_end(1.0);
/// let err = sim.max_recorded(1000).run().unwrap_err();
/// assert!(matches!(err, Error::RecordingBudgetExceeded { needed: Some(1_000_001), .. }));
/// assert!(err.to_string().contains("record_every"));
/// // Keeping every 1000th step fits.
/// assert_eq!(sim.max_recorded(1001).record_every(1000).run()?.len(), 1001);
/// # Ok::<(), ep_core::Error>(())
/// ```
///
/// ```
/// use ep_core::prelude::*;
/// use ep_core::FnField;
///
/// // A harmonic oscillator x'' = -x as a first-order system, with its exact Jacobian.
/// let osc = FnField::new(|_t, x: &SVector<f64, 2>| SVector::<f64, 2>::new(x[1], -x[0]))
///     .with_jacobian(|_t, _x: &SVector<f64, 2>| SMatrix::<f64, 2, 2>::new(0.0, 1.0, -1.0, 0.0));
/// let traj = Simulation::new(&osc, SVector::<f64, 2>::new(1.0, 0.0))
///     .method(Method::ImplicitMidpoint)
///     .dt(0.01)
///     .t_end(10.0)
///     .record_every(100)
///     .run()?;
/// // Every 100th step plus the initial state: t = 0, 1, ..., 10.
/// assert_eq!(traj.times().len(), 11);
/// assert_eq!(traj.last_time(), 10.0);
/// // The implicit midpoint rule keeps the quadratic invariant x^2 + v^2 to round-off.
/// let x = traj.last();
/// assert!((x.norm_squared() - 1.0).abs() < 1e-13);
/// // ... while its phase error is second order: |x(10) - cos 10| ~ 10 h^2 / 24.
/// assert!((x[0] - 10f64.cos()).abs() < 1e-3);
/// assert_eq!(traj.stats().steps, 1000);
/// # Ok::<(), ep_core::Error>(())
/// ```
///
/// Generic over the state's dimension `D` ([`crate::dim`]): `Simulation<'_, F, N>` is the
/// fixed-size name (`SimulationOf` at `Const<N>`), and a run-time system (a declaration) runs
/// as `SimulationOf<'_, F, Dyn>` from an `OVector<f64, Dyn>` initial state.
pub struct SimulationOf<'a, F: ?Sized, D: Dim>
where
    DefaultAllocator: DimAlloc<D>,
{
    pub(crate) field: &'a F,
    x0: OVector<f64, D>,
    pub(crate) method: Method,
    t0: f64,
    t_end: Option<f64>,
    dt: Option<f64>,
    rtol: f64,
    atol: f64,
    record_every: usize,
    max_steps: usize,
    max_recorded: usize,
    dense_output: bool,
    newton_tolerance: f64,
    max_newton_iterations: usize,
}

/// Integrate a [`VectorField`](crate::VectorField) of state size `N`: [`SimulationOf`] at
/// `Const<N>`. **Pinned.**
pub type Simulation<'a, F, const N: usize> = SimulationOf<'a, F, Const<N>>;

// By hand: a derive would require `F: Clone`, which a `dyn VectorField` is not.
impl<F: ?Sized, D: Dim> Clone for SimulationOf<'_, F, D>
where
    DefaultAllocator: DimAlloc<D>,
{
    fn clone(&self) -> Self {
        SimulationOf {
            field: self.field,
            x0: self.x0.clone(),
            ..*self
        }
    }
}

impl<F: ?Sized, const N: usize> Copy for SimulationOf<'_, F, Const<N>> {}

impl<'a, F: VectorFieldOf<D> + ?Sized, D: Dim> SimulationOf<'a, F, D>
where
    DefaultAllocator: DimAlloc<D>,
{
    /// A simulation of `field` from `x0` at `t0 = 0`, with [`Method::Gauss4`] by default (fourth
    /// order and structure preserving). `t_end` must be set; `dt` too for fixed-step methods.
    pub fn new(field: &'a F, x0: OVector<f64, D>) -> Self {
        let n = x0.nrows();
        SimulationOf {
            field,
            x0,
            method: Method::Gauss4,
            t0: 0.0,
            t_end: None,
            dt: None,
            rtol: DEFAULT_RTOL,
            atol: DEFAULT_ATOL,
            record_every: 1,
            max_steps: DEFAULT_MAX_STEPS,
            max_recorded: default_max_recorded(n),
            dense_output: false,
            newton_tolerance: DEFAULT_TOLERANCE,
            max_newton_iterations: DEFAULT_MAX_ITERATIONS,
        }
    }

    /// The dimension of the state.
    pub(crate) fn state_dim(&self) -> D {
        dim_of(&self.x0)
    }

    /// The integration method.
    pub fn method(mut self, method: Method) -> Self {
        self.method = method;
        self
    }

    /// The step size of a fixed-step method (required there), or the first step of an adaptive
    /// one (optional; chosen by Hairer's heuristic otherwise). Must be finite and `> 0`.
    pub fn dt(mut self, dt: f64) -> Self {
        self.dt = Some(dt);
        self
    }

    /// The start time (default 0), for time-dependent fields.
    pub fn t0(mut self, t0: f64) -> Self {
        self.t0 = t0;
        self
    }

    /// The end time; the last recorded time equals it exactly. `t_end == t0` is a valid
    /// zero-length run.
    pub fn t_end(mut self, t_end: f64) -> Self {
        self.t_end = Some(t_end);
        self
    }

    /// Relative and absolute tolerance of an adaptive method (defaults [`DEFAULT_RTOL`],
    /// [`DEFAULT_ATOL`]); ignored by fixed-step methods but still validated.
    pub fn tolerance(mut self, rtol: f64, atol: f64) -> Self {
        self.rtol = rtol;
        self.atol = atol;
        self
    }

    /// Keep the state of every `k`-th accepted step (default 1); the initial and the final
    /// state are always kept.
    pub fn record_every(mut self, k: usize) -> Self {
        self.record_every = k;
        self
    }

    /// The step budget: cap on the number of steps ([`DEFAULT_MAX_STEPS`] by default;
    /// attempted steps for an adaptive method); a fixed-step run that would need more fails
    /// before it starts, with [`Error::TooManySteps`].
    pub fn max_steps(mut self, n: usize) -> Self {
        self.max_steps = n;
        self
    }

    /// The recording budget: the most states the trajectory may keep, the initial and final
    /// ones included ([`default_max_recorded`]`(N)` by default, 256 MiB; at least 2). A run
    /// that would keep more fails with [`Error::RecordingBudgetExceeded`], before it starts
    /// when the count is known (fixed step).
    pub fn max_recorded(mut self, n: usize) -> Self {
        self.max_recorded = n;
        self
    }

    /// Store every step's interpolant, so that [`Trajectory::at`](crate::TrajectoryOf::at) can evaluate the solution at
    /// any time of the run (default off). Costs memory (counted against
    /// [`max_recorded`](Self::max_recorded) as 9 states per step) and, per step, the dense
    /// output's own price: nothing for Gauss4/Gauss6, two evaluations for RK4 and the midpoint
    /// rule, the step's stages again for Dopri5 (5) and Dop853 (14).
    pub fn dense_output(mut self, on: bool) -> Self {
        self.dense_output = on;
        self
    }

    /// Replace the initial state (to run the same settings from many initial conditions, e.g.
    /// for a Poincaré section; see also [`run_from`](Self::run_from)).
    pub fn initial_state(mut self, x0: OVector<f64, D>) -> Self {
        self.x0 = x0;
        self
    }

    /// Relative tolerance of the Newton iteration of the implicit methods: converged when the
    /// correction is at most `tol * |state|_inf` (default `4 eps`, i.e. round-off, which is what
    /// keeps quadratic invariants exact). Larger values trade invariants for speed. The test is
    /// normwise (relative to the largest component), so a state whose components differ by many
    /// orders of magnitude should be rescaled.
    pub fn newton_tolerance(mut self, tol: f64) -> Self {
        self.newton_tolerance = tol;
        self
    }

    /// Cap on Newton iterations per step (default 100); exceeding it is
    /// [`Error::NewtonDidNotConverge`].
    pub fn max_newton_iterations(mut self, n: usize) -> Self {
        self.max_newton_iterations = n;
        self
    }

    /// Check every setting and build the run's configuration.
    fn validate(&self) -> Result<RunConfig<D>, Error> {
        if !self.t0.is_finite() {
            return Err(Error::invalid("t0", self.t0, "must be finite"));
        }
        let t_end = self
            .t_end
            .ok_or_else(|| Error::invalid("t_end", "unset", "must be set with .t_end(..)"))?;
        if !t_end.is_finite() {
            return Err(Error::invalid("t_end", t_end, "must be finite"));
        }
        if t_end < self.t0 {
            return Err(Error::invalid(
                "t_end",
                t_end,
                format!("must be >= t0 = {}", self.t0),
            ));
        }
        if let Some(i) = self.x0.iter().position(|v| !v.is_finite()) {
            return Err(Error::invalid(
                "x0",
                format!("component {i} = {}", self.x0[i]),
                "the initial state must be finite",
            ));
        }
        match self.dt {
            Some(dt) if !(dt.is_finite() && dt > 0.0) => {
                return Err(Error::invalid("dt", dt, "must be finite and > 0"));
            }
            None if !self.method.is_adaptive() => {
                return Err(Error::invalid(
                    "dt",
                    "unset",
                    format!("the fixed-step method {} needs .dt(..)", self.method),
                ));
            }
            _ => {}
        }
        if !(self.rtol.is_finite() && self.rtol > 0.0) {
            return Err(Error::invalid("rtol", self.rtol, "must be finite and > 0"));
        }
        if self.rtol < MIN_RTOL {
            return Err(Error::invalid(
                "rtol",
                self.rtol,
                format!(
                    "must be >= {MIN_RTOL:e} (10 eps): a smaller relative tolerance cannot be delivered in double precision"
                ),
            ));
        }
        if !(self.atol.is_finite() && self.atol > 0.0) {
            return Err(Error::invalid("atol", self.atol, "must be finite and > 0"));
        }
        if self.record_every == 0 {
            return Err(Error::invalid("record_every", 0, "must be >= 1"));
        }
        if self.max_steps == 0 {
            return Err(Error::invalid("max_steps", 0, "must be >= 1"));
        }
        if self.max_recorded < 2 {
            return Err(Error::invalid(
                "max_recorded",
                self.max_recorded,
                "must be >= 2 (the initial and the final state are always kept)",
            ));
        }
        if !(self.newton_tolerance.is_finite() && self.newton_tolerance > 0.0) {
            return Err(Error::invalid(
                "newton_tolerance",
                self.newton_tolerance,
                "must be finite and > 0",
            ));
        }
        if self.max_newton_iterations == 0 {
            return Err(Error::invalid("max_newton_iterations", 0, "must be >= 1"));
        }
        Ok(RunConfig {
            method: self.method,
            x0: self.x0.clone(),
            t0: self.t0,
            t_end,
            dt: self.dt,
            rtol: self.rtol,
            atol: self.atol,
            record_every: self.record_every,
            max_steps: self.max_steps,
            max_recorded: self.max_recorded,
            newton: NewtonSettings {
                tolerance: self.newton_tolerance,
                max_iterations: self.max_newton_iterations,
            },
        })
    }

    /// Validate the settings and integrate. **Pinned.**
    ///
    /// Errors: [`Error::InvalidSetting`] for any setting out of its domain (before any step is
    /// taken); [`Error::NonFiniteState`] when the state overflows; [`Error::NewtonDidNotConverge`]
    /// or [`Error::Singular`] when an implicit step cannot be solved; [`Error::StepSizeTooSmall`]
    /// when the adaptive method hits its step floor; [`Error::TooManySteps`] and
    /// [`Error::RecordingBudgetExceeded`] when a budget is exceeded (see the type's docs).
    pub fn run(&self) -> Result<TrajectoryOf<D>, Error> {
        if self.dense_output {
            self.run_with_events(&[])
        } else {
            self.run_watched(&mut Unobserved)
        }
    }

    /// [`run`](Self::run) from another initial state, with the same settings.
    pub fn run_from(&self, x0: OVector<f64, D>) -> Result<TrajectoryOf<D>, Error> {
        self.clone().initial_state(x0).run()
    }

    /// Run watched for `events` (and dense output, if set), and attach what was found.
    pub(crate) fn run_with_events(
        &self,
        events: &[EventOf<'_, D>],
    ) -> Result<TrajectoryOf<D>, Error> {
        let mut watcher = EventWatcher::new(events, self.dense_output, self.max_recorded);
        let mut traj = self.run_watched(&mut watcher)?;
        traj.events = watcher.hits;
        traj.dense = watcher.dense.unwrap_or_default();
        Ok(traj)
    }

    /// Validate, then dispatch once: each arm runs a loop monomorphized for its stepper and its
    /// observer, with the field behind `dyn VectorFieldOf<D>` ([`ErasedField`]: the integrators
    /// are compiled once per dimension, not once per field type).
    pub(crate) fn run_watched<O: StepObserver<D>>(
        &self,
        obs: &mut O,
    ) -> Result<TrajectoryOf<D>, Error> {
        let cfg = self.validate()?;
        let start = Instant::now();
        let mut stats = Stats::default();
        let erased = ErasedField(self.field);
        let field: &dyn VectorFieldOf<D> = &erased;
        let h = fixed_dt(&cfg);
        let d = dim_of(&cfg.x0);
        let mut traj = match cfg.method {
            Method::Rk4 => fixed::run(field, &mut Rk4::new(d), &cfg, h, &mut stats, obs),
            Method::Dopri5 => dopri5::run(field, &cfg, &mut stats, obs),
            Method::Dop853 => dop853::run(field, &cfg, &mut stats, obs),
            Method::ImplicitMidpoint => {
                let mut s =
                    Collocation::<D, 1>::new(GaussTableau::cached_midpoint(), cfg.newton, d);
                fixed::run(field, &mut s, &cfg, h, &mut stats, obs)
            }
            Method::Gauss4 => {
                let mut s = Collocation::<D, 2>::new(GaussTableau::cached_gauss4(), cfg.newton, d);
                fixed::run(field, &mut s, &cfg, h, &mut stats, obs)
            }
            Method::Gauss6 => {
                let mut s = Collocation::<D, 3>::new(GaussTableau::cached_gauss6(), cfg.newton, d);
                fixed::run(field, &mut s, &cfg, h, &mut stats, obs)
            }
            Method::Rkmk4 => {
                let mut s = Rkmk4::for_field(field, cfg.t0, &cfg.x0)?;
                fixed::run(field, &mut s, &cfg, h, &mut stats, obs)
            }
            Method::LiePoissonVariational => {
                let mut s = LiePoissonVariational::for_field(
                    "lie-poisson-variational",
                    field,
                    cfg.t0,
                    &cfg.x0,
                    cfg.newton,
                )?;
                fixed::run(field, &mut s, &cfg, h, &mut stats, obs)
            }
            Method::LiePoissonVariational4 => {
                let mut s = LiePoissonVariational4::for_field(field, cfg.t0, &cfg.x0, cfg.newton)?;
                fixed::run(field, &mut s, &cfg, h, &mut stats, obs)
            }
            Method::Rkmk45 => rkmk_adaptive::run_45(field, &cfg, &mut stats, obs),
            Method::Rkmk853 => rkmk_adaptive::run_853(field, &cfg, &mut stats, obs),
            Method::Cfree4 => {
                let mut s = ProductOfExponentials::for_field(&CFREE4, field, cfg.t0, &cfg.x0)?;
                fixed::run(field, &mut s, &cfg, h, &mut stats, obs)
            }
            Method::CrouchGrossman3 => {
                let mut s =
                    ProductOfExponentials::for_field(&CROUCH_GROSSMAN3, field, cfg.t0, &cfg.x0)?;
                fixed::run(field, &mut s, &cfg, h, &mut stats, obs)
            }
        }?;
        traj.stats_mut().wall_time = start.elapsed();
        Ok(traj)
    }
}

/// The validated step of a fixed-step method (`validate` guarantees it is set).
fn fixed_dt<D: Dim>(cfg: &RunConfig<D>) -> f64
where
    DefaultAllocator: DimAlloc<D>,
{
    cfg.dt.unwrap_or(f64::NAN)
}
