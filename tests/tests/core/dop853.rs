//! `Method::Dop853` (Dormand–Prince 8(5,3), Hairer's DOP853) against independent references:
//! the 30-digit mpmath Taylor states of `reference.json` (free rigid body, heavy top), closed-form
//! solutions of scalar fields, and exact invariants of the heavy top. Also: its observed order,
//! its cost against Dopri5, exact evaluation counts and the failure modes it shares with Dopri5.
//!
//! The tableau itself (every order condition up to order 8) is checked by the unit tests of
//! `ep-core/src/integrators/dop853_tableau.rs`; here the method is checked as a whole.

use std::cell::Cell;

use ep_core::nalgebra::SVector;
use ep_core::prelude::*;
use ep_core::FnField;
use ep_tests::oracles::{HeavyTop, RigidBody};
use ep_tests::reference;

const RTOL: f64 = 1e-12;
const ATOL: f64 = 1e-14;

fn run<S: VectorField<N>, const N: usize>(
    method: Method,
    sys: &S,
    x0: SVector<f64, N>,
    t_end: f64,
    rtol: f64,
    atol: f64,
) -> Trajectory<N> {
    Simulation::new(sys, x0)
        .method(method)
        .tolerance(rtol, atol)
        .t_end(t_end)
        .record_every(usize::MAX)
        .run()
        .unwrap()
}

fn heavy_top_x0() -> SVector<f64, 6> {
    SVector::<f64, 6>::from_column_slice(&reference::vector("/heavy_top/y0"))
}

fn heavy_top_at(key: &str) -> SVector<f64, 6> {
    SVector::<f64, 6>::from_column_slice(&reference::vector(&format!("/heavy_top/samples/{key}")))
}

/// Reference: `reference.json`'s `rigid_body` samples (mpmath Taylor integration, 30 digits).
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
        let traj = run(Method::Dop853, &body, x0, t, RTOL, ATOL);
        let exact = SVector::<f64, 3>::from_column_slice(&reference::vector(&format!(
            "/rigid_body/samples/{key}"
        )));
        let err = (traj.last() - exact).amax();
        println!("rigid body t = {t}: error {err:.3e} ({})", traj.stats());
        assert_eq!(traj.last_time(), t);
        assert!(err < 1e-11, "t = {t}: error {err:e}");
    }
}

/// Reference: `reference.json`'s `heavy_top` samples (mpmath Taylor integration, 30 digits).
#[test]
fn heavy_top_matches_reference() {
    let top = HeavyTop::reference();
    for key in ["1", "5", "10"] {
        let t: f64 = key.parse().unwrap();
        let traj = run(Method::Dop853, &top, heavy_top_x0(), t, RTOL, ATOL);
        let err = (traj.last() - heavy_top_at(key)).amax();
        println!("heavy top t = {t}: error {err:.3e} ({})", traj.stats());
        assert_eq!(traj.last_time(), t);
        assert!(err < 1e-11, "t = {t}: error {err:e}");
    }
}

/// One DOP853 step of exactly `h` from `(t, x)`: a run over `[t, t + h]` with first step `h`
/// and a tolerance so loose that the step is accepted, checked to be one step.
fn one_step(top: &HeavyTop, t: f64, h: f64, x: SVector<f64, 6>) -> SVector<f64, 6> {
    let traj = Simulation::new(top, x)
        .method(Method::Dop853)
        .tolerance(1e3, 1e3)
        .dt(h)
        .t0(t)
        .t_end(t + h)
        .run()
        .unwrap();
    assert_eq!((traj.stats().steps, traj.stats().rejections), (1, 0));
    *traj.last()
}

/// Observed order with fixed steps (chained one-step runs, so the controller does not move the
/// step): the global error at t = 10 on the heavy top (reference: the mpmath state of
/// `reference.json`) against n = 28 .. 80 steps. For an order-8 method it falls like `n^-8`;
/// the least-squares slope of `log(error)` against `log(n)` must be between -9 and -7. (A
/// tolerance sweep would measure tolerance proportionality instead: the error follows rtol,
/// while the evaluations grow more slowly than `rtol^(-1/8)` at loose tolerances.)
#[test]
fn observed_order_is_8() {
    let top = HeavyTop::reference();
    let exact = heavy_top_at("10");
    let points: Vec<(f64, f64)> = [28usize, 40, 56, 80]
        .iter()
        .map(|&n| {
            let h = 10.0 / n as f64;
            let mut x = heavy_top_x0();
            for k in 0..n {
                x = one_step(&top, k as f64 * h, h, x);
            }
            let err = (x - exact).amax();
            println!("n = {n}: error {err:.3e}");
            ((n as f64).ln(), err.ln())
        })
        .collect();
    let n = points.len() as f64;
    let mx = points.iter().map(|p| p.0).sum::<f64>() / n;
    let my = points.iter().map(|p| p.1).sum::<f64>() / n;
    let sxy: f64 = points.iter().map(|p| (p.0 - mx) * (p.1 - my)).sum();
    let sxx: f64 = points.iter().map(|p| (p.0 - mx).powi(2)).sum();
    let slope = sxy / sxx;
    println!("slope of log(error) against log(steps): {slope:.2}");
    assert!((-9.0..=-7.0).contains(&slope), "slope {slope}");
}

