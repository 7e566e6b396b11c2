//! A stop requested by SIGTERM or SIGINT, for the runs that can stop cleanly (a beam with a
//! checkpoint): [`install`] replaces the default action of both signals (ending the process at
//! once) by setting a flag, and the run polls [`requested`] between chunks of work, writes its
//! checkpoint and ends with exit status 3. Batch systems send SIGTERM before they preempt a job
//! (Slurm's `--signal`), so nothing tracked before it is lost.

use std::sync::atomic::{AtomicBool, Ordering};

static REQUESTED: AtomicBool = AtomicBool::new(false);

/// Whether SIGTERM or SIGINT has arrived since [`install`].
pub fn requested() -> bool {
    REQUESTED.load(Ordering::Relaxed)
}

/// Ask the running work to stop, as the signals do (for callers other than the signals).
pub fn request() {
    REQUESTED.store(true, Ordering::Relaxed);
}

#[cfg(unix)]
extern "C" fn on_signal(_signal: i32) {
    // Only an atomic store: async-signal-safe.
    REQUESTED.store(true, Ordering::Relaxed);
}

/// Route SIGTERM and SIGINT to [`requested`] (Unix; elsewhere a no-op, the signals keep their
/// default action).
pub fn install() {
    #[cfg(unix)]
    {
        extern "C" {
            fn signal(signum: i32, handler: extern "C" fn(i32)) -> usize;
        }
        const SIGINT: i32 = 2;
        const SIGTERM: i32 = 15;
        // SAFETY: `signal` from the C library std links; the handler only stores to an atomic,
        // which is async-signal-safe.
        unsafe {
            signal(SIGTERM, on_signal);
            signal(SIGINT, on_signal);
        }
    }
}
