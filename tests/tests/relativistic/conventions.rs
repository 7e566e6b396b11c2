//! The sign conventions of the relativistic particle, each checked against an independent
//! physical statement rather than against the code's own formulas: the Lorentz force turns a
//! positive charge clockwise seen from +B; a spin at rest precesses as ds/dt = mu x B; the
//! rest mass is shifted by the magnetic energy -mu.B; S^12 = +lambda for spin along +z; and the
//! fields are solutions of the vacuum Maxwell equations with the gradients they report.

use ep_core::nalgebra::{Matrix4, Vector3, Vector4};
use ep_core::VectorField;
use ep_systems::relativistic::bmt::Bmt;
use ep_systems::relativistic::charged::ChargedSpinningParticle;
use ep_systems::relativistic::fields::{electric_magnetic, field_tensor};
use ep_systems::relativistic::fields::{
    ExternalField, MagneticQuadrupole, PlaneWave, UniformField,
};
use ep_systems::relativistic::observe::instantaneous_rates;
use ep_systems::relativistic::tensor::ETA;

const ORIGIN: Vector4<f64> = Vector4::new(0.0, 0.0, 0.0, 0.0);

#[test]
fn positive_charge_circles_clockwise_seen_from_plus_b() {
    // dp/dt = e v x B with v = +x, B = +z gives -y: clockwise from above, for both models.
    let field = UniformField::magnetic(Vector3::z());
    let v = Vector3::new(0.8, 0.0, 0.0);
    for e in [1.0, -1.0] {
        let bmt = Bmt::new(1.0, e, 2.0, field).unwrap();
        let x = bmt.initial_state(&ORIGIN, &v, &Vector3::x()).unwrap();
        let f = bmt.derivative(0.0, &x);
        assert!(f[6] * e < 0.0, "du_y/dtau = {} for e = {e}", f[6]);
        let seed = ChargedSpinningParticle::new(1.0, e, 2.0, 1e-3, field).unwrap();
        let xs = seed.initial_state(&ORIGIN, &v, &Vector3::x()).unwrap();
        let fs = seed.derivative(0.0, &xs);
        assert!(fs[6] * e < 0.0, "dp_y/dtau = {} for e = {e}", fs[6]);
        // The turning rate about +z is negative (clockwise) for e > 0.
        let r = instantaneous_rates(&seed, &xs, &Vector3::z());
        assert!(r.cyclotron * e < 0.0);
    }
}

#[test]
fn field_tensor_layout() {
    let (e, b) = (Vector3::new(1.0, 2.0, 3.0), Vector3::new(4.0, 5.0, 6.0));
    let f = field_tensor(&e, &b);
    // F^0_i = F^i_0 = E_i, F^1_2 = B_3, F^2_3 = B_1, F^3_1 = B_2.
    assert_eq!(
        (f[(0, 1)], f[(2, 0)], f[(1, 2)], f[(2, 3)], f[(3, 1)]),
        (1.0, 2.0, 6.0, 4.0, 5.0)
    );
    // eta F (= F_{mu nu}) is antisymmetric.
    let low = Matrix4::from_diagonal(&Vector4::from(ETA)) * f;
    assert_eq!(low + low.transpose(), Matrix4::zeros());
    assert_eq!(electric_magnetic(&f), (e, b));
}

#[test]
fn spin_at_rest_precesses_as_mu_cross_b() {
    // ds/dt = (g e / 2m) s x B: s = x, B = z gives -(g e / 2m) y (Larmor, sense of mu x B).
    let (g, e, m) = (2.6, 1.5, 2.0);
    let field = UniformField::magnetic(Vector3::z() * 0.7);
    let seed = ChargedSpinningParticle::new(m, e, g, 1e-4, field).unwrap();
    let x = seed
        .initial_state(&ORIGIN, &Vector3::zeros(), &Vector3::x())
        .unwrap();
    let f = seed.derivative(0.0, &x);
    let expect = -g * e / (2.0 * m) * 0.7;
    // Rest-frame spin components (s^23, s^31, s^12) = (s_x, s_y, s_z).
    assert!(
        (f[9] - expect).abs() < 1e-12 * expect.abs(),
        "{} vs {expect}",
        f[9]
    );
    assert!(f[8].abs() < 1e-15 && f[10].abs() < 1e-15);
    let bmt = Bmt::new(m, e, g, field).unwrap();
    let xb = bmt
        .initial_state(&ORIGIN, &Vector3::zeros(), &Vector3::x())
        .unwrap();
    let fb = bmt.derivative(0.0, &xb);
    assert!(
        (fb[10] - expect).abs() < 1e-12 * expect.abs(),
        "{} vs {expect}",
        fb[10]
    );
}

#[test]
fn spin_tensor_component_and_magnetic_energy() {
    // S^12 = +lambda for spin along +z at rest; M - m = -(g e / 2m) lambda s.B = -mu.B.
    let (g, e, m, lam) = (2.4, 0.8, 1.3, 0.01);
    let b = Vector3::new(0.2, -0.5, 0.9);
    let seed = ChargedSpinningParticle::new(m, e, g, lam, UniformField::magnetic(b)).unwrap();
    let x = seed
        .initial_state(&ORIGIN, &Vector3::zeros(), &Vector3::z())
        .unwrap();
    let s = seed.spin_tensor(&x);
    assert!((s[(1, 2)] - lam).abs() < 1e-16 && (s[(2, 1)] + lam).abs() < 1e-16);
    let mu_dot_b = g * e / (2.0 * m) * lam * b[2];
    assert!((seed.dynamical_mass(&x) - m + mu_dot_b).abs() < 1e-15);
    // Anti-aligned spin raises the mass by the same amount.
    let xa = seed
        .initial_state(&ORIGIN, &Vector3::zeros(), &-Vector3::z())
        .unwrap();
    assert!((seed.dynamical_mass(&xa) - m - mu_dot_b).abs() < 1e-15);
    // The momentum is M u.
    assert!((x[4] - seed.dynamical_mass(&x)).abs() < 1e-15);
}

