//! What a library caller may ask of a run beyond its [`RunSettings`](crate::interface::RunSettings):
//! events to locate, the dense output to keep, and a watcher that may stop the run (the Python
//! package's Ctrl-C and progress bar). The command line asks for none of it.
//!
//! A plan is given to [`CliSystem::simulate_planned`](crate::interface::CliSystem::simulate_planned)
//! with plain slices and closures, so the caller needs no state size; the system's adapter
//! turns it into ep-core [`Event`](ep_core::Event)s of its own size
//! ([`crate::integrate::integrate_planned`]). What the run found comes back in the
//! [`RunResult`](crate::interface::RunResult): [`EventRecord`]s and a [`DenseRun`].

use std::collections::HashSet;
use std::fmt;
use std::sync::{Arc, Mutex, OnceLock, PoisonError};

use ep_core::nalgebra::SVector;
use ep_core::{Direction, Error, Trajectory};

/// An event function on a state of any size: `g(t, x)`.
pub type EventFn<'a> = Box<dyn Fn(f64, &[f64]) -> f64 + Send + Sync + 'a>;

/// A watcher called once per accepted step with the time reached; `false` ends the run there
/// (the caller then knows why and discards or reports the partial run).
pub type Watch<'a> = &'a (dyn Fn(f64) -> bool + Send + Sync);

/// One event to locate (see [`ep_core::Event`]).
pub struct PlannedEvent<'a> {
    /// Its name, as the hits carry it.
    pub name: &'static str,
    /// The function whose zeros are located.
    pub g: EventFn<'a>,
    /// Which sign changes count.
    pub direction: Direction,
    /// Whether the first hit ends the run.
    pub terminal: bool,
}

/// Everything a run may be asked beyond its settings; [`RunPlan::default`] asks nothing.
#[derive(Default)]
pub struct RunPlan<'a> {
    /// Events to locate, in this order for hits at the same time.
    pub events: Vec<PlannedEvent<'a>>,
    /// Keep every step's interpolant ([`DenseRun`]).
    pub dense: bool,
    /// Called after every accepted step; `false` stops the run.
    pub watch: Option<Watch<'a>>,
}

impl RunPlan<'_> {
    /// Whether the plan asks for anything a plain run does not do.
    pub fn is_plain(&self) -> bool {
        self.events.is_empty() && !self.dense && self.watch.is_none()
    }
}

/// `name` as a `&'static str` (ep-core's events are named by one), leaked once per distinct
/// name: a notebook that builds the same event in a loop leaks nothing after the first time.
pub fn event_name(name: &str) -> &'static str {
    static NAMES: OnceLock<Mutex<HashSet<&'static str>>> = OnceLock::new();
    let mut names = NAMES
        .get_or_init(|| Mutex::new(HashSet::new()))
        .lock()
        .unwrap_or_else(PoisonError::into_inner);
    if let Some(&known) = names.get(name) {
        return known;
    }
    let leaked: &'static str = Box::leak(name.to_string().into_boxed_str());
    names.insert(leaked);
    leaked
}

/// The name of the watcher's own event, which never reaches the hits (no user name can be
/// this: it starts with a NUL character).
pub const WATCH_EVENT: &str = "\0watch";

/// One located event.
#[derive(Debug, Clone, PartialEq)]
pub struct EventRecord {
    /// The event's name.
    pub name: &'static str,
    /// The time of the crossing.
    pub t: f64,
    /// The state there.
    pub x: Vec<f64>,
}

impl EventRecord {
    /// The hits of `traj` without the watcher's.
    pub fn of<const N: usize>(traj: &Trajectory<N>) -> Vec<EventRecord> {
        traj.events()
            .iter()
            .filter(|h| h.name != WATCH_EVENT)
            .map(|h| EventRecord {
                name: h.name,
                t: h.t,
                x: h.x.iter().copied().collect(),
            })
            .collect()
    }
}

/// A run's dense output without its state size.
pub trait DenseOutput: Send + Sync {
    /// The state at time `t` of the run (an error outside `[t0, t_end]`).
    fn at(&self, t: f64) -> Result<Vec<f64>, Error>;
}

impl<const N: usize> DenseOutput for Trajectory<N> {
    fn at(&self, t: f64) -> Result<Vec<f64>, Error> {
        let x: SVector<f64, N> = Trajectory::at(self, t)?;
        Ok(x.iter().copied().collect())
    }
}

/// A run's dense output, shared (cloning the handle copies nothing).
#[derive(Clone)]
pub struct DenseRun(pub Arc<dyn DenseOutput>);

impl DenseRun {
    /// The dense output of `traj` (a run with `dense_output(true)`).
    pub fn of<const N: usize>(traj: Trajectory<N>) -> Self {
        DenseRun(Arc::new(traj))
    }

    /// The state at `t`.
    pub fn at(&self, t: f64) -> Result<Vec<f64>, Error> {
        self.0.at(t)
    }
}

impl fmt::Debug for DenseRun {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str("DenseRun")
    }
}

impl PartialEq for DenseRun {
    /// The same handle: two runs' interpolants are not compared by value.
    fn eq(&self, other: &Self) -> bool {
        Arc::ptr_eq(&self.0, &other.0)
    }
}
