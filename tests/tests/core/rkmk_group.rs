//! `Method::Rkmk4` on systems that carry their group element (`group = [..]`), whose
//! Lagrangian depends on it: g moves by right multiplication with an exact exponential, so it
//! stays on the group to round-off with this explicit method, where RK4 drifts off it.
//!
//! References: the group relations themselves (`R R^T = 1`, `L^T eta L = eta`, the affine last
//! row of SE(3)); the semidirect-product heavy top (`ep_systems::HeavyTop`, an independent
//! derivation with `Gamma` advected) integrated by Dop853 at `rtol = 1e-13`, against which the
//! observed order must be 4.

use ep_core::nalgebra::{Matrix3, Matrix4};
use ep_core::prelude::*;
use ep_systems::{HeavyTop, HeavyTopInSpace};

/// A "Lorentz top": so(3,1) with Lambda in the state and a potential in `Lambda_00`.
#[euler_poincare(
    algebra = so31,
    group = [l00, l01, l02, l03, l10, l11, l12, l13, l20, l21, l22, l23, l30, l31, l32, l33],
    velocity = [w1, w2, w3, b1, b2, b3],
    momentum = [j1, j2, j3, k1, k2, k3],
    lagrangian = 0.5 * (w1 * w1 + 2 * w2 * w2 + 3 * w3 * w3 + b1 * b1 + b2 * b2 + b3 * b3)
        - c * l00,
)]
struct LorentzTop {
    c: f64,
}

/// A rigid body in a fluid with its pose in SE(3) (top three rows of the affine matrix) and a
/// potential in the height of its centre, z = g_24.
#[euler_poincare(
    algebra = se3,
    group = [g11, g12, g13, g14, g21, g22, g23, g24, g31, g32, g33, g34],
    velocity = [w1, w2, w3, v1, v2, v3],
    momentum = [p1, p2, p3, q1, q2, q3],
    lagrangian = 0.5 * (w1 * w1 + 2 * w2 * w2 + 3 * w3 * w3 + v1 * v1 + v2 * v2 + 2 * v3 * v3)
        - k * g34 * g34 - c * g31,
)]
struct PosedBody {
    k: f64,
    c: f64,
}

fn top() -> (HeavyTop, HeavyTopInSpace) {
    let p = HeavyTop {
        i1: 1.0,
        i2: 1.5,
        i3: 2.5,
        m: 1.0,
        g: 1.0,
        chi1: 0.1,
        chi2: 0.2,
        chi3: 0.9,
    };
    let q = HeavyTopInSpace {
        i1: p.i1,
        i2: p.i2,
        i3: p.i3,
        m: p.m,
        g: p.g,
        chi1: p.chi1,
        chi2: p.chi2,
        chi3: p.chi3,
    };
    (p, q)
}

/// Pi and R(0) = a rotation about e1 by 0.3, row by row.
fn top_state() -> SVector<f64, 12> {
    let (s, c) = 0.3f64.sin_cos();
    SVector::<f64, 12>::from_column_slice(&[0.4, -0.3, 2.0, 1.0, 0.0, 0.0, 0.0, c, -s, 0.0, s, c])
}

fn rotation_defect(x: &SVector<f64, 12>) -> f64 {
    let r = Matrix3::from_row_slice(&x.as_slice()[3..12]);
    (r * r.transpose() - Matrix3::identity()).amax()
}

fn max_over<const N: usize>(traj: &Trajectory<N>, f: impl Fn(&SVector<f64, N>) -> f64) -> f64 {
    traj.states().iter().map(f).fold(0.0, f64::max)
}

#[test]
fn the_heavy_top_through_r_stays_on_so3_where_rk4_drifts() {
    let (_, body) = top();
    let run = |method| {
        Simulation::new(&body, top_state())
            .method(method)
            .dt(0.05)
            .t_end(200.0)
            .run()
            .unwrap()
    };
    let rkmk = max_over(&run(Method::Rkmk4), rotation_defect);
    let rk4 = max_over(&run(Method::Rk4), rotation_defect);
    assert!(rkmk < 1e-13, "rkmk4: |R R^T - 1| = {rkmk:e}");
    assert!(rk4 > 1e-7, "rk4 should drift off SO(3): {rk4:e}");
}

