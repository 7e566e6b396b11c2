//! The compile-fail cases of `#[euler_poincare]`, checked by the `ui` test (`ui.rs`): every
//! `<check>/<case>.rs` must fail to compile with exactly the reviewed message of its `.stderr`.
//! The library itself is empty; the package exists so that trybuild builds only ep-core for the
//! cases, not the whole workspace.
