//! The g-2 API (what `ep g2` calls) against the measured numbers of reference.json: the muon in
//! the Fermilab ring (1.4513 T, magic gamma) has f_a = a_mu e B / (2 pi m_mu) = 229.08 kHz, and
//! the electron 32.46 MHz per tesla (Fan et al. 2023), for both models.

use ep_systems::relativistic::constants;
use ep_systems::relativistic::g2::{run, Energy, G2Config, G2Model, Particle};
use ep_tests::reference;

#[test]
fn constants_are_the_reference_values() {
    assert_eq!(constants::MUON_ANOMALY, reference::number("/muon_g2/a_mu"));
    assert_eq!(
        constants::ELECTRON_ANOMALY,
        reference::number("/electron_g2/a_e")
    );
    let p = Particle::muon();
    assert!(
        (p.magic_gamma().unwrap() / reference::number("/muon_g2/gamma_magic") - 1.0).abs() < 1e-14
    );
}

#[test]
fn muon_at_the_magic_momentum_in_the_fermilab_field() {
    let f_ref = reference::number("/muon_g2/f_a_Hz");
    let fc_ref = reference::number("/muon_g2/f_cyclotron_Hz_at_magic");
    let b = reference::number("/muon_g2/B_T");
    for model in [G2Model::Bmt, G2Model::Seed] {
        let r = run(&G2Config::new(Particle::muon(), b, Energy::Magic).model(model)).unwrap();
        assert_eq!(r.model, model);
        assert!(
            (r.f_a_theory_hz / f_ref - 1.0).abs() < 1e-10,
            "theory {}",
            r.f_a_theory_hz
        );
        assert!(
            (r.f_a_hz / f_ref - 1.0).abs() < 1e-5,
            "{model}: f_a = {} Hz",
            r.f_a_hz
        );
        assert!(
            (r.f_cyclotron_hz / fc_ref - 1.0).abs() < 1e-5,
            "{model}: f_c = {}",
            r.f_cyclotron_hz
        );
        // mu+ (a > 0): the spin runs ahead of the clockwise momentum, d theta/dt < 0.
        assert!(r.omega_a_rad_s < 0.0 && r.omega_a_theory_rad_s < 0.0);
        let json = r.to_json();
        for key in ["\"f_a_hz\"", "\"f_a_theory_hz\"", "\"gamma\"", "\"model\""] {
            assert!(json.contains(key), "{json}");
        }
    }
}

#[test]
fn electron_per_tesla() {
    let per_tesla = reference::number("/electron_g2/f_a_per_tesla_Hz");
    for model in [G2Model::Bmt, G2Model::Seed, G2Model::Reduced] {
        for (b, energy) in [(1.0, Energy::Magic), (2.0, Energy::Gamma(3.0))] {
            let r = run(&G2Config::new(Particle::electron(), b, energy).model(model)).unwrap();
            let f = r.f_a_hz / b;
            assert!(
                (f / per_tesla - 1.0).abs() < 1e-5,
                "{model} {b} T: {f} Hz/T"
            );
            // Negative charge: the precession has the opposite sense to the muon's.
            assert!(r.omega_a_rad_s > 0.0);
        }
    }
}

#[test]
fn invalid_settings_are_errors() {
    let ok = G2Config::new(Particle::muon(), 1.0, Energy::Gamma(2.0));
    let mut c = ok.clone();
    c.field_tesla = 0.0;
    assert!(run(&c).is_err());
    let mut c = ok.clone();
    c.energy = Energy::Gamma(1.0);
    assert!(run(&c).is_err());
    assert!(run(&ok.clone().periods(0.0)).is_err());
    assert!(
        run(&ok.clone().periods(1e9)).is_err(),
        "too many steps must be refused"
    );
    let mut c = ok.clone();
    c.particle.mass_mev = -1.0;
    assert!(run(&c).is_err());
    let mut c = ok.clone();
    c.particle.anomaly = -0.1;
    c.energy = Energy::Magic;
    assert!(run(&c).is_err(), "no magic gamma for a < 0");
    assert!("SEED".parse::<G2Model>().unwrap() == G2Model::Seed);
    assert!("nope".parse::<G2Model>().is_err());
    assert!(Particle::by_name("tau").is_err());
}

#[test]
fn custom_particle_without_anomaly_does_not_precess() {
    let mut p = Particle::by_name("mu").unwrap();
    p.anomaly = 0.0;
    p.charge_e = 2.0;
    let r = run(&G2Config::new(p, 1.0, Energy::Gamma(5.0))).unwrap();
    assert_eq!(r.relative_error, None);
    assert!(r.f_a_hz < 1e-9 * r.f_cyclotron_hz, "{}", r.f_a_hz);
    assert!(r.to_json().contains("\"relative_error\": null"));
}
