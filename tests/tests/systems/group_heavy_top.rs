//! The heavy top written through its attitude R (`ep_systems::HeavyTopInSpace`, `group = [..]` on
//! so3) against three independent references: the hand-written heavy-top oracle
//! (`ep_tests::oracles::HeavyTop`, semidirect product, Gamma = R^T e3 = R's third row),
//! `dR/dt = R hat(Omega)` written with nalgebra, and the 30-digit mpmath samples of
//! `reference.json` ("heavy_top").

use ep_core::groups::so3;
use ep_core::nalgebra::{Matrix3, SVector, Vector3};
use ep_core::prelude::*;
use ep_core::self_test::SplitMix;
use ep_systems::HeavyTopInSpace;
use ep_tests::oracles::HeavyTop;
use ep_tests::reference;

fn top_in_space(o: &HeavyTop) -> HeavyTopInSpace {
    HeavyTopInSpace {
        i1: o.i1,
        i2: o.i2,
        i3: o.i3,
        m: o.m,
        g: o.g,
        chi1: o.chi1,
        chi2: o.chi2,
        chi3: o.chi3,
    }
}

/// The state `(Pi, R row by row)`.
fn state(pi: Vector3<f64>, r: &Matrix3<f64>) -> SVector<f64, 12> {
    let mut x = SVector::<f64, 12>::zeros();
    x.fixed_rows_mut::<3>(0).copy_from(&pi);
    for a in 0..3 {
        for b in 0..3 {
            x[3 + 3 * a + b] = r[(a, b)];
        }
    }
    x
}

fn attitude(x: &SVector<f64, 12>) -> Matrix3<f64> {
    Matrix3::from_fn(|a, b| x[3 + 3 * a + b])
}

/// The reduced state `(Pi, Gamma)` with Gamma = R^T e3, R's third row.
fn reduced(x: &SVector<f64, 12>) -> SVector<f64, 6> {
    SVector::<f64, 6>::from([x[0], x[1], x[2], x[9], x[10], x[11]])
}

/// A rotation whose third row is the unit vector `gamma` (Gram–Schmidt on e1).
fn rotation_with_third_row(gamma: Vector3<f64>) -> Matrix3<f64> {
    let e3 = gamma.normalize();
    let e1 = (Vector3::x() - e3 * e3.x).normalize();
    let e2 = e3.cross(&e1);
    Matrix3::from_rows(&[e1.transpose(), e2.transpose(), e3.transpose()])
}

fn random_vector(rng: &mut SplitMix) -> Vector3<f64> {
    Vector3::from_fn(|_, _| rng.uniform(-1.0, 1.0))
}

/// Pointwise, at random states (R on the group and off it): the momentum and third-row rates
/// equal the oracle's `(dPi/dt, dGamma/dt)`, and the whole of dR/dt is `R hat(Omega)`; the
/// Jacobian's blocks in (Pi, third row) equal the oracle's.
#[test]
fn rhs_equals_the_semidirect_heavy_top_pointwise() {
    let oracle = HeavyTop::reference();
    let top = top_in_space(&oracle);
    let mut rng = SplitMix::new(7);
    for sample in 0..50 {
        let pi = random_vector(&mut rng) * 2.0;
        let r = if sample % 2 == 0 {
            so3::exp(&(random_vector(&mut rng) * 3.0))
        } else {
            Matrix3::from_fn(|_, _| rng.uniform(-1.0, 1.0))
        };
        let x = state(pi, &r);
        let f = top.rhs(&x);
        let reference = oracle.rhs(&reduced(&x));
        let err = (reduced(&f) - reference).amax();
        assert!(
            err < 1e-13,
            "sample {sample}: (Pi, Gamma) rates differ by {err:e}"
        );
        let omega = Vector3::new(pi.x / oracle.i1, pi.y / oracle.i2, pi.z / oracle.i3);
        let dr = r * so3::hat(&omega);
        let err = (attitude(&f) - dr).amax();
        assert!(
            err < 1e-13,
            "sample {sample}: dR/dt differs from R hat(Omega) by {err:e}"
        );

        let j = top.jacobian(&x);
        let jo = oracle.jacobian(&reduced(&x));
        let rows = [0, 1, 2, 9, 10, 11];
        for (ro, &r_full) in rows.iter().enumerate() {
            for (co, &c_full) in rows.iter().enumerate() {
                let d = (j[(r_full, c_full)] - jo[(ro, co)]).abs();
                assert!(
                    d < 1e-13,
                    "sample {sample}: Jacobian ({r_full}, {c_full}) differs by {d:e}"
                );
            }
        }
        // dPi/dt does not depend on the first two rows of R (gravity sees only R^T e3).
        for row in 0..3 {
            for col in 3..9 {
                assert_eq!(
                    j[(row, col)],
                    0.0,
                    "sample {sample}: dPi/dt depends on entry {col}"
                );
            }
        }
    }
}

/// Along trajectories: Dop853 at tight tolerance from `reference.json`'s initial state, with R0
/// any rotation whose third row is Gamma0, reproduces the mpmath samples of (Pi, Gamma) at
/// t = 1, 5, 10, and R stays orthogonal.
#[test]
fn trajectory_matches_the_reference_samples() {
    let top = top_in_space(&HeavyTop::reference());
    let y0 = reference::vector("/heavy_top/y0");
    let r0 = rotation_with_third_row(Vector3::new(y0[3], y0[4], y0[5]));
    let x0 = state(Vector3::new(y0[0], y0[1], y0[2]), &r0);
    for key in ["1", "5", "10"] {
        let t: f64 = key.parse().unwrap();
        let traj = Simulation::new(&top, x0)
            .method(Method::Dop853)
            .tolerance(1e-12, 1e-14)
            .t_end(t)
            .record_every(usize::MAX)
            .run()
            .unwrap();
        let exact = SVector::<f64, 6>::from_column_slice(&reference::vector(&format!(
            "/heavy_top/samples/{key}"
        )));
        let err = (reduced(traj.last()) - exact).amax();
        let r = attitude(traj.last());
        let defect = (r * r.transpose() - Matrix3::identity()).amax();
        println!("t = {t}: error {err:.3e}, |R R^T - 1| = {defect:.3e}");
        assert!(err < 1e-11, "t = {t}: error {err:e}");
        assert!(defect < 1e-11, "t = {t}: R drifted off SO(3) by {defect:e}");
    }
}

/// Along a Gauss6 run the group-dependent top and the oracle, started at the same (Pi, Gamma),
/// agree to round-off at every step (same method, same step, equal right-hand sides).
#[test]
fn trajectory_equals_the_oracle_step_by_step() {
    let oracle = HeavyTop::reference();
    let top = top_in_space(&oracle);
    let r0 = so3::exp(&Vector3::new(0.3, -1.1, 0.7));
    let x0 = state(Vector3::new(0.4, -0.3, 2.0), &r0);
    let run = |dt| {
        let a = Simulation::new(&top, x0)
            .method(Method::Gauss6)
            .dt(dt)
            .t_end(20.0)
            .run()
            .unwrap();
        let b = Simulation::new(&oracle, reduced(&x0))
            .method(Method::Gauss6)
            .dt(dt)
            .t_end(20.0)
            .run()
            .unwrap();
        a.states()
            .iter()
            .zip(b.states())
            .map(|(x, y)| (reduced(x) - y).amax())
            .fold(0.0, f64::max)
    };
    let worst = run(0.02);
    println!("max |(Pi, Gamma) - oracle| over 1000 Gauss6 steps: {worst:.3e}");
    assert!(worst < 1e-11, "trajectories differ by {worst:e}");
}
