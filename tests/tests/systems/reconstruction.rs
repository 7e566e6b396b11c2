//! Reconstruction of the group motion for the macro-declared systems, with the velocity taken
//! from the generated code (`Reconstruction::attitude`, `rigid_motion`, `adjoint`), on the
//! Hairer–Lubich–Wanner benchmark (GNI IV.1: `I = (2, 1, 2/3)`, `Pi0 = (cos 1.1, 0, sin 1.1)`,
//! h = 0.1, t in [0, 100]) and the heavy top of `reference.json`.
//!
//! Scheme chosen for the 1e-10 space-frame checks: **implicit midpoint + Cayley midpoint at
//! h = 0.1**. It is of the same order as the reduced method (2) and keeps `R Pi` and
//! `R Gamma = e3` exactly, since `cay(h hat(Omega_mid)) Pi_{n+1} = Pi_n` is the midpoint step
//! itself (`ep_core::reconstruction` docs), so the check is cheap and holds at any step. The
//! exponential midpoint at the same step is shown to miss by O(h^2), so the identity, not the
//! step, is what is tested; the fourth-order path (Gauss6 + Magnus4) is shown to reach 1e-10
//! too, at h = 0.005.
//!
//! Beyond so(3): the adjoint reconstruction of the so(4) body (declared by brackets) is checked
//! against an independent reconstruction in SO(4)'s defining 4x4 representation, and its
//! spatial momentum `Ad_g^{-T} M` is kept exactly by Cayley midpoint; likewise the full
//! spatial momentum `(R Pi + x × R P, R P)` of Kirchhoff's body on SE(3).

use ep_core::groups::{self, so3};
use ep_core::nalgebra::{Matrix3, Matrix4, SMatrix, Vector3};
use ep_core::prelude::*;
use ep_core::reconstruction::{
    adjoint_matrices, body_vertical, momentum_part, orthogonality_error, spatial_angular_momentum,
    spatial_momentum, vertical_angular_momentum, Reconstruction, Scheme,
};
use ep_core::EulerPoincare;
use ep_systems::{FreeRigidBody, HeavyTop, Kirchhoff, RigidBodySo4};

fn hlw_state() -> SVector<f64, 3> {
    SVector::<f64, 3>::new(1.1f64.cos(), 0.0, 1.1f64.sin())
}

/// A generic initial attitude, so that nothing relies on `R0 = I`.
fn r0() -> Matrix3<f64> {
    so3::exp(&Vector3::new(0.3, -0.7, 0.4))
}

fn run<S: LiePoisson<N>, const N: usize>(
    sys: &S,
    x0: SVector<f64, N>,
    method: Method,
    h: f64,
    t_end: f64,
) -> Trajectory<N> {
    Simulation::new(sys, x0)
        .method(method)
        .dt(h)
        .t_end(t_end)
        .run()
        .unwrap()
}

fn pi3<const N: usize>(x: &SVector<f64, N>) -> Vector3<f64> {
    Vector3::new(x[0], x[1], x[2])
}

/// `max_n |R_n Pi_n - R_0 Pi_0|_inf` for the HLW body.
fn hlw_momentum_drift(method: Method, scheme: Scheme, h: f64) -> f64 {
    let body = FreeRigidBody::default();
    let traj = run(&body, hlw_state(), method, h, 100.0);
    let r = Reconstruction::new(&body, &traj, scheme)
        .attitude(&r0())
        .unwrap();
    let m0 = spatial_angular_momentum(&r[0], &pi3(&hlw_state()));
    r.iter()
        .zip(traj.states())
        .map(|(r, x)| (spatial_angular_momentum(r, &pi3(x)) - m0).amax())
        .fold(0.0, f64::max)
}

