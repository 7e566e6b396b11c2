//! Generated systems equal hand-written ones: the free rigid body, the heavy top with
//! general inertia and an off-axis centre of mass, and Kirchhoff's equations on se(3), at 1000
//! random states each; their Jacobians against the hand-written Jacobian and central
//! differences.

use ep_core::nalgebra::{SMatrix, SVector};
use ep_core::prelude::*;
use ep_core::self_test::SplitMix;
use ep_tests::oracles;

const SAMPLES: usize = 1000;

fn random<const N: usize>(rng: &mut SplitMix) -> SVector<f64, N> {
    SVector::<f64, N>::from_fn(|_, _| rng.uniform(-2.0, 2.0))
}

/// `|a - b| <= tol * max(|b|_inf, 1e-300)` componentwise, relative to the vector's size.
fn assert_close_vec<const N: usize>(
    a: &SVector<f64, N>,
    b: &SVector<f64, N>,
    tol: f64,
    what: &str,
) {
    let scale = b.amax().max(1e-300);
    for i in 0..N {
        assert!(
            (a[i] - b[i]).abs() <= tol * scale,
            "{what}: component {i}: generated {} vs hand-written {} (scale {scale})",
            a[i],
            b[i]
        );
    }
}

fn central_difference<S: LiePoisson<N>, const N: usize>(
    s: &S,
    x: &SVector<f64, N>,
) -> SMatrix<f64, N, N> {
    let mut j = SMatrix::<f64, N, N>::zeros();
    for k in 0..N {
        let h = 1e-5 * x[k].abs().max(1.0);
        let mut xp = *x;
        let mut xm = *x;
        xp[k] += h;
        xm[k] -= h;
        let col = (s.rhs(&xp) - s.rhs(&xm)) / (2.0 * h);
        j.set_column(k, &col);
    }
    j
}

fn assert_close_mat<const N: usize>(
    a: &SMatrix<f64, N, N>,
    b: &SMatrix<f64, N, N>,
    tol: f64,
    what: &str,
) {
    for i in 0..N {
        for k in 0..N {
            assert!(
                (a[(i, k)] - b[(i, k)]).abs() <= tol * (1.0 + b[(i, k)].abs()),
                "{what}: entry ({i},{k}): {} vs {}",
                a[(i, k)],
                b[(i, k)]
            );
        }
    }
}

/// The generated system against the hand-written one at `x`: `rhs` to `rhs_tol` relative, the
/// Jacobian to `jac_tol` against the hand-written Jacobian and to 1e-8 against central
/// differences of the generated `rhs`.
fn assert_matches<G: LiePoisson<N>, H: LiePoisson<N>, const N: usize>(
    gen: &G,
    hand: &H,
    x: &SVector<f64, N>,
    (rhs_tol, jac_tol): (f64, f64),
    what: &str,
) {
    assert_close_vec(&gen.rhs(x), &hand.rhs(x), rhs_tol, &format!("{what} rhs"));
    assert_close_mat(
        &gen.jacobian(x),
        &hand.jacobian(x),
        jac_tol,
        &format!("{what} jacobian vs hand-written"),
    );
    assert_close_mat(
        &gen.jacobian(x),
        &central_difference(gen, x),
        1e-8,
        &format!("{what} jacobian vs FD"),
    );
}

#[test]
fn free_rigid_body_matches_hand_written() {
    let mut rng = SplitMix::new(1);
    for _ in 0..SAMPLES {
        let (i1, i2, i3) = (
            rng.uniform(0.5, 3.0),
            rng.uniform(0.5, 3.0),
            rng.uniform(0.5, 3.0),
        );
        let gen = ep_systems::FreeRigidBody { i1, i2, i3 };
        let hand = oracles::RigidBody { i1, i2, i3 };
        let x: SVector<f64, 3> = random(&mut rng);
        assert_matches(&gen, &hand, &x, (1e-14, 1e-13), "rigid body");
        assert!((gen.energy(&x) - hand.energy(&x)).abs() <= 1e-14 * hand.energy(&x).abs().max(1.0));
    }
}

