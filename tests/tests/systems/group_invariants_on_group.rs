//! Invariants that hold only on the group: their time derivative is not identically zero in
//! the entries of g, and the macro proves them modulo `g^T eta g = eta` (Cayley parametrization
//! of every component of O(eta), `derive/on_group.rs`). Checked here numerically both ways:
//! conserved along runs that start on the group, not conserved along runs that start off it
//! (so the relation was needed and the proof was not vacuous).

use ep_core::groups::{lorentz, so3};
use ep_core::nalgebra::{Matrix3, Matrix4, SVector, Vector3};
use ep_core::prelude::*;

/// A free asymmetric body with R in the state; the squared norm of R's first column is 1 on
/// SO(3) (and O(3)) but not conserved for a general matrix, unlike the rows' norms.
#[euler_poincare(
    algebra = so3,
    group = [r11, r12, r13, r21, r22, r23, r31, r32, r33],
    velocity = [w1, w2, w3],
    momentum = [p1, p2, p3],
    lagrangian = 0.5 * (i1 * w1 * w1 + i2 * w2 * w2 + i3 * w3 * w3) - k * r33 * r33,
    conserved(
        column_norm = r11 * r11 + r21 * r21 + r31 * r31,
        column_product = r11 * r12 + r21 * r22 + r31 * r32,
    ),
)]
struct BodyWithColumns {
    i1: f64,
    i2: f64,
    i3: f64,
    k: f64,
}

/// A "Lorentz top" on so(3,1) with Lambda in the state: the Minkowski norm of Lambda's first
/// column is conserved on O(3,1) only.
#[euler_poincare(
    algebra = so31,
    group = [l00, l01, l02, l03, l10, l11, l12, l13, l20, l21, l22, l23, l30, l31, l32, l33],
    velocity = [w1, w2, w3, b1, b2, b3],
    momentum = [j1, j2, j3, k1, k2, k3],
    lagrangian = 0.5 * (w1 * w1 + 2 * w2 * w2 + 3 * w3 * w3 + b1 * b1 + b2 * b2 + b3 * b3)
        - c * l00,
    conserved(column_norm = l00 * l00 - l10 * l10 - l20 * l20 - l30 * l30),
)]
struct LorentzTop {
    c: f64,
}

fn with_rotation(pi: [f64; 3], r: &Matrix3<f64>) -> SVector<f64, 12> {
    let mut x = SVector::<f64, 12>::zeros();
    for i in 0..3 {
        x[i] = pi[i];
    }
    for a in 0..3 {
        for b in 0..3 {
            x[3 + 3 * a + b] = r[(a, b)];
        }
    }
    x
}

/// The largest change of each invariant along a Gauss6 run from `x0`.
fn drift<S: LiePoisson<N>, const N: usize>(s: &S, x0: SVector<f64, N>) -> Vec<f64> {
    let traj = Simulation::new(s, x0)
        .method(Method::Gauss6)
        .dt(0.01)
        .t_end(10.0)
        .run()
        .unwrap();
    let c0 = s.conserved(&x0);
    let mut worst = vec![0.0f64; c0.len()];
    for x in traj.states() {
        for (k, c) in s.conserved(x).iter().enumerate() {
            worst[k] = worst[k].max((c - c0[k]).abs());
        }
    }
    worst
}

#[test]
fn column_invariants_hold_on_so3_and_fail_off_it() {
    let body = BodyWithColumns {
        i1: 1.0,
        i2: 2.0,
        i3: 3.0,
        k: 0.7,
    };
    let on = with_rotation([0.3, 1.0, -0.5], &so3::exp(&Vector3::new(0.4, -0.9, 1.3)));
    // -R is in O(3) but not SO(3): the other component.
    let reflected = with_rotation(
        [0.3, 1.0, -0.5],
        &(-so3::exp(&Vector3::new(1.1, 0.2, -0.6))),
    );
    for x0 in [on, reflected] {
        let d = drift(&body, x0);
        println!("on the group: drift {d:?}");
        assert!(d.iter().all(|&v| v < 1e-12), "{d:?}");
    }
    let off = with_rotation(
        [0.3, 1.0, -0.5],
        &Matrix3::new(1.0, 0.2, 0.0, 0.1, 0.9, 0.3, 0.0, -0.2, 1.1),
    );
    let d = drift(&body, off);
    println!("off the group: drift {d:?}");
    assert!(d.iter().all(|&v| v > 1e-3), "{d:?}");
}

#[test]
fn lorentz_column_norm_holds_on_the_lorentz_group_and_fails_off_it() {
    let top = LorentzTop { c: 0.4 };
    let state = |lambda: &Matrix4<f64>| {
        let mut x = SVector::<f64, 22>::zeros();
        let mu = [0.2, -0.4, 0.6, 0.1, 0.3, -0.2];
        for i in 0..6 {
            x[i] = mu[i];
        }
        for a in 0..4 {
            for b in 0..4 {
                x[6 + 4 * a + b] = lambda[(a, b)];
            }
        }
        x
    };
    let xi = SVector::<f64, 6>::from([0.3, -0.2, 0.5, 0.4, -0.1, 0.2]);
    let on = lorentz::exp(&xi).unwrap();
    let d = drift(&top, state(&on));
    println!("on the Lorentz group: drift {d:?}");
    assert!(d[0] < 1e-11, "{d:?}");
    let mut off = on;
    off[(1, 0)] += 0.3;
    let d = drift(&top, state(&off));
    println!("off the group: drift {d:?}");
    assert!(d[0] > 1e-3, "{d:?}");
}

/// Each declaration above, declared at run time from its own text, computes what its generated
/// code computes, bit for bit, with the same metadata (`ep_tests::twins`; the twin check of
/// every declaration in the workspace, `declare/tape_schedule.rs`, finds this one).
#[test]
fn the_declarations_here_are_their_declared_twins() {
    let source = include_str!("group_invariants_on_group.rs");
    let body = BodyWithColumns {
        i1: 1.0,
        i2: 1.7,
        i3: 2.3,
        k: 0.4,
    };
    ep_tests::twins::regular_twin(source, "BodyWithColumns", &body);
    ep_tests::twins::regular_twin(source, "LorentzTop", &LorentzTop { c: 0.7 });
}
