//! The one error type of the runtime. Nothing in ep-core panics on user input: every invalid
//! setting and every numerical failure comes back as an [`Error`].

/// Everything that can go wrong when setting up or running a simulation. **Pinned** (variants
/// may be added).
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum Error {
    /// A setting of the [`Simulation`](crate::Simulation) builder (or of a system) is out of its
    /// domain, e.g. `dt <= 0`, `t_end` NaN, a non-finite initial state, `rtol <= 0`.
    #[error("invalid setting `{name}` = {value}: {reason}")]
    InvalidSetting {
        /// The setting, e.g. `"dt"`.
        name: &'static str,
        /// The offending value, formatted.
        value: String,
        /// What holds instead, e.g. `"must be finite and > 0"`.
        reason: String,
    },

    /// The state became NaN or infinite (overflow) during the run. A system whose
    /// velocity is solved numerically returns NaN where `mu = dl/dxi` has no solution (its
    /// `rhs` cannot return an error), so the message names that cause too.
    #[error(
        "the state became non-finite at t = {t} (step {step}): the step overflowed, or the right-hand side is not finite there (for a system whose velocity has no closed form: no velocity solves mu = dl/dxi at that state; ep_core::legendre::invert says why)"
    )]
    NonFiniteState {
        /// Time at the start of the failing step.
        t: f64,
        /// Index of the failing step (the first step is 1).
        step: usize,
    },

    /// Newton's method on the implicit stage equations did not converge.
    #[error(
        "Newton iteration did not converge at t = {t} (step {step}, h = {h}): residual {residual:e} after {iterations} iterations"
    )]
    NewtonDidNotConverge {
        /// Time at the start of the failing step.
        t: f64,
        /// Index of the failing step (the first step is 1).
        step: usize,
        /// The step size that was attempted.
        h: f64,
        /// Max-norm of the stage residual at the last iterate.
        residual: f64,
        /// Iterations performed.
        iterations: usize,
    },

    /// An adaptive method needed a step smaller than its floor (the problem is too stiff or
    /// singular for the requested tolerance).
    #[error("step size {h:e} fell below its floor {min:e} at t = {t}")]
    StepSizeTooSmall {
        /// Time where the step failed.
        t: f64,
        /// The rejected step size.
        h: f64,
        /// The floor.
        min: f64,
    },

    /// The run needed more steps than the step budget
    /// ([`Simulation::max_steps`](crate::Simulation::max_steps)).
    #[error(
        "the run exceeded max_steps = {max_steps} steps at t = {t}: raise .max_steps(..) if it is meant to be that long, or take fewer steps (a larger dt, looser rtol/atol, a shorter t_end; many rejected adaptive steps mean the problem is stiff for an explicit method: use an implicit one)"
    )]
    TooManySteps {
        /// Time reached.
        t: f64,
        /// The configured maximum.
        max_steps: usize,
    },

    /// The run would keep more states than the recording budget
    /// ([`Simulation::max_recorded`](crate::Simulation::max_recorded)) allows. A fixed-step
    /// run knows its count before it starts and fails before the first step (`needed` is then
    /// that count); an adaptive run fails when the budget is full.
    #[error(
        "the run {} more than max_recorded = {max_recorded} states (at t = {t}): raise .max_recorded(..), keep fewer states with .record_every(..), or shorten t_end",
        needed_words(.needed)
    )]
    RecordingBudgetExceeded {
        /// Time reached (the start time when the count was known before the run).
        t: f64,
        /// The configured budget, in recorded states.
        max_recorded: usize,
        /// The number of states the run would keep, when known before the run.
        needed: Option<usize>,
    },

    /// A named parameter does not exist on a system.
    #[error("unknown parameter `{name}`")]
    UnknownParameter {
        /// The name given.
        name: String,
    },

    /// A linear system met during a run is singular (e.g. a Legendre map that is not
    /// invertible at the current state).
    #[error("singular {what} at t = {t}")]
    Singular {
        /// What was being solved.
        what: &'static str,
        /// Time.
        t: f64,
    },

    /// A state given as an equilibrium is not one: the right-hand side there exceeds the
    /// tolerance (see [`stability`](crate::stability)).
    #[error("not an equilibrium: |f(x)| = {residual:e} exceeds the tolerance {tolerance:e}")]
    NotAnEquilibrium {
        /// Max-norm of the right-hand side at the state.
        residual: f64,
        /// The tolerance it was held to.
        tolerance: f64,
    },

    /// A one-parameter family has the same linear stability at every point of the searched
    /// interval that was looked at (its two ends, and for a scan the points sampled between),
    /// so there is no change of stability to bracket.
    #[error(
        "no change of stability on [{from}, {to}]: {} at both ends{} (largest real parts {re_from:e}, {re_to:e})",
        stability_word(.unstable),
        sampled_between(.samples)
    )]
    NoStabilityChange {
        /// The first end of the interval.
        from: f64,
        /// The other end.
        to: f64,
        /// Whether both ends are unstable (else both are spectrally stable).
        unstable: bool,
        /// Largest real part of the spectrum at `from`.
        re_from: f64,
        /// Largest real part of the spectrum at `to`.
        re_to: f64,
        /// How many points were looked at, the ends included (2 for a plain bisection).
        samples: usize,
    },

    /// An iterative numerical algorithm (e.g. the Schur decomposition) did not converge.
    #[error("{what} did not converge")]
    NoConvergence {
        /// What was being computed.
        what: &'static str,
    },

    /// The declared gauge of a first-order system does not fix the velocity at this state: the
    /// constraint `K(a) xi = b(a)` with the gauge rows leaves directions free.
    #[error(
        "the gauge does not fix the velocity at this state: {free_directions} direction(s) of xi are left free"
    )]
    GaugeDoesNotFixVelocity {
        /// How many directions remain undetermined.
        free_directions: usize,
    },
    /// The Legendre map `mu = dl/dxi` of a non-quadratic Lagrangian could not be inverted at
    /// this state: damped Newton from every start of [`crate::legendre::invert`] failed (no
    /// velocity has this momentum, or it lies where the Hessian is singular).
    #[error(
        "the Legendre map mu = dl/dxi could not be inverted at this state (best residual {residual:e})"
    )]
    LegendreInversion {
        /// The smallest max-norm residual `|dl/dxi - mu|` any start reached.
        residual: f64,
    },

    /// The constraint `K(a) xi = b(a)` of a first-order system has no solution at this state:
    /// with the gauge fixed, the equations left over do not hold (`b` is not in the range of
    /// `K`), so there is no velocity, not even a gauge-dependent one.
    #[error(
        "the constraint K(a) xi = b(a) has no solution at this state (residual {residual:e} of a unit row)"
    )]
    InconsistentConstraint {
        /// The largest residual of the left-over equations, relative to unit-scaled rows.
        residual: f64,
    },
}

impl Error {
    /// Shorthand for [`Error::InvalidSetting`].
    pub fn invalid(
        name: &'static str,
        value: impl std::fmt::Display,
        reason: impl Into<String>,
    ) -> Self {
        Error::InvalidSetting {
            name,
            value: value.to_string(),
            reason: reason.into(),
        }
    }
}

/// The word for [`Error::NoStabilityChange`]'s message.
fn stability_word(unstable: &bool) -> &'static str {
    if *unstable {
        "unstable"
    } else {
        "spectrally stable"
    }
}

/// The part of [`Error::NoStabilityChange`]'s message that names the points sampled between
/// the ends, if any were.
fn sampled_between(samples: &usize) -> String {
    match samples.saturating_sub(2) {
        0 => String::new(),
        inner => format!(" and at the {inner} points sampled between"),
    }
}

/// The start of [`Error::RecordingBudgetExceeded`]'s message.
fn needed_words(needed: &Option<usize>) -> String {
    match needed {
        Some(n) => format!("would keep {n} states,"),
        None => "needed".to_string(),
    }
}
