//! The group exponentials and Cayley transforms of `ep_core::groups` against each other, against
//! the Taylor series `sum A^k / k!`, and against closed forms (planar rotations, diagonal and
//! nilpotent matrices, Jordan blocks, boosts).

use ep_core::groups::{cayley, expm, lorentz, se3, so3};
use ep_core::nalgebra::{Matrix2, Matrix3, Matrix4, SMatrix, Vector3};

/// The Taylor series of the exponential, summed until the terms stop changing the sum. Used
/// only for norms up to ~3, where it loses at most a few digits to cancellation.
fn series<const D: usize>(a: &SMatrix<f64, D, D>) -> SMatrix<f64, D, D> {
    let mut term = SMatrix::<f64, D, D>::identity();
    let mut sum = term;
    for k in 1..80 {
        term = term * a / k as f64;
        sum += term;
    }
    sum
}

fn rotation_vectors() -> Vec<Vector3<f64>> {
    vec![
        Vector3::new(1e-12, -2e-12, 5e-13),
        Vector3::new(1e-5, 3e-6, -2e-5),
        Vector3::new(0.03, -0.05, 0.02),
        Vector3::new(0.3, -0.4, 0.5),
        Vector3::new(1.0, 2.0, -0.5),
        Vector3::new(-1.7, 0.9, 2.2),
        Vector3::new(0.0, 0.0, std::f64::consts::PI * 0.999_999_9),
        Vector3::new(6.0, -7.0, 3.0),
    ]
}

#[test]
fn rodrigues_matches_the_general_exponential_and_the_series() {
    for w in rotation_vectors() {
        let r = so3::exp(&w);
        let general = expm(&so3::hat(&w)).unwrap();
        assert!(
            (r - general).amax() < 4e-15 * (1.0 + w.norm()),
            "w = {w:?}: {:e}",
            (r - general).amax()
        );
        if w.norm() < 3.5 {
            assert!((r - series(&so3::hat(&w))).amax() < 1e-14, "w = {w:?}");
        }
        assert!((r.transpose() * r - Matrix3::identity()).amax() < 1e-15);
        assert!((r.determinant() - 1.0).abs() < 1e-15);
    }
}

#[test]
fn rodrigues_about_an_axis_is_the_planar_rotation() {
    for t in [0.1, 1.0, 2.5, -3.0, 10.0] {
        let r = so3::exp(&Vector3::new(0.0, 0.0, t));
        let exact = Matrix3::new(t.cos(), -t.sin(), 0.0, t.sin(), t.cos(), 0.0, 0.0, 0.0, 1.0);
        assert!((r - exact).amax() < 1e-15, "t = {t}");
    }
}

#[test]
fn hat_vee_and_the_so3_brackets() {
    let e = so3::basis();
    let eps = |i: usize, j: usize, k: usize| -> f64 {
        match (i, j, k) {
            (0, 1, 2) | (1, 2, 0) | (2, 0, 1) => 1.0,
            (0, 2, 1) | (2, 1, 0) | (1, 0, 2) => -1.0,
            _ => 0.0,
        }
    };
    for i in 0..3 {
        for j in 0..3 {
            let expect = (0..3).fold(Matrix3::zeros(), |acc, k| acc + e[k] * eps(i, j, k));
            assert_eq!(
                ep_core::groups::commutator(&e[i], &e[j]),
                expect,
                "[e{i}, e{j}]"
            );
        }
    }
    let (a, b) = (Vector3::new(0.3, -1.2, 2.0), Vector3::new(-0.7, 0.4, 1.1));
    assert!((so3::hat(&a) * b - a.cross(&b)).amax() < 1e-15);
    assert_eq!(so3::vee(&so3::hat(&a)), a);
}

#[test]
fn cayley_closed_form_matches_the_general_transform_and_is_second_order() {
    for w in rotation_vectors() {
        let c = so3::cayley(&w);
        let general = cayley(&so3::hat(&w)).unwrap();
        assert!((c - general).amax() < 1e-14, "w = {w:?}");
        assert!((c.transpose() * c - Matrix3::identity()).amax() < 1e-15);
    }
    // cay(A) - exp(A) = -A^3 / 12 + O(A^4): the difference shrinks 8-fold per halving.
    let w = Vector3::new(0.2, -0.1, 0.3);
    let d1 = (so3::cayley(&w) - so3::exp(&w)).norm();
    let d2 = (so3::cayley(&(w * 0.5)) - so3::exp(&(w * 0.5))).norm();
    let ratio = d1 / d2;
    assert!((ratio - 8.0).abs() < 0.2, "ratio {ratio}");
    let cubic = (so3::hat(&w) * so3::hat(&w) * so3::hat(&w) / 12.0).norm();
    assert!((d1 - cubic).abs() < 0.05 * cubic, "{d1} vs {cubic}");
}

