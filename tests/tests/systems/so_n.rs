//! The built-in families `so(N)` and `se(N)` against matrices computed here with nalgebra from
//! the definitions (`E_ij = e_i e_j^T - e_j e_i^T`, `i < j`, lexicographic; translations
//! `[[0, e_k], [0, 0]]`): the structure constants are the matrix commutators, the equations of
//! Manakov's rigid body are `dM/dt = [M, Omega]`, his integrals `tr (M + lambda J^2)^k` are
//! kept, and `so(4)`, `se(3)` agree with the same systems written by brackets or on `se3`.

use std::collections::BTreeMap;

use ep_core::nalgebra::{DMatrix, SMatrix, SVector};
use ep_core::prelude::*;
use ep_core::reconstruction::{spatial_momentum, Reconstruction, Scheme};
use ep_core::SystemInfo;
use ep_systems::{Kirchhoff, ManakovTop};
use ep_tests::orthogonal::{
    antisymmetric, e_matrix, pairs, upper_triangle, KirchhoffSe3, ManakovSo4, ManakovSo5,
};
use ep_tests::twins::{same_bits, samples};

/// The metadata of a run-time declaration of a free body on `algebra` of dimension `dim`.
fn info_of(algebra: &str, dim: usize) -> &'static SystemInfo {
    let names = |s: &str| (0..dim).map(|k| format!("{s}{k}")).collect::<Vec<_>>();
    let kinetic: Vec<String> = names("u").iter().map(|u| format!("{u} * {u}")).collect();
    let text = format!(
        "algebra = {algebra}, velocity = [{}], momentum = [{}], lagrangian = 0.5 * ({})",
        names("u").join(", "),
        names("q").join(", "),
        kinetic.join(" + ")
    );
    ep_declare::declare(&text, &BTreeMap::new())
        .unwrap_or_else(|e| panic!("{algebra}: {e}"))
        .system_info()
}

/// The coordinates of `x` in the basis: the upper triangle of the rotation block, then (for
/// `se(n)`) the translation column. Also checks that `x` is in the span.
fn coordinates(n: usize, affine: bool, basis: &[DMatrix<f64>], x: &DMatrix<f64>) -> Vec<f64> {
    let mut c: Vec<f64> = pairs(n).into_iter().map(|(i, j)| x[(i, j)]).collect();
    if affine {
        c.extend((0..n).map(|k| x[(k, n)]));
    }
    let rebuilt = basis
        .iter()
        .zip(&c)
        .fold(DMatrix::zeros(x.nrows(), x.ncols()), |acc, (b, &ck)| {
            acc + b * ck
        });
    assert_eq!(&rebuilt, x, "the commutator is not in the span");
    c
}

#[test]
fn so_n_and_se_n_brackets_are_the_matrix_commutators() {
    for n in 2..=7 {
        for affine in [false, true] {
            let size = if affine { n + 1 } else { n };
            let mut basis: Vec<DMatrix<f64>> = pairs(n)
                .into_iter()
                .map(|(i, j)| e_matrix(size, i, j))
                .collect();
            if affine {
                basis.extend((0..n).map(|k| {
                    let mut t = DMatrix::zeros(size, size);
                    t[(k, n)] = 1.0;
                    t
                }));
            }
            let algebra = format!("{}({n})", if affine { "se" } else { "so" });
            let info = info_of(&algebra, basis.len());
            assert_eq!(info.algebra, algebra);
            assert_eq!(info.group_dim, size, "{algebra}");
            for (m, b) in info.matrices.iter().zip(&basis) {
                assert_eq!(
                    *m,
                    b.transpose().as_slice(),
                    "{algebra}: row-major matrices"
                );
            }
            let dim = basis.len();
            let mut c = vec![vec![vec![0.0; dim]; dim]; dim];
            for &(i, j, k, v) in info.structure_constants {
                c[i][j][k] = v;
            }
            for (a, (ea, ca)) in basis.iter().zip(&c).enumerate() {
                for (b, (eb, cab)) in basis.iter().zip(ca).enumerate() {
                    let comm = ea * eb - eb * ea;
                    let expected = coordinates(n, affine, &basis, &comm);
                    let names = (info.basis[a], info.basis[b]);
                    assert_eq!(cab, &expected, "{algebra}: {names:?}");
                }
            }
        }
    }
    assert_eq!(
        info_of("so(4)", 6).basis,
        ["E12", "E13", "E14", "E23", "E24", "E34"]
    );
    assert_eq!(info_of("se(2)", 3).basis, ["E12", "T1", "T2"]);
    assert_eq!(info_of("so(10)", 45).basis[8], "E1_10");
}

/// `J = diag(j1..j5)` of the default so(5) body.
fn inertia(body: &ManakovSo5) -> DMatrix<f64> {
    DMatrix::from_diagonal(&ep_core::nalgebra::DVector::from_vec(vec![
        body.j1, body.j2, body.j3, body.j4, body.j5,
    ]))
}

