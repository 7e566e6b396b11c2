//! The macro-declared free rigid body (`ep_systems::FreeRigidBody`) against its closed-form
//! solution in Jacobi elliptic functions (Landau & Lifshitz, *Mechanics*, §37, implemented
//! independently of ep in `ep_tests::elliptic`) and against `reference.json` (30-digit Taylor
//! integration with mpmath and the elliptic period, computed outside the project).
//!
//! The step is h = 0.1, not 0.01: at h = 0.01 Gauss6's error on these bodies is at round-off
//! and a comparison would test nothing about the method. At h = 0.1 the worst state error over
//! t in [0, 20] is 1e-15..8.4e-11 depending on the body, and the same runs at h = 0.2 are 2^6
//! times worse (observed order 6, asserted below), so the 1e-10 bound is met by the method's
//! accuracy, not by a step so small that round-off is all that is left.

use ep_core::prelude::*;
use ep_systems::FreeRigidBody;
use ep_tests::elliptic::FreeBodySolution;
use ep_tests::reference::{number, vector};

/// The step of every run in this file; see the module docs.
const H: f64 = 0.1;

/// (inertia, Pi0): the reference.json body first, then both regimes of L&L §37
/// (`M^2 < 2 E I2` and `M^2 > 2 E I2`), negative components, a nearly symmetric body.
fn cases() -> Vec<([f64; 3], [f64; 3])> {
    vec![
        ([1.0, 2.0, 3.0], [1.0, 0.5, 0.2]),
        ([1.0, 2.0, 3.0], [0.2, 0.5, 1.0]),
        ([2.0 / 3.0, 1.0, 2.0], [1.1f64.sin(), 0.0, 1.1f64.cos()]),
        ([0.5, 0.8, 1.7], [-0.3, 0.9, -0.4]),
        ([1.5, 2.5, 2.6], [-0.8, -0.2, 0.3]),
    ]
}

fn body(i: [f64; 3]) -> FreeRigidBody {
    FreeRigidBody {
        i1: i[0],
        i2: i[1],
        i3: i[2],
    }
}

fn gauss6(body: &FreeRigidBody, p0: [f64; 3], h: f64, t_end: f64) -> Trajectory<3> {
    Simulation::new(body, SVector::<f64, 3>::from(p0))
        .method(Method::Gauss6)
        .dt(h)
        .t_end(t_end)
        .run()
        .unwrap()
}

/// max over every step of |Pi_numerical - Pi_exact|_inf, for a run with step `h` to t = 20.
fn worst_error(i: [f64; 3], p0: [f64; 3], h: f64) -> f64 {
    let exact = FreeBodySolution::new(i, p0);
    gauss6(&body(i), p0, h, 20.0)
        .iter()
        .map(|(t, x)| (x - SVector::<f64, 3>::from(exact.pi(t))).amax())
        .fold(0.0, f64::max)
}

#[test]
fn gauss6_states_match_the_closed_form_at_h_0_1() {
    for (i, p0) in cases() {
        let exact = FreeBodySolution::new(i, p0);
        let traj = gauss6(&body(i), p0, H, 20.0);
        assert_eq!(traj.len(), 201);
        for (k, t) in [(10, 1.0), (25, 2.5), (50, 5.0), (100, 10.0), (200, 20.0)] {
            assert!((traj.times()[k] - t).abs() < 1e-12);
            let err = (traj.states()[k] - SVector::<f64, 3>::from(exact.pi(t))).amax();
            println!("I = {i:?}, t = {t:>4}: |Pi - Pi_exact| = {err:.2e}");
            assert!(err < 1e-10, "I = {i:?}, Pi0 = {p0:?}, t = {t}: {err:e}");
        }
        let worst = worst_error(i, p0, H);
        println!("I = {i:?}: worst over t in [0, 20] = {worst:.2e}");
        assert!(worst < 1e-10, "I = {i:?}: {worst:e}");
    }
}

#[test]
fn the_error_at_h_0_1_is_the_methods_sixth_order_error_not_round_off() {
    // Where the error at h = 0.1 is well above round-off, halving the step from 0.2 divides it
    // by 2^6 = 64: the comparison above measures Gauss6, not floating-point noise.
    let mut checked = 0;
    for (i, p0) in cases() {
        let (coarse, fine) = (worst_error(i, p0, 2.0 * H), worst_error(i, p0, H));
        if fine > 1e-12 {
            let order = (coarse / fine).log2();
            println!("I = {i:?}: e(0.2) = {coarse:.2e}, e(0.1) = {fine:.2e}, order {order:.2}");
            assert!(
                (order - 6.0).abs() < 0.3,
                "I = {i:?}: observed order {order}"
            );
            checked += 1;
        }
    }
    assert!(checked >= 3, "only {checked} bodies above round-off");
}

#[test]
fn gauss6_states_match_the_mpmath_reference_samples() {
    let i = vector("/rigid_body/inertia");
    let p0 = vector("/rigid_body/pi0");
    let traj = gauss6(&body([i[0], i[1], i[2]]), [p0[0], p0[1], p0[2]], H, 20.0);
    for t in [1usize, 5, 10, 20] {
        let r = vector(&format!("/rigid_body/samples/{t}"));
        let x = traj.states()[10 * t];
        assert!((traj.times()[10 * t] - t as f64).abs() < 1e-12);
        let err = (0..3).map(|k| (x[k] - r[k]).abs()).fold(0.0, f64::max);
        println!("reference.json t = {t}: {err:.2e}");
        assert!(err < 1e-10, "t = {t}: {err:e}");
    }
}
/// The shared measurement at the step `H` of these tests.
fn measured_period(body: &FreeRigidBody, p0: SVector<f64, 3>, t_max: f64) -> f64 {
    ep_tests::elliptic::measured_period(body, p0, H, t_max, 0.0)
}

#[test]
fn the_period_measured_on_the_gauss6_run_is_four_k_over_lambda() {
    let reference = number("/rigid_body/period");
    for (n, (i, p0)) in cases().into_iter().enumerate() {
        let formula = FreeBodySolution::new(i, p0).period();
        // The search window is generous and not tuned to the answer: the period is only
        // needed to be below it.
        let measured = measured_period(&body(i), SVector::<f64, 3>::from(p0), 40.0);
        let err = (measured - formula).abs();
        println!("I = {i:?}: T = {measured:.15}, 4K/lambda = {formula:.15}, error {err:.2e}");
        assert!(
            err < 1e-10,
            "I = {i:?}: measured {measured}, 4K/lambda {formula}"
        );
        if n == 0 {
            let err_ref = (measured - reference).abs();
            println!("reference.json /rigid_body/period = {reference}: error {err_ref:.2e}");
            assert!(err_ref < 1e-10, "{measured} vs reference.json {reference}");
        }
    }
}
