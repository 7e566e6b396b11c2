//! Events: zero crossings of user functions `g(t, x)` located on the dense output.
//!
//! After every accepted step the watcher evaluates each event function at the step's end and
//! compares its sign with the value at the step's start. Only when the sign changes (in a
//! direction the event asks for) does it build the step's interpolant (the method's dense
//! output, see [`Trajectory::at`](crate::Trajectory::at): free for the Gauss methods,
//! recomputed stages for the adaptive ones, two evaluations for RK4 and the midpoint rule) and
//! refine the crossing time by the
//! Illinois method on `G(t) = g(t, p(t))`, to a bracket of a few ulps of `t`. The time is then
//! as accurate as the interpolant: the method's dense order, not its step order.
//!
//! **Known limit: two crossings within one step.** When `g` crosses zero twice inside one step
//! (out and back), its sign at the two ends is the same and neither crossing is seen. The sign
//! test is what keeps the no-event cost at one evaluation of `g` per step; sampling inside
//! every step would cost an interpolant per step. So a step must not be longer than the
//! shortest interval between two crossings of the same event: for a periodic `g` of period
//! `T`, `dt < T / 2` (and, for adaptive methods, a tolerance fine enough that the controller
//! keeps such steps, which any tolerance that resolves the motion does).
//!
//! A crossing counts when `g` goes from `< 0` to `>= 0` (rising) or from `> 0` to `<= 0`
//! (falling); a start exactly on `g = 0` is not a crossing.

use nalgebra::Const;

use crate::Error;
use crate::dense::StepPolynomial;
use crate::dim::{DefaultAllocator, Dim, DimAlloc, OVector};
use crate::integrators::observer::{StepObserver, Stop};
use crate::trajectory::EventHitOf;

/// Which sign changes of an event function count.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Direction {
    /// From negative to non-negative.
    Rising,
    /// From positive to non-positive.
    Falling,
    /// Both (the default).
    Both,
}

/// The type of an event function `g(t, x)`.
type EventFunction<'f, D> = dyn Fn(f64, &OVector<f64, D>) -> f64 + 'f;

/// A zero crossing to locate during a run: `g(t, x) = 0`. **Pinned.**
///
/// ```
/// use ep_core::prelude::*;
/// use ep_core::{Event, FnField};
/// // x'' = -x from (1, 0): x = cos t crosses zero falling at pi/2, rising at 3 pi/2.
/// let osc = FnField::new(|_t, x: &SVector<f64, 2>| SVector::<f64, 2>::new(x[1], -x[0]));
/// let traj = Simulation::new(&osc, SVector::<f64, 2>::new(1.0, 0.0))
///     .method(Method::Dop853)
///     .tolerance(1e-12, 1e-14)
///     .t_end(10.0)
///     .event(Event::new("x_up", |_t, x: &SVector<f64, 2>| x[0]).rising())
///     .event(Event::new("v_zero", |_t, x: &SVector<f64, 2>| x[1]).falling().terminal())
///     .run()?;
/// // v = -sin t falls through zero at t = 2 pi, which ends the run; x rose through 0 at 3 pi/2.
/// let hits = traj.events();
/// assert_eq!(hits.len(), 2);
/// assert_eq!(hits[0].name, "x_up");
/// assert!((hits[0].t - 1.5 * std::f64::consts::PI).abs() < 1e-10);
/// assert_eq!(hits[1].name, "v_zero");
/// assert!((hits[1].t - 2.0 * std::f64::consts::PI).abs() < 1e-10);
/// assert_eq!(traj.last_time(), hits[1].t);
/// # Ok::<(), ep_core::Error>(())
/// ```
///
/// Generic over the state's dimension `D` (see [`crate::dim`]); [`Event`] is the fixed-size
/// name.
pub struct EventOf<'f, D: Dim>
where
    DefaultAllocator: DimAlloc<D>,
{
    pub(crate) name: &'static str,
    g: Box<EventFunction<'f, D>>,
    pub(crate) direction: Direction,
    pub(crate) terminal: bool,
}

/// An event of a state of size `N`: [`EventOf`] at `Const<N>`. **Pinned.**
pub type Event<'f, const N: usize> = EventOf<'f, Const<N>>;

