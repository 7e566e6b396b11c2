//! Watching a long run from the inside, for a progress display.
//!
//! The integrators take a [`VectorField`](ep_core::VectorField) and report nothing while they run, so progress is
//! observed from the inside: [`Tracked`] forwards every evaluation to the system and notes the
//! largest time it was asked about in a [`Progress`]. Nothing is shown for the first
//! [`SHOW_AFTER`] of wall time, so short runs print nothing; after that the [`ProgressView`]
//! made by the run's [`ProgressDisplay`] is updated every few hundred evaluations.
//!
//! Work that is counted rather than timed (the particles of a beam, tracked on many threads)
//! reports to a [`CountProgress`] instead.
//!
//! This module draws nothing itself: the `ep` program's views are the terminal bars of
//! `output::bar` (feature `cli`), and a library caller passes its own (or none, as the Python
//! package does). A run without a display is not wrapped at all and pays nothing.

use std::cell::{Cell, RefCell};
use std::fmt;
use std::time::{Duration, Instant};

use ep_core::dim::{DefaultAllocator, Dim, DimAlloc, OMatrix, OVector, VectorFieldOf};

/// Runs shorter than this show nothing.
pub const SHOW_AFTER: Duration = Duration::from_secs(1);

/// Evaluations between looks at the clock (a clock read costs about as much as a small
/// right-hand side).
const CHECK_EVERY: u32 = 512;

/// Something that shows how far a run has got (a terminal bar, a notebook widget).
pub trait ProgressView {
    /// The run has reached time `t` of `[t0, t_end]`, `fraction` of the interval.
    fn show(&mut self, t: f64, t_end: f64, fraction: f64);
    /// The run is over: remove the display.
    fn finish(&mut self);
}

/// How a run shows its progress: the constructor of its [`ProgressView`], called once the run
/// has taken [`SHOW_AFTER`] (a plain function, so that run settings stay `Copy`-cheap, `Send`
/// and comparable).
#[derive(Clone, Copy)]
pub struct ProgressDisplay(pub fn() -> Box<dyn ProgressView>);

impl fmt::Debug for ProgressDisplay {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str("ProgressDisplay")
    }
}

impl PartialEq for ProgressDisplay {
    fn eq(&self, other: &Self) -> bool {
        std::ptr::fn_addr_eq(self.0, other.0)
    }
}

/// Something that counts finished pieces of work done on many threads (the particles of a
/// beam). `()` counts nothing.
pub trait CountProgress: Sync {
    /// The work has `total` pieces.
    fn start(&self, total: u64);
    /// One more piece is done.
    fn advance(&self);
    /// The work is over: remove the display.
    fn finish(&self);
}

impl CountProgress for () {
    fn start(&self, _total: u64) {}
    fn advance(&self) {}
    fn finish(&self) {}
}

/// The state of one run's progress.
pub struct Progress {
    t0: f64,
    t_end: f64,
    start: Instant,
    calls: Cell<u32>,
    t_max: Cell<f64>,
    display: Option<ProgressDisplay>,
    view: RefCell<Option<Box<dyn ProgressView>>>,
}

impl Progress {
    /// The progress of a run over `[t0, t_end]`, shown through `display` (if any) once the run
    /// has taken [`SHOW_AFTER`].
    pub fn new(t0: f64, t_end: f64, display: Option<ProgressDisplay>) -> Self {
        Progress {
            t0,
            t_end,
            start: Instant::now(),
            calls: Cell::new(0),
            t_max: Cell::new(t0),
            display,
            view: RefCell::new(None),
        }
    }

    /// Note an evaluation at time `t`.
    #[inline]
    fn tick(&self, t: f64) {
        if t > self.t_max.get() {
            self.t_max.set(t);
        }
        let calls = self.calls.get().wrapping_add(1);
        self.calls.set(calls);
        if calls.is_multiple_of(CHECK_EVERY) {
            self.refresh();
        }
    }

    /// The fraction of `[t0, t_end]` covered so far.
    pub fn fraction(&self) -> f64 {
        let span = self.t_end - self.t0;
        if span > 0.0 {
            ((self.t_max.get() - self.t0) / span).clamp(0.0, 1.0)
        } else {
            1.0
        }
    }

    #[cold]
    fn refresh(&self) {
        let Some(display) = self.display else {
            return;
        };
        if self.start.elapsed() < SHOW_AFTER {
            return;
        }
        let mut view = self.view.borrow_mut();
        let view = view.get_or_insert_with(display.0);
        view.show(self.t_max.get(), self.t_end, self.fraction());
    }

