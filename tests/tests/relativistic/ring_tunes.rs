//! Betatron tunes measured by tracking against the closed forms of the continuous quadrupole:
//! radial nu_x = sqrt(1 - n), vertical nu_y = sqrt(n) (small amplitudes, on momentum).

use ep_systems::relativistic::g2::Particle;
use ep_systems::relativistic::ring::{run, RingConfig};

#[test]
fn measured_tunes_are_the_linear_closed_forms() {
    for n in [0.108, 0.2] {
        let mut c = RingConfig::new(Particle::muon());
        c.field_index = n;
        c.vertical_amplitude_m = 0.005;
        c.radial_amplitude_m = 0.005;
        c.turns = 100;
        let r = run(&c).unwrap();
        let (nu_x, nu_y) = (r.tune_radial.unwrap(), r.tune_vertical.unwrap());
        assert!((nu_x - (1.0 - n).sqrt()).abs() < 2e-5, "n {n}: nu_x {nu_x}");
        assert!((nu_y - n.sqrt()).abs() < 2e-5, "n {n}: nu_y {nu_y}");
        assert_eq!(r.tunes_theory, ((1.0 - n).sqrt(), n.sqrt()));
    }
}

#[test]
fn tunes_are_not_reported_without_betatron_motion() {
    let mut c = RingConfig::new(Particle::muon());
    c.turns = 20;
    let r = run(&c).unwrap();
    assert_eq!((r.tune_radial, r.tune_vertical), (None, None));
}

#[test]
fn bad_ring_settings_are_errors() {
    let mut c = RingConfig::new(Particle::muon());
    c.field_index = 1.5;
    assert!(run(&c).is_err());
    let mut c = RingConfig::new(Particle::muon());
    c.radius_m = Some(-1.0);
    assert!(run(&c).is_err());
    let mut c = RingConfig::new(Particle::muon());
    c.turns = 2;
    assert!(run(&c).is_err());
    let mut c = RingConfig::new(Particle::muon());
    c.momentum_offset = f64::NAN;
    assert!(run(&c).is_err());
}