impl<'f, D: Dim> EventOf<'f, D>
where
    DefaultAllocator: DimAlloc<D>,
{
    /// An event named `name` at the zeros of `g(t, x)`, in both directions, not terminal.
    pub fn new(name: &'static str, g: impl Fn(f64, &OVector<f64, D>) -> f64 + 'f) -> Self {
        EventOf {
            name,
            g: Box::new(g),
            direction: Direction::Both,
            terminal: false,
        }
    }

    /// Only crossings from negative to non-negative.
    pub fn rising(mut self) -> Self {
        self.direction = Direction::Rising;
        self
    }

    /// Only crossings from positive to non-positive.
    pub fn falling(mut self) -> Self {
        self.direction = Direction::Falling;
        self
    }

    /// The first crossing ends the run there: the hit is the trajectory's last state.
    pub fn terminal(mut self) -> Self {
        self.terminal = true;
        self
    }

    /// The event function's value.
    #[inline]
    pub(crate) fn value(&self, t: f64, x: &OVector<f64, D>) -> f64 {
        (self.g)(t, x)
    }

    /// Whether `g` going from `before` to `after` is a crossing this event counts.
    #[inline]
    fn counts(&self, before: f64, after: f64) -> bool {
        let rising = before < 0.0 && after >= 0.0;
        let falling = before > 0.0 && after <= 0.0;
        match self.direction {
            Direction::Rising => rising,
            Direction::Falling => falling,
            Direction::Both => rising || falling,
        }
    }
}

impl<D: Dim> std::fmt::Debug for EventOf<'_, D>
where
    DefaultAllocator: DimAlloc<D>,
{
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Event")
            .field("name", &self.name)
            .field("direction", &self.direction)
            .field("terminal", &self.terminal)
            .finish_non_exhaustive()
    }
}

/// The observer of a run with events and/or stored dense output.
pub(crate) struct EventWatcher<'e, 'f, D: Dim>
where
    DefaultAllocator: DimAlloc<D>,
{
    events: &'e [EventOf<'f, D>],
    /// Each event's value at the start of the current step.
    values: Vec<f64>,
    pub(crate) hits: Vec<EventHitOf<D>>,
    /// Every step's interpolant, when stored.
    pub(crate) dense: Option<Vec<StepPolynomial<D>>>,
    /// The recording budget, which bounds the hits and the stored interpolants too.
    max_recorded: usize,
}

/// A stored interpolant holds this many vectors of `N`, which is what it counts against the
/// recording budget (in states).
const DENSE_COST: usize = crate::dense::MAX_DEGREE + 2;

impl<'e, 'f, D: Dim> EventWatcher<'e, 'f, D>
where
    DefaultAllocator: DimAlloc<D>,
{
    pub(crate) fn new(
        events: &'e [EventOf<'f, D>],
        store_dense: bool,
        max_recorded: usize,
    ) -> Self {
        EventWatcher {
            events,
            values: vec![0.0; events.len()],
            hits: Vec::new(),
            dense: store_dense.then(Vec::new),
            max_recorded,
        }
    }

    fn budget_error(&self, t: f64) -> Error {
        Error::RecordingBudgetExceeded {
            t,
            max_recorded: self.max_recorded,
            needed: None,
        }
    }
}

