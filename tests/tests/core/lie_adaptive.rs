//! The adaptive RKMK methods `Rkmk45` and `Rkmk853`: their global error follows the tolerance,
//! events and dense output work through them, and sensitivities refuse them by name.
//!
//! Reference: the Hairer–Lubich–Wanner body's closed form (Jacobi elliptic functions,
//! `ep_tests::elliptic`), at t = 10 and at points inside steps for the dense output.

use ep_core::prelude::*;
use ep_core::Event;
use ep_systems::FreeRigidBody;
use ep_tests::elliptic::FreeBodySolution;

fn hlw() -> FreeRigidBody {
    FreeRigidBody {
        i1: 2.0,
        i2: 1.0,
        i3: 2.0 / 3.0,
    }
}

fn hlw_x0() -> SVector<f64, 3> {
    SVector::<f64, 3>::new(1.1f64.cos(), 0.0, 1.1f64.sin())
}

/// `Pi(t)` in closed form (axes relabelled `(1, 2, 3) -> (3, 2, 1)` for `I1 < I2 < I3`, which
/// reverses time; see `lie_methods`).
fn solution() -> FreeBodySolution {
    let p0 = hlw_x0();
    FreeBodySolution::new([2.0 / 3.0, 1.0, 2.0], [p0[2], p0[1], p0[0]])
}

fn exact(s: &FreeBodySolution, t: f64) -> SVector<f64, 3> {
    let p = s.pi(-t);
    SVector::<f64, 3>::new(p[2], p[1], p[0])
}

fn run(method: Method, rtol: f64) -> Trajectory<3> {
    Simulation::new(&hlw(), hlw_x0())
        .method(method)
        .tolerance(rtol, rtol * 1e-2)
        .t_end(10.0)
        .record_every(usize::MAX)
        .run()
        .unwrap()
}

/// `|Pi(10) - exact| <= 10 rtol` over rtol 1e-4 .. 1e-10 (|Pi| = 1, so absolute is relative).
#[test]
fn rkmk45_global_error_is_within_ten_times_rtol() {
    let s = solution();
    for k in 4..=10 {
        let rtol = 10f64.powi(-k);
        let traj = run(Method::Rkmk45, rtol);
        let err = (traj.last() - exact(&s, 10.0)).amax();
        let dopri = (run(Method::Dopri5, rtol).last() - exact(&s, 10.0)).amax();
        eprintln!(
            "rkmk45 rtol {rtol:.0e}: error {err:.2e} ({} steps, {} evaluations); dopri5 {dopri:.2e}",
            traj.stats().steps,
            traj.stats().evaluations
        );
        assert!(err <= 10.0 * rtol, "rtol {rtol:e}: error {err:e}");
    }
}

/// Rkmk853 follows the tolerance (its error norm is DOP853's), but looser than Rkmk45: at rtol
/// 1e-6 it crosses t = 10 in 10 steps with error 1.15e-5, at 1e-8 in 15 steps with 2.1e-7
/// (21 rtol), so it is held to 100 rtol.
#[test]
fn rkmk853_global_error_follows_the_tolerance() {
    let s = solution();
    for k in [8, 10, 12] {
        let rtol = 10f64.powi(-k);
        let traj = run(Method::Rkmk853, rtol);
        let err = (traj.last() - exact(&s, 10.0)).amax();
        eprintln!(
            "rkmk853 rtol {rtol:.0e}: error {err:.2e} ({} steps)",
            traj.stats().steps
        );
        assert!(err <= 100.0 * rtol, "rtol {rtol:e}: error {err:e}");
    }
}

/// Dense output between the steps, at 997 points of [0, 10] against the closed form: Rkmk45's
/// extension of order 4 within 100 rtol (measured 2.8e-9 at rtol 1e-8); Rkmk853's cubic
/// Hermite interpolant is only as good as a cubic over its long steps (3.8e-5 at rtol 1e-10),
/// which is why Rkmk45 is the method for dense output.
#[test]
fn dense_output_is_accurate_between_steps() {
    let s = solution();
    for (method, rtol, bound) in [(Method::Rkmk45, 1e-8, 1e-6), (Method::Rkmk853, 1e-10, 1e-4)] {
        let traj = Simulation::new(&hlw(), hlw_x0())
            .method(method)
            .tolerance(rtol, rtol * 1e-2)
            .t_end(10.0)
            .dense_output(true)
            .run()
            .unwrap();
        let worst = (1..998)
            .map(|i| {
                let t = 10.0 * i as f64 / 998.0;
                (traj.at(t).unwrap() - exact(&s, t)).amax()
            })
            .fold(0.0, f64::max);
        eprintln!("{method} dense output at rtol {rtol:e}: worst error {worst:.2e}");
        assert!(worst <= bound, "{method}: {worst:e}");
    }
}

/// The crossings of `Pi_2 = 0` found through Rkmk45's dense output match the closed form's
/// (bisected on it here) to 1e-7 at rtol 1e-10.
#[test]
fn events_through_rkmk45() {
    let s = solution();
    let traj = Simulation::new(&hlw(), hlw_x0())
        .method(Method::Rkmk45)
        .tolerance(1e-10, 1e-12)
        .t_end(30.0)
        .event(Event::new("pi2", |_t, x: &SVector<f64, 3>| x[1]))
        .run()
        .unwrap();
    let hits = traj.events();
    assert!(hits.len() >= 3, "{} crossings", hits.len());
    for hit in hits {
        // Bisect the closed form's Pi_2 in a bracket around the hit.
        let g = |t: f64| exact(&s, t)[1];
        let (mut a, mut b) = (hit.t - 1e-3, hit.t + 1e-3);
        assert!(g(a) * g(b) < 0.0, "no closed-form crossing near {}", hit.t);
        for _ in 0..60 {
            let m = 0.5 * (a + b);
            if g(a) * g(m) <= 0.0 {
                b = m;
            } else {
                a = m;
            }
        }
        assert!((hit.t - a).abs() < 1e-7, "{} vs {}", hit.t, a);
    }
}

/// Sensitivities follow the derivative of a Runge–Kutta map; the new orbit methods refuse them
/// with an error naming the method.
#[test]
fn sensitivities_refuse_the_new_methods_by_name() {
    for method in [
        Method::Rkmk45,
        Method::Rkmk853,
        Method::Cfree4,
        Method::CrouchGrossman3,
        Method::LiePoissonVariational4,
    ] {
        let body = hlw();
        let sim = Simulation::new(&body, hlw_x0()).method(method).t_end(1.0);
        let sim = if method.is_adaptive() {
            sim
        } else {
            sim.dt(0.1)
        };
        let err = sim.run_with_sensitivity().unwrap_err();
        let msg = err.to_string();
        assert!(
            matches!(err, Error::InvalidSetting { name: "method", .. }),
            "{msg}"
        );
        assert!(msg.contains(method.name()), "{msg}");
    }
}
