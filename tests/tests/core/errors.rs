//! Bad settings and numerical failures come back as `ep_core::Error`, never as panics, and each
//! one names what went wrong.

use ep_core::nalgebra::{SMatrix, SVector};
use ep_core::prelude::*;
use ep_core::FnField;
use ep_tests::oracles::RigidBody;

fn body() -> RigidBody {
    RigidBody::hlw()
}

fn x0() -> SVector<f64, 3> {
    RigidBody::hlw_initial_state()
}

/// Assert that `r` is `InvalidSetting` for the setting `name`.
fn assert_invalid<const N: usize>(r: Result<Trajectory<N>, Error>, name: &str) {
    match r {
        Err(Error::InvalidSetting { name: got, .. }) => assert_eq!(got, name),
        Err(e) => panic!("expected InvalidSetting({name}), got {e}"),
        Ok(_) => panic!("expected InvalidSetting({name}), got a trajectory"),
    }
}

#[test]
fn dt_must_be_positive_and_finite() {
    let b = body();
    for dt in [0.0, -0.1, f64::NAN, f64::INFINITY] {
        for m in Method::ALL {
            assert_invalid(
                Simulation::new(&b, x0()).method(m).dt(dt).t_end(1.0).run(),
                "dt",
            );
        }
    }
}

#[test]
fn fixed_step_methods_need_dt() {
    let b = body();
    for m in Method::ALL.into_iter().filter(|m| !m.is_adaptive()) {
        assert_invalid(Simulation::new(&b, x0()).method(m).t_end(1.0).run(), "dt");
    }
    // The adaptive method chooses its own first step.
    assert!(Simulation::new(&b, x0())
        .method(Method::Dopri5)
        .t_end(1.0)
        .run()
        .is_ok());
}

#[test]
fn t_end_must_be_finite_and_not_before_t0() {
    let b = body();
    for t_end in [-1.0, f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
        for m in Method::ALL {
            assert_invalid(
                Simulation::new(&b, x0())
                    .method(m)
                    .dt(0.1)
                    .t_end(t_end)
                    .run(),
                "t_end",
            );
        }
    }
    assert_invalid(
        Simulation::new(&b, x0()).dt(0.1).t0(2.0).t_end(1.0).run(),
        "t_end",
    );
    assert_invalid(Simulation::new(&b, x0()).dt(0.1).run(), "t_end");
    assert_invalid(
        Simulation::new(&b, x0())
            .dt(0.1)
            .t0(f64::NAN)
            .t_end(1.0)
            .run(),
        "t0",
    );
}

#[test]
fn t_end_equal_to_t0_is_a_zero_length_run() {
    let b = body();
    // The hand-written oracle has no coadjoint generator, so Rkmk4 refuses it (rkmk_casimirs.rs).
    for m in Method::ALL
        .into_iter()
        .filter(|m| !m.steps_on_coadjoint_orbit())
    {
        let traj = Simulation::new(&b, x0())
            .method(m)
            .dt(0.1)
            .t0(3.0)
            .t_end(3.0)
            .run()
            .unwrap();
        assert_eq!(traj.times(), &[3.0]);
        assert_eq!(traj.last(), &x0());
        assert_eq!(traj.stats().steps, 0);
    }
}

#[test]
fn initial_state_must_be_finite() {
    let b = body();
    for bad in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
        let x = SVector::<f64, 3>::new(1.0, bad, 0.0);
        for m in Method::ALL {
            assert_invalid(
                Simulation::new(&b, x).method(m).dt(0.1).t_end(1.0).run(),
                "x0",
            );
        }
    }
}

#[test]
fn tolerances_must_be_positive_and_finite() {
    let b = body();
    for bad in [0.0, -1e-8, f64::NAN, f64::INFINITY] {
        for m in Method::ALL {
            assert_invalid(
                Simulation::new(&b, x0())
                    .method(m)
                    .dt(0.1)
                    .t_end(1.0)
                    .tolerance(bad, 1e-10)
                    .run(),
                "rtol",
            );
            assert_invalid(
                Simulation::new(&b, x0())
                    .method(m)
                    .dt(0.1)
                    .t_end(1.0)
                    .tolerance(1e-8, bad)
                    .run(),
                "atol",
            );
        }
        assert_invalid(
            Simulation::new(&b, x0())
                .dt(0.1)
                .t_end(1.0)
                .newton_tolerance(bad)
                .run(),
            "newton_tolerance",
        );
    }
}

#[test]
fn counts_must_be_positive() {
    let b = body();
    assert_invalid(
        Simulation::new(&b, x0())
            .dt(0.1)
            .t_end(1.0)
            .record_every(0)
            .run(),
        "record_every",
    );
    assert_invalid(
        Simulation::new(&b, x0())
            .dt(0.1)
            .t_end(1.0)
            .max_steps(0)
            .run(),
        "max_steps",
    );
    assert_invalid(
        Simulation::new(&b, x0())
            .dt(0.1)
            .t_end(1.0)
            .max_newton_iterations(0)
            .run(),
        "max_newton_iterations",
    );
}