impl<D: Dim> StepObserver<D> for EventWatcher<'_, '_, D>
where
    DefaultAllocator: DimAlloc<D>,
{
    const ACTIVE: bool = true;

    fn start(&mut self, t0: f64, x0: &OVector<f64, D>) {
        for (v, e) in self.values.iter_mut().zip(self.events) {
            *v = e.value(t0, x0);
        }
    }

    fn step<P: FnMut() -> StepPolynomial<D>>(
        &mut self,
        t0: f64,
        _x0: &OVector<f64, D>,
        t1: f64,
        x1: &OVector<f64, D>,
        mut dense: P,
    ) -> Result<Stop<D>, Error> {
        let mut poly: Option<StepPolynomial<D>> = None;
        if let Some(store) = &self.dense {
            if (store.len() + 1) * DENSE_COST > self.max_recorded {
                return Err(self.budget_error(t1));
            }
            poly = Some(dense());
        }
        // The first terminal crossing in this step, and where the hits of this step begin.
        let first_new = self.hits.len();
        let mut stop: Option<f64> = None;
        for (k, e) in self.events.iter().enumerate() {
            let before = self.values[k];
            let after = e.value(t1, x1);
            self.values[k] = after;
            if !e.counts(before, after) {
                continue;
            }
            let p = &*poly.get_or_insert_with(&mut dense);
            let t = crossing(|t| e.value(t, &p.at(t)), t0, before, t1, after);
            if self.hits.len() >= self.max_recorded {
                return Err(self.budget_error(t));
            }
            self.hits.push(EventHitOf {
                name: e.name,
                t,
                x: p.at(t),
            });
            if e.terminal && stop.is_none_or(|s| t < s) {
                stop = Some(t);
            }
        }
        // Time order within the step (the steps themselves come in order).
        self.hits[first_new..].sort_by(|a, b| a.t.total_cmp(&b.t));
        if let Some(p) = poly
            && let Some(store) = &mut self.dense
        {
            store.push(p);
        }
        Ok(stop.map(|t_stop| {
            // Hits after the terminal one did not happen.
            self.hits.retain(|h| h.t <= t_stop);
            let x = self
                .hits
                .iter()
                .rev()
                .find(|h| h.t == t_stop)
                .map(|h| h.x.clone());
            (t_stop, x.unwrap_or_else(|| x1.clone()))
        }))
    }
}

/// A zero of `g` in `[a, b]`, where `g(a) = ga` and `g(b) = gb` have opposite signs (or `gb` is
/// zero): the Illinois variant of regula falsi, with a bisection whenever two iterations have
/// not halved the bracket, until the bracket is a few ulps of `t` wide. Returns the end of the
/// final bracket where `|g|` is smaller.
fn crossing(g: impl Fn(f64) -> f64, a: f64, ga: f64, b: f64, gb: f64) -> f64 {
    let (mut a, mut ga, mut b, mut gb) = (a, ga, b, gb);
    if gb == 0.0 {
        return b;
    }
    // Which end was kept last (-1: a, +1: b), for the Illinois halving.
    let mut kept = 0i8;
    let mut widths = [f64::INFINITY; 2];
    for _ in 0..200 {
        let width = b - a;
        if width <= 4.0 * f64::EPSILON * a.abs().max(b.abs()) || width <= f64::MIN_POSITIVE {
            break;
        }
        let secant = b - gb * (b - a) / (gb - ga);
        let mid = a + 0.5 * width;
        let c = if width > 0.5 * widths[0] || !(secant > a && secant < b) {
            mid
        } else {
            secant
        };
        widths = [widths[1], width];
        let gc = g(c);
        if gc == 0.0 {
            return c;
        }
        if (gc < 0.0) == (gb < 0.0) {
            // The root is in [a, c].
            b = c;
            gb = gc;
            if kept == -1 {
                ga *= 0.5;
            }
            kept = -1;
        } else {
            a = c;
            ga = gc;
            if kept == 1 {
                gb *= 0.5;
            }
            kept = 1;
        }
    }
    if g(a).abs() <= g(b).abs() { a } else { b }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn crossing_finds_roots_to_an_ulp() {
        // A simple root, a root at a bracket end, and a root of odd multiplicity 3.
        let r = crossing(|t| t.cos(), 1.0, 1f64.cos(), 2.0, 2f64.cos());
        assert!((r - std::f64::consts::FRAC_PI_2).abs() <= 4.0 * f64::EPSILON * 2.0);
        assert_eq!(crossing(|t| t - 2.0, 1.0, -1.0, 2.0, 0.0), 2.0);
        let r = crossing(|t| (t - 1.3).powi(3), 1.0, -0.027, 2.0, 0.343);
        assert!((r - 1.3).abs() < 1e-5, "{r}");
    }

    #[test]
    fn directions_filter_sign_changes() {
        let e = Event::<1>::new("e", |_t, x| x[0]);
        assert!(e.counts(-1.0, 1.0) && e.counts(1.0, -1.0) && e.counts(-1.0, 0.0));
        assert!(!e.counts(0.0, 1.0) && !e.counts(1.0, 2.0));
        let up = Event::<1>::new("e", |_t, x| x[0]).rising();
        assert!(up.counts(-1.0, 1.0) && !up.counts(1.0, -1.0));
        let down = Event::<1>::new("e", |_t, x| x[0]).falling();
        assert!(!down.counts(-1.0, 1.0) && down.counts(1.0, -1.0));
    }
}
