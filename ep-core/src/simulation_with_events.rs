//! [`Simulation::event`](crate::SimulationOf::event) and the builder it returns, [`SimulationWithEvents`]: the same
//! settings plus a list of [`Event`](crate::Event)s. A separate type because events own closures, while a
//! plain [`Simulation`](crate::Simulation) stays `Copy`.

use nalgebra::Const;

use crate::dim::{DefaultAllocator, Dim, DimAlloc, OVector, VectorFieldOf};
use crate::events::EventOf;
use crate::simulation::SimulationOf;
use crate::trajectory::TrajectoryOf;
use crate::{Error, Method};

impl<'a, F: VectorFieldOf<D> + ?Sized, D: Dim> SimulationOf<'a, F, D>
where
    DefaultAllocator: DimAlloc<D>,
{
    /// Locate the zero crossings of `event` during the run (see [`Event`](crate::Event)); found ones are in
    /// [`Trajectory::events`](crate::TrajectoryOf::events), and a terminal one ends the run. **Pinned.**
    pub fn event(self, event: EventOf<'a, D>) -> SimulationWithEventsOf<'a, F, D> {
        SimulationWithEventsOf {
            simulation: self,
            events: vec![event],
        }
    }
}

/// A [`Simulation`](crate::Simulation) with events (built by [`Simulation::event`](crate::SimulationOf::event)); every setting of
/// `Simulation` is available here too, in any order.
///
/// Many initial conditions with the same events (a Poincaré section): build it once and call
/// [`run_from`](Self::run_from) for each.
///
/// ```
/// use ep_core::prelude::*;
/// use ep_core::{Event, FnField};
/// let osc = FnField::new(|_t, x: &SVector<f64, 2>| SVector::<f64, 2>::new(x[1], -x[0]));
/// let section = Simulation::new(&osc, SVector::<f64, 2>::new(1.0, 0.0))
///     .method(Method::Gauss6)
///     .dt(0.1)
///     .t_end(20.0)
///     .record_every(usize::MAX)
///     .event(Event::new("x_up", |_t, x: &SVector<f64, 2>| x[0]).rising());
/// for a in [0.5, 1.0, 2.0] {
///     let traj = section.run_from(SVector::<f64, 2>::new(a, 0.0))?;
///     // x = a cos t rises through 0 at 3 pi / 2 + 2 pi k, with v = a there.
///     assert_eq!(traj.events().len(), 3);
///     assert!((traj.events()[0].x[1] - a).abs() < 1e-5 * a);
/// }
/// # Ok::<(), ep_core::Error>(())
/// ```
pub struct SimulationWithEventsOf<'a, F: ?Sized, D: Dim>
where
    DefaultAllocator: DimAlloc<D>,
{
    simulation: SimulationOf<'a, F, D>,
    events: Vec<EventOf<'a, D>>,
}

/// [`SimulationWithEventsOf`] of a state of size `N`. **Pinned.**
pub type SimulationWithEvents<'a, F, const N: usize> = SimulationWithEventsOf<'a, F, Const<N>>;

/// The setters of [`Simulation`](crate::Simulation), forwarded.
macro_rules! forward {
    ($($(#[$doc:meta])* $name:ident($($arg:ident: $ty:ty),*);)*) => {
        $(
            $(#[$doc])*
            pub fn $name(mut self, $($arg: $ty),*) -> Self {
                self.simulation = self.simulation.$name($($arg),*);
                self
            }
        )*
    };
}

impl<'a, F: VectorFieldOf<D> + ?Sized, D: Dim> SimulationWithEventsOf<'a, F, D>
where
    DefaultAllocator: DimAlloc<D>,
{
    /// One more event.
    pub fn event(mut self, event: EventOf<'a, D>) -> Self {
        self.events.push(event);
        self
    }

    forward! {
        /// See [`Simulation::method`](crate::SimulationOf::method).
        method(method: Method);
        /// See [`Simulation::dt`](crate::SimulationOf::dt).
        dt(dt: f64);
        /// See [`Simulation::t0`](crate::SimulationOf::t0).
        t0(t0: f64);
        /// See [`Simulation::t_end`](crate::SimulationOf::t_end).
        t_end(t_end: f64);
        /// See [`Simulation::tolerance`](crate::SimulationOf::tolerance).
        tolerance(rtol: f64, atol: f64);
        /// See [`Simulation::record_every`](crate::SimulationOf::record_every).
        record_every(k: usize);
        /// See [`Simulation::max_steps`](crate::SimulationOf::max_steps).
        max_steps(n: usize);
        /// See [`Simulation::max_recorded`](crate::SimulationOf::max_recorded).
        max_recorded(n: usize);
        /// See [`Simulation::dense_output`](crate::SimulationOf::dense_output).
        dense_output(on: bool);
        /// See [`Simulation::initial_state`](crate::SimulationOf::initial_state).
        initial_state(x0: OVector<f64, D>);
        /// See [`Simulation::newton_tolerance`](crate::SimulationOf::newton_tolerance).
        newton_tolerance(tol: f64);
        /// See [`Simulation::max_newton_iterations`](crate::SimulationOf::max_newton_iterations).
        max_newton_iterations(n: usize);
    }

    /// Validate and integrate, locating the events. **Pinned.** Errors as
    /// [`Simulation::run`](crate::SimulationOf::run)'s; the hits count against the recording budget too.
    pub fn run(&self) -> Result<TrajectoryOf<D>, Error> {
        self.simulation.run_with_events(&self.events)
    }

    /// [`run`](Self::run) from another initial state, with the same settings and events.
    pub fn run_from(&self, x0: OVector<f64, D>) -> Result<TrajectoryOf<D>, Error> {
        self.simulation
            .clone()
            .initial_state(x0)
            .run_with_events(&self.events)
    }
}
