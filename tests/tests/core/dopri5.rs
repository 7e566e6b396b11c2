//! Dopri5 at rtol = 1e-12 reproduces the independent reference states of `reference.json`
//! (30-digit mpmath Taylor integration) for the free rigid body (t = 1, 5, 10, 20) and the heavy
//! top (t = 1, 5, 10) to 1e-9, and its controller behaves (rejections counted, t_end hit).

use ep_core::nalgebra::SVector;
use ep_core::prelude::*;
use ep_tests::oracles::{HeavyTop, RigidBody};
use ep_tests::reference;

const RTOL: f64 = 1e-12;
const ATOL: f64 = 1e-14;

fn run<S: VectorField<N>, const N: usize>(
    sys: &S,
    x0: SVector<f64, N>,
    t_end: f64,
) -> Trajectory<N> {
    Simulation::new(sys, x0)
        .method(Method::Dopri5)
        .tolerance(RTOL, ATOL)
        .t_end(t_end)
        .run()
        .unwrap()
}

#[test]
fn rigid_body_matches_reference() {
    let i = reference::vector("/rigid_body/inertia");
    let body = RigidBody {
        i1: i[0],
        i2: i[1],
        i3: i[2],
    };
    let x0 = SVector::<f64, 3>::from_column_slice(&reference::vector("/rigid_body/pi0"));
    for key in ["1", "5", "10", "20"] {
        let t: f64 = key.parse().unwrap();
        let traj = run(&body, x0, t);
        let exact = SVector::<f64, 3>::from_column_slice(&reference::vector(&format!(
            "/rigid_body/samples/{key}"
        )));
        let err = (traj.last() - exact).amax();
        println!("rigid body t = {t}: error {err:.3e} ({})", traj.stats());
        assert_eq!(traj.last_time(), t);
        assert!(err < 1e-9, "t = {t}: error {err:e}");
    }
}

#[test]
fn heavy_top_matches_reference() {
    let top = HeavyTop::reference();
    let x0 = SVector::<f64, 6>::from_column_slice(&reference::vector("/heavy_top/y0"));
    for key in ["1", "5", "10"] {
        let t: f64 = key.parse().unwrap();
        let traj = run(&top, x0, t);
        let exact = SVector::<f64, 6>::from_column_slice(&reference::vector(&format!(
            "/heavy_top/samples/{key}"
        )));
        let err = (traj.last() - exact).amax();
        println!("heavy top t = {t}: error {err:.3e} ({})", traj.stats());
        assert_eq!(traj.last_time(), t);
        assert!(err < 1e-9, "t = {t}: error {err:e}");
    }
}

/// With a deliberately huge first step the controller must reject, count the rejections, and
/// still meet the tolerance.
#[test]
fn rejections_are_counted_and_harmless() {
    let top = HeavyTop::reference();
    let x0 = SVector::<f64, 6>::from_column_slice(&reference::vector("/heavy_top/y0"));
    let traj = Simulation::new(&top, x0)
        .method(Method::Dopri5)
        .tolerance(RTOL, ATOL)
        .dt(5.0)
        .t_end(10.0)
        .run()
        .unwrap();
    let exact = SVector::<f64, 6>::from_column_slice(&reference::vector("/heavy_top/samples/10"));
    assert!(traj.stats().rejections >= 1, "{}", traj.stats());
    assert!((traj.last() - exact).amax() < 1e-9);
    // FSAL: 6 evaluations per attempted step plus the first one.
    let s = traj.stats();
    assert_eq!(s.evaluations, 1 + 6 * (s.steps + s.rejections));
}

/// The automatic initial step and the explicit one agree on the answer.
#[test]
fn automatic_and_explicit_first_step_agree() {
    let body = RigidBody::hlw();
    let x0 = RigidBody::hlw_initial_state();
    let auto = run(&body, x0, 10.0);
    let explicit = Simulation::new(&body, x0)
        .method(Method::Dopri5)
        .tolerance(RTOL, ATOL)
        .dt(1e-3)
        .t_end(10.0)
        .run()
        .unwrap();
    assert!((auto.last() - explicit.last()).amax() < 1e-10);
}