#[test]
fn heavy_top_matches_hand_written() {
    let mut rng = SplitMix::new(2);
    for _ in 0..SAMPLES {
        let hand = oracles::HeavyTop {
            i1: rng.uniform(0.5, 3.0),
            i2: rng.uniform(0.5, 3.0),
            i3: rng.uniform(0.5, 3.0),
            m: rng.uniform(0.5, 2.0),
            g: rng.uniform(0.5, 10.0),
            chi1: rng.uniform(-1.0, 1.0),
            chi2: rng.uniform(-1.0, 1.0),
            chi3: rng.uniform(-1.0, 1.0),
        };
        let gen = ep_systems::HeavyTop {
            i1: hand.i1,
            i2: hand.i2,
            i3: hand.i3,
            m: hand.m,
            g: hand.g,
            chi1: hand.chi1,
            chi2: hand.chi2,
            chi3: hand.chi3,
        };
        let x: SVector<f64, 6> = random(&mut rng);
        assert_matches(&gen, &hand, &x, (1e-14, 1e-8), "heavy top");
        assert!((gen.energy(&x) - hand.energy(&x)).abs() <= 1e-13 * hand.energy(&x).abs().max(1.0));
        let (cg, ch) = (gen.conserved(&x), hand.conserved(&x));
        assert!((cg[0] - ch[0]).abs() < 1e-13 && (cg[1] - ch[1]).abs() < 1e-13);
    }
}

#[test]
fn kirchhoff_matches_hand_written() {
    let mut rng = SplitMix::new(3);
    for _ in 0..SAMPLES {
        let hand = oracles::Kirchhoff {
            i1: rng.uniform(0.5, 3.0),
            i2: rng.uniform(0.5, 3.0),
            i3: rng.uniform(0.5, 3.0),
            m1: rng.uniform(0.5, 3.0),
            m2: rng.uniform(0.5, 3.0),
            m3: rng.uniform(0.5, 3.0),
        };
        let gen = ep_systems::Kirchhoff {
            i1: hand.i1,
            i2: hand.i2,
            i3: hand.i3,
            m1: hand.m1,
            m2: hand.m2,
            m3: hand.m3,
        };
        let x: SVector<f64, 6> = random(&mut rng);
        assert_matches(&gen, &hand, &x, (1e-14, 1e-8), "kirchhoff");
    }
}

/// The same algebra declared by its brackets gives the same right-hand side as `algebra = so3`.
mod declared_so3 {
    use ep_core::prelude::*;

    #[euler_poincare(
        algebra(basis = [e1, e2, e3], brackets = [[e1, e2] = e3, [e2, e3] = e1, [e3, e1] = e2]),
        velocity = [w1, w2, w3],
        momentum = [p1, p2, p3],
        advected(gamma = [g1, g2, g3], rep(
            e1 = [[0, 0, 0], [0, 0, -1], [0, 1, 0]],
            e2 = [[0, 0, 1], [0, 0, 0], [-1, 0, 0]],
            e3 = [[0, -1, 0], [1, 0, 0], [0, 0, 0]],
        )),
        lagrangian = 0.5 * (i1 * w1 * w1 + i2 * w2 * w2 + i3 * w3 * w3)
            - m * g * (chi1 * g1 + chi2 * g2 + chi3 * g3),
        conserved(gravity_norm = g1 * g1 + g2 * g2 + g3 * g3, spin_along_gravity = p1 * g1 + p2 * g2 + p3 * g3),
    )]
    pub struct DeclaredTop {
        pub i1: f64,
        pub i2: f64,
        pub i3: f64,
        pub m: f64,
        pub g: f64,
        pub chi1: f64,
        pub chi2: f64,
        pub chi3: f64,
    }
}

#[test]
fn declared_brackets_equal_builtin_so3() {
    let mut rng = SplitMix::new(4);
    for _ in 0..SAMPLES {
        let p: Vec<f64> = (0..8).map(|_| rng.uniform(0.5, 2.0)).collect();
        let builtin = ep_systems::HeavyTop {
            i1: p[0],
            i2: p[1],
            i3: p[2],
            m: p[3],
            g: p[4],
            chi1: p[5],
            chi2: p[6],
            chi3: p[7],
        };
        let declared = declared_so3::DeclaredTop {
            i1: p[0],
            i2: p[1],
            i3: p[2],
            m: p[3],
            g: p[4],
            chi1: p[5],
            chi2: p[6],
            chi3: p[7],
        };
        let x: SVector<f64, 6> = random(&mut rng);
        assert_eq!(
            builtin.rhs(&x),
            declared.rhs(&x),
            "identical right-hand sides (bitwise)"
        );
        assert_eq!(builtin.jacobian(&x), declared.jacobian(&x));
    }
}

/// Each declaration above, declared at run time from its own text, computes what its generated
/// code computes, bit for bit, with the same metadata (`ep_tests::twins`; the twin check of
/// every declaration in the workspace, `declare/tape_schedule.rs`, finds this one).
#[test]
fn the_declaration_here_is_its_declared_twin() {
    let top = declared_so3::DeclaredTop {
        i1: 1.0,
        i2: 1.7,
        i3: 2.3,
        m: 0.8,
        g: 9.81,
        chi1: 0.1,
        chi2: -0.25,
        chi3: 0.6,
    };
    ep_tests::twins::regular_twin(include_str!("macro_equivalence.rs"), "DeclaredTop", &top);
}