#[test]
fn log_inverts_exp_up_to_pi() {
    let mut ws = rotation_vectors();
    ws.retain(|w| w.norm() < std::f64::consts::PI);
    ws.push(Vector3::new(1.0, 1.0, 1.0).normalize() * (std::f64::consts::PI - 1e-7));
    ws.push(Vector3::new(-0.2, 0.9, 0.1).normalize() * 2.0);
    for w in ws {
        let back = so3::log(&so3::exp(&w));
        // Accurate at every angle: no 1 / sin(t) blow-up near pi.
        assert!(
            (back - w).amax() < 1e-15 * (1.0 + w.norm()),
            "w = {w:?}, got {back:?}"
        );
    }
    // At exactly pi, either sign of the axis is a logarithm.
    let w = Vector3::new(0.0, 0.6, 0.8) * std::f64::consts::PI;
    let back = so3::log(&so3::exp(&w));
    assert!((so3::exp(&back) - so3::exp(&w)).amax() < 1e-15);
    assert!((back.norm() - std::f64::consts::PI).abs() < 1e-15);
}

#[test]
fn align_takes_one_direction_to_another() {
    let vs = [
        Vector3::new(0.1, 0.2, 0.9746794344808964),
        Vector3::new(0.0, 0.0, 1.0),
        Vector3::new(0.0, 0.0, -1.0),
        Vector3::new(1e-9, 0.0, -1.0),
        Vector3::new(-3.0, 2.0, 0.5),
    ];
    for a in vs {
        for b in vs {
            let r = so3::align(&a, &b).unwrap();
            assert!(
                (r * a.normalize() - b.normalize()).amax() < 1e-15,
                "{a:?} -> {b:?}"
            );
            assert!((r.transpose() * r - Matrix3::identity()).amax() < 1e-15);
            assert!((r.determinant() - 1.0).abs() < 1e-15);
        }
    }
    assert!(so3::align(&Vector3::zeros(), &Vector3::z()).is_none());
    assert!(so3::align(&Vector3::new(f64::NAN, 0.0, 1.0), &Vector3::z()).is_none());
}

#[test]
fn se3_closed_form_matches_the_general_exponential_and_the_series() {
    let vs = [Vector3::new(1.0, -2.0, 0.5), Vector3::new(-0.3, 0.0, 4.0)];
    for w in rotation_vectors() {
        for v in vs {
            let g = se3::exp(&w, &v);
            let a = se3::hat(&w, &v);
            let general = expm(&a).unwrap();
            let scale = 1.0 + w.norm() + v.norm();
            assert!(
                (g - general).amax() < 4e-15 * scale * scale,
                "w = {w:?}: {:e}",
                (g - general).amax()
            );
            if w.norm() < 3.5 {
                assert!((g - series(&a)).amax() < 2e-14 * scale, "w = {w:?}");
            }
            assert_eq!(se3::rotation(&g), so3::exp(&w));
            assert_eq!(
                g.row(3).into_owned(),
                Matrix4::identity().row(3).into_owned()
            );
        }
    }
    // The closed-form Cayley transform against the general one.
    for w in rotation_vectors() {
        for v in vs {
            let c = se3::cayley(&w, &v);
            let general = cayley(&se3::hat(&w, &v)).unwrap();
            assert!((c - general).amax() < 1e-14 * (1.0 + v.norm()), "w = {w:?}");
        }
    }
    // Pure translation: exp([[0, v], [0, 0]]) = [[I, v], [0, 1]].
    let v = Vector3::new(1.0, 2.0, 3.0);
    assert_eq!(se3::translation(&se3::exp(&Vector3::zeros(), &v)), v);
}

#[test]
fn se3_brackets_follow_design() {
    // [R_i, R_j] = eps_ijk R_k, [R_i, T_j] = eps_ijk T_k, [T_i, T_j] = 0.
    let e = se3::basis();
    let c = ep_core::groups::commutator;
    assert_eq!(c(&e[0], &e[1]), e[2]);
    assert_eq!(c(&e[1], &e[2]), e[0]);
    assert_eq!(c(&e[0], &e[4]), e[5]);
    assert_eq!(c(&e[2], &e[3]), e[4]);
    assert_eq!(c(&e[1], &e[3]), -e[5]);
    assert_eq!(c(&e[3], &e[4]), Matrix4::zeros());
}

