//! Run-time declarations (`ep_declare::declare`) against the macro's compiled systems for the
//! same text: right-hand side, Jacobian, energy, invariants at sample states, and whole
//! trajectories, to round-off. The reference is an independent path through the engine's
//! output: compiled Rust (the macro) versus the register tape (ep-declare).
//!
//! The built-ins' texts are read from ep-systems' sources, so they are exactly the declarations
//! the macro compiled; the forced and solved-velocity systems are declared here once, as a
//! macro item and (through `stringify!`) as text.

use ep_tests::at_size::at_size;
use std::collections::BTreeMap;

use ep_core::nalgebra::SVector;
use ep_core::prelude::*;
use ep_core::EulerPoincare;
use ep_declare::{declare, Declaration};
use ep_systems::{FreeRigidBody, GravityGradientBody, HeavyTop, Kirchhoff, RigidBodySo4};
use ep_tests::declarations;

/// The attribute of `pub struct NAME` in `source`.
fn attribute_of(source: &str, name: &str) -> String {
    declarations::attribute_of(source, name).unwrap_or_else(|| panic!("no declaration of {name}"))
}

/// The declaration of `text` with the parameter values of `sys`.
fn declared_like<S: EulerPoincare<N>, const N: usize>(text: &str, sys: &S) -> Declaration {
    let params: BTreeMap<String, f64> = sys
        .parameters()
        .into_iter()
        .map(|(n, v)| (n.to_string(), v))
        .collect();
    declare(text, &params).unwrap_or_else(|e| panic!("{e}"))
}

