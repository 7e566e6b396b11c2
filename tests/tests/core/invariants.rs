//! The Hairer–Lubich–Wanner rigid-body benchmark (Geometric Numerical Integration, sec. IV.1
//! and VII.5): I = (2, 1, 2/3), Pi0 = (cos 1.1, 0, sin 1.1), h = 0.1, t in [0, 100].
//!
//! Gauss–Legendre methods preserve every quadratic invariant exactly in exact arithmetic; the
//! free rigid body's energy and Casimir |Pi|^2 are both quadratic, so ImplicitMidpoint, Gauss4 and
//! Gauss6 must keep them to round-off (< 1e-13 absolute at every recorded step). RK4 does not
//! preserve them; its drift is measured and must be orders of magnitude larger.

use ep_core::diagnostics::{invariant_report, max_deviation, InvariantReport};
use ep_core::prelude::*;
use ep_tests::oracles::{HeavyTop, RigidBody};
use ep_tests::reference;

fn hlw(method: Method) -> (Trajectory<3>, InvariantReport) {
    let body = RigidBody::hlw();
    let traj = Simulation::new(&body, RigidBody::hlw_initial_state())
        .method(method)
        .dt(0.1)
        .t_end(100.0)
        .run()
        .unwrap();
    assert_eq!(traj.stats().steps, 1000);
    assert_eq!(traj.len(), 1001, "every step recorded");
    let report = invariant_report(&body, &traj);
    let table = report.to_string();
    assert!(
        table.contains("energy") && table.contains("casimir"),
        "{table}"
    );
    println!("{method} ({}):\n{table}", traj.stats());
    (traj, report)
}

fn assert_preserved(method: Method) {
    let (_, report) = hlw(method);
    assert!(
        report.energy.absolute < 1e-13,
        "{method}: energy drift {:e}",
        report.energy.absolute
    );
    let (name, casimir) = report.invariants[0];
    assert_eq!(name, "casimir");
    assert!(
        casimir.absolute < 1e-13,
        "{method}: |Pi|^2 drift {:e}",
        casimir.absolute
    );
}

#[test]
fn implicit_midpoint_keeps_energy_and_casimir_to_round_off() {
    assert_preserved(Method::ImplicitMidpoint);
}

#[test]
fn gauss4_keeps_energy_and_casimir_to_round_off() {
    assert_preserved(Method::Gauss4);
}

#[test]
fn gauss6_keeps_energy_and_casimir_to_round_off() {
    assert_preserved(Method::Gauss6);
}

/// RK4's drift over the same run, for contrast: it must exceed the round-off level of the
/// implicit methods by at least three orders of magnitude.
#[test]
fn rk4_drifts() {
    let (traj, report) = hlw(Method::Rk4);
    let casimir = max_deviation(&traj, |x| x.norm_squared());
    println!(
        "RK4 drift over t = 100: energy {:.3e}, |Pi|^2 {:.3e}",
        report.energy.absolute, casimir.absolute
    );
    assert_eq!(casimir, report.invariants[0].1);
    assert!(
        report.energy.absolute > 1e-10,
        "energy drift {:e}",
        report.energy.absolute
    );
    assert!(
        casimir.absolute > 1e-10,
        "casimir drift {:e}",
        casimir.absolute
    );
    // The drift grows: the second half is worse than the first (secular, not oscillating).
    let half = traj.times().iter().position(|&t| t >= 50.0).unwrap();
    let casimir_at =
        |k: usize| (traj.states()[k].norm_squared() - traj.states()[0].norm_squared()).abs();
    assert!(casimir_at(traj.len() - 1) > casimir_at(half));
}

/// The heavy top's energy `sum Pi_i^2 / (2 I_i) + m g chi.Gamma` and its Casimirs |Gamma|^2 and
/// Pi.Gamma are all quadratic (or linear) in the state, so Gauss methods keep them to round-off.
#[test]
fn gauss_methods_keep_heavy_top_invariants() {
    let top = HeavyTop::reference();
    let x0 = ep_core::nalgebra::SVector::<f64, 6>::from_column_slice(&reference::vector(
        "/heavy_top/y0",
    ));
    for method in [Method::ImplicitMidpoint, Method::Gauss4, Method::Gauss6] {
        let traj = Simulation::new(&top, x0)
            .method(method)
            .dt(0.01)
            .t_end(10.0)
            .run()
            .unwrap();
        let report = invariant_report(&top, &traj);
        println!("{method} heavy top:\n{report}");
        assert!(
            report.energy.absolute < 1e-13,
            "{method}: energy drift {:e}",
            report.energy.absolute
        );
        for (name, d) in &report.invariants {
            assert!(
                d.absolute < 1e-13,
                "{method}: {name} drift {:e}",
                d.absolute
            );
        }
    }
}
