//! Forced systems (`force = [..]`, Lagrange–d'Alembert) against closed forms derived by hand:
//!
//! - a spherical body with linear damping: `Pi × Omega = 0`, so `dPi/dt = -k Pi / i` and
//!   `Pi(t) = Pi(0) e^{-k t / i}`;
//! - a symmetric spacecraft (`I = (a, a, c)`) with damping `k` and a constant axial torque `tau`:
//!   `c dw3/dt = tau - k w3`, so `w3(t) = tau/k + (w3(0) - tau/k) e^{-k t / c}`; the transverse
//!   `z = w1 + i w2` obeys `a dz/dt = -k z - i (a - c) w3 z`, so
//!   `z(t) = z(0) e^{-k t / a} e^{-i (a - c)/a ∫_0^t w3}` with
//!   `∫_0^t w3 = (tau/k) t + (w3(0) - tau/k) (c/k) (1 - e^{-k t / c})`;
//! - a heavy top with pivot friction `f = -k Omega`: `dE/dt = <f, Omega> = -k |Omega|^2`, checked
//!   as `E(T) - E(0)` against the integral of `-k |Omega|^2` (composite Simpson over the run),
//!   with `Omega` from the generated velocity and the power written out here.

use ep_core::prelude::*;
// The damped spacecraft (damping and an axial torque as a declared force), as the
// library ships it.
use ep_systems::DampedSpacecraft;

#[euler_poincare(
    algebra = so3,
    velocity = [w1, w2, w3],
    momentum = [p1, p2, p3],
    lagrangian = 0.5 * i * (w1 * w1 + w2 * w2 + w3 * w3),
    force = [-k * w1, -k * w2, -k * w3],
)]
struct DampedSphere {
    i: f64,
    k: f64,
}

#[euler_poincare(
    algebra = so3,
    velocity = [w1, w2, w3],
    momentum = [p1, p2, p3],
    advected(gamma = [g1, g2, g3], rep = vector),
    lagrangian = 0.5 * (i1 * w1 * w1 + i2 * w2 * w2 + i3 * w3 * w3)
        - mg * (chi1 * g1 + chi2 * g2 + chi3 * g3),
    force = [-k * w1, -k * w2, -k * w3],
    conserved(gravity_norm = g1 * g1 + g2 * g2 + g3 * g3),
)]
struct FrictionTop {
    i1: f64,
    i2: f64,
    i3: f64,
    mg: f64,
    chi1: f64,
    chi2: f64,
    chi3: f64,
    k: f64,
}

#[test]
fn damped_sphere_decays_exponentially() {
    let body = DampedSphere { i: 2.0, k: 0.3 };
    let x0 = SVector::<f64, 3>::new(0.4, -0.7, 1.1);
    let t_end = 5.0;
    let expected = x0 * (-body.k * t_end / body.i).exp();
    for method in [Method::Gauss6, Method::Gauss4, Method::Rk4, Method::Dop853] {
        let traj = Simulation::new(&body, x0)
            .method(method)
            .dt(0.01)
            .tolerance(1e-12, 1e-14)
            .t_end(t_end)
            .run()
            .unwrap();
        let err = (traj.last() - expected).amax();
        assert!(err < 1e-11, "{method}: |Pi(T) - closed form| = {err:e}");
    }
    // The power is -k |Omega|^2 and the energy falls at twice the decay rate.
    let w = x0 / body.i;
    assert!((body.power(&x0) + body.k * w.norm_squared()).abs() < 1e-15);
}