#[test]
fn expm_of_diagonal_nilpotent_jordan_and_planar_rotation_matrices() {
    // Diagonal, including norms that need scaling and squaring.
    for d in [[0.001, -0.002, 0.0], [1.0, -2.0, 0.5], [10.0, -20.0, 35.0]] {
        let a = Matrix3::from_diagonal(&Vector3::from(d));
        let e = expm(&a).unwrap();
        for i in 0..3 {
            assert!((e[(i, i)] / d[i].exp() - 1.0).abs() < 1e-13, "d = {d:?}");
        }
        assert_eq!(e - Matrix3::from_diagonal(&e.diagonal()), Matrix3::zeros());
    }
    // Strictly upper triangular N with N^4 = 0: exp N = I + N + N^2/2 + N^3/6 exactly.
    let n = SMatrix::<f64, 4, 4>::new(
        0.0, 1.0, -2.0, 3.0, 0.0, 0.0, 4.0, 0.5, 0.0, 0.0, 0.0, -7.0, 0.0, 0.0, 0.0, 0.0,
    );
    let exact = SMatrix::<f64, 4, 4>::identity() + n + n * n / 2.0 + n * n * n / 6.0;
    assert!((expm(&n).unwrap() - exact).amax() < 1e-13 * exact.amax());
    // Jordan block: exp [[l, 1], [0, l]] = e^l [[1, 1], [0, 1]].
    for l in [-1.0, 0.3, 6.0] {
        let e = expm(&Matrix2::new(l, 1.0, 0.0, l)).unwrap();
        let exact = Matrix2::new(1.0, 1.0, 0.0, 1.0) * f64::exp(l);
        assert!((e - exact).amax() < 1e-14 * exact.amax(), "l = {l}");
    }
    // Planar rotation by a large angle (scaling and squaring through many turns).
    for t in [0.5, 3.0, 30.0] {
        let e = expm(&Matrix2::new(0.0, -t, t, 0.0)).unwrap();
        let exact = Matrix2::new(t.cos(), -t.sin(), t.sin(), t.cos());
        assert!(
            (e - exact).amax() < 1e-14 * t.max(1.0),
            "t = {t}: {:e}",
            (e - exact).amax()
        );
    }
}

#[test]
fn expm_is_a_group_homomorphism_on_commuting_arguments_and_rejects_bad_input() {
    let a = SMatrix::<f64, 5, 5>::from_fn(|i, j| ((3 * i + 7 * j) % 5) as f64 * 0.3 - 0.6);
    let e = expm(&a).unwrap();
    let inv = expm(&-a).unwrap();
    assert!((e * inv - SMatrix::<f64, 5, 5>::identity()).amax() < 1e-13);
    let two = expm(&(a * 2.0)).unwrap();
    assert!((two - e * e).amax() < 1e-13 * two.amax());
    assert!((e - series(&a)).amax() < 1e-13 * e.amax());
    let mut bad = a;
    bad[(1, 2)] = f64::NAN;
    assert!(expm(&bad).is_none());
    assert!(
        expm(&(Matrix2::identity() * 1e3)).is_none(),
        "e^1000 overflows"
    );
    assert!(
        cayley(&(Matrix2::identity() * 2.0)).is_none(),
        "I - A/2 singular"
    );
}

#[test]
fn lorentz_basis_brackets_exponentials_and_boosts() {
    let e = lorentz::basis();
    let c = ep_core::groups::commutator;
    // docs/ARCHITECTURE.md: [J_i, J_j] = eps J_k, [J_i, K_j] = eps K_k, [K_i, K_j] = -eps J_k.
    for (i, j, k) in [(0, 1, 2), (1, 2, 0), (2, 0, 1)] {
        assert_eq!(c(&e[i], &e[j]), e[k]);
        assert_eq!(c(&e[i], &e[3 + j]), e[3 + k]);
        assert_eq!(c(&e[3 + i], &e[j]), e[3 + k]);
        assert_eq!(c(&e[3 + i], &e[3 + j]), -e[k]);
    }
    let eta = lorentz::metric();
    for m in e {
        assert_eq!(m.transpose() * eta + eta * m, Matrix4::zeros());
    }
    // A pure boost by the general exponential equals its closed form.
    for r in [Vector3::new(0.5, 0.0, 0.0), Vector3::new(0.3, -1.2, 2.0)] {
        let xi = ep_core::nalgebra::SVector::<f64, 6>::new(0.0, 0.0, 0.0, r[0], r[1], r[2]);
        let l = lorentz::exp(&xi).unwrap();
        let b = lorentz::boost(&r);
        assert!((l - b).amax() < 1e-14 * b.amax(), "{r:?}");
        assert!(lorentz::defect(&l) < 1e-13 * b.amax() * b.amax());
    }
    // A generic element: exact group membership of exp and cay.
    let xi = ep_core::nalgebra::SVector::<f64, 6>::new(0.4, -1.1, 0.7, 0.9, 0.2, -0.5);
    let l = lorentz::exp(&xi).unwrap();
    assert!(lorentz::defect(&l) < 1e-13);
    assert!(lorentz::defect(&cayley(&lorentz::hat(&xi)).unwrap()) < 1e-14);
    // Rotations embed: exp of a pure J is the spatial rotation.
    let w = Vector3::new(0.4, -1.1, 0.7);
    let xi = ep_core::nalgebra::SVector::<f64, 6>::new(w[0], w[1], w[2], 0.0, 0.0, 0.0);
    let l = lorentz::exp(&xi).unwrap();
    assert!((l.fixed_view::<3, 3>(1, 1).into_owned() - so3::exp(&w)).amax() < 1e-15);
    assert_eq!(l[(0, 0)], 1.0);
}