/// The heavy top's energy and Casimirs `|Gamma|^2`, `Pi . Gamma` are exact invariants of the
/// equations (the reference is their initial value). An explicit method drifts, but at
/// rtol = 1e-10 over t = 100 (~16 periods of the fast motion) the drift stays at the tolerance's
/// scale: below `20 rtol` relative for each.
#[test]
fn invariant_drift_is_bounded_by_the_tolerance() {
    let top = HeavyTop::reference();
    let x0 = heavy_top_x0();
    let rtol = 1e-10;
    let traj = Simulation::new(&top, x0)
        .method(Method::Dop853)
        .tolerance(rtol, 1e-12)
        .t_end(100.0)
        .run()
        .unwrap();
    let e0 = top.energy(&x0);
    let c0 = top.conserved(&x0);
    let (mut de, mut dc) = (0.0f64, [0.0f64; 2]);
    for x in traj.states() {
        de = de.max(((top.energy(x) - e0) / e0).abs());
        for (d, (c, c0)) in dc.iter_mut().zip(top.conserved(x).iter().zip(&c0)) {
            *d = d.max(((c - c0) / c0).abs());
        }
    }
    println!(
        "max relative drift: energy {de:.2e}, |Gamma|^2 {:.2e}, Pi.Gamma {:.2e} ({})",
        dc[0],
        dc[1],
        traj.stats()
    );
    assert!(de < 20.0 * rtol, "energy drift {de:e}");
    assert!(dc.iter().all(|&d| d < 20.0 * rtol), "Casimir drift {dc:?}");
}

/// The point of the method: at a tight tolerance it is at least as accurate as Dopri5 at the
/// same tolerance, for several times fewer evaluations (reference: the mpmath heavy-top state at
/// t = 10).
#[test]
fn fewer_evaluations_than_dopri5_at_tight_tolerance() {
    let top = HeavyTop::reference();
    let exact = heavy_top_at("10");
    let d8 = run(Method::Dop853, &top, heavy_top_x0(), 10.0, RTOL, ATOL);
    let d5 = run(Method::Dopri5, &top, heavy_top_x0(), 10.0, RTOL, ATOL);
    let (e8, e5) = ((d8.last() - exact).amax(), (d5.last() - exact).amax());
    let (n8, n5) = (d8.stats().evaluations, d5.stats().evaluations);
    println!("dop853: {n8} evaluations, error {e8:.2e}; dopri5: {n5} evaluations, error {e5:.2e}");
    assert!(e8 <= e5, "dop853 error {e8:e} > dopri5 error {e5:e}");
    assert!(3 * n8 < n5, "dop853 {n8} evaluations, dopri5 {n5}");
}

/// With a deliberately huge first step the controller must reject, count the rejections, and
/// still meet the tolerance (reference: the mpmath heavy-top state at t = 10). Each attempted
/// step costs 11 evaluations and each accepted one one more (the FSAL stage), plus the first.
#[test]
fn rejections_are_counted_and_evaluations_exact() {
    let top = HeavyTop::reference();
    let traj = Simulation::new(&top, heavy_top_x0())
        .method(Method::Dop853)
        .tolerance(RTOL, ATOL)
        .dt(5.0)
        .t_end(10.0)
        .run()
        .unwrap();
    let s = *traj.stats();
    println!("{s}");
    assert!(s.rejections >= 1, "{s}");
    assert!((traj.last() - heavy_top_at("10")).amax() < 1e-10);
    assert_eq!(s.evaluations, 1 + 11 * (s.steps + s.rejections) + s.steps);
    assert_eq!(traj.len(), s.steps + 1);
    // The automatic first step costs one more evaluation (Hairer's heuristic).
    let auto = run(Method::Dop853, &top, heavy_top_x0(), 10.0, RTOL, ATOL);
    let a = *auto.stats();
    assert_eq!(a.evaluations, 2 + 11 * (a.steps + a.rejections) + a.steps);
    assert!((auto.last() - traj.last()).amax() < 1e-10);
}

/// Dense output reuses the accepted step's own stages: storing the CONTD8 extension of every
/// step costs exactly its three extra stages (not the twelve of a recomputation), and does not
/// change the steps (the same states bit for bit). The interpolant at a step's nodes is the
/// step's end points, and between nodes it agrees with a run that stops there (at a 1000
/// times tighter tolerance) to the tolerance.
#[test]
fn dense_output_costs_three_evaluations_per_step() {
    let top = HeavyTop::reference();
    let sim = Simulation::new(&top, heavy_top_x0())
        .method(Method::Dop853)
        .tolerance(RTOL, ATOL)
        .t_end(10.0);
    let plain = sim.run().unwrap();
    let dense = sim.dense_output(true).run().unwrap();
    let (p, d) = (*plain.stats(), *dense.stats());
    assert_eq!(p.steps, d.steps);
    assert_eq!(plain.last(), dense.last(), "dense output changed the steps");
    assert_eq!(
        d.evaluations,
        p.evaluations + 3 * d.steps,
        "plain {p}, dense {d}"
    );
    for k in [1, dense.len() / 2, dense.len() - 1] {
        let at_node = dense.at(dense.times()[k]).unwrap();
        assert!((at_node - dense.states()[k]).amax() < 1e-14, "node {k}");
    }
    let t_mid = 0.5 * (dense.times()[1] + dense.times()[2]);
    let x_mid = dense.at(t_mid).unwrap();
    let back = Simulation::new(&top, heavy_top_x0())
        .method(Method::Dop853)
        .tolerance(1e-13, 1e-15)
        .t_end(t_mid)
        .run()
        .unwrap();
    assert!(
        (x_mid - back.last()).amax() < 1e-9,
        "{:e}",
        (x_mid - back.last()).amax()
    );
}

