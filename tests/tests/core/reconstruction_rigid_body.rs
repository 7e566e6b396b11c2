//! Reconstruction of the attitude `R(t)` of the free rigid body and the heavy top from reduced
//! runs (`ep_core::reconstruction`), on the Hairer–Lubich–Wanner benchmark (GNI IV.1 / VII.5:
//! I = (2, 1, 2/3), Pi0 = (cos 1.1, 0, sin 1.1), h = 0.1, t in [0, 100]) and the heavy top of
//! `reference.json` (Gamma0 a unit vector).
//!
//! What is checked, and why it can fail: the Cayley-midpoint reconstruction of an implicit
//! midpoint run keeps `R Pi` (free body) and `R Gamma = e3` (heavy top) to round-off at h = 0.1
//! because `cay(h hat(Omega_mid)) Pi_{n+1} = Pi_n` exactly; the exponential midpoint, with the
//! same order, does not (shown for contrast); the attitude stays orthogonal over 10^5 steps;
//! and the Magnus4 scheme converges with order 4 (the midpoint schemes with order 2) against a
//! reference computed with a step 64 times smaller, so more than the Cayley identity is tested.

use ep_core::groups::so3;
use ep_core::nalgebra::{Matrix3, Vector3};
use ep_core::prelude::*;
use ep_core::reconstruction::{
    body_vertical, orthogonality_error, spatial_angular_momentum, vertical_angular_momentum,
    Reconstruction, Scheme,
};
use ep_tests::oracles::{HeavyTop, RigidBody};

fn omega(body: &RigidBody) -> impl Fn(&SVector<f64, 3>) -> Vector3<f64> + '_ {
    move |x| Vector3::new(x[0] / body.i1, x[1] / body.i2, x[2] / body.i3)
}

fn top_omega(top: &HeavyTop) -> impl Fn(&SVector<f64, 6>) -> Vector3<f64> + '_ {
    move |x| Vector3::new(x[0] / top.i1, x[1] / top.i2, x[2] / top.i3)
}

fn pi3<const N: usize>(x: &SVector<f64, N>) -> Vector3<f64> {
    Vector3::new(x[0], x[1], x[2])
}

/// A generic initial attitude, so that nothing relies on R0 = I.
fn r0() -> Matrix3<f64> {
    so3::exp(&Vector3::new(0.3, -0.7, 0.4))
}

/// max_n |R_n Pi_n - R_0 Pi_0|.
fn momentum_drift(body: &RigidBody, traj: &Trajectory<3>, scheme: Scheme) -> f64 {
    let r = Reconstruction::new(body, traj, scheme)
        .so3(omega(body), &r0())
        .unwrap();
    let m0 = spatial_angular_momentum(&r[0], &pi3(&traj.states()[0]));
    r.iter()
        .zip(traj.states())
        .map(|(r, x)| (spatial_angular_momentum(r, &pi3(x)) - m0).amax())
        .fold(0.0, f64::max)
}

#[test]
fn free_body_spatial_momentum_is_constant_with_cayley_midpoint_at_h_0_1() {
    let body = RigidBody::hlw();
    let traj = Simulation::new(&body, RigidBody::hlw_initial_state())
        .method(Method::ImplicitMidpoint)
        .dt(0.1)
        .t_end(100.0)
        .run()
        .unwrap();
    assert_eq!(traj.states().len(), 1001);
    let cayley = momentum_drift(&body, &traj, Scheme::CayleyMidpoint);
    assert!(cayley < 1e-10, "Cayley midpoint: |R Pi - m0| = {cayley:e}");
    // The exponential midpoint has the same order but no exact identity: its drift is O(h^2).
    let exponential = momentum_drift(&body, &traj, Scheme::ExponentialMidpoint);
    assert!(
        exponential > 1e-5,
        "exponential midpoint drift {exponential:e} should be visible"
    );
    assert_eq!(
        Scheme::for_method(Method::ImplicitMidpoint),
        Scheme::CayleyMidpoint
    );
    assert_eq!(Scheme::for_method(Method::Gauss6), Scheme::Magnus4);
}

#[test]
fn attitude_stays_orthogonal_over_1e5_steps() {
    let body = RigidBody::hlw();
    let traj = Simulation::new(&body, RigidBody::hlw_initial_state())
        .method(Method::ImplicitMidpoint)
        .dt(0.1)
        .t_end(1e4)
        .run()
        .unwrap();
    assert_eq!(traj.states().len(), 100_001);
    for scheme in [Scheme::CayleyMidpoint, Scheme::Magnus4] {
        let r = Reconstruction::new(&body, &traj, scheme)
            .so3(omega(&body), &r0())
            .unwrap();
        let worst = r.iter().map(orthogonality_error).fold(0.0, f64::max);
        assert!(worst < 1e-12, "{scheme:?}: |R^T R - I| reached {worst:e}");
        assert!(r.iter().all(|m| (m.determinant() - 1.0).abs() < 1e-12));
    }
    // And the spatial momentum is still kept after 10^5 steps.
    let drift = momentum_drift(&body, &traj, Scheme::CayleyMidpoint);
    assert!(drift < 1e-11, "after 1e5 steps: {drift:e}");
}

