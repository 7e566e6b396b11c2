//! Events on the systems of round 2: a Lagrangian that depends on the group element
//! (`group = [..]`) and a forced one (`force = [..]`). References are closed forms and an
//! independent formulation of the same motion:
//!
//! - a spherical body, free, with its attitude R in the state: `R(t) = exp(t hat(w))` from
//!   `R(0) = 1`, so `r21 = sin(w t)` falls through zero at `t = pi / w`, rises at `2 pi / w`;
//! - the heavy top through R against the semidirect-product heavy top (Gamma = R's third row,
//!   an advected vector): the crossings of `r33 = 0` and `g3 = 0` are the same motion written
//!   twice, found in two different state spaces;
//! - a damped sphere, `force = -k w`: `|p(t)| = |p0| exp(-k t / i)`, so a terminal event at
//!   `|p|^2 = s^2` fires at `t* = (i / k) ln(|p0| / s)`.

use ep_core::prelude::*;
use ep_core::Event;
use ep_systems::{HeavyTop, HeavyTopInSpace};

#[euler_poincare(
    algebra = so3,
    group = [r11, r12, r13, r21, r22, r23, r31, r32, r33],
    velocity = [w1, w2, w3],
    momentum = [p1, p2, p3],
    lagrangian = 0.5 * i * (w1 * w1 + w2 * w2 + w3 * w3),
)]
#[derive(Debug, Clone, Copy)]
struct SphereWithAttitude {
    i: f64,
}

#[euler_poincare(
    algebra = so3,
    velocity = [w1, w2, w3],
    momentum = [p1, p2, p3],
    lagrangian = 0.5 * i * (w1 * w1 + w2 * w2 + w3 * w3),
    force = [-k * w1, -k * w2, -k * w3],
)]
#[derive(Debug, Clone, Copy)]
struct DampedSphere {
    i: f64,
    k: f64,
}

#[test]
fn attitude_crossings_of_a_spinning_sphere_match_the_closed_form() {
    let body = SphereWithAttitude { i: 2.0 };
    let w = 1.3;
    let mut x0 = SVector::<f64, 12>::zeros();
    x0[2] = body.i * w; // p3 = i w: spin about e3
    for (k, &v) in [1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0]
        .iter()
        .enumerate()
    {
        x0[3 + k] = v;
    }
    for (method, dt, tol) in [
        (Method::Gauss6, 0.05, 1e-9),
        (Method::Dop853, 0.05, 1e-9),
        (Method::Rk4, 0.01, 1e-8),
    ] {
        let traj = Simulation::new(&body, x0)
            .method(method)
            .dt(dt)
            .tolerance(1e-12, 1e-14)
            .t_end(7.0 / w * std::f64::consts::PI / 2.0)
            .event(Event::new("r21", |_t, x: &SVector<f64, 12>| x[6]))
            .run()
            .unwrap();
        let hits = traj.events();
        // r21 = sin(w t): zeros at pi/w (falling), 2 pi/w (rising), 3 pi/w (falling).
        assert_eq!(hits.len(), 3, "{method:?}");
        for (k, hit) in hits.iter().enumerate() {
            let exact = (k + 1) as f64 * std::f64::consts::PI / w;
            assert!(
                (hit.t - exact).abs() < tol,
                "{method:?}: {} vs {exact}",
                hit.t
            );
        }
    }
}

