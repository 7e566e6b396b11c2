//! The corrected seed equations keep S^{mu nu} p_nu = 0 and p^2 = -M^2 in nonuniform and
//! time-dependent fields (the mass shell is not imposed: it holds only if the force and torque
//! equations are consistent with the Lagrangian), and in a field gradient they give the
//! Stern–Gerlach force +grad(mu.B) = -grad(M), the force of the potential energy -mu.B. The
//! Jacobians the implicit integrators use are exact (checked against central differences).

use ep_core::nalgebra::{SMatrix, SVector, Vector3, Vector4};
use ep_core::{Method, Simulation, VectorField};
use ep_systems::relativistic::alternative::AlternativeSpinningParticle;
use ep_systems::relativistic::bmt::Bmt;
use ep_systems::relativistic::charged::{ChargedSpinningParticle, Equations};
use ep_systems::relativistic::fields::{ExternalField, MagneticQuadrupole, PlaneWave};

fn worst_residuals<F: ExternalField>(
    sys: &ChargedSpinningParticle<F>,
    x0: SVector<f64, 14>,
    dt: f64,
    t_end: f64,
) -> (f64, f64) {
    let traj = Simulation::new(sys, x0)
        .method(Method::Gauss6)
        .dt(dt)
        .t_end(t_end)
        .run()
        .unwrap();
    traj.states().iter().fold((0.0f64, 0.0f64), |acc, x| {
        let r = sys.constraint_residuals(x);
        (acc.0.max(r.0), acc.1.max(r.1))
    })
}

#[test]
fn constraints_hold_in_a_plane_wave() {
    let wave = PlaneWave::new(0.3, 0.7, Vector3::new(0.2, 0.1, 1.0), Vector3::x(), 0.4).unwrap();
    let seed = ChargedSpinningParticle::new(1.0, 1.0, 2.4, 1e-2, wave).unwrap();
    let x0 = seed
        .initial_state(
            &Vector4::new(0.0, 0.1, -0.2, 0.3),
            &Vector3::new(0.3, -0.4, 0.5),
            &Vector3::new(0.2, 0.5, 0.9),
        )
        .unwrap();
    let (sp, shell) = worst_residuals(&seed, x0, 0.05, 200.0);
    assert!(sp < 1e-9, "S.p residual {sp:e}");
    assert!(shell < 1e-9, "p^2 + M^2 residual {shell:e}");
}

#[test]
fn constraints_hold_in_a_quadrupole() {
    let quad = MagneticQuadrupole {
        b0: Vector3::new(0.0, 0.0, 0.5),
        gradient: 0.3,
    };
    let seed = ChargedSpinningParticle::new(1.0, -1.0, 2.4, 1e-2, quad).unwrap();
    let x0 = seed
        .initial_state(
            &Vector4::new(0.0, 1.0, 0.5, 0.0),
            &Vector3::new(0.3, 0.2, 0.1),
            &Vector3::new(0.2, 0.5, 0.9),
        )
        .unwrap();
    let (sp, shell) = worst_residuals(&seed, x0, 0.05, 100.0);
    assert!(sp < 1e-9, "S.p residual {sp:e}");
    assert!(shell < 1e-9, "p^2 + M^2 residual {shell:e}");
}

/// `grad(mu.B)` at `x` for spin direction `s`: `(g e / 2m) lambda grad(s.B)`, with
/// `B = G (y, x, 0)`.
fn grad_mu_b(g: f64, e: f64, m: f64, lam: f64, grad: f64, s: &Vector3<f64>) -> Vector3<f64> {
    Vector3::new(s[1], s[0], 0.0) * (g * e / (2.0 * m) * lam * grad)
}

#[test]
fn stern_gerlach_force_is_plus_grad_mu_dot_b() {
    let (g, e, m, lam, grad) = (2.4, 1.0, 1.0, 1e-5, 0.3);
    let quad = MagneticQuadrupole {
        b0: Vector3::zeros(),
        gradient: grad,
    };
    let seed = ChargedSpinningParticle::new(m, e, g, lam, quad).unwrap();
    let at = Vector4::new(0.0, 1.0, 0.0, 0.0);
    // At (1, 0, 0) B = (0, G, 0): spin along +y (aligned) is pulled to +x, toward larger
    // mu.B; anti-aligned is pushed to -x; and the force is -grad M (M = m - mu.B).
    for s in [Vector3::y(), -Vector3::y(), Vector3::new(0.6, 0.8, 0.0)] {
        let x0 = seed.initial_state(&at, &Vector3::zeros(), &s).unwrap();
        let f = seed.derivative(0.0, &x0);
        let force = Vector3::new(f[5], f[6], f[7]);
        let expect = grad_mu_b(g, e, m, lam, grad, &s);
        // Corrections are O(lambda e B / m^2).
        assert!(
            (force - expect).norm() < 1e-4 * expect.norm(),
            "{force:?} vs {expect:?}"
        );
        // -grad M by central differences of the dynamical mass.
        let minus_grad_m = Vector3::from_fn(|i, _| {
            let h = 1e-4;
            let (mut xp, mut xm) = (x0, x0);
            xp[1 + i] += h;
            xm[1 + i] -= h;
            -(seed.dynamical_mass(&xp) - seed.dynamical_mass(&xm)) / (2.0 * h)
        });
        assert!((force - minus_grad_m).norm() < 1e-4 * expect.norm());
    }
}