/// A non-autonomous field from t0 != 0: `x' = cos t`, exact `x(t) = 1 + sin t - sin t0`. A wrong
/// stage time would make the error first order.
#[test]
fn time_dependent_field_and_t0() {
    let f = FnField::new(|t: f64, _x: &SVector<f64, 1>| SVector::<f64, 1>::new(t.cos()));
    let (t0, t_end) = (2.0f64, 5.0f64);
    let exact = 1.0 + t_end.sin() - t0.sin();
    let traj = Simulation::new(&f, SVector::<f64, 1>::new(1.0))
        .method(Method::Dop853)
        .tolerance(1e-12, 1e-14)
        .t0(t0)
        .t_end(t_end)
        .run()
        .unwrap();
    let err = (traj.last()[0] - exact).abs();
    println!("error {err:e} ({})", traj.stats());
    assert_eq!(traj.times()[0], t0);
    assert_eq!(traj.last_time(), t_end);
    assert!(err < 1e-12, "error {err:e}");
}

/// `x' = -x` whose evaluation is NaN outside `|x| <= 2`: the exact solution `e^-t` from 1 never
/// goes there, but the stages of an oversized first step (h = 10) do. Those trials must be
/// rejected and retried smaller, not accepted and not reported as failures.
#[test]
fn non_finite_trial_steps_are_rejected_and_retried() {
    let nan_calls = Cell::new(0usize);
    let f = FnField::new(|_t, x: &SVector<f64, 1>| {
        if x[0].abs() > 2.0 {
            nan_calls.set(nan_calls.get() + 1);
            SVector::<f64, 1>::new(f64::NAN)
        } else {
            -x
        }
    });
    let traj = Simulation::new(&f, SVector::<f64, 1>::new(1.0))
        .method(Method::Dop853)
        .tolerance(1e-10, 1e-12)
        .dt(10.0)
        .t_end(10.0)
        .run()
        .unwrap();
    let err = (traj.last()[0] - (-10f64).exp()).abs();
    println!(
        "{} NaN evaluations, error {err:e} ({})",
        nan_calls.get(),
        traj.stats()
    );
    assert!(nan_calls.get() >= 1, "the test field never produced a NaN");
    assert!(traj.stats().rejections >= 1);
    assert!(err < 1e-12, "error {err:e}");
}

/// A field that is NaN from the start is a `NonFiniteState` at t0, step 1.
#[test]
fn non_finite_initial_derivative_is_reported() {
    let f = FnField::new(|_t, _x: &SVector<f64, 2>| SVector::<f64, 2>::new(f64::NAN, 0.0));
    let r = Simulation::new(&f, SVector::<f64, 2>::new(1.0, 0.0))
        .method(Method::Dop853)
        .t0(1.5)
        .t_end(2.0)
        .run();
    assert!(
        matches!(r, Err(Error::NonFiniteState { t, step: 1 }) if t == 1.5),
        "{r:?}"
    );
}

/// `x' = x^2` from 1 blows up at t = 1 (closed form `1/(1 - t)`): the step shrinks towards the
/// singularity until it hits the floor, and the error says where.
#[test]
fn blow_up_hits_the_step_floor() {
    let blowup = FnField::new(|_t, x: &SVector<f64, 1>| x.component_mul(x));
    let r = Simulation::new(&blowup, SVector::<f64, 1>::new(1.0))
        .method(Method::Dop853)
        .t_end(2.0)
        .run();
    match r {
        Err(Error::StepSizeTooSmall { t, h, min }) => {
            println!("stopped at t = {t}, h = {h:e} < {min:e}");
            assert!((t - 1.0).abs() < 1e-6, "t = {t}");
            assert!(h < min);
        }
        other => panic!("expected StepSizeTooSmall, got {other:?}"),
    }
}

/// `max_steps` caps attempted steps.
#[test]
fn too_many_steps() {
    let body = RigidBody::hlw();
    let r = Simulation::new(&body, RigidBody::hlw_initial_state())
        .method(Method::Dop853)
        .tolerance(1e-12, 1e-14)
        .max_steps(10)
        .t_end(100.0)
        .run();
    assert!(
        matches!(r, Err(Error::TooManySteps { max_steps: 10, .. })),
        "{r:?}"
    );
}
