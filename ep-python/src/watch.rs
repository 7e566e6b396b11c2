//! Watching a run from Python while the GIL is released: Ctrl-C, failures of Python callbacks
//! and the progress bar.
//!
//! CPython runs signal handlers (the one that raises `KeyboardInterrupt`) only when the main
//! thread holds the GIL and asks, so a run that releases the GIL must ask from time to time.
//! The [`Watcher`] is the run plan's watch function (ep-cli's `run_plan`): after every step
//! it counts; every `stride` steps it reads the clock, and once about [`LOOK_EVERY`] of wall
//! time has passed it takes the GIL briefly, calls `Python::check_signals` and moves the
//! progress bar. The stride adapts so that the clock is read a few times per look, whatever a
//! step costs. A run on other threads (an ensemble) is watched by its calling thread instead
//! ([`Watcher::supervise`]), and its workers only read the stop flag.

use std::sync::atomic::{AtomicBool, AtomicU32, Ordering};
use std::sync::Mutex;
use std::time::{Duration, Instant};

use pyo3::prelude::*;

/// How often a run looks at Python: often enough that Ctrl-C ends it well within half a
/// second, rarely enough that the look (taking the GIL) costs nothing measurable.
pub const LOOK_EVERY: Duration = Duration::from_millis(50);

/// Most steps between two reads of the clock.
const MAX_STRIDE: u32 = 1 << 14;

/// The watcher of one run (or one ensemble).
pub struct Watcher {
    stop: AtomicBool,
    calls: AtomicU32,
    stride: AtomicU32,
    last_look: Mutex<Instant>,
    last_clock: Mutex<Instant>,
    failure: Mutex<Option<PyErr>>,
    progress: Option<Progress>,
}

/// A progress bar: a tqdm bar when tqdm is installed, else a line on stderr.
struct Progress {
    bar: Option<Py<PyAny>>,
    /// The run's interval, known once the run is prepared.
    span: Mutex<(f64, f64)>,
    shown: Mutex<f64>,
}

impl Progress {
    /// A bar in percent of the work, named `what`.
    fn new(py: Python<'_>, what: &str) -> Self {
        let bar = py
            .import("tqdm.auto")
            .or_else(|_| py.import("tqdm"))
            .and_then(|m| {
                let kwargs = pyo3::types::PyDict::new(py);
                kwargs.set_item("total", 100.0)?;
                kwargs.set_item("desc", what)?;
                kwargs.set_item("unit", "%")?;
                m.getattr("tqdm")?.call((), Some(&kwargs))
            })
            .ok()
            .map(Bound::unbind);
        Progress {
            bar,
            span: Mutex::new((0.0, 0.0)),
            shown: Mutex::new(0.0),
        }
    }

    /// Show that the run has reached `fraction` of its work.
    fn show(&self, py: Python<'_>, fraction: f64) {
        let percent = (100.0 * fraction).clamp(0.0, 100.0);
        let mut shown = self.shown.lock().unwrap_or_else(|e| e.into_inner());
        let delta = percent - *shown;
        if delta <= 0.0 {
            return;
        }
        *shown = percent;
        match &self.bar {
            Some(bar) => {
                let _ = bar.call_method1(py, "update", (delta,));
            }
            None => {
                let line = format!("\rep: {percent:5.1} %");
                let _ = py
                    .import("sys")
                    .and_then(|sys| sys.getattr("stderr"))
                    .and_then(|err| err.call_method1("write", (line,)));
            }
        }
    }

    fn fraction_at(&self, t: f64) -> f64 {
        let (t0, t_end) = *self.span.lock().unwrap_or_else(|e| e.into_inner());
        if t_end > t0 {
            (t - t0) / (t_end - t0)
        } else {
            1.0
        }
    }

    fn close(&self, py: Python<'_>, completed: bool) {
        if completed {
            self.show(py, 1.0);
        }
        match &self.bar {
            Some(bar) => {
                let _ = bar.call_method0(py, "close");
            }
            None => {
                let _ = py
                    .import("sys")
                    .and_then(|sys| sys.getattr("stderr"))
                    .and_then(|err| err.call_method1("write", ("\n",)));
            }
        }
    }
}

impl Watcher {
    /// A watcher; with `progress`, a bar named `what` (its interval set by
    /// [`set_span`](Self::set_span)).
    pub fn new(py: Python<'_>, progress: bool, what: &str) -> Self {
        let now = Instant::now();
        Watcher {
            stop: AtomicBool::new(false),
            calls: AtomicU32::new(0),
            stride: AtomicU32::new(16),
            last_look: Mutex::new(now),
            last_clock: Mutex::new(now),
            failure: Mutex::new(None),
            progress: progress.then(|| Progress::new(py, what)),
        }
    }

