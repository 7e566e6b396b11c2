//! A progress bar for long runs, on stderr only.
//!
//! The integrators take a [`VectorField`] and report nothing while they run, so progress is
//! observed from the inside: [`Tracked`] forwards every evaluation to the system and notes the
//! largest time it was asked about. The bar appears only after [`SHOW_AFTER`] of wall time, so
//! short runs print nothing; the command line uses `Tracked` only when stderr is a terminal
//! and `--quiet` is off, so scripts and pipes never see it and untracked runs pay nothing.

use std::cell::{Cell, RefCell};
use std::time::{Duration, Instant};

use ep_core::nalgebra::{SMatrix, SVector};
use ep_core::VectorField;
use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};

/// Runs shorter than this show no bar.
pub const SHOW_AFTER: Duration = Duration::from_secs(1);

/// Evaluations between looks at the clock (a clock read costs about as much as a small
/// right-hand side).
const CHECK_EVERY: u32 = 512;

/// Bar resolution.
const TICKS: u64 = 1000;

/// The state of one run's bar.
pub struct Progress {
    t0: f64,
    t_end: f64,
    start: Instant,
    calls: Cell<u32>,
    t_max: Cell<f64>,
    bar: RefCell<Option<ProgressBar>>,
}

impl Progress {
    /// A bar for a run over `[t0, t_end]`, hidden until the run has taken [`SHOW_AFTER`].
    pub fn new(t0: f64, t_end: f64) -> Self {
        Progress {
            t0,
            t_end,
            start: Instant::now(),
            calls: Cell::new(0),
            t_max: Cell::new(t0),
            bar: RefCell::new(None),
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
        if calls % CHECK_EVERY == 0 {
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
        if self.start.elapsed() < SHOW_AFTER {
            return;
        }
        let mut bar = self.bar.borrow_mut();
        let bar = bar.get_or_insert_with(|| {
            let b = ProgressBar::with_draw_target(Some(TICKS), ProgressDrawTarget::stderr());
            if let Ok(style) = ProgressStyle::with_template(
                "{spinner} t = {msg} [{bar:30}] {percent:>3}% eta {eta}",
            ) {
                b.set_style(style.progress_chars("=> "));
            }
            b
        });
        bar.set_message(format!("{:.1} / {}", self.t_max.get(), self.t_end));
        bar.set_position((self.fraction() * TICKS as f64) as u64);
    }

    /// Remove the bar (if it was shown).
    pub fn finish(&self) {
        if let Some(bar) = self.bar.borrow_mut().take() {
            bar.finish_and_clear();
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

impl<F: VectorField<N> + ?Sized, const N: usize> VectorField<N> for Tracked<'_, F> {
    #[inline]
    fn derivative(&self, t: f64, x: &SVector<f64, N>) -> SVector<f64, N> {
        self.progress.tick(t);
        self.field.derivative(t, x)
    }

    #[inline]
    fn exact_jacobian(&self, t: f64, x: &SVector<f64, N>) -> Option<SMatrix<f64, N, N>> {
        self.field.exact_jacobian(t, x)
    }

    #[inline]
    fn algebra_info(&self) -> Option<&'static ep_core::SystemInfo> {
        self.field.algebra_info()
    }

    /// Counted like an evaluation: it is what `rkmk4` evaluates at each stage.
    #[inline]
    fn algebra_generator(&self, t: f64, x: &SVector<f64, N>) -> Option<SVector<f64, N>> {
        self.progress.tick(t);
        self.field.algebra_generator(t, x)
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
        let progress = Progress::new(0.0, 5.0);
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
}