#[test]
fn rkmk4_on_the_group_has_order_four_against_the_semidirect_top() {
    let (advected, body) = top();
    let x0 = top_state();
    // Gamma = R's third row.
    let y0 = SVector::<f64, 6>::from_column_slice(&[x0[0], x0[1], x0[2], x0[9], x0[10], x0[11]]);
    let t_end = 4.0;
    let reference = *Simulation::new(&advected, y0)
        .method(Method::Dop853)
        .tolerance(1e-13, 1e-15)
        .t_end(t_end)
        .run()
        .unwrap()
        .last();
    let error = |h: f64| {
        let x = *Simulation::new(&body, x0)
            .method(Method::Rkmk4)
            .dt(h)
            .t_end(t_end)
            .run()
            .unwrap()
            .last();
        let y = SVector::<f64, 6>::from_column_slice(&[x[0], x[1], x[2], x[9], x[10], x[11]]);
        (y - reference).amax()
    };
    let (e1, e2) = (error(0.1), error(0.05));
    let order = (e1 / e2).log2();
    assert!((3.7..4.4).contains(&order), "order {order}: {e1:e}, {e2:e}");
    assert!(e2 < 1e-6, "{e2:e}");
}

#[test]
fn a_lorentz_top_keeps_lambda_in_o31() {
    let top = LorentzTop { c: 0.7 };
    let mut x0 = SVector::<f64, 22>::zeros();
    x0.fixed_rows_mut::<6>(0)
        .copy_from_slice(&[0.3, -0.2, 0.5, 0.4, 0.1, -0.3]);
    for k in [6, 11, 16, 21] {
        x0[k] = 1.0;
    }
    let eta = Matrix4::from_diagonal(&ep_core::nalgebra::Vector4::new(-1.0, 1.0, 1.0, 1.0));
    let defect = |x: &SVector<f64, 22>| {
        let l = Matrix4::from_row_slice(&x.as_slice()[6..22]);
        (l.transpose() * eta * l - eta).amax() / l.amax().powi(2)
    };
    let run = |method| {
        Simulation::new(&top, x0)
            .method(method)
            .dt(0.02)
            .t_end(20.0)
            .run()
            .unwrap()
    };
    let rkmk = max_over(&run(Method::Rkmk4), defect);
    let rk4 = max_over(&run(Method::Rk4), defect);
    assert!(rkmk < 1e-13, "rkmk4: {rkmk:e}");
    assert!(
        rk4 > 100.0 * rkmk.max(1e-15),
        "rk4 {rk4:e} vs rkmk4 {rkmk:e}"
    );
}

#[test]
fn a_posed_body_keeps_its_rotation_block_orthogonal() {
    let body = PosedBody { k: 0.5, c: 0.3 };
    let mut x0 = SVector::<f64, 18>::zeros();
    x0.fixed_rows_mut::<6>(0)
        .copy_from_slice(&[0.3, -0.2, 0.9, 0.4, 0.1, -0.3]);
    for k in [6, 11, 16] {
        x0[k] = 1.0;
    }
    x0[17] = 0.5; // z(0) = g34
    let defect = |x: &SVector<f64, 18>| {
        let g = x.as_slice();
        let r = Matrix3::from_fn(|a, b| g[6 + 4 * a + b]);
        (r * r.transpose() - Matrix3::identity()).amax()
    };
    let run = |method| {
        Simulation::new(&body, x0)
            .method(method)
            .dt(0.05)
            .t_end(50.0)
            .run()
            .unwrap()
    };
    let rkmk = run(Method::Rkmk4);
    let rk4 = run(Method::Rk4);
    assert!(
        max_over(&rkmk, defect) < 1e-13,
        "{:e}",
        max_over(&rkmk, defect)
    );
    assert!(
        max_over(&rk4, defect) > 1e-9,
        "{:e}",
        max_over(&rk4, defect)
    );
    // The translation moved: the test is not of a body at rest.
    assert!((rkmk.last()[17] - 0.5).abs() > 1e-3);
}

/// Each declaration above, declared at run time from its own text, computes what its generated
/// code computes, bit for bit, with the same metadata (`ep_tests::twins`; the twin check of
/// every declaration in the workspace, `declare/tape_schedule.rs`, finds this one).
#[test]
fn the_declarations_here_are_their_declared_twins() {
    let source = include_str!("rkmk_group.rs");
    ep_tests::twins::regular_twin(source, "LorentzTop", &LorentzTop { c: 0.7 });
    ep_tests::twins::regular_twin(source, "PosedBody", &PosedBody { k: 0.4, c: 0.3 });
}
