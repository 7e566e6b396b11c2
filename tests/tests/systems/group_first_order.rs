//! `group = [..]` on the first-order path: a spin in a magnetic field written through the
//! attitude R, `l = s w3 + gamma s B.(R e3)` (the spin's rest-frame angular momentum `s` about
//! the body 3-axis, the magnetic energy `-gamma s B.n` of its direction `n = R e3`).
//!
//! The derived constraint is `e3 x (Omega + gamma R^T B) = 0` (torque `gamma s e3 x R^T B`), with
//! the spin phase `w3` as its gauge, so `dn/dt = R (Omega x e3) = gamma n x B`: Larmor precession
//! about B at the rate `gamma |B|`, here checked against that closed form (Rodrigues' rotation of
//! n0 by the angle `-gamma |B| t` about B), for every method of ep-core that takes a first-order
//! flow. The exact Jacobian is checked against central differences of the flow's own
//! derivative (independent of the symbolic derivatives), and Gauss6 keeps `R R^T = 1` to
//! round-off (quadratic first integral of `dR/dt = R hat(Omega)`).

use ep_core::nalgebra::{Matrix3, SVector, Vector3};
use ep_core::prelude::*;
use ep_core::{first_order, FirstOrderFlow};

/// A spin of magnitude `s` and gyromagnetic ratio `gamma` in the uniform field `(b1, b2, b3)`.
#[euler_poincare(
    algebra = so3,
    group = [r11, r12, r13, r21, r22, r23, r31, r32, r33],
    velocity = [w1, w2, w3],
    momentum = [p1, p2, p3],
    lagrangian = s * w3 + gamma * s * (b1 * r13 + b2 * r23 + b3 * r33),
    gauge(w3 = 0),
)]
struct SpinInField {
    s: f64,
    gamma: f64,
    b1: f64,
    b2: f64,
    b3: f64,
}

const SPIN: SpinInField = SpinInField {
    s: 0.7,
    gamma: 1.3,
    b1: 0.2,
    b2: -0.5,
    b3: 0.9,
};

fn field() -> Vector3<f64> {
    Vector3::new(SPIN.b1, SPIN.b2, SPIN.b3)
}

/// Rodrigues' rotation by `angle` about the unit vector `u` (closed form, not ep's exp).
fn rotation(u: Vector3<f64>, angle: f64) -> Matrix3<f64> {
    let k = Matrix3::new(0.0, -u[2], u[1], u[2], 0.0, -u[0], -u[1], u[0], 0.0);
    Matrix3::identity() + k * angle.sin() + k * k * (1.0 - angle.cos())
}

fn initial_attitude() -> Matrix3<f64> {
    rotation(Vector3::new(0.3, 0.8, -0.5).normalize(), 1.1)
}

fn state(r: &Matrix3<f64>) -> SVector<f64, 9> {
    SVector::<f64, 9>::from_fn(|i, _| r[(i / 3, i % 3)])
}

fn attitude(x: &SVector<f64, 9>) -> Matrix3<f64> {
    Matrix3::from_fn(|a, c| x[3 * a + c])
}

/// The spin direction `n(t)` in closed form: `dn/dt = gamma n x B = (-gamma B) x n`.
fn larmor(t: f64) -> Vector3<f64> {
    let b = field();
    let n0 = initial_attitude().column(2).into_owned();
    rotation(b.normalize(), -SPIN.gamma * b.norm() * t) * n0
}

type Flow<'a> = FirstOrderFlow<'a, SpinInField, 9, 3, 0, 9>;

#[test]
fn the_constraint_has_the_spin_phase_as_its_kernel() {
    let x0 = state(&initial_attitude());
    assert_eq!(first_order::kernel_dimension(&SPIN, &x0), 1);
    let flow = Flow::new(&SPIN).unwrap();
    let xi = flow.velocity(&x0).unwrap();
    // Omega's part across e3 is -gamma R^T B's (closed form above).
    let body_field = initial_attitude().transpose() * field();
    let expected = [
        -SPIN.gamma * body_field[0],
        -SPIN.gamma * body_field[1],
        0.0,
    ];
    for i in 0..3 {
        assert!(
            (xi[i] - expected[i]).abs() < 1e-14,
            "{xi:?} vs {expected:?}"
        );
    }
}