/// A step so small that the run would take more than `max_steps` fails before it starts.
#[test]
fn too_many_steps() {
    let b = body();
    let r = Simulation::new(&b, x0())
        .method(Method::Rk4)
        .dt(1e-300)
        .t_end(1.0)
        .run();
    assert!(matches!(r, Err(Error::TooManySteps { .. })), "{r:?}");
    let r = Simulation::new(&b, x0())
        .method(Method::Dopri5)
        .tolerance(1e-12, 1e-14)
        .max_steps(10)
        .t_end(100.0)
        .run();
    assert!(
        matches!(r, Err(Error::TooManySteps { max_steps: 10, .. })),
        "{r:?}"
    );
}

/// dx/dt = x^2 from x(0) = 1 has the solution 1/(1 - t), which blows up at t = 1. RK4 with
/// h = 0.01 follows it until the state overflows a few steps past t = 1; the error reports the
/// time and the step, consistently with the grid t = (step - 1) h.
#[test]
fn overflow_reports_time_and_step() {
    let blowup = FnField::new(|_t, x: &SVector<f64, 1>| x.component_mul(x));
    let h = 0.01;
    let r = Simulation::new(&blowup, SVector::<f64, 1>::new(1.0))
        .method(Method::Rk4)
        .dt(h)
        .t_end(2.0)
        .run();
    match r {
        Err(Error::NonFiniteState { t, step }) => {
            println!("RK4 overflow at t = {t}, step {step}");
            assert!((0.95..1.2).contains(&t), "t = {t}");
            assert!(
                (t - (step - 1) as f64 * h).abs() < 1e-12,
                "t = {t}, step {step}"
            );
        }
        other => panic!("expected NonFiniteState, got {other:?}"),
    }
    // The adaptive method shrinks its step towards the singularity until it hits its floor.
    let r = Simulation::new(&blowup, SVector::<f64, 1>::new(1.0))
        .method(Method::Dopri5)
        .t_end(2.0)
        .run();
    match r {
        Err(Error::StepSizeTooSmall { t, h, min }) => {
            println!("Dopri5 stopped at t = {t}, h = {h:e} < {min:e}");
            assert!((t - 1.0).abs() < 1e-6, "t = {t}");
            assert!(h < min);
        }
        other => panic!("expected StepSizeTooSmall, got {other:?}"),
    }
}

/// A stiff field x' = -1e6 x^3 with its exact Jacobian and a step of 1 (a million times the
/// stiffness time scale): simplified Newton with the Jacobian frozen at the step start contracts
/// with a factor ~ 1 - 1e-4 and cannot converge within the iteration cap. The result must be the
/// Newton error with the step's time, index and size, not a silently wrong step.
#[test]
fn newton_failure_is_reported() {
    let stiff = FnField::new(|_t, x: &SVector<f64, 1>| SVector::<f64, 1>::new(-1e6 * x[0].powi(3)))
        .with_jacobian(|_t, x: &SVector<f64, 1>| SMatrix::<f64, 1, 1>::new(-3e6 * x[0] * x[0]));
    for m in [Method::ImplicitMidpoint, Method::Gauss4, Method::Gauss6] {
        let r = Simulation::new(&stiff, SVector::<f64, 1>::new(1.0))
            .method(m)
            .dt(1.0)
            .t_end(3.0)
            .run();
        match r {
            Err(Error::NewtonDidNotConverge {
                t,
                step,
                h,
                residual,
                iterations,
            }) => {
                println!("{m}: Newton failed at t = {t}, step {step}, h = {h}, residual {residual:e}, {iterations} iterations");
                assert_eq!((t, step, h), (0.0, 1, 1.0));
                assert!(residual > 1e-10, "residual {residual:e}");
                assert!(iterations >= 2);
            }
            other => panic!("{m}: expected NewtonDidNotConverge, got {other:?}"),
        }
    }
    // The same field with a step it can handle integrates fine (the failure is the step's).
    let ok = Simulation::new(&stiff, SVector::<f64, 1>::new(1.0))
        .method(Method::ImplicitMidpoint)
        .dt(1e-7)
        .t_end(1e-4)
        .run();
    assert!(ok.is_ok(), "{ok:?}");
}

/// A field that turns NaN on its own (not an overflow of the state) is caught as well.
#[test]
fn nan_from_the_field_is_caught() {
    let sqrt_field =
        FnField::new(|_t, x: &SVector<f64, 1>| SVector::<f64, 1>::new(-(x[0].sqrt()) - 1.0));
    let r = Simulation::new(&sqrt_field, SVector::<f64, 1>::new(1.0))
        .method(Method::Rk4)
        .dt(0.1)
        .t_end(5.0)
        .run();
    assert!(matches!(r, Err(Error::NonFiniteState { .. })), "{r:?}");
    let r = Simulation::new(&sqrt_field, SVector::<f64, 1>::new(1.0))
        .method(Method::Gauss4)
        .dt(0.1)
        .t_end(5.0)
        .run();
    assert!(
        matches!(r, Err(Error::NewtonDidNotConverge { .. })),
        "{r:?}"
    );
}

/// Error messages say what is wrong.
#[test]
fn messages_are_informative() {
    let b = body();
    let e = Simulation::new(&b, x0())
        .dt(-1.0)
        .t_end(1.0)
        .run()
        .unwrap_err();
    assert_eq!(
        e.to_string(),
        "invalid setting `dt` = -1: must be finite and > 0"
    );
}
