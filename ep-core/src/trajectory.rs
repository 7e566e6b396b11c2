//! The result of a run: the recorded times and states, and what the run cost.

use std::fmt;
use std::time::Duration;

use nalgebra::Const;

use crate::dense::StepPolynomial;
use crate::dim::{DefaultAllocator, Dim, DimAlloc, OVector};
use crate::{Error, Method};

/// What a run cost. Counters are totals over the run, including rejected steps.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct Stats {
    /// Accepted steps.
    pub steps: usize,
    /// Evaluations of the right-hand side `f(t, x)` (finite-difference Jacobians included).
    pub evaluations: usize,
    /// Jacobians formed (exact or by finite differences), one per implicit step.
    pub jacobian_evaluations: usize,
    /// Jacobians formed by finite differences (the slow path, see
    /// [`VectorField`](crate::VectorField)); included in `jacobian_evaluations`.
    pub finite_difference_jacobians: usize,
    /// LU factorizations of Newton matrices (real and complex counted alike).
    pub factorizations: usize,
    /// Steps rejected by the adaptive controller.
    pub rejections: usize,
    /// Newton iterations on the stage equations, summed over all steps.
    pub newton_iterations: usize,
    /// The largest number of Newton iterations any single step needed.
    pub max_newton_iterations_per_step: usize,
    /// Wall-clock time of the run.
    pub wall_time: Duration,
}

impl Stats {
    /// Add `other`'s counters to these (several runs counted as one: the stretches of a long
    /// orbit, the particles of a beam); the largest Newton count per step is a maximum.
    ///
    /// ```
    /// let mut total = ep_core::Stats::default();
    /// let part = ep_core::Stats { steps: 3, max_newton_iterations_per_step: 2, ..Default::default() };
    /// total.absorb(&part);
    /// total.absorb(&part);
    /// assert_eq!((total.steps, total.max_newton_iterations_per_step), (6, 2));
    /// ```
    pub fn absorb(&mut self, other: &Stats) {
        self.steps += other.steps;
        self.evaluations += other.evaluations;
        self.jacobian_evaluations += other.jacobian_evaluations;
        self.finite_difference_jacobians += other.finite_difference_jacobians;
        self.factorizations += other.factorizations;
        self.rejections += other.rejections;
        self.newton_iterations += other.newton_iterations;
        self.max_newton_iterations_per_step = self
            .max_newton_iterations_per_step
            .max(other.max_newton_iterations_per_step);
        self.wall_time += other.wall_time;
    }

    /// Accepted steps per second of wall time (0 for an instantaneous run).
    pub fn steps_per_second(&self) -> f64 {
        let secs = self.wall_time.as_secs_f64();
        if secs > 0.0 {
            self.steps as f64 / secs
        } else {
            0.0
        }
    }
}

impl fmt::Display for Stats {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "{} steps, {} evaluations, {} rejections",
            self.steps, self.evaluations, self.rejections
        )?;
        if self.jacobian_evaluations > 0 {
            write!(
                f,
                ", {} jacobians ({} by finite differences), {} newton iterations (max {} per step)",
                self.jacobian_evaluations,
                self.finite_difference_jacobians,
                self.newton_iterations,
                self.max_newton_iterations_per_step
            )?;
        }
        write!(f, ", {:.3?}", self.wall_time)
    }
}

/// One located event of a state of size `N`: [`EventHitOf`] at `Const<N>`. **Pinned.**
pub type EventHit<const N: usize> = EventHitOf<Const<N>>;

/// One located event: the event's name, the time of the crossing and the interpolated state
/// there, for a state of any dimension `D` (see [`crate::dim`]). **Pinned** (public fields).
#[derive(Debug, Clone, PartialEq)]
pub struct EventHitOf<D: Dim>
where
    DefaultAllocator: DimAlloc<D>,
{
    /// The name given to [`Event::new`](crate::Event::new).
    pub name: &'static str,
    /// The time of the crossing, refined on the step's dense output.
    pub t: f64,
    /// The state at `t`, from the step's dense output.
    pub x: OVector<f64, D>,
}

impl<const N: usize> Copy for EventHitOf<Const<N>> {}

/// The recorded states of a run of a state of size `N`: [`TrajectoryOf`] at `Const<N>`.
/// **Pinned.**
pub type Trajectory<const N: usize> = TrajectoryOf<Const<N>>;

