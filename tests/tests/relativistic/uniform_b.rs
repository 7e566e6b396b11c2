//! In a uniform magnetic field the rest-frame spin precesses relative to the momentum at
//! omega_a = a e B / m, independently of gamma (Bargmann, Michel, Telegdi 1959; Jackson,
//! Classical Electrodynamics, eq. 11.171 with E = 0), and the momentum turns at e B / (gamma M).
//! Measured by integrating BMT and the corrected seed equations and fitting the angles.

use ep_core::nalgebra::{Vector3, Vector4};
use ep_systems::relativistic::bmt::Bmt;
use ep_systems::relativistic::charged::ChargedSpinningParticle;
use ep_systems::relativistic::fields::UniformField;
use ep_systems::relativistic::g2::uniform_b_plan;
use ep_systems::relativistic::observe::{measure_precession, PrecessionMeasurement};
use ep_tests::reference;

const ORIGIN: Vector4<f64> = Vector4::new(0.0, 0.0, 0.0, 0.0);

#[derive(Clone, Copy, Debug)]
enum Model {
    Bmt,
    Seed,
}

/// A particle of mass m, charge e, anomaly a moving along +x with Lorentz factor gamma in
/// B along +z, spin along the momentum; `turns` cyclotron turns.
fn measure(
    model: Model,
    a: f64,
    gamma: f64,
    e: f64,
    m: f64,
    b: f64,
    turns: f64,
) -> PrecessionMeasurement {
    let g = 2.0 * (1.0 + a);
    let field = UniformField::magnetic(Vector3::z() * b);
    let v = Vector3::x() * (gamma * gamma - 1.0).sqrt();
    let plan = uniform_b_plan(a, gamma, e.abs() * b / m, turns, 32).unwrap();
    match model {
        Model::Bmt => {
            let sys = Bmt::new(m, e, g, field).unwrap();
            let x0 = sys.initial_state(&ORIGIN, &v, &Vector3::x()).unwrap();
            measure_precession(&sys, x0, &plan).unwrap()
        }
        Model::Seed => {
            let sys = ChargedSpinningParticle::new(m, e, g, 1e-6, field).unwrap();
            let x0 = sys.initial_state(&ORIGIN, &v, &Vector3::x()).unwrap();
            measure_precession(&sys, x0, &plan).unwrap()
        }
    }
}

/// Enough turns for at least one radian of relative precession (and at least 4).
fn turns_for(a: f64, gamma: f64) -> f64 {
    (1.0 / (std::f64::consts::TAU * a * gamma)).ceil().max(4.0)
}

#[test]
fn omega_a_for_a_large_anomaly() {
    let a = 0.2;
    for model in [Model::Bmt, Model::Seed] {
        for gamma in [1.5, 29.3, 100.0] {
            let r = measure(model, a, gamma, 1.0, 1.0, 1.0, 4.0);
            // d theta/dt about +B is -(e/m) a B.
            let rel = (r.omega_a / -a - 1.0).abs();
            assert!(
                rel < 1e-8,
                "{model:?} gamma {gamma}: relative error {rel:e}"
            );
            // The momentum turns clockwise at e B / (gamma m) (here M = m: spin in the plane).
            let rel_c = (r.omega_c * gamma + 1.0).abs();
            assert!(
                rel_c < 1e-9,
                "{model:?} gamma {gamma}: cyclotron error {rel_c:e}"
            );
        }
    }
}

#[test]
fn omega_a_for_the_muon_anomaly() {
    let a = reference::number("/muon_g2/a_mu");
    for model in [Model::Bmt, Model::Seed] {
        for gamma in [1.5, 29.3, 100.0] {
            let r = measure(model, a, gamma, 1.0, 1.0, 1.0, turns_for(a, gamma));
            let rel = (r.omega_a / -a - 1.0).abs();
            assert!(
                rel < 1e-6,
                "{model:?} gamma {gamma}: relative error {rel:e}"
            );
        }
    }
}

#[test]
fn omega_a_scales_as_e_b_over_m_with_its_sign() {
    // m = 2, e = -0.5, B = 3: omega_a = -(e/m) a B = +0.15 a; the charge circles
    // counterclockwise.
    let (a, e, m, b) = (0.2, -0.5, 2.0, 3.0);
    for model in [Model::Bmt, Model::Seed] {
        let gamma = 29.3;
        let r = measure(model, a, gamma, e, m, b, 4.0);
        let expect = -(e / m) * a * b;
        assert!(
            (r.omega_a / expect - 1.0).abs() < 1e-8,
            "{model:?}: {} vs {expect}",
            r.omega_a
        );
        let expect_c = -e * b / (gamma * m);
        assert!(
            (r.omega_c / expect_c - 1.0).abs() < 1e-9,
            "{model:?}: {}",
            r.omega_c
        );
    }
}

#[test]
fn no_relative_precession_at_g_equal_two() {
    for model in [Model::Bmt, Model::Seed] {
        for gamma in [1.5, 29.3] {
            let r = measure(model, 0.0, gamma, 1.0, 1.0, 1.0, 4.0);
            // Compare with the cyclotron rate, the natural scale.
            assert!(
                r.omega_a.abs() < 1e-12 * r.omega_c.abs(),
                "{model:?} gamma {gamma}: omega_a = {:e}",
                r.omega_a
            );
        }
    }
}

#[test]
fn momentum_turns_at_e_b_over_gamma_m_with_the_dynamical_mass() {
    // Spin along B: M = m - (g e / 2m) lambda s.B' with the rest-frame B' = gamma B, visibly
    // below m. At g = 2 the hidden velocity vanishes to O(lambda^2), so the orbital frequency
    // is e B / (gamma M) with gamma = p^0 / M.
    let (lam, gamma): (f64, f64) = (1e-4, 1.5);
    let field = UniformField::magnetic(Vector3::z());
    let seed = ChargedSpinningParticle::new(1.0, 1.0, 2.0, lam, field).unwrap();
    let v = Vector3::x() * (gamma * gamma - 1.0).sqrt();
    let x0 = seed.initial_state(&ORIGIN, &v, &Vector3::z()).unwrap();
    let mm = seed.dynamical_mass(&x0);
    assert!((mm - (1.0 - lam * gamma)).abs() < 1e-15, "M = {mm}");
    let plan = uniform_b_plan(0.0, gamma, 1.0, 4.0, 32).unwrap();
    let r = measure_precession(&seed, x0, &plan).unwrap();
    let expect = -1.0 / (gamma * mm);
    let rel = (r.omega_c / expect - 1.0).abs();
    assert!(
        rel < 1e-8,
        "turning rate {} vs e B/(gamma M) = {expect}: {rel:e}",
        r.omega_c
    );
    // ... which is not e B / (gamma m).
    assert!((r.omega_c * gamma + 1.0).abs() > 1e-5);
}