#[test]
fn spacecraft_spins_up_and_its_transverse_rate_turns_and_decays() {
    let sc = DampedSpacecraft {
        a: 2.0,
        c: 1.2,
        k: 0.25,
        tau: 0.4,
    };
    let w0 = [0.6, -0.3, 0.1];
    let x0 = SVector::<f64, 3>::new(sc.a * w0[0], sc.a * w0[1], sc.c * w0[2]);
    let t_end = 8.0;
    let traj = Simulation::new(&sc, x0)
        .method(Method::Gauss6)
        .dt(0.005)
        .t_end(t_end)
        .record_every(200)
        .run()
        .unwrap();
    let w3_inf = sc.tau / sc.k;
    for (&t, x) in traj.times().iter().zip(traj.states()) {
        let decay3 = (-sc.k * t / sc.c).exp();
        let w3 = w3_inf + (w0[2] - w3_inf) * decay3;
        let turned = w3_inf * t + (w0[2] - w3_inf) * (sc.c / sc.k) * (1.0 - decay3);
        let angle = -(sc.a - sc.c) / sc.a * turned;
        let shrink = (-sc.k * t / sc.a).exp();
        let (cos, sin) = (angle.cos(), angle.sin());
        let w1 = shrink * (w0[0] * cos - w0[1] * sin);
        let w2 = shrink * (w0[0] * sin + w0[1] * cos);
        let got = [x[0] / sc.a, x[1] / sc.a, x[2] / sc.c];
        for (g, e) in got.iter().zip([w1, w2, w3]) {
            assert!(
                (g - e).abs() < 1e-11,
                "t = {t}: {got:?} vs ({w1}, {w2}, {w3})"
            );
        }
    }
    // The spin-up is real: w3 went from 0.1 towards tau/k = 1.6.
    assert!(traj.last()[2] / sc.c > 1.0);
}

#[test]
fn friction_top_loses_energy_at_the_derived_power() {
    let top = FrictionTop {
        i1: 1.0,
        i2: 1.5,
        i3: 2.5,
        mg: 1.0,
        chi1: 0.1,
        chi2: 0.2,
        chi3: 0.9,
        k: 0.2,
    };
    let x0 = SVector::<f64, 6>::new(0.5, -0.4, 1.2, 0.1, 0.3, (1.0f64 - 0.1).sqrt());
    let (dt, t_end) = (0.002, 4.0);
    let traj = Simulation::new(&top, x0)
        .method(Method::Gauss6)
        .dt(dt)
        .t_end(t_end)
        .run()
        .unwrap();
    // The power written out here: -k |Omega|^2 with Omega = (p1/i1, p2/i2, p3/i3).
    let power = |x: &SVector<f64, 6>| {
        let w = [x[0] / top.i1, x[1] / top.i2, x[2] / top.i3];
        -top.k * (w[0] * w[0] + w[1] * w[1] + w[2] * w[2])
    };
    let states = traj.states();
    assert_eq!(states.len() % 2, 1, "Simpson needs an even number of steps");
    let mut integral = 0.0;
    for pair in 0..states.len() / 2 {
        let (a, m, b) = (
            &states[2 * pair],
            &states[2 * pair + 1],
            &states[2 * pair + 2],
        );
        integral += dt / 3.0 * (power(a) + 4.0 * power(m) + power(b));
        assert!((top.power(m) - power(m)).abs() < 1e-14);
    }
    let drop = top.energy(traj.last()) - top.energy(&x0);
    assert!(drop < -0.1, "friction must remove energy: {drop}");
    assert!(
        (drop - integral).abs() < 1e-10,
        "E(T) - E(0) = {drop} but the integrated power is {integral}"
    );
    // |gamma|^2 is still proved and kept along the forced flow.
    let c0 = top.conserved(&x0)[0];
    assert!((top.conserved(traj.last())[0] - c0).abs() < 1e-13);
}

/// Each declaration above, declared at run time from its own text, computes what its generated
/// code computes, bit for bit, with the same metadata (`ep_tests::twins`; the twin check of
/// every declaration in the workspace, `declare/tape_schedule.rs`, finds this one).
#[test]
fn the_declarations_here_are_their_declared_twins() {
    let source = include_str!("forces_closed_forms.rs");
    ep_tests::twins::regular_twin(source, "DampedSphere", &DampedSphere { i: 1.3, k: 0.2 });
    let top = FrictionTop {
        i1: 1.0,
        i2: 1.5,
        i3: 2.5,
        mg: 0.7,
        chi1: 0.1,
        chi2: 0.2,
        chi3: 0.9,
        k: 0.3,
    };
    ep_tests::twins::regular_twin(source, "FrictionTop", &top);
}