#[test]
fn the_so5_equations_are_dm_dt_equal_m_omega_minus_omega_m() {
    let body = ManakovSo5::default();
    let j = inertia(&body);
    for x in samples::<10>(32, 0x51_5eed) {
        let m = antisymmetric(5, x.as_slice());
        // Manakov's inertia M = J Omega + Omega J: Omega_ab = M_ab / (j_a + j_b).
        let omega = DMatrix::from_fn(5, 5, |a, b| m[(a, b)] / (j[(a, a)] + j[(b, b)]));
        let expected = upper_triangle(&(&m * &omega - &omega * &m));
        let rhs = body.rhs(&x);
        let scale = 1.0 + expected.iter().fold(0.0_f64, |s, v| s.max(v.abs()));
        for (k, (&got, &want)) in rhs.iter().zip(&expected).enumerate() {
            assert!(
                (got - want).abs() < 1e-14 * scale,
                "entry {k}: {got} vs {want}"
            );
        }
        // The velocity is the upper triangle of Omega.
        let w = body.velocity(&x);
        for (k, (&got, want)) in w.iter().zip(upper_triangle(&omega)).enumerate() {
            assert!(
                (got - want).abs() < 1e-15 * (1.0 + want.abs()),
                "velocity {k}"
            );
        }
    }
}

#[test]
fn the_declared_so5_invariants_are_the_matrix_traces() {
    // The expressions of the declaration (proved conserved at compile time) against the traces
    // computed from the matrices: -tr M^2 / 2, tr M^4, -tr(M^2 J^2).
    let body = ManakovSo5::default();
    let j2 = inertia(&body).map(|v| v * v);
    for x in samples::<10>(16, 0xc0ffee) {
        let m = antisymmetric(5, x.as_slice());
        let m2 = &m * &m;
        let want = [-m2.trace() / 2.0, (&m2 * &m2).trace(), -(&m2 * &j2).trace()];
        for (k, (got, want)) in body.conserved(&x).into_iter().zip(want).enumerate() {
            assert!(
                (got - want).abs() < 1e-13 * want.abs().max(1.0),
                "{k}: {got} vs {want}"
            );
        }
    }
}

#[test]
fn gauss6_keeps_manakovs_integrals_on_so5() {
    // d/dt (M + lambda J^2) = [M + lambda J^2, Omega + lambda J] (Manakov's Lax pair), so every
    // tr (M + lambda J^2)^k is conserved; computed here from the matrices, not from ep.
    let body = ManakovSo5::default();
    let j2 = inertia(&body).map(|v| v * v);
    let x0 = SVector::<f64, 10>::from([0.3, -0.5, 0.2, 0.7, 0.1, -0.4, 0.6, -0.2, 0.5, 0.35]);
    let traj = Simulation::new(&body, x0)
        .method(Method::Gauss6)
        .dt(0.01)
        .t_end(20.0)
        .run()
        .unwrap();
    let trace = |x: &SVector<f64, 10>, lambda: f64, k: i32| {
        let a = antisymmetric(5, x.as_slice()) + &j2 * lambda;
        (0..k - 1).fold(a.clone(), |p, _| &p * &a).trace()
    };
    let mut worst = 0.0_f64;
    for lambda in [0.0_f64, 0.7, -1.3] {
        // The size of the terms of tr A^k, to measure the drift of those that vanish.
        let scale = (antisymmetric(5, x0.as_slice()).norm() + lambda.abs() * j2.norm()).max(1.0);
        for k in 2..=5 {
            let i0 = trace(&x0, lambda, k);
            for x in traj.states() {
                let drift = (trace(x, lambda, k) - i0).abs() / scale.powi(k);
                worst = worst.max(drift);
            }
        }
    }
    println!("Gauss6, h = 0.01, t = 20: worst relative drift of tr (M + lambda J^2)^k: {worst:e}");
    assert!(worst < 1e-12, "{worst:e}");
    // A generic flow does not keep them: the check can fail (RK4 with a large step).
    let rough = Simulation::new(&body, x0)
        .method(Method::Rk4)
        .dt(0.2)
        .t_end(20.0)
        .run()
        .unwrap();
    let drift = (trace(rough.last(), 0.7, 3) - trace(&x0, 0.7, 3)).abs();
    assert!(drift > 1e-9, "{drift:e}");
}

#[test]
fn rkmk4_keeps_the_so5_casimirs_to_round_off() {
    let body = ManakovSo5::default();
    let x0 = SVector::<f64, 10>::from([0.3, -0.5, 0.2, 0.7, 0.1, -0.4, 0.6, -0.2, 0.5, 0.35]);
    let traj = Simulation::new(&body, x0)
        .method(Method::Rkmk4)
        .dt(0.05)
        .t_end(20.0)
        .run()
        .unwrap();
    let c0 = body.conserved(&x0);
    for x in traj.states() {
        let c = body.conserved(x);
        for (k, (now, start)) in c.iter().zip(&c0).take(2).enumerate() {
            assert!((now - start).abs() < 1e-13 * start.abs(), "casimir {k}");
        }
    }
}