/// The recorded states of a run: the initial state, every `record_every`-th accepted step, and
/// always the final state (at `t_end`, or at a terminal event). **Pinned** (`times`, `states`,
/// `last`, `stats`, `events`).
///
/// Generic over the state's dimension `D` (see [`crate::dim`]); `Trajectory<N>` is the
/// fixed-size name.
#[derive(Debug, Clone, PartialEq)]
pub struct TrajectoryOf<D: Dim>
where
    DefaultAllocator: DimAlloc<D>,
{
    method: Method,
    times: Vec<f64>,
    states: Vec<OVector<f64, D>>,
    stats: Stats,
    pub(crate) events: Vec<EventHitOf<D>>,
    /// Every step's interpolant, when the run stored dense output.
    pub(crate) dense: Vec<StepPolynomial<D>>,
}

impl<D: Dim> TrajectoryOf<D>
where
    DefaultAllocator: DimAlloc<D>,
{
    /// The recorded times, increasing; the first is `t0`, the last is exactly `t_end`.
    pub fn times(&self) -> &[f64] {
        &self.times
    }

    /// The recorded states, one per entry of [`times`](Self::times).
    pub fn states(&self) -> &[OVector<f64, D>] {
        &self.states
    }

    /// The final state (at `t_end`).
    pub fn last(&self) -> &OVector<f64, D> {
        // A trajectory always holds at least the initial state (see `Recorder::new`).
        &self.states[self.states.len() - 1]
    }

    /// The final time (`t_end`).
    pub fn last_time(&self) -> f64 {
        self.times[self.times.len() - 1]
    }

    /// The initial state.
    pub fn first(&self) -> &OVector<f64, D> {
        &self.states[0]
    }

    /// What the run cost.
    pub fn stats(&self) -> &Stats {
        &self.stats
    }

    /// The method that produced this trajectory.
    pub fn method(&self) -> Method {
        self.method
    }

    /// Number of recorded states (at least 1).
    pub fn len(&self) -> usize {
        self.states.len()
    }

    /// Always `false`: the initial state is always recorded.
    pub fn is_empty(&self) -> bool {
        self.states.is_empty()
    }

    /// Mutable statistics, for the simulation to stamp the wall time.
    pub(crate) fn stats_mut(&mut self) -> &mut Stats {
        &mut self.stats
    }

    /// `(t, x)` pairs in order.
    pub fn iter(&self) -> impl Iterator<Item = (f64, &OVector<f64, D>)> {
        self.times.iter().copied().zip(self.states.iter())
    }

    /// The located events, in time order. **Pinned.**
    pub fn events(&self) -> &[EventHitOf<D>] {
        &self.events
    }

    /// The state at any time `t` of the run, from the dense output of the step that contains
    /// it (the method's continuous extension: order 4 for Dopri5, 7 for Dop853, the collocation
    /// polynomial for Gauss4/Gauss6, cubic Hermite for RK4 and the midpoint rule). Needs a run
    /// with [`Simulation::dense_output`](crate::Simulation::dense_output); `t` must lie in
    /// `[t0, last_time]`.
    ///
    /// ```
    /// use ep_core::prelude::*;
    /// use ep_core::FnField;
    /// let osc = FnField::new(|_t, x: &SVector<f64, 2>| SVector::<f64, 2>::new(x[1], -x[0]));
    /// let traj = Simulation::new(&osc, SVector::<f64, 2>::new(1.0, 0.0))
    ///     .method(Method::Dop853)
    ///     .tolerance(1e-12, 1e-14)
    ///     .t_end(10.0)
    ///     .dense_output(true)
    ///     .run()?;
    /// // Between the steps, to the tolerance: cos t.
    /// assert!((traj.at(2.345)?[0] - 2.345f64.cos()).abs() < 1e-10);
    /// assert!(traj.at(11.0).is_err());
    /// # Ok::<(), ep_core::Error>(())
    /// ```
    pub fn at(&self, t: f64) -> Result<OVector<f64, D>, Error> {
        let (first, last) = (self.times[0], self.last_time());
        if !(t >= first && t <= last) {
            return Err(Error::invalid(
                "t",
                t,
                format!("must lie in the run's interval [{first}, {last}]"),
            ));
        }
        if t == last {
            return Ok(self.last().clone());
        }
        if self.dense.is_empty() {
            return Err(Error::invalid(
                "dense_output",
                "off",
                "Trajectory::at needs a run with .dense_output(true)",
            ));
        }
        // The first step that ends after t (steps are contiguous and increasing).
        let k = self
            .dense
            .partition_point(|p| p.t1() <= t)
            .min(self.dense.len() - 1);
        Ok(self.dense[k].at(t))
    }
}