#[test]
fn hlw_spatial_angular_momentum_is_constant() {
    assert_eq!(
        FreeRigidBody::default(),
        FreeRigidBody {
            i1: 2.0,
            i2: 1.0,
            i3: 2.0 / 3.0
        }
    );
    let cayley = hlw_momentum_drift(Method::ImplicitMidpoint, Scheme::CayleyMidpoint, 0.1);
    let exponential =
        hlw_momentum_drift(Method::ImplicitMidpoint, Scheme::ExponentialMidpoint, 0.1);
    let magnus = hlw_momentum_drift(Method::Gauss6, Scheme::Magnus4, 0.005);
    println!(
        "HLW, t in [0, 100]: |R Pi - R0 Pi0| implicit midpoint + Cayley (h = 0.1) {cayley:.2e}, \
         + exponential midpoint {exponential:.2e}; Gauss6 + Magnus4 (h = 0.005) {magnus:.2e}"
    );
    assert!(cayley < 1e-10, "{cayley:e}");
    assert!(
        exponential > 1e-5,
        "the exponential midpoint has no exact identity: {exponential:e}"
    );
    assert!(magnus < 1e-10, "{magnus:e}");
}

#[test]
fn attitude_stays_orthogonal_over_1e5_steps() {
    let body = FreeRigidBody::default();
    let traj = run(&body, hlw_state(), Method::ImplicitMidpoint, 0.1, 1e4);
    assert_eq!(traj.len(), 100_001);
    for scheme in [
        Scheme::CayleyMidpoint,
        Scheme::ExponentialMidpoint,
        Scheme::Magnus4,
    ] {
        let r = Reconstruction::new(&body, &traj, scheme)
            .attitude(&r0())
            .unwrap();
        let worst = r.iter().map(orthogonality_error).fold(0.0, f64::max);
        let det = r
            .iter()
            .map(|m| (m.determinant() - 1.0).abs())
            .fold(0.0, f64::max);
        println!(
            "1e5 steps, {scheme:?}: max |R^T R - I| = {worst:.2e}, max |det R - 1| = {det:.2e}"
        );
        assert!(
            worst < 1e-12 && det < 1e-12,
            "{scheme:?}: {worst:e}, {det:e}"
        );
    }
    // The heavy top's attitude, from a Gauss6 run: 1e5 steps of h = 0.01.
    let (top, y0, r0) = heavy_top();
    let traj = run(&top, y0, Method::Gauss6, 0.01, 1e3);
    assert_eq!(traj.len(), 100_001);
    let r = Reconstruction::new(&top, &traj, Scheme::Magnus4)
        .attitude(&r0)
        .unwrap();
    let worst = r.iter().map(orthogonality_error).fold(0.0, f64::max);
    println!("heavy top, 1e5 Gauss6 steps + Magnus4: max |R^T R - I| = {worst:.2e}");
    assert!(worst < 1e-12, "{worst:e}");
}

/// The reference.json heavy top, its initial state, and `R0` with `R0^T e3 = Gamma0`.
fn heavy_top() -> (HeavyTop, SVector<f64, 6>, Matrix3<f64>) {
    let top = HeavyTop::default();
    let v = |p: &str| ep_tests::reference::vector(p);
    let (i, chi) = (v("/heavy_top/inertia"), v("/heavy_top/chi"));
    assert_eq!([top.i1, top.i2, top.i3], [i[0], i[1], i[2]]);
    assert_eq!([top.chi1, top.chi2, top.chi3], [chi[0], chi[1], chi[2]]);
    assert_eq!(top.m * top.g, ep_tests::reference::number("/heavy_top/m_g"));
    let y0 = SVector::<f64, 6>::from_column_slice(&v("/heavy_top/y0"));
    let gamma0 = Vector3::new(y0[3], y0[4], y0[5]);
    let r0 = so3::align(&gamma0, &Vector3::z()).unwrap();
    assert!((body_vertical(&r0) - gamma0).amax() < 1e-15);
    (top, y0, r0)
}

/// `(max_n |R_n^T e3 - Gamma_n|_inf, max_n |e3 . R_n Pi_n - e3 . R_0 Pi_0|)` over t in [0, 100].
fn heavy_top_errors(method: Method, scheme: Scheme, h: f64) -> (f64, f64) {
    let (top, y0, r0) = heavy_top();
    let traj = run(&top, y0, method, h, 100.0);
    let r = Reconstruction::new(&top, &traj, scheme)
        .attitude(&r0)
        .unwrap();
    let v0 = vertical_angular_momentum(&r0, &pi3(&y0));
    let mut gamma_err: f64 = 0.0;
    let mut vertical_err: f64 = 0.0;
    for (r, x) in r.iter().zip(traj.states()) {
        gamma_err = gamma_err.max((body_vertical(r) - Vector3::new(x[3], x[4], x[5])).amax());
        vertical_err = vertical_err.max((vertical_angular_momentum(r, &pi3(x)) - v0).abs());
    }
    (gamma_err, vertical_err)
}

