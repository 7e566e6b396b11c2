//! Events and dense output on the free rigid body against its closed form in Jacobi elliptic
//! functions (`ep_tests::elliptic::FreeBodySolution`, itself checked against 30-digit
//! reference data in `elliptic_rigid_body.rs`): the HLW body with its axes ordered
//! `I = (2/3, 1, 2)`, `Pi0 = (sin 1.1, 0, cos 1.1)`.
//!
//! `Pi_2` starts at 0 and rises through 0 again at every multiple of the period `T = 4 K(m) /
//! lambda`, so the rising crossings of `g = Pi_2` are at `k T` exactly. Which order applies: the
//! crossing time is as accurate as the interpolant it is found on, and the dense output's order
//! can be below the method's: cubic Hermite for RK4 (4) and the midpoint rule (2, its global
//! error dominates), the collocation polynomial for Gauss4 (degree 2: order 3) and Gauss6
//! (degree 3: order 4, below the step order 6); for the adaptive methods the error follows the
//! tolerance (Dopri5's extension has order 4, Dop853's 7).

use ep_core::prelude::*;
use ep_core::{Event, EventHit};
use ep_tests::elliptic::FreeBodySolution;
use ep_tests::oracles::RigidBody;

const INERTIA: [f64; 3] = [2.0 / 3.0, 1.0, 2.0];

fn body() -> RigidBody {
    RigidBody {
        i1: INERTIA[0],
        i2: INERTIA[1],
        i3: INERTIA[2],
    }
}

fn p0() -> SVector<f64, 3> {
    SVector::<f64, 3>::new(1.1f64.sin(), 0.0, 1.1f64.cos())
}

fn exact() -> FreeBodySolution {
    let p = p0();
    FreeBodySolution::new(INERTIA, [p[0], p[1], p[2]])
}

/// The dense output's order for the fixed-step methods (see the module docs).
fn dense_order(m: Method) -> i32 {
    match m {
        Method::Rk4 | Method::Gauss6 => 4,
        Method::Gauss4 => 3,
        Method::ImplicitMidpoint => 2,
        _ => unreachable!("fixed-step methods only"),
    }
}

fn fixed_methods() -> impl Iterator<Item = Method> {
    // The hand-written oracle has no coadjoint generator, so Rkmk4 refuses it; its events and
    // dense output (the shared Hermite interpolant) are tested on a declared body in rkmk_casimirs.rs.
    Method::ALL
        .into_iter()
        .filter(|m| !m.is_adaptive() && !m.steps_on_coadjoint_orbit())
}

/// A run of `m` over five periods and a bit, with step `h` or tolerance `rtol = setting`,
/// storing dense output and watching `events`.
fn run(m: Method, setting: f64, dense: bool, events: Vec<Event<'static, 3>>) -> Trajectory<3> {
    let b = body();
    let sim = Simulation::new(&b, p0())
        .method(m)
        .t_end(5.2 * exact().period())
        .record_every(usize::MAX)
        .dense_output(dense);
    let sim = if m.is_adaptive() {
        sim.tolerance(setting, setting * 1e-2)
    } else {
        sim.dt(setting)
    };
    let mut events = events.into_iter();
    let mut with = sim.event(events.next().expect("at least one event"));
    for e in events {
        with = with.event(e);
    }
    with.run().unwrap()
}

fn p2_up() -> Event<'static, 3> {
    Event::new("p2_up", |_t, x: &SVector<f64, 3>| x[1]).rising()
}

/// `max_k |t_k - k T|` over the rising crossings, which must be the five periods.
fn crossing_error(hits: &[EventHit<3>], period: f64) -> f64 {
    assert_eq!(hits.len(), 5, "{hits:?}");
    hits.iter()
        .enumerate()
        .map(|(k, h)| (h.t - (k + 1) as f64 * period).abs())
        .fold(0.0, f64::max)
}