fn heavy_top_initial() -> (HeavyTop, SVector<f64, 6>, Matrix3<f64>) {
    let top = HeavyTop::reference();
    let y0 = SVector::<f64, 6>::from_column_slice(&ep_tests::reference::vector("/heavy_top/y0"));
    let gamma0 = Vector3::new(y0[3], y0[4], y0[5]);
    assert!(
        (gamma0.norm() - 1.0).abs() < 1e-15,
        "Gamma0 is a unit vector"
    );
    // R0 Gamma0 = e3, i.e. R0^T e3 = Gamma0.
    let r0 = so3::align(&gamma0, &Vector3::z()).unwrap();
    (top, y0, r0)
}

/// (max_n |R_n^T e3 - Gamma_n|, max_n |e3 . R_n Pi_n - e3 . R_0 Pi_0|).
fn heavy_top_errors(method: Method, scheme: Scheme, h: f64) -> (f64, f64) {
    let (top, y0, r0) = heavy_top_initial();
    let traj = Simulation::new(&top, y0)
        .method(method)
        .dt(h)
        .t_end(100.0)
        .run()
        .unwrap();
    let r = Reconstruction::new(&top, &traj, scheme)
        .so3(top_omega(&top), &r0)
        .unwrap();
    let v0 = vertical_angular_momentum(&r0, &pi3(&y0));
    let mut gamma_err: f64 = 0.0;
    let mut vertical_err: f64 = 0.0;
    for (r, x) in r.iter().zip(traj.states()) {
        gamma_err = gamma_err.max((body_vertical(r) - Vector3::new(x[3], x[4], x[5])).amax());
        vertical_err = vertical_err.max((vertical_angular_momentum(r, &pi3(x)) - v0).abs());
    }
    (gamma_err, vertical_err)
}

#[test]
fn heavy_top_body_vertical_matches_the_advected_gamma() {
    // Implicit midpoint + Cayley midpoint at h = 0.1: exact to round-off.
    let (gamma_err, vertical_err) =
        heavy_top_errors(Method::ImplicitMidpoint, Scheme::CayleyMidpoint, 0.1);
    assert!(gamma_err < 1e-10, "|R^T e3 - Gamma| = {gamma_err:e}");
    assert!(
        vertical_err < 1e-10,
        "vertical spatial momentum drifted by {vertical_err:e}"
    );
    // Exponential midpoint at the same step: an O(h^2) mismatch.
    let (gamma_exp, _) =
        heavy_top_errors(Method::ImplicitMidpoint, Scheme::ExponentialMidpoint, 0.1);
    assert!(gamma_exp > 1e-4, "{gamma_exp:e}");
    // The fourth-order path (Gauss6 + Magnus4) reaches 1e-10 too, at h = 0.005.
    let (gamma_m4, vertical_m4) = heavy_top_errors(Method::Gauss6, Scheme::Magnus4, 0.005);
    assert!(
        gamma_m4 < 1e-10 && vertical_m4 < 1e-10,
        "Magnus4: {gamma_m4:e}, {vertical_m4:e}"
    );
}

/// The attitude at t = 10 on the HLW benchmark from a Gauss6 run with step h.
fn attitude_at_10(h: f64, scheme: Scheme) -> Matrix3<f64> {
    let body = RigidBody::hlw();
    let traj = Simulation::new(&body, RigidBody::hlw_initial_state())
        .method(Method::Gauss6)
        .dt(h)
        .t_end(10.0)
        .run()
        .unwrap();
    *Reconstruction::new(&body, &traj, scheme)
        .so3(omega(&body), &r0())
        .unwrap()
        .last()
        .unwrap()
}

/// Observed orders log2(e(h) / e(h/2)) for h = 0.4, 0.2, 0.1, 0.05 against a reference at
/// h = 0.1 / 64 (Gauss6 + Magnus4: the reference's own error is below 1e-15).
fn observed_orders(scheme: Scheme) -> Vec<f64> {
    let reference = attitude_at_10(0.1 / 64.0, Scheme::Magnus4);
    let errors: Vec<f64> = [0.4, 0.2, 0.1, 0.05]
        .iter()
        .map(|&h| (attitude_at_10(h, scheme) - reference).norm())
        .collect();
    errors.windows(2).map(|w| (w[0] / w[1]).log2()).collect()
}

#[test]
fn magnus4_converges_with_order_four_and_the_midpoint_schemes_with_order_two() {
    // Gauss6's own error is O(h^6), so the reconstruction's order shows.
    let m4 = observed_orders(Scheme::Magnus4);
    assert!(
        m4.iter().all(|p| (p - 4.0).abs() < 0.1),
        "Magnus4 orders {m4:?}"
    );
    for scheme in [Scheme::ExponentialMidpoint, Scheme::CayleyMidpoint] {
        let p2 = observed_orders(scheme);
        assert!(
            p2.iter().all(|p| (p - 2.0).abs() < 0.1),
            "{scheme:?} orders {p2:?}"
        );
    }
}
