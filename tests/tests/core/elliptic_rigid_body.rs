//! The free rigid body against its closed-form solution in Jacobi elliptic functions
//! (Landau & Lifshitz, *Mechanics*, §37; `ep_tests::elliptic::FreeBodySolution`).
//!
//! The closed form is first checked against `reference.json` (30-digit Taylor integration with
//! mpmath and the elliptic period, computed independently of ep); then `Gauss6` runs are
//! compared with it at several times, for several bodies on both sides of the separatrix
//! (`M^2 > 2 E I2` and `M^2 < 2 E I2`), and the period `T = 4 K(m) / lambda` is measured on the
//! numerical trajectory as the first return of `Pi_2` to its initial value with the same slope.

use ep_core::prelude::*;
use ep_tests::elliptic::{free_body_pi, FreeBodySolution};
use ep_tests::oracles::RigidBody;
use ep_tests::reference::{number, vector};

/// (inertia, Pi0): the reference.json body first; both regimes of L&L §37.
fn cases() -> Vec<([f64; 3], [f64; 3])> {
    vec![
        ([1.0, 2.0, 3.0], [1.0, 0.5, 0.2]), // M^2 < 2 E I2
        ([1.0, 2.0, 3.0], [0.2, 0.5, 1.0]), // M^2 > 2 E I2
        ([2.0 / 3.0, 1.0, 2.0], [1.1f64.sin(), 0.0, 1.1f64.cos()]), // HLW body, axes reordered
        ([0.5, 0.8, 1.7], [-0.3, 0.9, -0.4]), // M^2 > 2 E I2, negative components
        ([1.5, 2.5, 2.6], [-0.8, -0.2, 0.3]), // M^2 < 2 E I2, Omega_1 < 0
    ]
}

fn is_above_separatrix(i: [f64; 3], p: [f64; 3]) -> bool {
    let m2: f64 = p.iter().map(|v| v * v).sum();
    let e2: f64 = (0..3).map(|k| p[k] * p[k] / i[k]).sum();
    m2 > e2 * i[1]
}

/// A Gauss6 run of the body `inertia` from `p0`, recording every `record_every`-th step.
fn gauss6(
    inertia: [f64; 3],
    p0: [f64; 3],
    h: f64,
    t_end: f64,
    record_every: usize,
) -> Trajectory<3> {
    let body = RigidBody {
        i1: inertia[0],
        i2: inertia[1],
        i3: inertia[2],
    };
    Simulation::new(&body, SVector::<f64, 3>::from(p0))
        .method(Method::Gauss6)
        .dt(h)
        .t_end(t_end)
        .record_every(record_every)
        .run()
        .unwrap()
}

#[test]
fn closed_form_matches_the_reference_samples_and_period() {
    let i = vector("/rigid_body/inertia");
    let p0 = vector("/rigid_body/pi0");
    let exact = FreeBodySolution::new([i[0], i[1], i[2]], [p0[0], p0[1], p0[2]]);
    for t in ["1", "5", "10", "20"] {
        let r = vector(&format!("/rigid_body/samples/{t}"));
        let p = exact.pi(t.parse().unwrap());
        for k in 0..3 {
            assert!(
                (p[k] - r[k]).abs() < 1e-13,
                "t = {t}: Pi_{} = {} vs {}",
                k + 1,
                p[k],
                r[k]
            );
        }
    }
    let period = number("/rigid_body/period");
    assert!(
        (exact.period() - period).abs() < 1e-10 * period,
        "{} vs {period}",
        exact.period()
    );
    // The two regimes are both exercised by `cases()`.
    let regimes: Vec<bool> = cases()
        .iter()
        .map(|&(i, p)| is_above_separatrix(i, p))
        .collect();
    assert!(regimes.contains(&true) && regimes.contains(&false));
}