/// The period from successive crossings, every method: error against the step size (fixed
/// step, asserted at the dense output's order) or the tolerance (adaptive).
#[test]
fn period_from_successive_crossings_converges_at_the_dense_order() {
    let period = exact().period();
    for m in fixed_methods() {
        let p = dense_order(m);
        let errors: Vec<f64> = [0.2, 0.1, 0.05]
            .iter()
            .map(|&h| crossing_error(run(m, h, false, vec![p2_up()]).events(), period))
            .collect();
        let from_differences = {
            let traj = run(m, 0.05, false, vec![p2_up()]);
            let h = traj.events();
            ((h[4].t - h[0].t) / 4.0 - period).abs()
        };
        eprintln!(
            "{m}: crossing-time error {:.2e} {:.2e} {:.2e} at h = 0.2, 0.1, 0.05; period from differences {from_differences:.2e} at 0.05",
            errors[0], errors[1], errors[2]
        );
        // Order p over two halvings, with slack for where the crossings fall in their steps:
        // at least 4^p / 8.
        assert!(
            errors[0] / errors[2] >= 4f64.powi(p) / 8.0,
            "{m}: {errors:?}"
        );
        // And the constant: E / h^p measured at 1.52 (midpoint), 6.8e-2 (RK4), 4.0e-3 (Gauss4),
        // 1.4e-5 (Gauss6); the bounds are twice those. (Over five periods the error is mostly
        // the accumulated phase error, growing with the crossing's time.)
        let c = match m {
            Method::ImplicitMidpoint => 3.1,
            Method::Rk4 => 0.14,
            Method::Gauss4 => 8e-3,
            _ => 3e-5,
        };
        for (e, h) in errors.iter().zip([0.2f64, 0.1, 0.05]) {
            assert!(*e <= c * h.powi(p), "{m} h = {h}: {e:e}");
        }
    }
    for m in [Method::Dopri5, Method::Dop853] {
        let mut previous = f64::INFINITY;
        for rtol in [1e-6, 1e-8, 1e-10, 1e-12] {
            let e = crossing_error(run(m, rtol, false, vec![p2_up()]).events(), period);
            eprintln!("{m}: crossing-time error {e:.2e} at rtol = {rtol:e}");
            // Measured: at most 6.6 rtol (Dopri5), 2.1 rtol (Dop853); and falling with the
            // tolerance.
            assert!(e <= 15.0 * rtol, "{m} rtol = {rtol}: {e:e}");
            assert!(
                e < previous / 10.0,
                "{m} rtol = {rtol}: {e:e} vs {previous:e}"
            );
            previous = e;
        }
    }
}

/// The largest error of `Trajectory::at` against the closed form at 997 times between the
/// steps.
fn dense_error(traj: &Trajectory<3>) -> f64 {
    let exact = exact();
    let t_end = traj.last_time();
    (0..997)
        .map(|k| {
            let t = t_end * (k as f64 + 0.5) / 997.0;
            let x = traj.at(t).unwrap();
            let e = exact.pi(t);
            (0..3).map(|i| (x[i] - e[i]).abs()).fold(0.0, f64::max)
        })
        .fold(0.0, f64::max)
}

/// Dense output of every method between the steps against the closed form.
#[test]
fn dense_output_is_accurate_between_steps() {
    for m in fixed_methods() {
        let p = dense_order(m);
        let e: Vec<f64> = [0.1, 0.05]
            .iter()
            .map(|&h| dense_error(&run(m, h, true, vec![p2_up()])))
            .collect();
        let order = (e[0] / e[1]).log2();
        eprintln!(
            "{m}: dense error {:.2e} (h = 0.1), {:.2e} (h = 0.05), observed order {order:.2}",
            e[0], e[1]
        );
        assert!((order - p as f64).abs() < 0.4, "{m}: order {order}");
    }
    for m in [Method::Dopri5, Method::Dop853] {
        for rtol in [1e-8, 1e-11] {
            let e = dense_error(&run(m, rtol, true, vec![p2_up()]));
            eprintln!("{m}: dense error {e:.2e} at rtol = {rtol:e}");
            // Measured: ~4 rtol (Dopri5), ~1.5 rtol (Dop853).
            assert!(e <= 10.0 * rtol, "{m} rtol = {rtol}: {e:e}");
        }
    }
    // Without dense output, `at` says what to set; outside the run, what the interval is.
    let traj = run(Method::Gauss6, 0.1, false, vec![p2_up()]);
    let msg = traj.at(1.0).unwrap_err().to_string();
    assert!(msg.contains("dense_output"), "{msg}");
    let msg = traj.at(-1.0).unwrap_err().to_string();
    assert!(msg.contains("[0, "), "{msg}");
    assert_eq!(traj.at(traj.last_time()).unwrap(), *traj.last());
}

