//! Recording and the time grid: `record_every(k)` keeps states 0, k, 2k, ... and always the last;
//! `t_end` is hit exactly (bitwise) and never exceeded; `t0` shifts the grid for time-dependent
//! fields.

use ep_core::nalgebra::{SMatrix, SVector};
use ep_core::prelude::*;
use ep_core::FnField;
use ep_tests::oracles::{HeavyTop, RigidBody};

#[test]
fn record_every_keeps_multiples_and_the_last() {
    let body = RigidBody::hlw();
    let x0 = RigidBody::hlw_initial_state();
    // The hand-written oracles have no coadjoint generator, so Rkmk4 refuses them
    // (rkmk_casimirs.rs runs it on declared systems).
    for m in Method::ALL
        .into_iter()
        .filter(|m| !m.is_adaptive() && !m.steps_on_coadjoint_orbit())
    {
        let all = Simulation::new(&body, x0)
            .method(m)
            .dt(0.1)
            .t_end(2.35)
            .run()
            .unwrap();
        let some = Simulation::new(&body, x0)
            .method(m)
            .dt(0.1)
            .t_end(2.35)
            .record_every(7)
            .run()
            .unwrap();
        // 2.35 / 0.1 = 23.5: 23 full steps and a half step, 24 in all.
        assert_eq!(all.stats().steps, 24);
        assert_eq!(all.len(), 25);
        let expected: Vec<usize> = vec![0, 7, 14, 21, 24];
        assert_eq!(some.len(), expected.len(), "{m}");
        for (j, &k) in expected.iter().enumerate() {
            assert_eq!(some.times()[j], all.times()[k], "{m}: entry {j}");
            assert_eq!(some.states()[j], all.states()[k], "{m}: entry {j}");
        }
        // When the step count is a multiple of k, the last state is not duplicated.
        let exact = Simulation::new(&body, x0)
            .method(m)
            .dt(0.1)
            .t_end(2.4)
            .record_every(6)
            .run()
            .unwrap();
        assert_eq!(exact.times().len(), 5, "{m}: {:?}", exact.times());
    }
}

#[test]
fn t_end_is_hit_exactly_and_never_exceeded() {
    let top = HeavyTop::reference();
    let x0 = SVector::<f64, 6>::new(0.4, -0.3, 2.0, 0.1, 0.2, 0.9746794344808964);
    for t_end in [1.0, 0.73, 2.0 / 3.0, 1.0e-3, 10.000000001] {
        for m in Method::ALL
            .into_iter()
            .filter(|m| !m.steps_on_coadjoint_orbit())
        {
            let traj = Simulation::new(&top, x0)
                .method(m)
                .dt(0.07)
                .t_end(t_end)
                .run()
                .unwrap();
            let times = traj.times();
            assert_eq!(
                times.last().unwrap().to_bits(),
                t_end.to_bits(),
                "{m}, t_end = {t_end}"
            );
            assert!(
                times.iter().all(|&t| t <= t_end),
                "{m}: a time exceeds t_end"
            );
            assert!(
                times.windows(2).all(|w| w[0] < w[1]),
                "{m}: times not increasing"
            );
            if !m.is_adaptive() {
                // The grid is t0 + k h by multiplication, except the shortened last step.
                for (k, &t) in times[..times.len() - 1].iter().enumerate() {
                    assert_eq!(t, k as f64 * 0.07, "{m}: grid point {k}");
                }
            }
        }
    }
}

/// A step count within 1e-10 of an integer is that integer: no sliver step at the end.
#[test]
fn near_integer_step_counts_snap() {
    let body = RigidBody::hlw();
    let traj = Simulation::new(&body, RigidBody::hlw_initial_state())
        .method(Method::Rk4)
        .dt(0.1)
        .t_end(100.0)
        .run()
        .unwrap();
    assert_eq!(traj.stats().steps, 1000);
    assert_eq!(traj.last_time(), 100.0);
}