#[test]
fn closed_form_solves_eulers_equations() {
    for (i, p0) in cases() {
        let exact = FreeBodySolution::new(i, p0);
        let body = RigidBody {
            i1: i[0],
            i2: i[1],
            i3: i[2],
        };
        let p = exact.pi(0.0);
        assert!(
            (0..3).all(|k| (p[k] - p0[k]).abs() < 1e-14),
            "initial condition {p:?} vs {p0:?}"
        );
        for t in [0.3, 2.0, 7.5] {
            // Fourth-order central difference of the closed form against the right-hand side.
            let e = 1e-3;
            let at = |s: f64| SVector::<f64, 3>::from(exact.pi(s));
            let d = (-at(t + 2.0 * e) + at(t + e) * 8.0 - at(t - e) * 8.0 + at(t - 2.0 * e))
                / (12.0 * e);
            let f = body.rhs(&at(t));
            assert!(
                (d - f).amax() < 1e-10,
                "I = {i:?}, t = {t}: {:e}",
                (d - f).amax()
            );
        }
    }
}

#[test]
fn gauss6_states_match_the_closed_form() {
    for (i, p0) in cases() {
        let exact = FreeBodySolution::new(i, p0);
        let traj = gauss6(i, p0, 0.01, 20.0, 1);
        for (k, t) in [
            (100, 1.0),
            (250, 2.5),
            (500, 5.0),
            (1000, 10.0),
            (2000, 20.0),
        ] {
            assert!((traj.times()[k] - t).abs() < 1e-12);
            let p = exact.pi(traj.times()[k]);
            let err = (traj.states()[k] - SVector::<f64, 3>::from(p)).amax();
            assert!(err < 1e-10, "I = {i:?}, Pi0 = {p0:?}, t = {t}: {err:e}");
        }
    }
}
/// `free_body_pi` takes the moments in any order: every relabelling of two bodies (the HLW
/// body `I = (2, 1, 2/3)` of the work-precision study among them, at its `t = 100`) against a
/// tight Gauss6 run on the body as given (h = 1e-3: ~1e-15 per unit time), so a wrong time
/// direction for the odd relabellings cannot pass.
#[test]
fn the_closed_form_in_any_axis_order_matches_gauss6() {
    let bodies = [
        (
            [2.0, 1.0, 2.0 / 3.0],
            [1.1f64.cos(), 0.0, 1.1f64.sin()],
            100.0,
        ),
        ([0.5, 0.8, 1.7], [-0.3, 0.9, -0.4], 10.0),
    ];
    let permutations = [
        [0, 1, 2],
        [0, 2, 1],
        [1, 0, 2],
        [1, 2, 0],
        [2, 0, 1],
        [2, 1, 0],
    ];
    for (inertia, pi0, t_end) in bodies {
        for perm in permutations {
            let i = perm.map(|k| inertia[k]);
            let p0 = perm.map(|k| pi0[k]);
            let traj = gauss6(i, p0, 1e-3, t_end, usize::MAX);
            let exact = SVector::<f64, 3>::from(free_body_pi(i, p0, t_end));
            let err = (traj.last() - exact).amax();
            assert!(err < 1e-13, "I = {i:?}, Pi0 = {p0:?}, t = {t_end}: {err:e}");
        }
    }
}

/// The shared measurement at h = 0.01, ignoring returns in the first half time unit.
fn measured_period(body: &RigidBody, p0: SVector<f64, 3>, t_max: f64) -> f64 {
    ep_tests::elliptic::measured_period(body, p0, 0.01, t_max, 0.5)
}

#[test]
fn the_period_is_four_k_over_lambda() {
    let reference = number("/rigid_body/period");
    for (n, (i, p0)) in cases().into_iter().enumerate() {
        let exact = FreeBodySolution::new(i, p0);
        let formula = exact.period();
        if n == 0 {
            assert!((formula - reference).abs() < 1e-10 * reference);
        }
        let body = RigidBody {
            i1: i[0],
            i2: i[1],
            i3: i[2],
        };
        let measured = measured_period(&body, SVector::<f64, 3>::from(p0), 1.5 * formula);
        assert!(
            (measured - formula).abs() < 1e-10 * formula,
            "I = {i:?}: measured {measured}, 4K/lambda = {formula}"
        );
        // And the closed form is periodic with it.
        let back = exact.pi(formula);
        assert!(
            (0..3).all(|k| (back[k] - p0[k]).abs() < 1e-12),
            "{back:?} vs {p0:?}"
        );
    }
}
