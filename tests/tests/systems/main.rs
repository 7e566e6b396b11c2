//! The integration tests of the `#[euler_poincare]` systems, one module per topic: the
//! ep-systems models (their equations, integrals, long runs, reconstruction, stability), the
//! systems on a group (`group = [..]`), external functions, first-order Lagrangians, and what
//! the macro generates (its equivalence with hand-written oracles, the generated code, the
//! implicit velocity solve, the Legendre map, no allocation). They share one binary so that
//! nalgebra, the systems and the integrators are linked once for all of them.

/// `macro_alloc` and `first_order_jacobian` count allocations; a binary has one global
/// allocator, and this one counts per thread, so the tests running beside them on other
/// threads are not counted.
#[global_allocator]
static GLOBAL: ep_tests::alloc_count::Counting = ep_tests::alloc_count::Counting;

mod equations;
mod external_field_map;
mod external_invariants;
mod first_order_jacobian;
mod first_order_solve;
mod free_body;
mod group_declared_algebra;
mod group_first_order;
mod group_gravity_gradient;
mod group_heavy_top;
mod group_invariants_on_group;
mod group_several_fields;
mod group_stays_on_group;
mod integrals;
mod library_self_checks;
mod long_time;
mod macro_alloc;
mod macro_equivalence;
mod macro_generated_code;
mod macro_implicit_velocity;
mod macro_legendre;
mod reconstruction;
mod so_n;
mod stability;