    /// The run covers `[t0, t_end]` (for the bar).
    pub fn set_span(&self, t0: f64, t_end: f64) {
        if let Some(p) = &self.progress {
            *p.span.lock().unwrap_or_else(|e| e.into_inner()) = (t0, t_end);
        }
    }

    /// Whether a run on this thread may go on after reaching `t` (the run plan's watch
    /// function): `false` once Ctrl-C was pressed or a callback failed.
    pub fn go_on(&self, t: f64) -> bool {
        if self.stop.load(Ordering::Relaxed) {
            return false;
        }
        let calls = self.calls.fetch_add(1, Ordering::Relaxed).wrapping_add(1);
        let stride = self.stride.load(Ordering::Relaxed);
        if !calls.is_multiple_of(stride) {
            return true;
        }
        let now = Instant::now();
        self.adapt_stride(now, stride);
        let due = {
            let mut last = self.last_look.lock().unwrap_or_else(|e| e.into_inner());
            if now.duration_since(*last) >= LOOK_EVERY {
                *last = now;
                true
            } else {
                false
            }
        };
        if due {
            Python::attach(|py| self.look(py, t));
        }
        !self.stop.load(Ordering::Relaxed)
    }

    /// Read the clock about eight times per look: a longer stride when the last ones came
    /// quickly, a shorter one when they did not.
    fn adapt_stride(&self, now: Instant, stride: u32) {
        let mut last = self.last_clock.lock().unwrap_or_else(|e| e.into_inner());
        let since = now.duration_since(*last);
        *last = now;
        let wanted = LOOK_EVERY / 8;
        let next = if since < wanted / 2 {
            (stride * 2).min(MAX_STRIDE)
        } else if since > wanted * 2 {
            (stride / 2).max(1)
        } else {
            stride
        };
        self.stride.store(next, Ordering::Relaxed);
    }

    /// With the GIL: run the signal handlers and move the bar to `t`.
    fn look(&self, py: Python<'_>, t: f64) {
        if let Err(e) = py.check_signals() {
            self.fail(e);
            return;
        }
        if let Some(p) = &self.progress {
            p.show(py, p.fraction_at(t));
        }
    }

    /// Stop the run because of `e` (the first failure is the one reported).
    pub fn fail(&self, e: PyErr) {
        let mut failure = self.failure.lock().unwrap_or_else(|e| e.into_inner());
        if failure.is_none() {
            *failure = Some(e);
        }
        self.stop.store(true, Ordering::Relaxed);
    }

    /// Whether the run was stopped.
    pub fn stopped(&self) -> bool {
        self.stop.load(Ordering::Relaxed)
    }

    /// The workers' watch function: go on until the supervisor says stop.
    pub fn flag_only(&self, _t: f64) -> bool {
        !self.stop.load(Ordering::Relaxed)
    }

    /// Run `work` on another thread while this one (which must hold no GIL) looks at Python
    /// every [`LOOK_EVERY`], with `done()` (from 0 to 1) for the bar; `work` stops when the
    /// watcher's flag is set.
    pub fn supervise<T: Send>(&self, work: impl FnOnce() -> T + Send, done: impl Fn() -> f64) -> T {
        std::thread::scope(|s| {
            let worker = s.spawn(work);
            while !worker.is_finished() {
                std::thread::sleep(LOOK_EVERY / 5);
                if worker.is_finished() {
                    break;
                }
                Python::attach(|py| {
                    if let Err(e) = py.check_signals() {
                        self.fail(e);
                    } else if let Some(p) = &self.progress {
                        p.show(py, done());
                    }
                });
            }
            match worker.join() {
                Ok(value) => value,
                Err(panic) => std::panic::resume_unwind(panic),
            }
        })
    }

    /// After the run, with the GIL: close the bar and give back the failure that stopped the
    /// run, if one did (`KeyboardInterrupt`, a callback's exception).
    pub fn finish(&self, py: Python<'_>) -> PyResult<()> {
        let failure = self
            .failure
            .lock()
            .unwrap_or_else(|e| e.into_inner())
            .take();
        if let Some(p) = &self.progress {
            p.close(py, failure.is_none());
        }
        match failure {
            Some(e) => Err(e),
            None => Ok(()),
        }
    }
}
