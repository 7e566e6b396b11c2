//! The integration tests of run-time declarations (ep-declare), one module per topic: the
//! declared systems agree with the compiled macro systems, the tapes compute the compiled code's
//! values bit for bit, first-order declarations, and every error the macro reports comes out of
//! the string path the same. They share one binary so that the engine is linked once.

/// The fuzz campaign measures each case's peak heap; a binary has one global allocator.
#[global_allocator]
static GLOBAL: ep_tests::alloc_count::Counting = ep_tests::alloc_count::Counting;

mod agreement;
mod dynamic_runs;
mod errors;
mod export_c;
mod first_order;
mod fuzz;
mod native_cache;
mod so_n;
mod tape_schedule;
