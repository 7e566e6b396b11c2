//! `Method::Rkmk4` keeps every Casimir to round-off, for any declared algebra, where the
//! Gauss–Legendre methods keep only the quadratic ones.
//!
//! The Casimirs are computed here from the matrices (`tr M^2`, `tr M^4` of so(5); `tr X^2`,
//! `tr X^3` of sl(3) through the trace form, see `ep_tests::lie_algebras`), not by ep. Measured
//! (h = 0.2, t = 50, |x0| = 3): so(5) `tr M^4` Rkmk4 ~1e-15 relative, Gauss6 ~4e-9; sl(3)
//! `tr X^3` Rkmk4 ~1e-15, Gauss6 visibly drifting.

use ep_core::prelude::*;
use ep_core::{Event, FnField};
use ep_systems::{HeavyTop, Kirchhoff};
use ep_tests::lie_algebras::{sl3_matrix, so5_matrix, Sl3Body, So5Body};
use ep_tests::oracles::RigidBody;

/// The largest relative deviation of `f` over the recorded states, against its initial value.
fn drift<const N: usize>(traj: &Trajectory<N>, f: impl Fn(&SVector<f64, N>) -> f64) -> f64 {
    let f0 = f(&traj.states()[0]);
    traj.states()
        .iter()
        .map(|x| ((f(x) - f0) / f0).abs())
        .fold(0.0, f64::max)
}

fn run<S: LiePoisson<N>, const N: usize>(
    sys: &S,
    x0: SVector<f64, N>,
    method: Method,
    h: f64,
    t_end: f64,
) -> Trajectory<N> {
    Simulation::new(sys, x0)
        .method(method)
        .dt(h)
        .t_end(t_end)
        .record_every(5)
        .run()
        .unwrap()
}

fn so5_state() -> SVector<f64, 10> {
    let x = SVector::<f64, 10>::from([0.9, -0.4, 0.7, 0.2, -1.1, 0.5, 0.3, -0.8, 0.6, 1.0]);
    x * (3.0 / x.norm())
}

#[test]
fn so5_quadratic_and_quartic_casimirs_are_kept_where_gauss6_drifts() {
    let body = So5Body::default();
    let tr2 = |x: &SVector<f64, 10>| (so5_matrix(x).pow(2)).trace();
    let tr4 = |x: &SVector<f64, 10>| (so5_matrix(x).pow(4)).trace();
    let rkmk = run(&body, so5_state(), Method::Rkmk4, 0.2, 50.0);
    let gauss = run(&body, so5_state(), Method::Gauss6, 0.2, 50.0);
    let (q, quartic) = (drift(&rkmk, tr2), drift(&rkmk, tr4));
    let gauss_quartic = drift(&gauss, tr4);
    eprintln!(
        "so(5): rkmk4 tr M^2 {q:.2e} tr M^4 {quartic:.2e}; gauss6 tr M^4 {gauss_quartic:.2e}"
    );
    assert!(q < 1e-13 && quartic < 1e-13, "{q:e} {quartic:e}");
    assert!(
        gauss_quartic > 1e-10,
        "Gauss6 should drift in tr M^4: {gauss_quartic:e}"
    );
    // The macro's proved quadratic Casimir agrees.
    assert!(drift(&rkmk, |x| body.conserved(x)[0]) < 1e-13);
    assert_eq!(rkmk.stats().steps, 250);
}

#[test]
fn sl3_cubic_casimir_is_kept_where_gauss6_drifts() {
    let body = Sl3Body::default();
    let x0 = SVector::<f64, 8>::from([0.8, -0.5, 1.2, 0.4, -0.9, 0.7, -0.3, 1.1]);
    let x0 = x0 * (3.0 / x0.norm());
    let tr2 = |x: &SVector<f64, 8>| (sl3_matrix(x).pow(2)).trace();
    let tr3 = |x: &SVector<f64, 8>| (sl3_matrix(x).pow(3)).trace();
    assert!(
        tr3(&x0).abs() > 1.0,
        "a state with a sizeable cubic Casimir"
    );
    let rkmk = run(&body, x0, Method::Rkmk4, 0.2, 50.0);
    let gauss = run(&body, x0, Method::Gauss6, 0.2, 50.0);
    let (q, cubic, gauss_cubic) = (drift(&rkmk, tr2), drift(&rkmk, tr3), drift(&gauss, tr3));
    eprintln!("sl(3): rkmk4 tr X^2 {q:.2e} tr X^3 {cubic:.2e}; gauss6 tr X^3 {gauss_cubic:.2e}");
    assert!(q < 1e-13 && cubic < 1e-13, "{q:e} {cubic:e}");
    assert!(
        gauss_cubic > 1e-10,
        "Gauss6 should drift in tr X^3: {gauss_cubic:e}"
    );
}

