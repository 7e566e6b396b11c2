//! In a uniform electric field orthogonal to the motion the rest-frame spin turns relative to
//! the momentum at (e/m) (a - 1/(gamma^2 - 1)) beta x E (Jackson, Classical Electrodynamics,
//! eq. 11.171 with B = 0), which vanishes at the magic gamma = sqrt(1 + 1/a), the principle of
//! the BNL and Fermilab storage rings. Checked on the exact instantaneous rates (forward-mode
//! derivatives along the flow) of BMT and of the corrected seed equations.

use ep_core::nalgebra::{SVector, Vector3, Vector4};
use ep_core::VectorField;
use ep_systems::relativistic::bmt::Bmt;
use ep_systems::relativistic::charged::ChargedSpinningParticle;
use ep_systems::relativistic::fields::UniformField;
use ep_systems::relativistic::observe::{instantaneous_rates, Rates, SpinObservables};
use ep_tests::reference;

const ORIGIN: Vector4<f64> = Vector4::new(0.0, 0.0, 0.0, 0.0);

/// Velocity along +y, E along +x (so beta x E is along -z), spin in the plane at angle chi.
fn rates<S, const N: usize>(sys: &S, x: &SVector<f64, N>) -> Rates
where
    S: SpinObservables<N> + VectorField<N>,
{
    instantaneous_rates(sys, x, &Vector3::z())
}

fn bmt_formula(e: f64, m: f64, a: f64, gamma: f64, e_field: f64) -> f64 {
    let beta = (1.0 - 1.0 / (gamma * gamma)).sqrt();
    // (beta x E) . z = beta E (y x x) . z = -beta E.
    (e / m) * (a - 1.0 / (gamma * gamma - 1.0)) * (-beta * e_field)
}

fn both_models(e: f64, m: f64, a: f64, gamma: f64, ef: f64, chi: f64) -> (f64, f64) {
    let g = 2.0 * (1.0 + a);
    let field = UniformField::electric(Vector3::x() * ef);
    let v = Vector3::y() * (gamma * gamma - 1.0).sqrt();
    let spin = Vector3::new(chi.cos(), chi.sin(), 0.0);
    let bmt = Bmt::new(m, e, g, field).unwrap();
    let xb = bmt.initial_state(&ORIGIN, &v, &spin).unwrap();
    let seed = ChargedSpinningParticle::new(m, e, g, 1e-6, field).unwrap();
    let xs = seed.initial_state(&ORIGIN, &v, &spin).unwrap();
    (rates(&bmt, &xb).precession, rates(&seed, &xs).precession)
}

#[test]
fn relative_precession_rate_in_an_electric_field() {
    let a_mu = reference::number("/muon_g2/a_mu");
    for (e, m, ef) in [(1.0f64, 1.0f64, 0.7f64), (-0.6, 1.7, 2.3)] {
        for a in [0.2, a_mu] {
            for gamma in [1.5, 29.3, 100.0] {
                for chi in [0.0, 1.1] {
                    let expect = bmt_formula(e, m, a, gamma, ef);
                    let (b, s) = both_models(e, m, a, gamma, ef, chi);
                    for (name, got) in [("bmt", b), ("seed", s)] {
                        let rel = (got / expect - 1.0).abs();
                        assert!(
                            rel < 1e-7,
                            "{name} e {e} a {a} gamma {gamma}: {got:e} vs {expect:e} ({rel:e})"
                        );
                    }
                }
            }
        }
    }
}

#[test]
fn no_relative_precession_at_the_magic_gamma() {
    let a_mu = reference::number("/muon_g2/a_mu");
    let magic_ref = reference::number("/muon_g2/gamma_magic");
    assert!(((1.0 + 1.0 / a_mu).sqrt() / magic_ref - 1.0).abs() < 1e-14);
    for (e, m, ef) in [(1.0f64, 1.0f64, 0.7f64), (-0.6, 1.7, 2.3)] {
        for a in [0.2, a_mu] {
            let magic = (1.0f64 + 1.0 / a).sqrt();
            let scale = (e * ef / m).abs();
            let (b, s) = both_models(e, m, a, magic, ef, 0.4);
            assert!(b.abs() < 1e-10 * scale, "bmt a {a}: {b:e}");
            assert!(s.abs() < 1e-10 * scale, "seed a {a}: {s:e}");
            // Away from it the rate is of order a e E / m.
            let (b1, _) = both_models(e, m, a, 0.9 * magic, ef, 0.4);
            assert!(b1.abs() > 0.1 * a * scale);
        }
    }
}
