//! Systems with inputs and time in their forces (`input = [..]`, `t`): the generated
//! `ControlSystem` against independent references.
//!
//! - `jacobian`, `input_jacobian` and `param_jacobian` at `(t, x, u)` against central
//!   differences of the generated `rhs`, for a heavy top whose inertia has a product term (a
//!   velocity solved at run time) and whose force mixes inputs, state and time; `power` against
//!   `<f, xi>` written out here;
//! - a symmetric spacecraft with the axial torque `tau(t) = c cos(w t)` (no inputs, `U = 0`):
//!   `c3 dw3/dt = c cos(w t)` gives `w3(t) = w3(0) + c/(c3 w) sin(w t)`, and the transverse
//!   `z = w1 + i w2` obeys `a dz/dt = -i (a - c3) w3 z`, so
//!   `z(t) = z(0) exp(-i (a - c3)/a ∫_0^t w3)`, `∫_0^t w3 = w3(0) t + c/(c3 w²) (1 - cos(w t))`;
//! - the damping law `u = -k w` through three torque inputs against the `force = [-k w1, ..]`
//!   spacecraft of `forces_closed_forms.rs` (an independent path: there the damping is
//!   part of the declared force, here the law is applied by `ClosedLoop`), with the exact
//!   closed-loop Jacobian (`LinearFeedback`) and without one (a closure).

use ep_core::control::{ClosedLoop, LinearFeedback, NoInput};
use ep_core::prelude::*;
use ep_tests::differences::central_column;
// The damped spacecraft (damping and an axial torque as a declared force), as the
// library ships it.
use ep_systems::DampedSpacecraft;

#[euler_poincare(
    algebra = so3,
    velocity = [w1, w2, w3],
    momentum = [p1, p2, p3],
    advected(gamma = [g1, g2, g3], rep = vector),
    input = [u1, u2],
    lagrangian = 0.5 * (i1 * w1 * w1 + i2 * w2 * w2 + i3 * w3 * w3) + e * w1 * w2
        - mg * g3,
    force = [u1 * g2 - k * w1, u2 * w3 * (om * t).cos(), u1 * u2 * p3 + t * g1],
    conserved(gravity_norm = g1 * g1 + g2 * g2 + g3 * g3),
)]
#[derive(Clone, Copy)]
struct DrivenTop {
    i1: f64,
    i2: f64,
    i3: f64,
    e: f64,
    mg: f64,
    k: f64,
    om: f64,
}

#[euler_poincare(
    algebra = so3,
    velocity = [w1, w2, w3],
    momentum = [p1, p2, p3],
    lagrangian = 0.5 * (a * (w1 * w1 + w2 * w2) + c3 * w3 * w3),
    force = [0, 0, c * (om * t).cos()],
)]
struct OscillatingTorque {
    a: f64,
    c3: f64,
    c: f64,
    om: f64,
}

/// The same body with three torque inputs and the axial torque `tau` kept as a field.
#[euler_poincare(
    algebra = so3,
    velocity = [w1, w2, w3],
    momentum = [p1, p2, p3],
    input = [u1, u2, u3],
    lagrangian = 0.5 * (a * (w1 * w1 + w2 * w2) + c * w3 * w3),
    force = [u1, u2, tau + u3],
)]
struct ThrustedSpacecraft {
    a: f64,
    c: f64,
    tau: f64,
}

fn top() -> DrivenTop {
    DrivenTop {
        i1: 1.3,
        i2: 1.9,
        i3: 2.6,
        e: 0.4,
        mg: 0.8,
        k: 0.2,
        om: 1.7,
    }
}