/// Deterministic sample states in [-1, 1]^N (a fixed linear congruential sequence).
fn samples<const N: usize>(count: usize) -> Vec<SVector<f64, N>> {
    let mut s: u64 = 0x9e37_79b9_7f4a_7c15;
    let mut next = || {
        s = s
            .wrapping_mul(6_364_136_223_846_793_005)
            .wrapping_add(1_442_695_040_888_963_407);
        (s >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0
    };
    (0..count)
        .map(|_| SVector::<f64, N>::from_fn(|_, _| next()))
        .collect()
}

fn close(a: f64, b: f64, what: &str) {
    let scale = 1.0 + a.abs().max(b.abs());
    assert!(
        (a - b).abs() <= 1e-13 * scale,
        "{what}: tape {a:e} vs compiled {b:e}"
    );
}

/// Every method at sample states, then a Gauss6 trajectory, against the compiled `sys`.
fn agrees<S: EulerPoincare<N>, const N: usize>(sys: &S, d: &Declaration, x0: SVector<f64, N>) {
    let tape = at_size::<N>(d).expect("the dimension matches");
    assert_eq!(d.state_names(), sys.info().state);
    assert_eq!(d.conserved_names(), sys.conserved_names());
    assert_eq!(d.equations_latex(), sys.equations_latex());
    assert_eq!(d.equations_text(), sys.info().equations_unicode);
    for x in samples::<N>(20) {
        let (f, g) = (tape.rhs(&x), sys.rhs(&x));
        for k in 0..N {
            close(f[k], g[k], &format!("rhs[{k}] at {x:?}"));
        }
        let (jf, jg) = (tape.jacobian(&x), sys.jacobian(&x));
        for r in 0..N {
            for c in 0..N {
                close(jf[(r, c)], jg[(r, c)], &format!("jacobian[{r},{c}]"));
            }
        }
        close(tape.energy(&x), sys.energy(&x), "energy");
        close(tape.power(&x), sys.power(&x), "power");
        for (a, b) in tape.conserved(&x).iter().zip(sys.conserved(&x)) {
            close(*a, b, "conserved");
        }
        let slice = d.rhs(x.as_slice()).expect("right length");
        assert_eq!(slice.as_slice(), f.as_slice());
    }
    let run = |s: &dyn Fn(SVector<f64, N>) -> Trajectory<N>| s(x0);
    let a = run(&|x0| {
        Simulation::new(&tape, x0)
            .method(Method::Gauss6)
            .dt(0.01)
            .t_end(2.0)
            .run()
            .expect("tape run")
    });
    let b = run(&|x0| {
        Simulation::new(sys, x0)
            .method(Method::Gauss6)
            .dt(0.01)
            .t_end(2.0)
            .run()
            .expect("compiled run")
    });
    for k in 0..N {
        close(a.last()[k], b.last()[k], &format!("final state [{k}]"));
    }
}

#[test]
fn heavy_top_from_text_agrees_with_the_macro() {
    let text = attribute_of(
        include_str!("../../../ep-systems/src/tops/heavy.rs"),
        "HeavyTop",
    );
    let top = HeavyTop::default();
    let d = declared_like(&text, &top);
    assert_eq!(d.algebra_name(), "so3");
    assert_eq!(d.dimension(), 6);
    let x0 = SVector::<f64, 6>::from([0.4, -0.3, 2.0, 0.1, 0.2, 0.9746794344808964]);
    agrees(&top, &d, x0);
}

#[test]
fn free_rigid_body_from_text_agrees_with_the_macro() {
    let text = attribute_of(
        include_str!("../../../ep-systems/src/rigid_body.rs"),
        "FreeRigidBody",
    );
    let body = FreeRigidBody::default();
    let d = declared_like(&text, &body);
    agrees(&body, &d, SVector::<f64, 3>::from([1.0, 0.5, -0.2]));
}

#[test]
fn kirchhoff_from_text_agrees_with_the_macro() {
    let text = attribute_of(
        include_str!("../../../ep-systems/src/kirchhoff.rs"),
        "Kirchhoff",
    );
    let body = Kirchhoff::default();
    let d = declared_like(&text, &body);
    assert_eq!(d.algebra_name(), "se3");
    agrees(
        &body,
        &d,
        SVector::<f64, 6>::from([0.3, -0.2, 0.5, 0.1, 0.4, -0.3]),
    );
}

#[test]
fn gravity_gradient_on_the_group_from_text_agrees_with_the_macro() {
    let text = attribute_of(
        include_str!("../../../ep-systems/src/gravity_gradient.rs"),
        "GravityGradientBody",
    );
    let body = GravityGradientBody::default();
    let d = declared_like(&text, &body);
    assert_eq!(d.dimension(), 12);
    let x0 = SVector::<f64, 12>::from([
        0.05, -0.03, 0.0, 0.0, 0.0, -1.0, 0.0, 1.0, 0.0, 1.0, 0.0, 0.0,
    ]);
    agrees(&body, &d, x0);
}

#[test]
fn declared_so4_algebra_from_text_agrees_with_the_macro() {
    let text = attribute_of(
        include_str!("../../../ep-systems/src/so4.rs"),
        "RigidBodySo4",
    );
    let body = RigidBodySo4::default();
    let d = declared_like(&text, &body);
    assert_eq!(d.algebra_name(), "declared");
    agrees(
        &body,
        &d,
        SVector::<f64, 6>::from([0.3, -0.2, 0.5, 0.1, 0.4, -0.3]),
    );
}

/// One declaration as a macro item and as text (`stringify!` of the same tokens).
macro_rules! both {
    ($text:ident, $name:ident { $($field:ident = $value:expr),* $(,)? }, $($attr:tt)*) => {
        #[euler_poincare($($attr)*)]
        #[derive(Debug, Clone, Copy)]
        struct $name { $($field: f64),* }
        impl Default for $name {
            fn default() -> Self {
                $name { $($field: $value),* }
            }
        }
        const $text: &str = stringify!($($attr)*);
    };
}

both!(FRICTION_TOP, FrictionTop { i1 = 1.0, i2 = 1.5, i3 = 2.5, mg = 0.7, chi1 = 0.1, chi2 = 0.2, chi3 = 0.9, k = 0.3 },
    algebra = so3,
    velocity = [w1, w2, w3],
    momentum = [p1, p2, p3],
    advected(gamma = [g1, g2, g3], rep = vector),
    lagrangian = 0.5 * (i1 * w1 * w1 + i2 * w2 * w2 + i3 * w3 * w3)
        - mg * (chi1 * g1 + chi2 * g2 + chi3 * g3),
    force = [-k * w1, -k * w2, -k * w3],
    conserved(gravity_norm = g1 * g1 + g2 * g2 + g3 * g3),
);

both!(TILTED_BODY, TiltedBody { e = 0.3, m = 0.5 },
    algebra = so3,
    velocity = [w1, w2, w3],
    momentum = [p1, p2, p3],
    advected(gamma = [g1, g2, g3], rep = vector),
    lagrangian = 0.5 * (w1 * w1 + 2 * w2 * w2 + 3 * w3 * w3) + e * g1 * w1 * w2 - m * g3,
    conserved(gravity_norm = g1 * g1 + g2 * g2 + g3 * g3),
);

both!(QUARTIC_BODY, QuarticBody { c = 0.5 },
    algebra = so3,
    velocity = [w1, w2, w3],
    momentum = [p1, p2, p3],
    lagrangian = (w1.powi(4) + w2.powi(4) + w3.powi(4)) / 4 + c * (w1 * w1 + w2 * w2 + w3 * w3),
    conserved(casimir = p1 * p1 + p2 * p2 + p3 * p3),
    self_tests = false,
);

#[test]
fn forced_top_from_text_agrees_with_the_macro() {
    let top = FrictionTop::default();
    let d = declared_like(FRICTION_TOP, &top);
    let x = [0.4, -0.3, 2.0, 0.1, 0.2, 0.97];
    assert!(d.power(&x).expect("length") < 0.0, "friction takes energy");
    agrees(
        &top,
        &d,
        SVector::<f64, 6>::from([0.4, -0.3, 2.0, 0.1, 0.2, 0.9746794344808964]),
    );
}

#[test]
fn velocity_by_a_run_time_linear_solve_agrees_with_the_macro() {
    let body = TiltedBody::default();
    let d = declared_like(TILTED_BODY, &body);
    assert_eq!(
        d.system_info().legendre,
        ep_core::LegendreInversion::LinearSolve
    );
    agrees(
        &body,
        &d,
        SVector::<f64, 6>::from([0.4, -0.3, 1.0, 0.1, 0.2, 0.97]),
    );
}

#[test]
fn velocity_by_newton_agrees_with_the_macro() {
    let body = QuarticBody::default();
    let d = declared_like(QUARTIC_BODY, &body);
    assert_eq!(d.system_info().legendre, ep_core::LegendreInversion::Newton);
    agrees(&body, &d, SVector::<f64, 3>::from([0.4, -0.3, 1.0]));
}

#[test]
fn set_parameter_changes_the_tapes_like_the_macro_systems_fields() {
    let text = attribute_of(
        include_str!("../../../ep-systems/src/tops/heavy.rs"),
        "HeavyTop",
    );
    let mut top = HeavyTop::default();
    let d = declared_like(&text, &top);
    let mut tape = at_size::<6>(&d).expect("six components");
    tape.set_parameter("m", 2.5).expect("m is a parameter");
    tape.set_parameter("i3", 0.7).expect("i3 is a parameter");
    top.m = 2.5;
    top.i3 = 0.7;
    assert!(tape.set_parameter("mass", 1.0).is_err());
    assert!(tape.set_parameter("m", f64::INFINITY).is_err());
    for x in samples::<6>(10) {
        let (f, g) = (tape.rhs(&x), top.rhs(&x));
        let (jf, jg) = (tape.jacobian(&x), top.jacobian(&x));
        for k in 0..6 {
            close(f[k], g[k], "rhs after set_parameter");
            for c in 0..6 {
                close(jf[(k, c)], jg[(k, c)], "jacobian after set_parameter");
            }
        }
        close(
            tape.energy(&x),
            top.energy(&x),
            "energy after set_parameter",
        );
    }
    // The declaration it came from keeps its own values.
    assert_eq!(d.parameter_values()[3], HeavyTop::default().m);
}

/// Each declaration above, declared at run time from its own text, computes what its generated
/// code computes, bit for bit, with the same metadata (`ep_tests::twins`; the twin check of
/// every declaration in the workspace, `declare/tape_schedule.rs`, finds this one).
#[test]
fn the_declarations_here_are_their_declared_twins() {
    ep_tests::twins::regular_text_twin(FRICTION_TOP, "FrictionTop", &FrictionTop::default());
    ep_tests::twins::regular_text_twin(TILTED_BODY, "TiltedBody", &TiltedBody::default());
    ep_tests::twins::regular_text_twin(QUARTIC_BODY, "QuarticBody", &QuarticBody::default());
}