#[test]
fn heavy_top_body_vertical_is_the_advected_gamma() {
    let (gamma, vertical) = heavy_top_errors(Method::ImplicitMidpoint, Scheme::CayleyMidpoint, 0.1);
    let (gamma_exp, _) =
        heavy_top_errors(Method::ImplicitMidpoint, Scheme::ExponentialMidpoint, 0.1);
    let (gamma_m4, vertical_m4) = heavy_top_errors(Method::Gauss6, Scheme::Magnus4, 0.005);
    println!(
        "heavy top, t in [0, 100]: |R^T e3 - Gamma| implicit midpoint + Cayley (h = 0.1) \
         {gamma:.2e} (vertical momentum {vertical:.2e}); exponential midpoint {gamma_exp:.2e}; \
         Gauss6 + Magnus4 (h = 0.005) {gamma_m4:.2e} ({vertical_m4:.2e})"
    );
    assert!(gamma < 1e-10 && vertical < 1e-10, "{gamma:e}, {vertical:e}");
    assert!(gamma_exp > 1e-4, "{gamma_exp:e}");
    assert!(
        gamma_m4 < 1e-10 && vertical_m4 < 1e-10,
        "{gamma_m4:e}, {vertical_m4:e}"
    );
}

#[test]
fn adjoint_reconstruction_on_so3_is_the_attitude() {
    // ad(e_i) = hat(e_i) for so(3), so Ad_R = R: the two paths agree for every scheme.
    let body = FreeRigidBody::default();
    let traj = run(&body, hlw_state(), Method::Gauss6, 0.05, 20.0);
    let c = body.info().structure_constants;
    assert_eq!(adjoint_matrices::<3>(c).unwrap(), so3::basis());
    for scheme in [
        Scheme::CayleyMidpoint,
        Scheme::ExponentialMidpoint,
        Scheme::Magnus4,
    ] {
        let rec = Reconstruction::new(&body, &traj, scheme);
        let (r, ad) = (
            rec.attitude(&r0()).unwrap(),
            rec.adjoint::<3>(&r0()).unwrap(),
        );
        let diff = r
            .iter()
            .zip(&ad)
            .map(|(a, b)| (a - b).amax())
            .fold(0.0, f64::max);
        assert!(diff < 1e-13, "{scheme:?}: {diff:e}");
    }
}

/// The matrices `e_ij = E_i E_j^T - E_j E_i^T` of so(4)'s defining representation, in the
/// declaration's order `e12, e13, e14, e23, e24, e34`.
fn so4_basis() -> [SMatrix<f64, 4, 4>; 6] {
    let pairs = [(0, 1), (0, 2), (0, 3), (1, 2), (1, 3), (2, 3)];
    pairs.map(|(i, j)| {
        let mut e = SMatrix::<f64, 4, 4>::zeros();
        e[(i, j)] = 1.0;
        e[(j, i)] = -1.0;
        e
    })
}

/// Coordinates of an antisymmetric 4x4 matrix in `so4_basis()`: `a_ij = A[i][j]`.
fn so4_coordinates(a: &SMatrix<f64, 4, 4>) -> SVector<f64, 6> {
    SVector::<f64, 6>::new(
        a[(0, 1)],
        a[(0, 2)],
        a[(0, 3)],
        a[(1, 2)],
        a[(1, 3)],
        a[(2, 3)],
    )
}

/// `Ad_Q` as a 6x6 matrix: column k holds the coordinates of `Q e_k Q^T`.
fn ad_of(q: &SMatrix<f64, 4, 4>) -> SMatrix<f64, 6, 6> {
    let basis = so4_basis();
    SMatrix::<f64, 6, 6>::from_fn(|r, k| so4_coordinates(&(q * basis[k] * q.transpose()))[r])
}

