//! The fully reduced charged particle measured by the same g-2 procedure as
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

/// The reduced model in a uniform B for the Lorentz factors below: `omega_a = a e B / m` to
/// 1e-8 for a = 0.2 and 1e-6 for the muon's anomaly (closed form; the BMT and seed models are
/// checked the same way in `uniform_b.rs`).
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

/// At g = 2 the fully reduced particle's spin keeps its angle to the momentum in a uniform B
/// (no anomalous precession), while the momentum turns (natural units m = e = B = 1).
#[test]
fn reduced_model_has_no_relative_precession_at_g_equal_two() {
    use ep_core::nalgebra::{Matrix4, Vector4};
    use ep_systems::relativistic::observe::measure_precession;
    use ep_systems::relativistic::spinning::{field_tensor, ReducedFlow};
    use ep_systems::ReducedChargedParticle;
    let gamma: f64 = 1.5;
    let particle = ReducedChargedParticle {
        m: 1.0,
        lambda: 1e-3,
        e: 1.0,
        g_factor: 2.0,
    };
    let flow = ReducedFlow::new(&particle).unwrap();
    let r = gamma.acosh();
    let mut boost = Matrix4::identity();
    boost[(0, 0)] = r.cosh();
    boost[(1, 1)] = r.cosh();
    boost[(0, 1)] = r.sinh();
    boost[(1, 0)] = r.sinh();
    // body spin axis e3 -> x: spin along the momentum, in the orbit plane
    let mut turn = Matrix4::identity();
    turn[(1, 1)] = 0.0;
    turn[(3, 3)] = 0.0;
    turn[(1, 3)] = 1.0;
    turn[(3, 1)] = -1.0;
    let f = field_tensor([0.0; 3], [0.0, 0.0, 1.0]);
    let x0 = flow
        .initial_state(&f, &(boost * turn), &Vector4::zeros())
        .unwrap();
    let plan = g2::uniform_b_plan(0.0, gamma, 1.0, 10.0, 32).unwrap();
    let m = measure_precession(&flow, x0, &plan).unwrap();
    println!(
        "g = 2: omega_a = {:e}, omega_c = {:e}",
        m.omega_a, m.omega_c
    );
    assert!(
        (m.omega_c.abs() - 1.0 / gamma).abs() < 1e-3 / gamma,
        "the momentum turns: {}",
        m.omega_c
    );
    assert!(
        m.omega_a.abs() < 1e-10 * m.omega_c.abs(),
        "relative precession {:e}",
        m.omega_a
    );
}
