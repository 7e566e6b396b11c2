//! Observed order of convergence of the fixed-step methods on the free rigid body, against the
//! independent reference of `reference.json` (`/rigid_body`: I = (1, 2, 3), Pi0 = (1, 0.5, 0.2),
//! states at t = 1, 5, 10, 20 from a 30-digit mpmath Taylor integration).
//!
//! Each method is run at three step sizes h, h/2, h/4 chosen so that the global error is far above
//! round-off (1e-12) and in the asymptotic regime; the observed order between consecutive sizes is
//! `log2(e(h) / e(h/2))` and must be the method's order within ±0.3.

use ep_core::nalgebra::SVector;
use ep_core::prelude::*;
use ep_tests::oracles::RigidBody;
use ep_tests::reference;

fn body() -> RigidBody {
    let i = reference::vector("/rigid_body/inertia");
    RigidBody {
        i1: i[0],
        i2: i[1],
        i3: i[2],
    }
}

fn vec3(v: &[f64]) -> SVector<f64, 3> {
    SVector::<f64, 3>::from_column_slice(v)
}

/// Max-norm error at t = 10 and t = 20 (the larger), integrating with step `h`.
fn error(method: Method, h: f64) -> f64 {
    let b = body();
    let x0 = vec3(&reference::vector("/rigid_body/pi0"));
    let traj = Simulation::new(&b, x0)
        .method(method)
        .dt(h)
        .t_end(20.0)
        .record_every(1)
        .run()
        .unwrap();
    let mut worst = 0.0f64;
    for key in ["1", "5", "10", "20"] {
        let t: f64 = key.parse().unwrap();
        let k = traj
            .times()
            .iter()
            .position(|&s| (s - t).abs() < 1e-9)
            .expect("sample time on the grid");
        let exact = vec3(&reference::vector(&format!("/rigid_body/samples/{key}")));
        worst = worst.max((traj.states()[k] - exact).amax());
    }
    worst
}

fn check_order(method: Method, h: f64) {
    let hs = [h, h / 2.0, h / 4.0];
    let errs = hs.map(|h| error(method, h));
    println!("{method}: h = {hs:?}, errors = {errs:?}");
    for w in 0..2 {
        assert!(
            errs[w + 1] > 1e-12,
            "{method}: error {} too close to round-off",
            errs[w + 1]
        );
        let p = (errs[w] / errs[w + 1]).log2();
        println!(
            "{method}: observed order between h = {} and {}: {p:.3}",
            hs[w],
            hs[w + 1]
        );
        assert!(
            (p - method.order() as f64).abs() <= 0.3,
            "{method}: observed order {p:.3}, expected {}",
            method.order()
        );
    }
}

#[test]
fn rk4_is_fourth_order() {
    check_order(Method::Rk4, 0.2);
}

#[test]
fn implicit_midpoint_is_second_order() {
    check_order(Method::ImplicitMidpoint, 0.05);
}

#[test]
fn gauss4_is_fourth_order() {
    check_order(Method::Gauss4, 0.25);
}

#[test]
fn gauss6_is_sixth_order() {
    check_order(Method::Gauss6, 1.0);
}