/// `max |Ad [e_i, e_j] - [Ad e_i, Ad e_j]|`: zero exactly for automorphisms of the algebra.
fn automorphism_defect<const K: usize>(
    c: &[(usize, usize, usize, f64)],
    m: &SMatrix<f64, K, K>,
) -> f64 {
    let ad = adjoint_matrices::<K>(c).unwrap();
    let bracket = |x: &SVector<f64, K>, y: &SVector<f64, K>| groups::combine(&ad, x) * y;
    let mut worst: f64 = 0.0;
    for i in 0..K {
        for j in 0..K {
            let unit = |n: usize| SVector::<f64, K>::from_fn(|r, _| if r == n { 1.0 } else { 0.0 });
            let (ei, ej) = (unit(i), unit(j));
            let lhs = m * bracket(&ei, &ej);
            let rhs = bracket(&(m * ei), &(m * ej));
            worst = worst.max((lhs - rhs).amax());
        }
    }
    worst
}

#[test]
fn so4_declared_brackets_are_the_matrix_commutators() {
    // An independent check of the declaration in so4.rs: c_ij^k from info() against the
    // commutators of the defining matrices.
    let body = RigidBodySo4::default();
    let basis = so4_basis();
    let ad = adjoint_matrices::<6>(body.info().structure_constants).unwrap();
    for i in 0..6 {
        for j in 0..6 {
            let declared = ad[i] * SVector::<f64, 6>::ith(j, 1.0);
            let matrix = so4_coordinates(&groups::commutator(&basis[i], &basis[j]));
            assert_eq!(declared, matrix, "[e_{i}, e_{j}]");
        }
    }
}

#[test]
fn so4_adjoint_reconstruction_matches_the_defining_representation() {
    let body = RigidBodySo4::default();
    let m0 = SVector::<f64, 6>::from([0.3, -0.5, 0.2, 0.7, 0.1, -0.4]);
    let traj = run(&body, m0, Method::Gauss6, 0.05, 20.0);
    let omega = |x: &SVector<f64, 6>| SVector::<f64, 6>::from_column_slice(&body.velocity(x));
    // exp(ad X) = Ad(exp X) exactly, so the exponential schemes must agree with SO(4).
    for scheme in [Scheme::ExponentialMidpoint, Scheme::Magnus4] {
        let rec = Reconstruction::new(&body, &traj, scheme);
        let q = rec
            .matrix(&so4_basis(), omega, &SMatrix::<f64, 4, 4>::identity())
            .unwrap();
        let ad = rec.adjoint::<6>(&SMatrix::<f64, 6, 6>::identity()).unwrap();
        let diff = q
            .iter()
            .zip(&ad)
            .map(|(q, a)| (ad_of(q) - a).amax())
            .fold(0.0, f64::max);
        println!("so(4), {scheme:?}: |Ad(Q_SO4) - adjoint| = {diff:.2e}");
        assert!(diff < 1e-12, "{scheme:?}: {diff:e}");
    }
}

/// `max_n |Ad_{g_n}^{-T} mu_n - mu_0|` and the worst automorphism defect along the path.
fn adjoint_momentum_drift<S, const N: usize, const K: usize>(
    sys: &S,
    x0: SVector<f64, N>,
    method: Method,
    scheme: Scheme,
    h: f64,
) -> (f64, f64)
where
    S: EulerPoincare<N>,
{
    let traj = run(sys, x0, method, h, 100.0);
    let ad = Reconstruction::new(sys, &traj, scheme)
        .adjoint::<K>(&SMatrix::<f64, K, K>::identity())
        .unwrap();
    let mu0 = momentum_part::<K, N>(&x0);
    let drift = ad
        .iter()
        .zip(traj.states())
        .map(|(g, x)| (spatial_momentum(g, &momentum_part::<K, N>(x)).unwrap() - mu0).amax())
        .fold(0.0, f64::max);
    let defect = ad
        .iter()
        .map(|g| automorphism_defect(sys.info().structure_constants, g))
        .fold(0.0, f64::max);
    (drift, defect)
}