fn fields() -> Vec<Box<dyn ExternalField>> {
    vec![
        Box::new(UniformField::new(
            Vector3::new(0.1, 0.2, -0.3),
            Vector3::new(0.5, 0.1, 0.2),
        )),
        Box::new(MagneticQuadrupole {
            b0: Vector3::new(0.1, 0.0, 0.4),
            gradient: 0.7,
        }),
        Box::new(
            PlaneWave::new(
                0.4,
                1.3,
                Vector3::new(0.3, -0.2, 1.0),
                Vector3::new(1.0, 0.5, 0.0),
                0.2,
            )
            .unwrap(),
        ),
    ]
}

#[test]
fn fields_solve_the_vacuum_maxwell_equations() {
    let z = Vector4::new(0.3, -0.7, 0.4, 1.1);
    for (n, f) in fields().iter().enumerate() {
        let g = f.gradient(&z);
        // d_mu F^{mu nu} = sum_mu d_mu F^mu_a eta^{a nu} = 0 (no sources).
        for nu in 0..4 {
            let div: f64 = (0..4).map(|mu| g[mu][(mu, nu)] * ETA[nu]).sum();
            assert!(div.abs() < 1e-14, "field {n}: div F^(mu {nu}) = {div}");
        }
        // d_l F_{mn} + d_m F_{nl} + d_n F_{lm} = 0 with F_{mn} = eta_mm F^m_n.
        let low = |s: usize, m: usize, n: usize| ETA[m] * g[s][(m, n)];
        for l in 0..4 {
            for m in 0..4 {
                for k in 0..4 {
                    let c = low(l, m, k) + low(m, k, l) + low(k, l, m);
                    assert!(c.abs() < 1e-14, "field {n}: Bianchi ({l}{m}{k}) = {c}");
                }
            }
        }
    }
}

#[test]
fn field_gradients_match_finite_differences() {
    let z = Vector4::new(0.3, -0.7, 0.4, 1.1);
    for (n, f) in fields().iter().enumerate() {
        let (g, h) = (f.gradient(&z), f.second_gradient(&z));
        for s in 0..4 {
            let d = 1e-5;
            let (mut zp, mut zm) = (z, z);
            zp[s] += d;
            zm[s] -= d;
            let fd = (f.tensor(&zp) - f.tensor(&zm)) / (2.0 * d);
            assert!((fd - g[s]).amax() < 1e-9, "field {n}: d_{s} F");
            let gp = f.gradient(&zp);
            let gm = f.gradient(&zm);
            for r in 0..4 {
                let fd2 = (gp[r] - gm[r]) / (2.0 * d);
                assert!((fd2 - h[s][r]).amax() < 1e-8, "field {n}: d_{s} d_{r} F");
            }
        }
    }
}

#[test]
fn plane_wave_rejects_bad_geometry() {
    assert!(PlaneWave::new(1.0, 1.0, Vector3::zeros(), Vector3::x(), 0.0).is_err());
    assert!(PlaneWave::new(1.0, 1.0, Vector3::x(), Vector3::x() * 2.0, 0.0).is_err());
    assert!(PlaneWave::new(f64::NAN, 1.0, Vector3::x(), Vector3::y(), 0.0).is_err());
    // E is orthogonal to the direction, B = n x E, |E| = |B|.
    let w = PlaneWave::new(2.0, 1.0, Vector3::z(), Vector3::new(1.0, 0.0, 1.0), 0.0).unwrap();
    let (e, b) = electric_magnetic(&w.tensor(&Vector4::zeros()));
    assert!((e - Vector3::x() * 2.0).norm() < 1e-15 && (b - Vector3::y() * 2.0).norm() < 1e-15);
}

#[test]
fn invalid_parameters_are_errors() {
    let f = UniformField::magnetic(Vector3::z());
    assert!(ChargedSpinningParticle::new(0.0, 1.0, 2.0, 0.1, f).is_err());
    assert!(ChargedSpinningParticle::new(1.0, f64::NAN, 2.0, 0.1, f).is_err());
    assert!(ChargedSpinningParticle::new(1.0, 1.0, 2.0, -0.1, f).is_err());
    assert!(Bmt::new(-1.0, 1.0, 2.0, f).is_err());
    let seed = ChargedSpinningParticle::new(1.0, 1.0, 2.0, 0.1, f).unwrap();
    assert!(seed
        .initial_state(&ORIGIN, &Vector3::zeros(), &Vector3::zeros())
        .is_err());
    // A field so strong that M = m - alpha S.F <= 0 for aligned spin.
    let strong = ChargedSpinningParticle::new(
        1.0,
        1.0,
        2.0,
        0.1,
        UniformField::magnetic(Vector3::z() * 20.0),
    )
    .unwrap();
    assert!(strong
        .initial_state(&ORIGIN, &Vector3::zeros(), &Vector3::z())
        .is_err());
}
