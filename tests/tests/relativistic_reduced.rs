//! The fully reduced charged particle (issue 5, item 6) measured by the same g-2 procedure as
//! the Thomas–BMT and the corrected seed models: the precession frequency of the spin relative
//! to the momentum in a uniform magnetic field must be `a e B / (2 pi m)` (the closed form and
//! `reference.json`'s muon value), and agree with the partial reduction (the seed's equations).

use ep_systems::relativistic::g2::{self, Energy, G2Config, G2Model, Particle};
use ep_tests::reference;

#[test]
fn reduced_model_gives_the_muon_anomalous_precession_and_agrees_with_the_seed_model() {
    let field = reference::number("/muon_g2/B_T");
    let reduced =
        g2::run(&G2Config::new(Particle::muon(), field, Energy::Magic).model(G2Model::Reduced))
            .unwrap();
    let seed = g2::run(&G2Config::new(Particle::muon(), field, Energy::Magic).model(G2Model::Seed))
        .unwrap();
    let expected = reference::number("/muon_g2/f_a_Hz");
    let rel = (reduced.f_a_hz - expected) / expected;
    let agree = (reduced.f_a_hz - seed.f_a_hz) / seed.f_a_hz;
    println!(
        "reduced f_a = {} Hz ({rel:e} from reference), seed {} Hz, reduced vs seed {agree:e}",
        reduced.f_a_hz, seed.f_a_hz
    );
    assert!(rel.abs() < 1e-5, "{rel:e}");
    assert!(agree.abs() < 1e-8, "{agree:e}");
}

/// The reduced model in a uniform B for the Lorentz factors: `omega_a = a e B / m` to
/// 1e-8 for a = 0.2 and 1e-6 for the muon's anomaly (closed form; the BMT and seed models are
/// checked the same way in `relativistic_uniform_b.rs`).
#[test]
fn reduced_model_anomalous_precession_for_several_lorentz_factors() {
    let field = 1.0;
    for (anomaly, tolerance) in [(0.2, 1e-8), (reference::number("/muon_g2/a_mu"), 1e-6)] {
        for gamma in [1.5, 29.3, 100.0] {
            let mut particle = Particle::muon();
            particle.anomaly = anomaly;
            let r = g2::run(
                &G2Config::new(particle, field, Energy::Gamma(gamma)).model(G2Model::Reduced),
            )
            .unwrap();
            let rel = (r.f_a_hz - r.f_a_theory_hz) / r.f_a_theory_hz;
            println!("a = {anomaly}, gamma = {gamma}: reduced f_a relative error {rel:e}");
            assert!(
                rel.abs() < tolerance,
                "a = {anomaly}, gamma = {gamma}: {rel:e}"
            );
        }
    }
}