#[test]
fn cayley_midpoint_keeps_the_spatial_momentum_of_so4_and_kirchhoff_exactly() {
    let so4 = RigidBodySo4::default();
    let m0 = SVector::<f64, 6>::from([0.3, -0.5, 0.2, 0.7, 0.1, -0.4]);
    let fluid = Kirchhoff::default();
    let k0 = SVector::<f64, 6>::from([0.3, 0.1, -0.2, 1.0, 0.2, 0.1]);
    for (name, (cay, cay_defect), (exp, _)) in [
        (
            "so(4) body",
            adjoint_momentum_drift::<_, 6, 6>(
                &so4,
                m0,
                Method::ImplicitMidpoint,
                Scheme::CayleyMidpoint,
                0.1,
            ),
            adjoint_momentum_drift::<_, 6, 6>(
                &so4,
                m0,
                Method::ImplicitMidpoint,
                Scheme::ExponentialMidpoint,
                0.1,
            ),
        ),
        (
            "Kirchhoff",
            adjoint_momentum_drift::<_, 6, 6>(
                &fluid,
                k0,
                Method::ImplicitMidpoint,
                Scheme::CayleyMidpoint,
                0.1,
            ),
            adjoint_momentum_drift::<_, 6, 6>(
                &fluid,
                k0,
                Method::ImplicitMidpoint,
                Scheme::ExponentialMidpoint,
                0.1,
            ),
        ),
    ] {
        println!(
            "{name}, h = 0.1, t in [0, 100]: |Ad^-T mu - mu0| Cayley {cay:.2e} (automorphism \
             defect {cay_defect:.2e}), exponential {exp:.2e}"
        );
        assert!(cay < 1e-12, "{name}: {cay:e}");
        // cay(ad X) is an automorphism for these algebras (it need not be in general).
        assert!(cay_defect < 1e-12, "{name}: {cay_defect:e}");
        assert!(
            exp > 1e-6,
            "{name}: the exponential midpoint has no exact identity: {exp:e}"
        );
    }
}

#[test]
fn kirchhoff_rigid_motion_keeps_the_spatial_impulse() {
    let fluid = Kirchhoff::default();
    let k0 = SVector::<f64, 6>::from([0.3, 0.1, -0.2, 1.0, 0.2, 0.1]);
    let traj = run(&fluid, k0, Method::ImplicitMidpoint, 0.1, 100.0);
    let g0 = Matrix4::identity();
    let rec = Reconstruction::new(&fluid, &traj, Scheme::CayleyMidpoint);
    let (g, r) = (
        rec.rigid_motion(&g0).unwrap(),
        rec.attitude(&Matrix3::identity()).unwrap(),
    );
    let p = |x: &SVector<f64, 6>| Vector3::new(x[3], x[4], x[5]);
    let mut impulse: f64 = 0.0;
    let mut rotation: f64 = 0.0;
    for ((g, r), x) in g.iter().zip(&r).zip(traj.states()) {
        let rot = groups::se3::rotation(g);
        impulse = impulse.max((rot * p(x) - p(&k0)).amax());
        rotation = rotation.max((rot - r).amax());
    }
    println!("Kirchhoff: |R P - P0| = {impulse:.2e}; |rotation(g) - attitude| = {rotation:.2e}");
    assert!(
        impulse < 1e-12 && rotation < 1e-13,
        "{impulse:e}, {rotation:e}"
    );
    // The body moves: the reconstruction is not trivially the identity.
    assert!(groups::se3::translation(g.last().unwrap()).norm() > 1.0);
}

/// The defining matrices `info().matrices` as `D x D` matrices.
fn defining_basis<S: EulerPoincare<N>, const N: usize, const K: usize, const D: usize>(
    sys: &S,
) -> [SMatrix<f64, D, D>; K] {
    let m = sys.info().matrices;
    assert_eq!((m.len(), sys.info().group_dim), (K, D));
    std::array::from_fn(|i| SMatrix::<f64, D, D>::from_row_slice(m[i]))
}

/// `max |[E_i, E_j] - sum_k c_ij^k E_k|` over the basis: the declaration's matrices and its
/// structure constants describe the same algebra.
fn bracket_mismatch<S: EulerPoincare<N>, const N: usize, const K: usize, const D: usize>(
    sys: &S,
) -> f64 {
    let e = defining_basis::<S, N, K, D>(sys);
    let mut worst: f64 = 0.0;
    for i in 0..K {
        for j in 0..K {
            let mut rhs = SMatrix::<f64, D, D>::zeros();
            for &(a, b, k, c) in sys.info().structure_constants {
                if (a, b) == (i, j) {
                    rhs += e[k] * c;
                }
            }
            worst = worst.max((groups::commutator(&e[i], &e[j]) - rhs).amax());
        }
    }
    worst
}