#[test]
fn jacobians_in_state_input_and_parameters_match_central_differences() {
    let sys = top();
    let (t, u) = (0.7, SVector::<f64, 2>::new(0.6, -1.1));
    let x = SVector::<f64, 6>::new(0.3, -0.5, 0.8, 0.2, -0.6, 0.7);
    let jac = sys.jacobian(t, &x, &u);
    for k in 0..6 {
        let fd = central_column(|y| sys.rhs(t, y, &u), &x, k, 1e-6);
        assert!((jac.column(k) - fd).amax() < 1e-8, "df/dx column {k}");
    }
    let b = sys.input_jacobian(t, &x, &u);
    for k in 0..2 {
        let fd = central_column(|v| sys.rhs(t, &x, v), &u, k, 1e-6);
        assert!((b.column(k) - fd).amax() < 1e-8, "df/du column {k}");
        assert!(b.column(k).amax() > 0.1, "the input moves the state");
    }
    let dp = sys.param_jacobian(t, &x, &u);
    let p = SVector::<f64, 7>::from([sys.i1, sys.i2, sys.i3, sys.e, sys.mg, sys.k, sys.om]);
    let build = |q: &SVector<f64, 7>| DrivenTop {
        i1: q[0],
        i2: q[1],
        i3: q[2],
        e: q[3],
        mg: q[4],
        k: q[5],
        om: q[6],
    };
    for k in 0..7 {
        let fd = central_column(|q| build(q).rhs(t, &x, &u), &p, k, 1e-6);
        assert!((dp.column(k) - fd).amax() < 1e-8, "df/dp column {k}");
    }
    // The force's time dependence: d rhs/dt against differences in t.
    let h = 1e-6;
    let dt = (sys.rhs(t + h, &x, &u) - sys.rhs(t - h, &x, &u)) / (2.0 * h);
    assert!(dt.amax() > 0.1, "the force reads t");
    // The power <f, xi>, with f written out here and xi from the generated velocity.
    let w = sys.velocity(&x);
    let f = [
        u[0] * x[4] - sys.k * w[0],
        u[1] * w[2] * (sys.om * t).cos(),
        u[0] * u[1] * x[2] + t * x[3],
    ];
    let power: f64 = f.iter().zip(&w).map(|(a, b)| a * b).sum();
    assert!((sys.power(t, &x, &u) - power).abs() < 1e-14);
    assert_eq!(sys.input_names(), ["u1", "u2"]);
    assert_eq!(sys.conserved_names(), ["gravity_norm"]);
}

#[test]
fn invariants_hold_along_the_forced_flow_for_any_input() {
    let sys = top();
    let x0 = SVector::<f64, 6>::new(0.3, -0.5, 0.8, 0.0, 0.6, 0.8);
    let law = |t: f64, x: &SVector<f64, 6>| SVector::<f64, 2>::new((3.0 * t).sin(), x[0] * x[5]);
    let closed = ClosedLoop::new(&sys, law);
    let traj = Simulation::new(&closed, x0)
        .method(Method::Gauss6)
        .dt(0.01)
        .t_end(3.0)
        .run()
        .unwrap();
    let c0 = sys.conserved(&x0)[0];
    for x in traj.states() {
        assert!((sys.conserved(x)[0] - c0).abs() < 1e-12);
    }
    assert!((traj.last() - x0).amax() > 0.1, "the state moved");
}

#[test]
fn oscillating_axial_torque_matches_its_closed_form() {
    let sys = OscillatingTorque {
        a: 2.0,
        c3: 1.2,
        c: 0.7,
        om: 1.9,
    };
    let w0 = [0.3, -0.4, 0.9];
    let x0 = SVector::<f64, 3>::new(sys.a * w0[0], sys.a * w0[1], sys.c3 * w0[2]);
    let t_end = 6.0;
    let w3 = w0[2] + sys.c / (sys.c3 * sys.om) * (sys.om * t_end).sin();
    let integral =
        w0[2] * t_end + sys.c / (sys.c3 * sys.om * sys.om) * (1.0 - (sys.om * t_end).cos());
    let phase = -(sys.a - sys.c3) / sys.a * integral;
    let (z1, z2) = (
        w0[0] * phase.cos() - w0[1] * phase.sin(),
        w0[0] * phase.sin() + w0[1] * phase.cos(),
    );
    let expected = SVector::<f64, 3>::new(sys.a * z1, sys.a * z2, sys.c3 * w3);
    let closed = ClosedLoop::new(&sys, NoInput);
    for method in [Method::Gauss6, Method::Gauss4, Method::Rk4, Method::Dop853] {
        let traj = Simulation::new(&closed, x0)
            .method(method)
            .dt(0.005)
            .tolerance(1e-12, 1e-14)
            .t_end(t_end)
            .run()
            .unwrap();
        let err = (traj.last() - expected).amax();
        assert!(err < 1e-9, "{method}: |x(T) - closed form| = {err:e}");
    }
}

