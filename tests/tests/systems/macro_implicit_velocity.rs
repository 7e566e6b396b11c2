//! Non-quadratic Lagrangians whose Legendre map has no closed-form inverse:
//! the generated code inverts `mu = dl/dxi` by damped Newton from several starts
//! (`ep_core::legendre::invert`), where Newton from `xi = 0` alone fails, and the declared
//! invariants are proved at compile time with the velocity as free symbols (the declarations
//! below compile only if the proofs succeed). References are closed forms.

use ep_core::nalgebra::SVector;
use ep_core::prelude::*;
use ep_core::{EulerPoincare, LegendreInversion};

/// `l = (w1⁴ + w2⁴ + w3⁴)/4`: the Hessian vanishes at rest; `mu_i = w_i³`, so `w_i = cbrt(mu_i)`.
#[euler_poincare(
    algebra = so3,
    velocity = [w1, w2, w3],
    momentum = [p1, p2, p3],
    lagrangian = (w1.powi(4) + w2.powi(4) + w3.powi(4)) / 4,
    conserved(casimir = p1 * p1 + p2 * p2 + p3 * p3),
)]
pub struct QuarticBody {}

/// `l = |w|²/2 + c/w1`: singular at rest; `mu1 = w1 - c/w1²`, `mu2 = w2`, `mu3 = w3`. This and
/// the next Lagrangian are regular only on part of the velocity space (the Hessian
/// `1 + 2c/w1³` vanishes at `w1 = -(2c)^(1/3)`; `√w1` needs `w1 > 0`), so the generated
/// self-test, which samples states anywhere in a box, is off; the tests below check them at
/// states where the inverse exists and where it does not.
#[euler_poincare(
    algebra = so3,
    velocity = [w1, w2, w3],
    momentum = [p1, p2, p3],
    lagrangian = 0.5 * (w1 * w1 + w2 * w2 + w3 * w3) + c / w1,
    conserved(casimir = p1 * p1 + p2 * p2 + p3 * p3),
    self_tests = false,
)]
pub struct InverseBody {
    pub c: f64,
}

/// `l = |w|²/2 + c √w1`: `mu1 = w1 + c/(2√w1)`, which has no solution below its minimum.
#[euler_poincare(
    algebra = so3,
    velocity = [w1, w2, w3],
    momentum = [p1, p2, p3],
    lagrangian = 0.5 * (w1 * w1 + w2 * w2 + w3 * w3) + c * w1.sqrt(),
    self_tests = false,
)]
pub struct RootBody {
    pub c: f64,
}

#[test]
fn quartic_velocity_is_the_cube_root() {
    let s = QuarticBody {};
    assert_eq!(s.info().legendre, LegendreInversion::Newton);
    let x = SVector::<f64, 3>::new(8.0, -0.125, 27.0);
    let w = s.velocity(&x);
    for (wi, expected) in w.iter().zip([2.0, -0.5, 3.0]) {
        assert!((wi - expected).abs() <= 1e-13, "{w:?}");
    }
    // h = <mu, w> - l = 3/4 Σ |mu_i|^(4/3).
    let h: f64 = x.iter().map(|m: &f64| 0.75 * m.abs().powf(4.0 / 3.0)).sum();
    assert!((s.energy(&x) - h).abs() <= 1e-12 * h);
}

#[test]
fn inverse_power_velocity_solves_its_legendre_map() {
    let s = InverseBody { c: 1.0 };
    // w1 = 2 gives mu1 = 2 - 1/4.
    let x = SVector::<f64, 3>::new(1.75, 0.5, -1.0);
    let w = s.velocity(&x);
    assert!((w[0] - 2.0).abs() <= 1e-13, "{w:?}");
    assert!((w[1] - 0.5).abs() <= 1e-15 && (w[2] + 1.0).abs() <= 1e-15);
}

#[test]
fn root_velocity_and_a_momentum_without_velocity() {
    let s = RootBody { c: 1.0 };
    // w1 = 4 gives mu1 = 4 + 1/4.
    let x = SVector::<f64, 3>::new(4.25, 0.0, 0.0);
    let w = s.velocity(&x);
    assert!((w[0] - 4.0).abs() <= 1e-12, "{w:?}");
    // mu1 = 1 is below min(w1 + 1/(2√w1)) = 3/4^(1/3) ≈ 1.19: no velocity, NaN (never a wrong one).
    let x = SVector::<f64, 3>::new(1.0, 0.0, 0.0);
    assert!(s.velocity(&x).iter().all(|v| v.is_nan()));
    // The same Legendre map by hand, `dl/dxi - mu` with mu = (1, 0, 0), and its Hessian.
    let residual = |xi: &SVector<f64, 3>| {
        (
            SVector::<f64, 3>::new(xi[0] + 0.5 / xi[0].sqrt() - 1.0, xi[1], xi[2]),
            ep_core::nalgebra::SMatrix::<f64, 3, 3>::from_diagonal(&SVector::<f64, 3>::new(
                1.0 - 0.25 * xi[0].powf(-1.5),
                1.0,
                1.0,
            )),
        )
    };
    let mu = SVector::<f64, 3>::new(1.0, 0.0, 0.0);
    assert!(matches!(
        ep_core::legendre::invert(&mu, residual),
        Err(Error::LegendreInversion { .. })
    ));
    // A run from there stops with an error instead of integrating NaN.
    let run = Simulation::new(&s, x)
        .dt(0.01)
        .t_end(0.1)
        .method(Method::Gauss6)
        .run();
    assert!(run.is_err(), "{run:?}");
}

/// Each declaration above, declared at run time from its own text, computes what its generated
/// code computes, bit for bit, with the same metadata (`ep_tests::twins`; the twin check of
/// every declaration in the workspace, `declare/tape_schedule.rs`, finds this one).
#[test]
fn the_declarations_here_are_their_declared_twins() {
    let source = include_str!("macro_implicit_velocity.rs");
    ep_tests::twins::regular_twin(source, "QuarticBody", &QuarticBody {});
    ep_tests::twins::regular_twin(source, "InverseBody", &InverseBody { c: 0.3 });
    ep_tests::twins::regular_twin(source, "RootBody", &RootBody { c: 0.3 });
}