#[test]
fn defining_representation_reconstruction_agrees_with_the_closed_forms() {
    // The general exponential / Cayley on info().matrices against the closed forms of
    // `attitude` (SO(3)) and `rigid_motion` (SE(3)).
    let body = FreeRigidBody::default();
    assert_eq!(bracket_mismatch::<_, 3, 3, 3>(&body), 0.0);
    let traj = run(&body, hlw_state(), Method::Gauss6, 0.05, 20.0);
    let fluid = Kirchhoff::default();
    assert_eq!(bracket_mismatch::<_, 6, 6, 4>(&fluid), 0.0);
    let k0 = SVector::<f64, 6>::from([0.3, 0.1, -0.2, 1.0, 0.2, 0.1]);
    let ktraj = run(&fluid, k0, Method::Gauss6, 0.05, 20.0);
    let g0 = groups::se3::compose(&r0(), &Vector3::new(0.5, -1.0, 2.0));
    for scheme in [
        Scheme::CayleyMidpoint,
        Scheme::ExponentialMidpoint,
        Scheme::Magnus4,
    ] {
        let rec = Reconstruction::new(&body, &traj, scheme);
        let (a, b) = (
            rec.attitude(&r0()).unwrap(),
            rec.defining::<3, 3>(&r0()).unwrap(),
        );
        let so3_diff = a
            .iter()
            .zip(&b)
            .map(|(a, b)| (a - b).amax())
            .fold(0.0, f64::max);
        let rec = Reconstruction::new(&fluid, &ktraj, scheme);
        let (a, b) = (
            rec.rigid_motion(&g0).unwrap(),
            rec.defining::<6, 4>(&g0).unwrap(),
        );
        let se3_diff = a
            .iter()
            .zip(&b)
            .map(|(a, b)| (a - b).amax())
            .fold(0.0, f64::max);
        println!("{scheme:?}: defining vs closed form: so(3) {so3_diff:.1e}, se(3) {se3_diff:.1e}");
        assert!(
            so3_diff < 1e-12 && se3_diff < 1e-12,
            "{scheme:?}: {so3_diff:e}, {se3_diff:e}"
        );
    }
}

#[test]
fn declared_reconstruction_rejects_the_wrong_algebra_or_dimension() {
    let so4 = RigidBodySo4::default();
    let traj = run(
        &so4,
        SVector::<f64, 6>::from([0.3, -0.5, 0.2, 0.7, 0.1, -0.4]),
        Method::Gauss6,
        0.1,
        1.0,
    );
    let rec = Reconstruction::new(&so4, &traj, Scheme::Magnus4);
    let e = rec.attitude(&Matrix3::identity()).unwrap_err();
    assert!(
        matches!(
            e,
            Error::InvalidSetting {
                name: "algebra",
                ..
            }
        ),
        "{e:?}"
    );
    assert!(e.to_string().contains("adjoint"), "{e}");
    let e = rec.rigid_motion(&Matrix4::identity()).unwrap_err();
    assert!(
        matches!(
            e,
            Error::InvalidSetting {
                name: "algebra",
                ..
            }
        ),
        "{e:?}"
    );
    let e = rec.adjoint::<3>(&Matrix3::identity()).unwrap_err();
    assert!(
        matches!(e, Error::InvalidSetting { name: "K", .. }),
        "{e:?}"
    );
    // so(4) is declared by brackets: no defining matrices.
    let e = rec.defining::<6, 4>(&Matrix4::identity()).unwrap_err();
    assert!(
        matches!(
            e,
            Error::InvalidSetting {
                name: "algebra",
                ..
            }
        ),
        "{e:?}"
    );
    let body = FreeRigidBody::default();
    let traj = run(&body, hlw_state(), Method::Gauss6, 0.1, 1.0);
    let rec = Reconstruction::new(&body, &traj, Scheme::Magnus4);
    let e = rec.defining::<3, 4>(&Matrix4::identity()).unwrap_err();
    assert!(
        matches!(e, Error::InvalidSetting { name: "D", .. }),
        "{e:?}"
    );
    let e = rec
        .defining::<2, 3>(&SMatrix::<f64, 3, 3>::identity())
        .unwrap_err();
    assert!(
        matches!(e, Error::InvalidSetting { name: "K", .. }),
        "{e:?}"
    );
    assert!(adjoint_matrices::<2>(so4.info().structure_constants).is_err());
}