    /// Remove the display (if it was shown).
    pub fn finish(&self) {
        if let Some(mut view) = self.view.borrow_mut().take() {
            view.finish();
        }
    }
}

/// A field that reports its evaluations to a [`Progress`].
pub struct Tracked<'a, F: ?Sized> {
    field: &'a F,
    progress: &'a Progress,
}

impl<'a, F: ?Sized> Tracked<'a, F> {
    /// Wrap `field`.
    pub fn new(field: &'a F, progress: &'a Progress) -> Self {
        Tracked { field, progress }
    }
}

impl<F: VectorFieldOf<D> + ?Sized, D: Dim> VectorFieldOf<D> for Tracked<'_, F>
where
    DefaultAllocator: DimAlloc<D>,
{
    #[inline]
    fn derivative_into(&self, t: f64, x: &OVector<f64, D>, out: &mut OVector<f64, D>) {
        self.progress.tick(t);
        self.field.derivative_into(t, x, out)
    }

    #[inline]
    fn exact_jacobian_into(
        &self,
        t: f64,
        x: &OVector<f64, D>,
        out: &mut OMatrix<f64, D, D>,
    ) -> bool {
        self.field.exact_jacobian_into(t, x, out)
    }

    #[inline]
    fn field_algebra_info(&self) -> Option<&'static ep_core::SystemInfo> {
        self.field.field_algebra_info()
    }

    /// Counted like an evaluation: it is what `rkmk4` evaluates at each stage.
    #[inline]
    fn field_algebra_generator(&self, t: f64, x: &OVector<f64, D>) -> Option<OVector<f64, D>> {
        self.progress.tick(t);
        self.field.field_algebra_generator(t, x)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use ep_core::prelude::*;
    use ep_systems::HeavyTop;

    /// Tracking must not change the run: same steps, bit-identical states.
    #[test]
    fn tracked_runs_are_identical_and_cover_the_interval() {
        let top = HeavyTop::default();
        let x0 = SVector::<f64, 6>::from([0.4, -0.3, 2.0, 0.1, 0.2, 0.9746794344808964]);
        let progress = Progress::new(0.0, 5.0, None);
        let tracked = Tracked::new(&top, &progress);
        for method in [Method::Gauss4, Method::Dopri5, Method::Rkmk4] {
            let plain = Simulation::new(&top, x0)
                .method(method)
                .dt(0.01)
                .t_end(5.0)
                .run()
                .unwrap();
            let seen = Simulation::new(&tracked, x0)
                .method(method)
                .dt(0.01)
                .t_end(5.0)
                .run()
                .unwrap();
            assert_eq!(plain.states(), seen.states());
            assert_eq!(plain.stats().steps, seen.stats().steps);
        }
        // The last evaluations are inside the final step, within one step of t_end.
        assert!(progress.fraction() > 0.99, "{}", progress.fraction());
        progress.finish();
    }

    /// A display is made only once the run has taken `SHOW_AFTER`, and then shown and finished.
    #[test]
    fn the_view_appears_after_the_delay_and_is_finished() {
        use std::sync::atomic::{AtomicUsize, Ordering};
        static SHOWN: AtomicUsize = AtomicUsize::new(0);
        static FINISHED: AtomicUsize = AtomicUsize::new(0);
        struct Counting;
        impl ProgressView for Counting {
            fn show(&mut self, _t: f64, _t_end: f64, fraction: f64) {
                assert!((0.0..=1.0).contains(&fraction));
                SHOWN.fetch_add(1, Ordering::SeqCst);
            }
            fn finish(&mut self) {
                FINISHED.fetch_add(1, Ordering::SeqCst);
            }
        }
        let progress = Progress::new(0.0, 1.0, Some(ProgressDisplay(|| Box::new(Counting))));
        for _ in 0..CHECK_EVERY {
            progress.tick(0.5);
        }
        assert_eq!(SHOWN.load(Ordering::SeqCst), 0, "shown before the delay");
        std::thread::sleep(SHOW_AFTER);
        for _ in 0..CHECK_EVERY {
            progress.tick(0.75);
        }
        assert_eq!(SHOWN.load(Ordering::SeqCst), 1);
        progress.finish();
        assert_eq!(FINISHED.load(Ordering::SeqCst), 1);
    }
}
