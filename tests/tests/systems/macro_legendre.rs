//! The three ways the macro inverts the Legendre map, each checked against an
//! independent computation:
//! - closed form (diagonal Hessian): the free rigid body, `info().legendre == Explicit`;
//! - a generated linear solve (constant, non-diagonal Hessian): a body with a product of
//!   inertia, against nalgebra's inverse of the inertia tensor;
//! - Newton's method (a regular, non-quadratic Lagrangian): a body whose inertia stiffens with
//!   the spin, `l = 1/2 Omega.I Omega + c/4 |Omega|^4`, against a hand-written Newton solve, with
//!   the Jacobian from the implicit-function theorem against central differences.
//!
//! The generated self-tests (Gauss6 conservation, energy identity) run for both declarations too.

use ep_core::nalgebra::{Matrix3, SMatrix, SVector, Vector3};
use ep_core::prelude::*;
use ep_core::{EulerPoincare, LegendreInversion};

#[euler_poincare(
    algebra = so3,
    velocity = [w1, w2, w3],
    momentum = [p1, p2, p3],
    lagrangian = 0.5 * (i1 * w1 * w1 + i2 * w2 * w2 + i3 * w3 * w3) + i12 * w1 * w2,
    conserved(casimir = p1 * p1 + p2 * p2 + p3 * p3),
)]
pub struct TiltedBody {
    pub i1: f64,
    pub i2: f64,
    pub i3: f64,
    pub i12: f64,
}

#[euler_poincare(
    algebra = so3,
    velocity = [w1, w2, w3],
    momentum = [p1, p2, p3],
    lagrangian = 0.5 * (i1 * w1 * w1 + i2 * w2 * w2 + i3 * w3 * w3)
        + 0.25 * c * (w1 * w1 + w2 * w2 + w3 * w3).powi(2),
    conserved(casimir = p1 * p1 + p2 * p2 + p3 * p3),
)]
pub struct StiffeningBody {
    pub i1: f64,
    pub i2: f64,
    pub i3: f64,
    pub c: f64,
}

fn central_difference<S: LiePoisson<N>, const N: usize>(
    s: &S,
    x: &SVector<f64, N>,
) -> SMatrix<f64, N, N> {
    let mut j = SMatrix::<f64, N, N>::zeros();
    for k in 0..N {
        let h = 1e-5;
        let (mut xp, mut xm) = (*x, *x);
        xp[k] += h;
        xm[k] -= h;
        j.set_column(k, &((s.rhs(&xp) - s.rhs(&xm)) / (2.0 * h)));
    }
    j
}

#[test]
fn closed_form_for_a_diagonal_inertia() {
    let body = ep_systems::FreeRigidBody::default();
    assert_eq!(body.info().legendre, LegendreInversion::Explicit);
}

#[test]
fn linear_solve_for_a_product_of_inertia() {
    let body = TiltedBody {
        i1: 2.0,
        i2: 1.0,
        i3: 0.5,
        i12: 0.3,
    };
    assert_eq!(body.info().legendre, LegendreInversion::LinearSolve);
    let inertia = Matrix3::new(2.0, 0.3, 0.0, 0.3, 1.0, 0.0, 0.0, 0.0, 0.5);
    let x = SVector::<f64, 3>::new(0.3, -0.7, 1.1);
    let omega = inertia.try_inverse().unwrap() * x;
    let xi = body.velocity(&x);
    for i in 0..3 {
        assert!((xi[i] - omega[i]).abs() < 1e-15, "{xi:?} vs {omega}");
    }
    // Euler's equations with the full inertia tensor.
    let expected = x.cross(&omega);
    assert!((body.rhs(&x) - expected).amax() < 1e-15);
    assert!((body.jacobian(&x) - central_difference(&body, &x)).amax() < 1e-9);
}

/// Newton on `(I + c|w|^2) w = p`, written out by hand.
fn stiff_velocity(i: Vector3<f64>, c: f64, p: Vector3<f64>) -> Vector3<f64> {
    let mut w = Vector3::zeros();
    for _ in 0..100 {
        let n2 = w.norm_squared();
        let r = Vector3::new(i[0] * w[0], i[1] * w[1], i[2] * w[2]) + c * n2 * w - p;
        let h = Matrix3::from_diagonal(&i)
            + Matrix3::identity() * (c * n2)
            + 2.0 * c * w * w.transpose();
        let step = h.try_inverse().unwrap() * r;
        w -= step;
        if step.amax() < 1e-16 {
            break;
        }
    }
    w
}

#[test]
fn newton_for_a_non_quadratic_lagrangian() {
    let body = StiffeningBody {
        i1: 2.0,
        i2: 1.0,
        i3: 0.7,
        c: 0.4,
    };
    assert_eq!(body.info().legendre, LegendreInversion::Newton);
    let i = Vector3::new(2.0, 1.0, 0.7);
    for x in [
        SVector::<f64, 3>::new(0.3, -0.7, 1.1),
        SVector::<f64, 3>::new(2.0, 1.5, -3.0),
        SVector::<f64, 3>::new(-0.01, 0.02, 0.005),
    ] {
        let w = stiff_velocity(i, 0.4, x);
        let xi = body.velocity(&x);
        for k in 0..3 {
            assert!(
                (xi[k] - w[k]).abs() < 1e-13 * w.amax().max(1.0),
                "{xi:?} vs {w}"
            );
        }
        assert!((body.rhs(&x) - x.cross(&w)).amax() < 1e-13 * x.amax().powi(2).max(1.0));
        // The exact Jacobian through the implicit-function theorem.
        let fd = central_difference(&body, &x);
        assert!(
            (body.jacobian(&x) - fd).amax() < 1e-8 * fd.amax().max(1.0),
            "{} vs {fd}",
            body.jacobian(&x)
        );
    }
    // Energy h = <p, w> - l and the Casimir stay constant along a Gauss6 run.
    let x0 = SVector::<f64, 3>::new(1.0, 0.5, -0.8);
    let traj = Simulation::new(&body, x0)
        .method(Method::Gauss6)
        .dt(0.05)
        .t_end(50.0)
        .run()
        .unwrap();
    let (e0, c0) = (body.energy(&x0), body.conserved(&x0)[0]);
    for x in traj.states() {
        assert!((body.energy(x) - e0).abs() < 1e-12);
        assert!((body.conserved(x)[0] - c0).abs() < 1e-12);
    }
}

/// Each declaration above, declared at run time from its own text, computes what its generated
/// code computes, bit for bit, with the same metadata (`ep_tests::twins`; the twin check of
/// every declaration in the workspace, `declare/tape_schedule.rs`, finds this one).
#[test]
fn the_declarations_here_are_their_declared_twins() {
    let source = include_str!("macro_legendre.rs");
    let tilted = TiltedBody {
        i1: 1.0,
        i2: 1.7,
        i3: 2.3,
        i12: 0.3,
    };
    ep_tests::twins::regular_twin(source, "TiltedBody", &tilted);
    let stiffening = StiffeningBody {
        i1: 1.0,
        i2: 1.7,
        i3: 2.3,
        c: 0.2,
    };
    ep_tests::twins::regular_twin(source, "StiffeningBody", &stiffening);
}