/// The semidirect products: the heavy top's `|Gamma|^2` and `Pi·Gamma` (advected Gamma moved by
/// the group action) and Kirchhoff's `|P|^2` and `Pi·P` (se(3)), written out here by hand.
#[test]
fn heavy_top_and_kirchhoff_casimirs_are_kept() {
    let top = HeavyTop::default();
    let x0 = SVector::<f64, 6>::from([0.4, -0.3, 2.0, 0.1, 0.2, 0.9746794344808964]);
    let traj = run(&top, x0, Method::Rkmk4, 0.1, 100.0);
    let norm = drift(&traj, |x| x[3] * x[3] + x[4] * x[4] + x[5] * x[5]);
    let spin = drift(&traj, |x| x[0] * x[3] + x[1] * x[4] + x[2] * x[5]);
    eprintln!("heavy top: |Gamma|^2 {norm:.2e}, Pi.Gamma {spin:.2e}");
    assert!(norm < 1e-13 && spin < 1e-13, "{norm:e} {spin:e}");
    let rk4 = run(&top, x0, Method::Rk4, 0.1, 100.0);
    assert!(drift(&rk4, |x| x[0] * x[3] + x[1] * x[4] + x[2] * x[5]) > 1e-8);

    let body = Kirchhoff::default();
    let x0 = SVector::<f64, 6>::from([0.3, 0.1, -0.2, 1.0, 0.2, 0.1]);
    let traj = run(&body, x0, Method::Rkmk4, 0.1, 100.0);
    let norm = drift(&traj, |x| x[3] * x[3] + x[4] * x[4] + x[5] * x[5]);
    let dot = drift(&traj, |x| x[0] * x[3] + x[1] * x[4] + x[2] * x[5]);
    eprintln!("kirchhoff: |P|^2 {norm:.2e}, Pi.P {dot:.2e}");
    assert!(norm < 1e-13 && dot < 1e-13, "{norm:e} {dot:e}");
}

/// Systems that do not describe their algebra are refused before any step, saying why.
#[test]
fn fields_without_an_algebra_are_refused_clearly() {
    let osc = FnField::new(|_t, x: &SVector<f64, 2>| SVector::<f64, 2>::new(x[1], -x[0]));
    let hand_written = RigidBody::hlw();
    let errors = [
        Simulation::new(&osc, SVector::<f64, 2>::new(1.0, 0.0))
            .method(Method::Rkmk4)
            .dt(0.1)
            .t_end(1.0)
            .run()
            .unwrap_err(),
        Simulation::new(&hand_written, SVector::<f64, 3>::new(1.0, 0.0, 0.5))
            .method(Method::Rkmk4)
            .dt(0.1)
            .t_end(1.0)
            .run()
            .unwrap_err(),
    ];
    for err in errors {
        assert!(
            matches!(err, Error::InvalidSetting { name: "method", .. }),
            "{err}"
        );
        let msg = err.to_string();
        assert!(
            msg.contains("#[euler_poincare]") && msg.contains("coadjoint"),
            "{msg}"
        );
    }
}

/// The free rigid body (so(3), where the exponential is Rodrigues' closed form) against the
/// elliptic-function solution, and a terminal event located on the shared Hermite interpolant.
#[test]
fn free_rigid_body_matches_the_closed_form_and_stops_at_an_event() {
    use ep_systems::FreeRigidBody;
    use ep_tests::elliptic::FreeBodySolution;
    let inertia = [2.0 / 3.0, 1.0, 2.0];
    let body = FreeRigidBody {
        i1: inertia[0],
        i2: inertia[1],
        i3: inertia[2],
    };
    let p0 = SVector::<f64, 3>::new(1.1f64.sin(), 0.0, 1.1f64.cos());
    let exact = FreeBodySolution::new(inertia, [p0[0], p0[1], p0[2]]);
    let traj = run(&body, p0, Method::Rkmk4, 0.05, 20.0);
    let worst = traj
        .times()
        .iter()
        .zip(traj.states())
        .map(|(&t, x)| (x - SVector::<f64, 3>::from(exact.pi(t))).norm())
        .fold(0.0, f64::max);
    eprintln!("free rigid body, h = 0.05, t = 20: max error {worst:.2e}");
    assert!(worst < 1e-5, "{worst:e}");
    assert!(drift(&traj, |x| x.norm_squared()) < 1e-14);

    let threshold = 0.3;
    let traj = Simulation::new(&body, p0)
        .method(Method::Rkmk4)
        .dt(0.05)
        .t_end(100.0)
        .event(Event::new("tilt", move |_t, x: &SVector<f64, 3>| x[1] - threshold).terminal())
        .run()
        .unwrap();
    let hit = traj.events()[0];
    assert_eq!(traj.last_time(), hit.t);
    let (mut lo, mut hi) = (0.0, hit.t + 0.5);
    assert!(exact.pi(hi)[1] > threshold);
    for _ in 0..100 {
        let mid = 0.5 * (lo + hi);
        if exact.pi(mid)[1] < threshold {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    assert!((hit.t - lo).abs() < 1e-6, "{} vs {lo}", hit.t);
}