/// Builds a [`Trajectory`] while a run proceeds, applying the `record_every` rule and the
/// recording budget in one place so every integrator records the same way.
pub(crate) struct Recorder<D: Dim>
where
    DefaultAllocator: DimAlloc<D>,
{
    every: usize,
    /// Accepted steps until the next multiple of `every` (a countdown instead of `step % every`,
    /// which would put an integer division in every step of the cheapest integrators).
    countdown: usize,
    /// The most states the trajectory may hold ([`Simulation::max_recorded`](crate::Simulation::max_recorded)).
    max_recorded: usize,
    traj: TrajectoryOf<D>,
}

/// Upper bound on the entries reserved up front, so that a huge step count cannot trigger a
/// giant allocation before the run has even started.
const MAX_RESERVE: usize = 1 << 16;

/// The number of states a fixed-step run of `steps` steps keeps with `record_every = every`:
/// the initial state, every `every`-th step, and the last step if it is not one of those.
pub(crate) fn recorded_count(steps: usize, every: usize) -> usize {
    1 + steps / every + usize::from(!steps.is_multiple_of(every))
}

impl<D: Dim> Recorder<D>
where
    DefaultAllocator: DimAlloc<D>,
{
    /// Start recording at `(t0, x0)`; `expected_steps` (if known) sizes the buffers and, when
    /// the run would keep more than `max_recorded` states, fails before any step is taken.
    pub(crate) fn new(
        method: Method,
        every: usize,
        max_recorded: usize,
        t0: f64,
        x0: OVector<f64, D>,
        expected_steps: Option<usize>,
    ) -> Result<Self, Error> {
        if let Some(n) = expected_steps {
            let needed = recorded_count(n, every);
            if needed > max_recorded {
                return Err(Error::RecordingBudgetExceeded {
                    t: t0,
                    max_recorded,
                    needed: Some(needed),
                });
            }
        }
        let cap = expected_steps
            .map(|n| recorded_count(n, every))
            .unwrap_or(64)
            .min(MAX_RESERVE)
            .min(max_recorded);
        let mut times = Vec::with_capacity(cap);
        let mut states = Vec::with_capacity(cap);
        times.push(t0);
        states.push(x0);
        Ok(Recorder {
            every,
            countdown: every,
            max_recorded,
            traj: TrajectoryOf {
                method,
                times,
                states,
                stats: Stats::default(),
                events: Vec::new(),
                dense: Vec::new(),
            },
        })
    }

    /// Offer the state after the next accepted step (call once per accepted step, in order);
    /// kept when its 1-based index is a multiple of `record_every` or `last` is set.
    /// [`Error::RecordingBudgetExceeded`] when it should be kept and the budget is full.
    #[inline]
    pub(crate) fn offer(&mut self, t: f64, x: &OVector<f64, D>, last: bool) -> Result<(), Error> {
        self.countdown -= 1;
        if self.countdown == 0 || last {
            if self.countdown == 0 {
                self.countdown = self.every;
            }
            self.push(t, x)?;
        }
        Ok(())
    }

    /// Keep `(t, x)`, growing the buffers at most to the budget (doubling, but never past
    /// `max_recorded`, so the memory held stays within the budget).
    #[inline]
    fn push(&mut self, t: f64, x: &OVector<f64, D>) -> Result<(), Error> {
        let len = self.traj.states.len();
        if len >= self.max_recorded {
            return Err(Error::RecordingBudgetExceeded {
                t,
                max_recorded: self.max_recorded,
                needed: None,
            });
        }
        if len == self.traj.states.capacity() {
            let extra = len.max(64).min(self.max_recorded - len);
            self.traj.states.reserve_exact(extra);
            self.traj.times.reserve_exact(extra);
        }
        self.traj.times.push(t);
        self.traj.states.push(x.clone());
        Ok(())
    }

    /// Finish with the run's statistics.
    pub(crate) fn finish(mut self, stats: Stats) -> TrajectoryOf<D> {
        self.traj.stats = stats;
        self.traj
    }
}