/// The first-order state is the configuration alone, so the system's metadata names the group
/// entries and no momenta (the regular path's state starts with them).
#[test]
fn the_state_names_are_the_group_entries() {
    let info = ep_core::FirstOrder::info(&SPIN);
    let names = [
        "r11", "r12", "r13", "r21", "r22", "r23", "r31", "r32", "r33",
    ];
    assert_eq!(info.state, names);
    assert_eq!(info.group, names);
}

#[test]
fn a_flow_with_a_group_matrix_beside_the_configuration_is_refused() {
    let err = FirstOrderFlow::<'_, SpinInField, 9, 3, 3, 18>::new(&SPIN)
        .err()
        .expect("G = 3 duplicates g");
    assert!(err.to_string().contains("G = 0"), "{err}");
}

#[test]
fn every_first_order_method_follows_larmor_precession() {
    let flow = Flow::new(&SPIN).unwrap();
    let t_end = 20.0; // about 3.6 precession periods
    for method in Method::ALL {
        let run = Simulation::new(&flow, state(&initial_attitude()))
            .method(method)
            .dt(0.01)
            .tolerance(1e-11, 1e-13)
            .t_end(t_end)
            .run();
        if method.steps_on_coadjoint_orbit() {
            // Rkmk4 and the Lie–Poisson variational method step Lie–Poisson systems only.
            assert!(run.is_err(), "{method:?} should refuse a first-order flow");
            continue;
        }
        let traj = run.unwrap();
        let n = attitude(traj.last()).column(2).into_owned();
        let err = (n - larmor(traj.last_time())).amax();
        // The midpoint rule's phase error is about w^3 h^2 t / 12 = 4e-4 (w = gamma |B|).
        let bound = if method == Method::ImplicitMidpoint {
            5e-4
        } else {
            1e-8
        };
        assert!(err < bound, "{method:?}: |n - n_Larmor| = {err:e}");
    }
}

#[test]
fn gauss6_keeps_the_attitude_on_the_group() {
    let flow = Flow::new(&SPIN).unwrap();
    let traj = Simulation::new(&flow, state(&initial_attitude()))
        .method(Method::Gauss6)
        .dt(0.05)
        .t_end(100.0)
        .run()
        .unwrap();
    let worst = traj
        .states()
        .iter()
        .map(|x| {
            let r = attitude(x);
            (r * r.transpose() - Matrix3::identity()).amax()
        })
        .fold(0.0, f64::max);
    assert!(worst < 1e-12, "R R^T - 1 up to {worst:e}");
}

#[test]
fn exact_jacobian_matches_central_differences() {
    let flow = Flow::new(&SPIN).unwrap();
    let x = state(&initial_attitude());
    let exact = flow.exact_jacobian(0.0, &x).expect("generated partials");
    let reference = ep_tests::differences::central_jacobian(&flow, &x, 1e-5);
    let err = (exact - reference).amax() / reference.amax();
    assert!(err < 1e-9, "relative error {err:e}");
}

/// Each declaration above, declared at run time from its own text, computes what its generated
/// code computes, bit for bit, with the same metadata (`ep_tests::twins`; the twin check of
/// every declaration in the workspace, `declare/tape_schedule.rs`, finds this one).
#[test]
fn the_declaration_here_is_its_declared_twin() {
    let params = [
        ("s", SPIN.s),
        ("gamma", SPIN.gamma),
        ("b1", SPIN.b1),
        ("b2", SPIN.b2),
        ("b3", SPIN.b3),
    ];
    ep_tests::twins::first_order_twin::<_, 9, 3>(
        include_str!("group_first_order.rs"),
        "SpinInField",
        &params,
        &SPIN,
    );
}