/// A time-dependent field x' = cos t from t0 = 2: x(t) = x0 + sin t - sin 2. Checks that `t0`
/// shifts the grid and that the methods evaluate f at the right stage times (a wrong time would
/// make the error first order).
#[test]
fn time_dependent_field_and_t0() {
    let f = FnField::new(|t: f64, _x: &SVector<f64, 1>| SVector::<f64, 1>::new(t.cos()))
        .with_jacobian(|_t, _x: &SVector<f64, 1>| SMatrix::<f64, 1, 1>::zeros());
    let (t0, t_end) = (2.0f64, 5.0f64);
    let exact = 1.0 + t_end.sin() - t0.sin();
    let tol = [
        (Method::Rk4, 1e-7),
        (Method::Dopri5, 1e-8),
        (Method::ImplicitMidpoint, 1e-3),
        (Method::Gauss4, 1e-8),
        (Method::Gauss6, 1e-12),
    ];
    for (m, tol) in tol {
        let traj = Simulation::new(&f, SVector::<f64, 1>::new(1.0))
            .method(m)
            .t0(t0)
            .dt(0.05)
            .t_end(t_end)
            .run()
            .unwrap();
        assert_eq!(traj.times()[0], t0);
        let err = (traj.last()[0] - exact).abs();
        println!("{m}: error {err:e}");
        assert!(err < tol, "{m}: error {err:e}");
    }
}

/// Without an exact Jacobian the implicit methods fall back to forward differences: slower
/// (N + 1 more evaluations per step, more Newton iterations) but the same answer, because the
/// Jacobian only steers the Newton iteration and the converged stages solve the same equations.
#[test]
fn finite_difference_jacobian_gives_the_same_answer() {
    let body = RigidBody::hlw();
    let exact_field = FnField::new(|_t, x: &SVector<f64, 3>| LiePoisson::rhs(&body, x))
        .with_jacobian(|_t, x: &SVector<f64, 3>| LiePoisson::jacobian(&body, x));
    let fd_field = FnField::new(|_t, x: &SVector<f64, 3>| LiePoisson::rhs(&body, x));
    let x0 = RigidBody::hlw_initial_state();
    for m in [Method::ImplicitMidpoint, Method::Gauss4, Method::Gauss6] {
        let with = Simulation::new(&exact_field, x0)
            .method(m)
            .dt(0.1)
            .t_end(20.0)
            .run()
            .unwrap();
        let without = Simulation::new(&fd_field, x0)
            .method(m)
            .dt(0.1)
            .t_end(20.0)
            .run()
            .unwrap();
        let diff = (with.last() - without.last()).amax();
        println!(
            "{m}: |exact - fd| = {diff:e}; exact: {}; fd: {}",
            with.stats(),
            without.stats()
        );
        assert!(diff < 1e-13, "{m}: {diff:e}");
        assert_eq!(with.stats().finite_difference_jacobians, 0);
        assert_eq!(
            without.stats().finite_difference_jacobians,
            without.stats().steps
        );
        // The FD path still keeps the Casimir.
        let c0 = x0.norm_squared();
        assert!(without
            .states()
            .iter()
            .all(|x| (x.norm_squared() - c0).abs() < 1e-13));
    }
}

/// `&dyn VectorField` works too (the builder takes `?Sized` fields).
#[test]
fn trait_objects_are_accepted() {
    let body = RigidBody::hlw();
    let field: &dyn VectorField<3> = &body;
    let traj = Simulation::new(field, RigidBody::hlw_initial_state())
        .method(Method::Gauss4)
        .dt(0.1)
        .t_end(1.0)
        .run()
        .unwrap();
    let direct = Simulation::new(&body, RigidBody::hlw_initial_state())
        .method(Method::Gauss4)
        .dt(0.1)
        .t_end(1.0)
        .run()
        .unwrap();
    assert_eq!(traj.last(), direct.last());
}