#[test]
fn damping_through_an_input_equals_the_damping_force() {
    let (a, c, k, tau) = (2.0, 1.3, 0.15, 0.4);
    let forced = DampedSpacecraft { a, c, k, tau };
    let thrusted = ThrustedSpacecraft { a, c, tau };
    // u = -k w = -k (p1/a, p2/a, p3/c): linear in the state.
    let gain = SMatrix::<f64, 3, 3>::from_diagonal(&SVector::<f64, 3>::new(k / a, k / a, k / c));
    let exact = ClosedLoop::new(&thrusted, LinearFeedback::new(gain));
    let closure = ClosedLoop::new(&thrusted, move |_t: f64, x: &SVector<f64, 3>| -gain * x);
    let x0 = SVector::<f64, 3>::new(0.6, -0.3, 0.5);
    let jx = forced.jacobian(&x0);
    let jc = exact.exact_jacobian(0.0, &x0).unwrap();
    assert!(
        (jx - jc).amax() < 1e-15,
        "closed-loop Jacobian {jc} vs {jx}"
    );
    assert!(closure.exact_jacobian(0.0, &x0).is_none());
    for method in [Method::Gauss6, Method::Rk4, Method::Dop853] {
        let run = |field: &dyn VectorField<3>| {
            Simulation::new(field, x0)
                .method(method)
                .dt(0.01)
                .tolerance(1e-12, 1e-14)
                .t_end(8.0)
                .run()
                .unwrap()
        };
        let reference = run(&forced);
        for (what, field) in [
            ("LinearFeedback", &exact as &dyn VectorField<3>),
            ("closure", &closure),
        ] {
            let traj = run(field);
            if method.is_adaptive() {
                // The adaptive controller reads error estimates at round-off level, so the two
                // paths may take slightly different steps: compare the end states.
                let diff = (traj.last() - reference.last()).amax();
                assert!(
                    diff < 1e-10,
                    "{method}, {what}: end states differ by {diff:e}"
                );
                continue;
            }
            assert_eq!(traj.len(), reference.len());
            let diff = traj
                .states()
                .iter()
                .zip(reference.states())
                .map(|(p, q)| (p - q).amax())
                .fold(0.0, f64::max);
            assert!(diff < 1e-12, "{method}, {what}: max difference {diff:e}");
        }
        // And the energy falls at the power the closed loop reports.
        let last = reference.last();
        assert!((exact.power(8.0, last) - forced.power(last)).abs() < 1e-14);
    }
}

/// `run_with_closed_loop_param_sensitivity` against the closed form (`p3(T) = c3 w3(0) +
/// (c / w) sin(w T)`, so `dp3/dc = sin(w T) / w`) and against central differences of whole
/// closed-loop runs in `tau` under damping feedback.
#[test]
fn closed_loop_parameter_sensitivities_match_closed_form_and_differences() {
    let sys = OscillatingTorque {
        a: 2.0,
        c3: 1.2,
        c: 0.7,
        om: 1.9,
    };
    let x0 = SVector::<f64, 3>::new(0.6, -0.8, 1.08);
    let t_end = 3.0;
    let run = Simulation::new(&ClosedLoop::new(&sys, NoInput), x0)
        .method(Method::Gauss6)
        .dt(0.01)
        .t_end(t_end)
        .run_with_closed_loop_param_sensitivity::<4>()
        .unwrap();
    let expected = (sys.om * t_end).sin() / sys.om;
    assert!(
        (run.dx_dp[(2, 2)] - expected).abs() < 1e-11,
        "{}",
        run.dx_dp
    );

    let (a, c, k) = (2.0, 1.3, 0.15);
    let gain = SMatrix::<f64, 3, 3>::from_diagonal(&SVector::<f64, 3>::new(k / a, k / a, k / c));
    let end = |tau: f64| {
        let craft = ThrustedSpacecraft { a, c, tau };
        *Simulation::new(&ClosedLoop::new(&craft, LinearFeedback::new(gain)), x0)
            .method(Method::Gauss6)
            .dt(0.01)
            .t_end(t_end)
            .run()
            .unwrap()
            .last()
    };
    let craft = ThrustedSpacecraft { a, c, tau: 0.4 };
    let sens = Simulation::new(&ClosedLoop::new(&craft, LinearFeedback::new(gain)), x0)
        .method(Method::Gauss6)
        .dt(0.01)
        .t_end(t_end)
        .run_with_closed_loop_param_sensitivity::<3>()
        .unwrap();
    let h = 1e-5;
    let fd = (end(0.4 + h) - end(0.4 - h)) / (2.0 * h);
    let column = sens.dx_dp.column(2);
    assert!((column - fd).amax() < 1e-8, "{column} vs {fd}");
    assert!(fd.amax() > 0.1);
}

/// Each declaration above is refused at run time, with the message saying why (`ep_tests::twins`;
/// the twin check of every declaration in the workspace, `declare/tape_schedule.rs`, finds
/// this one).
#[test]
fn the_controlled_declarations_here_are_refused_at_run_time() {
    // The run-time path evaluates autonomous systems only: a force reading inputs or `t` is a
    // ControlSystem, which only a struct's generated impl provides.
    let source = include_str!("controls.rs");
    ep_tests::twins::refused_twin(source, "DrivenTop", "ControlSystem");
    ep_tests::twins::refused_twin(source, "OscillatingTorque", "ControlSystem");
    ep_tests::twins::refused_twin(source, "ThrustedSpacecraft", "ControlSystem");
}
