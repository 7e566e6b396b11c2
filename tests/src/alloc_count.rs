//! A counting global allocator for the tests that check generated code allocates nothing and
//! that runs stay within their memory budget. A test binary installs it with
//! `#[global_allocator] static GLOBAL: ep_tests::alloc_count::Counting = ep_tests::alloc_count::Counting;`
//! and measures with [`allocations_during`] (how many allocations) and [`peak_bytes_during`]
//! (the peak of the live heap). A binary has one global allocator, so both measures live in
//! this one type.
//!
//! The counts are per thread: the test harness runs other tests (the generated self-tests among
//! them) on other threads at the same time, and their allocations must not count.

use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;

/// The system allocator, counting this thread's allocations and tracking its live heap bytes
/// and their peak.
pub struct Counting;

thread_local! {
    static ALLOCATIONS: Cell<usize> = const { Cell::new(0) };
    static LIVE: Cell<usize> = const { Cell::new(0) };
    static PEAK: Cell<usize> = const { Cell::new(0) };
}

/// Records an allocation (or a reallocation) that changes this thread's live heap from
/// `old_size` to `new_size` bytes. `try_with`: the thread-locals may be gone while a thread
/// shuts down.
fn record(old_size: usize, new_size: usize) {
    let _ = ALLOCATIONS.try_with(|n| n.set(n.get() + 1));
    let _ = LIVE.try_with(|live| {
        live.set((live.get() + new_size).saturating_sub(old_size));
        let _ = PEAK.try_with(|peak| peak.set(peak.get().max(live.get())));
    });
}

unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        record(0, layout.size());
        // SAFETY: forwarded unchanged to the system allocator, whose contract the caller meets.
        unsafe { System.alloc(layout) }
    }

    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        let _ = LIVE.try_with(|live| live.set(live.get().saturating_sub(layout.size())));
        // SAFETY: as above.
        unsafe { System.dealloc(ptr, layout) }
    }

    /// Forwarded to the system's `realloc` (which grows large blocks in place, by remapping),
    /// counting the change of size, so the peak is what the process really holds; it counts as
    /// one allocation, as the default `realloc` (a new block and a copy) would.
    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        record(layout.size(), new_size);
        // SAFETY: as above.
        unsafe { System.realloc(ptr, layout, new_size) }
    }
}

/// How many allocations this thread made while running `f` (0 unless [`Counting`] is the
/// binary's global allocator).
pub fn allocations_during(f: impl FnOnce()) -> usize {
    let before = ALLOCATIONS.with(Cell::get);
    f();
    ALLOCATIONS.with(Cell::get) - before
}

/// The peak of this thread's heap above its level at the start, while `f` runs (0 unless
/// [`Counting`] is the binary's global allocator).
pub fn peak_bytes_during<T>(f: impl FnOnce() -> T) -> (T, usize) {
    let base = LIVE.with(Cell::get);
    PEAK.with(|p| p.set(base));
    let out = f();
    (out, PEAK.with(Cell::get) - base)
}
