//! A counting global allocator for the tests that check generated code allocates nothing. A
//! test binary installs it with
//! `#[global_allocator] static GLOBAL: ep_tests::alloc_count::Counting = ep_tests::alloc_count::Counting;`
//! and measures with [`allocations_during`].
//!
//! The count is per thread: the test harness runs other tests (the generated self-tests among
//! them) on other threads at the same time, and their allocations must not count.

use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;

/// The system allocator, counting this thread's allocations.
pub struct Counting;

thread_local! {
    static ALLOCATIONS: Cell<usize> = const { Cell::new(0) };
}

unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        ALLOCATIONS.with(|n| n.set(n.get() + 1));
        // SAFETY: forwarded unchanged to the system allocator, whose contract the caller meets.
        unsafe { System.alloc(layout) }
    }

    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        // SAFETY: as above.
        unsafe { System.dealloc(ptr, layout) }
    }
}

/// How many allocations this thread made while running `f` (0 unless [`Counting`] is the
/// binary's global allocator).
pub fn allocations_during(f: impl FnOnce()) -> usize {
    let before = ALLOCATIONS.with(Cell::get);
    f();
    ALLOCATIONS.with(Cell::get) - before
}