#[test]
fn built_in_so4_is_so4_declared_by_its_brackets_bit_for_bit() {
    // ep-systems' ManakovTop lists the twelve brackets by hand; the built-in computes them.
    let (built_in, by_brackets) = (ManakovSo4::default(), ManakovTop::default());
    let (a, b) = (built_in.info(), by_brackets.info());
    assert_eq!(a.structure_constants, b.structure_constants);
    assert_eq!((a.algebra, b.algebra), ("so(4)", "declared"));
    for x in samples::<6>(64, 0x2545_f491_4f6c_dd1d) {
        same_bits(
            "rhs",
            built_in.rhs(&x).as_slice(),
            by_brackets.rhs(&x).as_slice(),
        );
        same_bits(
            "jacobian",
            built_in.jacobian(&x).as_slice(),
            by_brackets.jacobian(&x).as_slice(),
        );
        same_bits(
            "conserved",
            &built_in.conserved(&x),
            &by_brackets.conserved(&x),
        );
    }
}

/// A run's attitudes in the defining matrices, momenta, and attitudes in the adjoint
/// representation.
type So4Run = (
    Vec<SMatrix<f64, 4, 4>>,
    Vec<SVector<f64, 6>>,
    Vec<SMatrix<f64, 6, 6>>,
);

/// The so(4) body under implicit midpoint, and `g` from the defining matrices with the
/// Cayley-midpoint lift.
fn so4_run(h: f64) -> So4Run {
    let body = ManakovSo4::default();
    let x0 = SVector::<f64, 6>::from([0.3, -0.5, 0.2, 0.7, 0.1, -0.4]);
    let traj = Simulation::new(&body, x0)
        .method(Method::ImplicitMidpoint)
        .dt(h)
        .t_end(10.0)
        .run()
        .unwrap();
    let lift = Reconstruction::new(&body, &traj, Scheme::CayleyMidpoint);
    let g = lift
        .defining::<6, 4>(&SMatrix::<f64, 4, 4>::identity())
        .unwrap();
    let ad = lift
        .adjoint::<6>(&SMatrix::<f64, 6, 6>::identity())
        .unwrap();
    (g, traj.states().to_vec(), ad)
}

#[test]
fn so4_reconstruction_stays_orthogonal_and_keeps_the_spatial_momentum() {
    let spatial = |g: &SMatrix<f64, 4, 4>, x: &SVector<f64, 6>| {
        let g = DMatrix::from_column_slice(4, 4, g.as_slice());
        &g * antisymmetric(4, x.as_slice()) * g.transpose()
    };
    let drift = |h: f64| {
        let (g, xs, ad) = so4_run(h);
        let s0 = spatial(&g[0], &xs[0]);
        let m0 = spatial_momentum(&ad[0], &xs[0]).unwrap();
        let mut worst = 0.0_f64;
        for ((gn, x), adn) in g.iter().zip(&xs).zip(&ad) {
            let orth = (gn.transpose() * gn - SMatrix::<f64, 4, 4>::identity()).norm();
            assert!(orth < 1e-12, "g^T g - 1: {orth:e}");
            // In the adjoint representation the Cayley lift keeps Ad*_{g^-1} M exactly.
            let m = spatial_momentum(adn, x).unwrap();
            assert!((m - m0).norm() < 1e-12, "Ad*: {:e}", (m - m0).norm());
            worst = worst.max((spatial(gn, x) - &s0).norm());
        }
        worst
    };
    // In the defining matrices g M g^T is not kept exactly: cay(A) M' cay(A)^T = M leaves
    // -A dM A / 4 = O(h^3) per step, so its drift is of second order in h.
    let (coarse, fine) = (drift(0.02), drift(0.01));
    println!("so(4), implicit midpoint + Cayley, t = 10: |g M g^T - M0| = {coarse:e} (h = 0.02), {fine:e} (h = 0.01)");
    assert!(fine < 1e-6, "{fine:e}");
    let ratio = coarse / fine;
    assert!((3.5..4.5).contains(&ratio), "order: ratio {ratio}");
}

#[test]
fn kirchhoff_on_se_3_is_kirchhoff_on_se3_in_the_other_basis() {
    // se3 coordinates (Pi, P) and se(3) coordinates (pi12, pi13, pi23, P) are related by
    // E12 = -e3, E13 = e2, E23 = -e1: (pi12, pi13, pi23) = (-Pi3, Pi2, -Pi1).
    let (on_se3, on_se_3) = (Kirchhoff::default(), KirchhoffSe3::default());
    let to = |x: &SVector<f64, 6>| SVector::<f64, 6>::from([-x[2], x[1], -x[0], x[3], x[4], x[5]]);
    for x in samples::<6>(32, 0x9e37_79b9_7f4a_7c15) {
        let want = to(&on_se3.rhs(&x));
        let got = on_se_3.rhs(&to(&x));
        assert!(
            (got - want).norm() < 1e-14 * (1.0 + want.norm()),
            "{got} vs {want}"
        );
        let (e1, e2) = (on_se3.energy(&x), on_se_3.energy(&to(&x)));
        assert!((e1 - e2).abs() < 1e-14 * (1.0 + e1.abs()));
        for (a, b) in on_se3.conserved(&x).iter().zip(on_se_3.conserved(&to(&x))) {
            assert!((a - b).abs() < 1e-14 * (1.0 + a.abs()));
        }
    }
}
