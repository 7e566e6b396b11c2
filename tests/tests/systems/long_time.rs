//! Long-time behaviour on the Hairer–Lubich–Wanner benchmark (GNI IV.1 and VII.5: the
//! macro-declared `FreeRigidBody` with `I = (2, 1, 2/3)`, `Pi0 = (cos 1.1, 0, sin 1.1)`,
//! h = 0.1): implicit midpoint keeps the energy and the Casimir `|Pi|^2` (both quadratic, hence
//! preserved by every Gauss–Legendre method up to round-off) with no drift, while RK4's errors
//! grow linearly in time. The tests run 10^5 steps; `ep-systems/examples/long_time.rs` runs the
//! full 10^6 and its figures are quoted in `ep_systems::rigid_body`.
//!
//! "No drift" is made quantitative with the least-squares slope of the error against time: the
//! implicit midpoint's fitted drift over the whole run must stay at round-off, while RK4's slope
//! must be clearly nonzero and the same over the first and second halves (linear growth, not a
//! random walk).

use ep_core::prelude::*;
use ep_systems::FreeRigidBody;

const H: f64 = 0.1;
const STEPS: usize = 100_000;

fn hlw_run(method: Method) -> (FreeRigidBody, Trajectory<3>) {
    let body = FreeRigidBody::default();
    let pi0 = SVector::<f64, 3>::new(1.1f64.cos(), 0.0, 1.1f64.sin());
    let traj = Simulation::new(&body, pi0)
        .method(method)
        .dt(H)
        .t_end(H * STEPS as f64)
        .run()
        .unwrap();
    assert_eq!(traj.stats().steps, STEPS);
    (body, traj)
}

/// Least-squares fit `e(t) ~ a + b t` over samples `(t, e)`: returns `(b, r^2)`.
fn linear_fit(samples: &[(f64, f64)]) -> (f64, f64) {
    let n = samples.len() as f64;
    let (mt, me) = samples
        .iter()
        .fold((0.0, 0.0), |(a, b), &(t, e)| (a + t / n, b + e / n));
    let (mut stt, mut ste, mut see) = (0.0, 0.0, 0.0);
    for &(t, e) in samples {
        stt += (t - mt) * (t - mt);
        ste += (t - mt) * (e - me);
        see += (e - me) * (e - me);
    }
    let slope = ste / stt;
    let r2 = if see > 0.0 {
        ste * ste / (stt * see)
    } else {
        0.0
    };
    (slope, r2)
}

/// The error series `q(x_n) - q(x_0)` of the energy (`which = None`) or invariant `k`.
fn errors(body: &FreeRigidBody, traj: &Trajectory<3>, which: Option<usize>) -> Vec<(f64, f64)> {
    let q = |x: &SVector<f64, 3>| match which {
        None => body.energy(x),
        Some(k) => body.conserved(x)[k],
    };
    let q0 = q(traj.first());
    traj.iter().map(|(t, x)| (t, q(x) - q0)).collect()
}

#[test]
fn implicit_midpoint_keeps_energy_and_casimir_without_drift() {
    let (body, traj) = hlw_run(Method::ImplicitMidpoint);
    let t_total = traj.last_time();
    for (name, which) in [("energy", None), ("casimir", Some(0))] {
        let e = errors(&body, &traj, which);
        let worst = e.iter().map(|&(_, d)| d.abs()).fold(0.0, f64::max);
        let (slope, _) = linear_fit(&e);
        println!(
            "implicit midpoint, 1e5 steps: max |{name} - initial| = {worst:.2e}, fitted drift \
             {slope:.2e} per unit time ({:.2e} over the run)",
            slope * t_total
        );
        assert!(worst < 1e-12, "{name}: {worst:e}");
        // Any systematic drift over the run is below round-off of the values themselves.
        assert!(
            (slope * t_total).abs() < 1e-14,
            "{name}: drift {slope:e} per unit time"
        );
    }
}

#[test]
fn rk4_drifts_linearly_at_the_same_step() {
    let (body, traj) = hlw_run(Method::Rk4);
    let t_total = traj.last_time();
    for (name, which) in [("energy", None), ("casimir", Some(0))] {
        let e = errors(&body, &traj, which);
        let worst = e.iter().map(|&(_, d)| d.abs()).fold(0.0, f64::max);
        let (slope, r2) = linear_fit(&e);
        let half = e.len() / 2;
        let (first, _) = linear_fit(&e[..half]);
        let (second, _) = linear_fit(&e[half..]);
        println!(
            "RK4, 1e5 steps: max |{name} - initial| = {worst:.2e}, drift {slope:.3e} per unit \
             time (r^2 = {r2:.6}; halves {first:.3e}, {second:.3e})"
        );
        // Clearly nonzero: the fitted drift over the run is many orders above round-off ...
        assert!((slope * t_total).abs() > 1e-7, "{name}: {slope:e}");
        // ... and linear: it explains the error series and is the same in both halves.
        assert!(r2 > 0.99, "{name}: r^2 = {r2}");
        assert!(
            (first - second).abs() < 0.05 * slope.abs(),
            "{name}: {first:e} vs {second:e}"
        );
        // RK4 loses energy and |Pi|^2 on this benchmark.
        assert!(slope < 0.0);
    }
}
