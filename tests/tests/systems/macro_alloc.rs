//! Generated `rhs` and `jacobian` allocate nothing, checked with a counting global
//! allocator around calls on every declared system kind: closed-form velocity (heavy top,
//! Kirchhoff) and a velocity solved at run time (a non-diagonal inertia).

use ep_core::prelude::*;
use ep_tests::alloc_count::allocations_during;

/// A rigid body whose inertia tensor has a product of inertia: the Legendre map is inverted
/// by a generated linear solve at run time.
#[euler_poincare(
    algebra = so3,
    velocity = [w1, w2, w3],
    momentum = [p1, p2, p3],
    lagrangian = 0.5 * (i1 * w1 * w1 + i2 * w2 * w2 + i3 * w3 * w3) + i12 * w1 * w2,
    conserved(casimir = p1 * p1 + p2 * p2 + p3 * p3),
)]
struct TiltedBody {
    i1: f64,
    i2: f64,
    i3: f64,
    i12: f64,
}

#[test]
fn generated_rhs_and_jacobian_do_not_allocate() {
    let top = ep_systems::HeavyTop::default();
    let x6 = SVector::<f64, 6>::from([0.4, -0.3, 2.0, 0.1, 0.2, 0.97]);
    let fluid = ep_systems::Kirchhoff::default();
    let tilted = TiltedBody {
        i1: 2.0,
        i2: 1.0,
        i3: 0.5,
        i12: 0.3,
    };
    let x3 = SVector::<f64, 3>::new(0.3, -0.2, 0.9);
    let mut sink = 0.0;
    let n = allocations_during(|| {
        for _ in 0..100 {
            sink += top.rhs(&x6).sum() + top.jacobian(&x6).sum();
            sink += fluid.rhs(&x6).sum() + fluid.jacobian(&x6).sum();
            sink += tilted.rhs(&x3).sum() + tilted.jacobian(&x3).sum();
        }
    });
    assert!(sink.is_finite());
    assert_eq!(n, 0, "generated rhs/jacobian allocated {n} times");
    // The counter does count: a Vec allocates.
    let m = allocations_during(|| {
        let v: Vec<f64> = top.conserved(&x6);
        assert_eq!(v.len(), 2);
    });
    assert!(m >= 1);
}

/// Each declaration above, declared at run time from its own text, computes what its generated
/// code computes, bit for bit, with the same metadata (`ep_tests::twins`; the twin check of
/// every declaration in the workspace, `declare/tape_schedule.rs`, finds this one).
#[test]
fn the_declaration_here_is_its_declared_twin() {
    let body = TiltedBody {
        i1: 1.0,
        i2: 1.7,
        i3: 2.3,
        i12: 0.3,
    };
    ep_tests::twins::regular_twin(include_str!("macro_alloc.rs"), "TiltedBody", &body);
}