/// A terminal event stops the run exactly at the crossing: the hit is the last state, `g` is
/// zero there to round-off, and nothing is recorded after it.
#[test]
fn a_terminal_event_stops_exactly_at_the_crossing() {
    let threshold = 0.3;
    for m in Method::ALL
        .into_iter()
        .filter(|m| !m.steps_on_coadjoint_orbit())
    {
        let setting = if m.is_adaptive() { 1e-10 } else { 0.05 };
        let b = body();
        let sim = Simulation::new(&b, p0()).method(m).t_end(100.0);
        let sim = if m.is_adaptive() {
            sim.tolerance(setting, 1e-12)
        } else {
            sim.dt(setting)
        };
        let traj = sim
            .event(Event::new("tilt", move |_t, x: &SVector<f64, 3>| x[1] - threshold).terminal())
            .run()
            .unwrap();
        let hits = traj.events();
        assert_eq!(hits.len(), 1, "{m}: {hits:?}");
        let hit = hits[0];
        assert_eq!(hit.name, "tilt");
        assert_eq!(traj.last_time(), hit.t, "{m}");
        assert_eq!(*traj.last(), hit.x, "{m}");
        assert!(
            (traj.last()[1] - threshold).abs() < 1e-12,
            "{m}: {}",
            traj.last()[1]
        );
        assert!(traj.times().iter().all(|&t| t <= hit.t), "{m}");
        // The time itself, to the method's accuracy: the first time Pi_2 reaches 0.3 on the
        // closed form, by bisection.
        let exact = exact();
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
        let tolerance = match m {
            Method::ImplicitMidpoint => 1e-3,
            Method::Rk4 | Method::Gauss4 => 1e-6,
            _ => 1e-8,
        };
        assert!((hit.t - lo).abs() < tolerance, "{m}: {} vs {lo}", hit.t);
    }
}

/// Rising, falling and both: the rising crossings of `Pi_2` are at `k T`, the falling ones
/// half a period later (by the symmetry `Pi_2(t + T/2) = -Pi_2(t)`); both together is their
/// union in time order, and the slope has the right sign at each.
#[test]
fn rising_and_falling_filters_select_the_crossings() {
    let period = exact().period();
    let b = body();
    let traj = Simulation::new(&b, p0())
        .method(Method::Dop853)
        .tolerance(1e-11, 1e-13)
        .t_end(3.2 * period)
        .event(Event::new("up", |_t, x: &SVector<f64, 3>| x[1]).rising())
        .event(Event::new("down", |_t, x: &SVector<f64, 3>| x[1]).falling())
        .event(Event::new("any", |_t, x: &SVector<f64, 3>| x[1]))
        .run()
        .unwrap();
    let hits = traj.events();
    let of = |name: &str| -> Vec<EventHit<3>> {
        hits.iter().filter(|h| h.name == name).copied().collect()
    };
    let (up, down, any) = (of("up"), of("down"), of("any"));
    assert_eq!(up.len(), 3);
    assert_eq!(down.len(), 3);
    assert_eq!(any.len(), 6);
    for (k, h) in up.iter().enumerate() {
        assert!((h.t - (k + 1) as f64 * period).abs() < 1e-9, "{h:?}");
        assert!(b.rhs(&h.x)[1] > 0.0);
    }
    for (k, h) in down.iter().enumerate() {
        assert!((h.t - (k as f64 + 0.5) * period).abs() < 1e-9, "{h:?}");
        assert!(b.rhs(&h.x)[1] < 0.0);
    }
    let mut union: Vec<f64> = up.iter().chain(&down).map(|h| h.t).collect();
    union.sort_by(f64::total_cmp);
    let any_t: Vec<f64> = any.iter().map(|h| h.t).collect();
    assert_eq!(any_t, union);
    // Time order over all events.
    assert!(hits.windows(2).all(|w| w[0].t <= w[1].t));
}
