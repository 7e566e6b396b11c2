//! The integration tests of ep-core's machinery, one module per topic: the integrators
//! (Dop853, Dopri5, the order of every method, step and recording budgets, errors, recording),
//! events, the group exponentials and Poincaré algebra, the RKMK and variational Lie–Poisson
//! integrators, reconstruction, stability, sensitivities, controls, forces, ensembles and the
//! elliptic closed forms. They share one binary so that nalgebra, the systems and the
//! integrators are linked once for all of them.

/// `budgets` measures the peak heap of a run; a binary has one global allocator, and this one
/// counts per thread, so the tests running beside it on other threads are not counted.
#[global_allocator]
static GLOBAL: ep_tests::alloc_count::Counting = ep_tests::alloc_count::Counting;

mod budgets;
mod controls;
mod dop853;
mod dopri5;
mod elliptic_functions;
mod elliptic_rigid_body;
mod ensemble_determinism;
mod errors;
mod events_free_body;
mod events_group_forced;
mod forces_closed_forms;
mod groups_exponentials;
mod groups_poincare;
mod invariants;
mod lie_adaptive;
mod lie_methods;
mod lie_poisson_variational;
mod lie_variational_advected;
mod order;
mod reconstruction_groups;
mod reconstruction_rigid_body;
mod recording;
mod rkmk_casimirs;
mod rkmk_group;
mod rkmk_order;
mod sensitivities;
mod sensitivity_uses;
mod stability_equilibria;
mod step_map;