#[test]
fn the_top_through_r_crosses_where_the_semidirect_top_does() {
    let top = HeavyTop {
        i1: 1.0,
        i2: 1.5,
        i3: 2.5,
        m: 1.0,
        g: 1.0,
        chi1: 0.1,
        chi2: 0.2,
        chi3: 0.9,
    };
    let in_space = HeavyTopInSpace {
        i1: top.i1,
        i2: top.i2,
        i3: top.i3,
        m: top.m,
        g: top.g,
        chi1: top.chi1,
        chi2: top.chi2,
        chi3: top.chi3,
    };
    // R(0): a rotation about e1 by 0.3, so Gamma(0) = R's third row = (0, sin 0.3, cos 0.3).
    let (s, c) = 0.3f64.sin_cos();
    let r0 = [1.0, 0.0, 0.0, 0.0, c, -s, 0.0, s, c];
    let p0 = [0.4, -0.3, 2.0];
    let advected =
        SVector::<f64, 6>::from_column_slice(&[p0[0], p0[1], p0[2], r0[6], r0[7], r0[8]]);
    let mut with_r = SVector::<f64, 12>::zeros();
    with_r.fixed_rows_mut::<3>(0).copy_from_slice(&p0);
    with_r.fixed_rows_mut::<9>(3).copy_from_slice(&r0);
    let t_end = 30.0;
    let semidirect = Simulation::new(&top, advected)
        .method(Method::Dop853)
        .tolerance(1e-12, 1e-14)
        .t_end(t_end)
        .event(Event::new("g3", |_t, x: &SVector<f64, 6>| x[5]).rising())
        .run()
        .unwrap();
    let through_r = Simulation::new(&in_space, with_r)
        .method(Method::Dop853)
        .tolerance(1e-12, 1e-14)
        .t_end(t_end)
        .event(Event::new("r33", |_t, x: &SVector<f64, 12>| x[11]).rising())
        .run()
        .unwrap();
    let a = semidirect.events();
    let b = through_r.events();
    assert!(a.len() >= 3, "{}", a.len());
    assert_eq!(a.len(), b.len());
    for (ha, hb) in a.iter().zip(b) {
        assert!((ha.t - hb.t).abs() < 1e-8, "{} vs {}", ha.t, hb.t);
        for k in 0..3 {
            assert!((ha.x[k] - hb.x[k]).abs() < 1e-8);
            assert!((ha.x[3 + k] - hb.x[9 + k]).abs() < 1e-8);
        }
    }
}

#[test]
fn a_terminal_event_stops_a_damped_sphere_at_the_closed_form_time() {
    let body = DampedSphere { i: 2.0, k: 0.5 };
    let p0 = SVector::<f64, 3>::new(0.6, -0.8, 1.2);
    let target = 0.25f64;
    let exact = body.i / body.k * (p0.norm() / target).ln();
    for (method, dt, tol) in [
        (Method::Gauss6, 0.05, 1e-9),
        (Method::Dopri5, 0.05, 1e-7),
        (Method::ImplicitMidpoint, 0.001, 1e-6),
    ] {
        let traj = Simulation::new(&body, p0)
            .method(method)
            .dt(dt)
            .tolerance(1e-11, 1e-13)
            .t_end(100.0)
            .event(
                Event::new("slow", move |_t, x: &SVector<f64, 3>| {
                    x.norm_squared() - target * target
                })
                .falling()
                .terminal(),
            )
            .run()
            .unwrap();
        let hits = traj.events();
        assert_eq!(hits.len(), 1, "{method:?}");
        assert!(
            (hits[0].t - exact).abs() < tol,
            "{method:?}: {} vs {exact}",
            hits[0].t
        );
        assert_eq!(traj.last_time(), hits[0].t);
        assert!((traj.last().norm() - target).abs() < tol);
    }
}

/// Each declaration above, declared at run time from its own text, computes what its generated
/// code computes, bit for bit, with the same metadata (`ep_tests::twins`; the twin check of
/// every declaration in the workspace, `declare/tape_schedule.rs`, finds this one).
#[test]
fn the_declarations_here_are_their_declared_twins() {
    let source = include_str!("events_group_forced.rs");
    ep_tests::twins::regular_twin(source, "SphereWithAttitude", &SphereWithAttitude { i: 1.3 });
    ep_tests::twins::regular_twin(source, "DampedSphere", &DampedSphere { i: 1.3, k: 0.2 });
}
