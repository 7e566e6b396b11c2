//! The variational Lie–Poisson methods with advected quantities (half kicks of the potential
//! around the variational step of the kinetic energy): the heavy top's energy error stays
//! bounded, and a Lagrangian that couples the velocity to the advected quantities is refused
//! with a reason naming the method.
//!
//! The long run (t = 1e5 at h = 0.05, with Gauss6 beside it) is `bench/src/bin/heavy_top_energy.rs`
//! and its plot in the README; here the same step over t = 2000 (4e4 steps).

use ep_core::prelude::*;
use ep_systems::HeavyTop;

fn top_x0() -> SVector<f64, 6> {
    SVector::<f64, 6>::from([0.4, -0.3, 2.0, 0.1, 0.2, 0.9746794344808964])
}

/// The largest energy error over `[0, t]` for each `t` of `marks`, in one run.
fn energy_errors(method: Method, h: f64, marks: &[f64]) -> Vec<f64> {
    let top = HeavyTop::default();
    let t_end = *marks.last().unwrap();
    let traj = Simulation::new(&top, top_x0())
        .method(method)
        .dt(h)
        .t_end(t_end)
        .run()
        .unwrap();
    let e0 = top.energy(&top_x0());
    marks
        .iter()
        .map(|&mark| {
            traj.times()
                .iter()
                .zip(traj.states())
                .filter(|(t, _)| **t <= mark)
                .map(|(_, x)| (top.energy(x) - e0).abs())
                .fold(0.0, f64::max)
        })
        .collect()
}

/// Bounded: the worst energy error over t <= 2000 is at most 1.5 times the worst over
/// t <= 200 (a drift linear in t would make it ten times), for both variational methods
/// (measured 6.23e-4 and 6.25e-4; 6.4e-7 and 9.1e-7); Gauss6 beside them keeps this quadratic
/// energy to round-off.
#[test]
fn heavy_top_energy_error_is_bounded() {
    let marks = [200.0, 2000.0];
    for method in [
        Method::LiePoissonVariational,
        Method::LiePoissonVariational4,
        Method::Gauss6,
    ] {
        let errors = energy_errors(method, 0.05, &marks);
        eprintln!(
            "{method}: worst energy error t <= 200 {:.2e}, t <= 2000 {:.2e}",
            errors[0], errors[1]
        );
        if method == Method::Gauss6 {
            // The heavy top's energy is quadratic: Gauss6 keeps it to round-off.
            assert!(errors[1] < 1e-13, "{method}: {errors:.3?}");
        } else {
            assert!(errors[1] <= 1.5 * errors[0], "{method}: {errors:.3?}");
            assert!(errors[1] < 1e-2, "{method}: {errors:.3?}");
        }
    }
}

/// A Lagrangian with a velocity–advected coupling `w1 g1`: the momentum depends on `g`, so the
/// split into kicks and a kinetic step does not exist. Refused before any step, by name.
#[euler_poincare(
    algebra = so3,
    velocity = [w1, w2, w3],
    momentum = [p1, p2, p3],
    advected(gamma = [g1, g2, g3], rep = vector),
    lagrangian = 0.5 * (w1 * w1 + 1.5 * w2 * w2 + 2.5 * w3 * w3) + c * w1 * g1 - (0.1 * g1 + 0.9 * g3),
)]
#[derive(Debug, Clone, Copy)]
struct CoupledTop {
    c: f64,
}

/// The coupled top's declaration, read at run time, is its compiled twin bit for bit.
#[test]
fn the_coupled_top_declared_is_its_twin() {
    let source = include_str!("lie_variational_advected.rs");
    ep_tests::twins::regular_twin(source, "CoupledTop", &CoupledTop { c: 0.3 });
}

#[test]
fn a_coupled_lagrangian_is_refused_by_name() {
    let top = CoupledTop { c: 0.3 };
    for method in [
        Method::LiePoissonVariational,
        Method::LiePoissonVariational4,
    ] {
        let err = Simulation::new(&top, top_x0())
            .method(method)
            .dt(0.05)
            .t_end(1.0)
            .run()
            .unwrap_err();
        let msg = err.to_string();
        assert!(
            matches!(err, Error::InvalidSetting { name: "method", .. }),
            "{msg}"
        );
        assert!(
            msg.contains(method.name()) && msg.contains("CoupledTop"),
            "{msg}"
        );
        // The explicit orbit methods step it (and keep its Casimirs).
        assert!(Simulation::new(&top, top_x0())
            .method(Method::Rkmk4)
            .dt(0.05)
            .t_end(1.0)
            .run()
            .is_ok());
    }
    // Without the coupling the same declaration is split and runs.
    let split = CoupledTop { c: 0.0 };
    assert!(Simulation::new(&split, top_x0())
        .method(Method::LiePoissonVariational)
        .dt(0.05)
        .t_end(1.0)
        .run()
        .is_ok());
}
