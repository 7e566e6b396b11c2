//! Gauss–Legendre methods keep a group-dependent system's attitude on SO(3) to round-off: for
//! `dR/dt = R hat(Omega)` every entry of `R R^T` is a quadratic first integral (identically, for
//! any R), and Gauss collocation keeps quadratic first integrals exactly (Hairer, Lubich &
//! Wanner, "Geometric Numerical Integration", Thm. IV.2.1). An explicit Runge–Kutta method does
//! not: its `R R^T` drifts with the step. Measured on the heavy top through R.

use ep_core::groups::so3;
use ep_core::nalgebra::{Matrix3, SVector, Vector3};
use ep_core::prelude::*;
use ep_systems::HeavyTopInSpace;

fn x0() -> SVector<f64, 12> {
    let r = so3::exp(&Vector3::new(0.7, -0.4, 1.1));
    let mut x = SVector::<f64, 12>::zeros();
    x[0] = 0.4;
    x[1] = -0.3;
    x[2] = 2.0;
    for a in 0..3 {
        for c in 0..3 {
            x[3 + 3 * a + c] = r[(a, c)];
        }
    }
    x
}

/// The largest `|R R^T - 1|` entry along a run of `method` at step `dt` to t = 200.
fn worst_defect(method: Method, dt: f64) -> f64 {
    let top = HeavyTopInSpace::default();
    let traj = Simulation::new(&top, x0())
        .method(method)
        .dt(dt)
        .t_end(200.0)
        .run()
        .unwrap();
    traj.states()
        .iter()
        .map(|x| {
            let r = Matrix3::from_fn(|a, c| x[3 + 3 * a + c]);
            (r * r.transpose() - Matrix3::identity()).amax()
        })
        .fold(0.0, f64::max)
}

#[test]
fn gauss_methods_keep_the_attitude_orthogonal_to_round_off() {
    for method in [Method::ImplicitMidpoint, Method::Gauss4, Method::Gauss6] {
        let defect = worst_defect(method, 0.05);
        println!("{method:?}: max |R R^T - 1| over 4000 steps = {defect:.3e}");
        assert!(defect < 1e-12, "{method:?}: {defect:e}");
    }
}

#[test]
fn explicit_rk4_drifts_off_the_group() {
    let gauss = worst_defect(Method::Gauss4, 0.05);
    let rk4 = worst_defect(Method::Rk4, 0.05);
    println!("max |R R^T - 1|: Rk4 {rk4:.3e}, Gauss4 {gauss:.3e} (h = 0.05, t = 200)");
    assert!(rk4 > 1e-8, "Rk4 stayed on the group: {rk4:e}");
    assert!(rk4 > 1e3 * gauss, "Rk4 {rk4:e} vs Gauss4 {gauss:e}");
    // The drift is the method's truncation error, not round-off: it shrinks at least like the
    // method's order, h^4, with the step (measured: 33.9 from h = 0.05 to 0.025, about 2^5).
    let finer = worst_defect(Method::Rk4, 0.025);
    let ratio = rk4 / finer;
    println!("Rk4 drift ratio at h and h/2: {ratio:.2}");
    assert!(ratio > 14.0 && ratio < 40.0, "ratio {ratio}");
}