#[test]
fn stern_gerlach_motion_trades_magnetic_for_kinetic_energy() {
    // A static magnetic field does no work: p^0 = M gamma is conserved, so as the aligned
    // moment moves to larger mu.B (M falls) it speeds up. Both signs have to agree.
    let (g, e, m, lam, grad) = (2.4, 1.0, 1.0, 1e-3, 0.3);
    let quad = MagneticQuadrupole {
        b0: Vector3::zeros(),
        gradient: grad,
    };
    let seed = ChargedSpinningParticle::new(m, e, g, lam, quad).unwrap();
    let x0 = seed
        .initial_state(
            &Vector4::new(0.0, 1.0, 0.0, 0.0),
            &Vector3::zeros(),
            &Vector3::y(),
        )
        .unwrap();
    let traj = Simulation::new(&seed, x0)
        .method(Method::Gauss6)
        .dt(0.02)
        .t_end(5.0)
        .run()
        .unwrap();
    let x1 = traj.last();
    assert!(
        x1[1] > x0[1] && x1[5] > 0.0,
        "moved to +x: x = {}, p_x = {}",
        x1[1],
        x1[5]
    );
    assert!(seed.dynamical_mass(x1) < seed.dynamical_mass(&x0));
    assert!(
        (x1[4] - x0[4]).abs() < 1e-12 * x0[4],
        "p^0 drifted by {:e}",
        x1[4] - x0[4]
    );
    for x in traj.states() {
        let (sp, shell) = seed.constraint_residuals(x);
        assert!(sp < 1e-9 && shell < 1e-9, "{sp:e} {shell:e}");
    }
}

fn central_jacobian<V: VectorField<N>, const N: usize>(
    f: &V,
    x: &SVector<f64, N>,
) -> SMatrix<f64, N, N> {
    let mut j = SMatrix::<f64, N, N>::zeros();
    for k in 0..N {
        let h = 1e-6 * (1.0 + x[k].abs());
        let (mut xp, mut xm) = (*x, *x);
        xp[k] += h;
        xm[k] -= h;
        j.set_column(
            k,
            &((f.derivative(0.0, &xp) - f.derivative(0.0, &xm)) / (xp[k] - xm[k])),
        );
    }
    j
}

fn assert_exact<V: VectorField<N>, const N: usize>(name: &str, f: &V, x: &SVector<f64, N>) {
    let exact = f.exact_jacobian(0.0, x).unwrap();
    let fd = central_jacobian(f, x);
    let err = (exact - fd).amax();
    assert!(err < 1e-7 * exact.amax().max(1.0), "{name}: {err:e}");
}

#[test]
fn jacobians_are_exact() {
    let wave = PlaneWave::new(0.3, 0.7, Vector3::new(0.2, 0.1, 1.0), Vector3::x(), 0.4).unwrap();
    let quad = MagneticQuadrupole {
        b0: Vector3::new(0.1, 0.0, 0.5),
        gradient: 0.3,
    };
    let (pos, v, s) = (
        Vector4::new(0.3, 1.0, 0.5, -0.2),
        Vector3::new(0.3, 0.2, 0.1),
        Vector3::new(0.2, 0.5, 0.9),
    );
    for eq in [Equations::Corrected, Equations::SeedTypeset] {
        let a = ChargedSpinningParticle::new(1.0, 1.3, 2.4, 0.05, wave)
            .unwrap()
            .with_equations(eq);
        assert_exact("seed, wave", &a, &a.initial_state(&pos, &v, &s).unwrap());
        let b = ChargedSpinningParticle::new(1.0, 1.3, 2.4, 0.05, quad)
            .unwrap()
            .with_equations(eq);
        assert_exact(
            "seed, quadrupole",
            &b,
            &b.initial_state(&pos, &v, &s).unwrap(),
        );
    }
    let bmt = Bmt::new(1.0, 1.3, 2.4, wave).unwrap();
    assert_exact("bmt, wave", &bmt, &bmt.initial_state(&pos, &v, &s).unwrap());
    let alt = AlternativeSpinningParticle::new(1.0, 1.3, 2.4, 0.05, wave).unwrap();
    assert_exact(
        "alternative, wave",
        &alt,
        &alt.initial_state(&pos, &v, &s).unwrap(),
    );
}
