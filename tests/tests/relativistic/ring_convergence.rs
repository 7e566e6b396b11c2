//! The f_a measurement is converged: the window (weight sin^4(pi t / T)) in the number of
//! turns, the integrator in its tolerance, and the samples in their number per turn.
//! References: the longest run, the run at `rtol = 1e-13`, the run with 32 samples a turn.

use ep_systems::relativistic::g2::Particle;
use ep_systems::relativistic::ring::{run, RingConfig};

fn config(delta: f64, vertical: f64, radial: f64, turns: usize) -> RingConfig {
    let mut c = RingConfig::new(Particle::muon());
    c.momentum_offset = delta;
    c.vertical_amplitude_m = vertical;
    c.radial_amplitude_m = radial;
    c.turns = turns;
    c
}

fn f_a(c: &RingConfig) -> f64 {
    run(c).unwrap().f_a_hz
}

#[test]
fn windowed_f_a_converges_once_the_window_spans_several_g2_periods() {
    let at = |turns| f_a(&config(1e-3, 0.04, 0.0, turns));
    let reference = at(400);
    let rel = |f: f64| (f / reference - 1.0).abs();
    // 20 turns is less than one g-2 period (29.3 turns): the modulation of the projected angle
    // at twice the g-2 frequency is not averaged out.
    assert!(rel(at(20)) > 1e-8);
    assert!(rel(at(100)) < 1e-10, "{}", rel(at(100)));
    assert!(rel(at(200)) < 1e-10);
}

/// The accuracy the throughput is quoted at: the default tolerance measures `f_a` to better
/// than `1e-10` relative (the spin-momentum phase to `1e-10` of its advance per turn) across
/// the momentum offsets and amplitudes of the correction tables.
#[test]
fn f_a_is_converged_in_the_integrator_tolerance() {
    for c in [
        config(1e-3, 0.04, 0.0, 100),
        config(0.02, 0.0, 0.0, 100),
        config(0.0, 0.5, 0.0, 100),
        config(1e-3, 0.01, 0.01, 100),
    ] {
        let default = f_a(&c);
        let mut tight = c.clone();
        tight.rtol = 1e-13;
        let tight = f_a(&tight);
        let rel = (default / tight - 1.0).abs();
        assert!(rel < 5e-11, "{c:?}: {default} {tight} ({rel:e})");
    }
}

#[test]
fn f_a_is_converged_in_the_samples_per_turn() {
    let c = config(1e-3, 0.04, 0.01, 100);
    let mut fine = c.clone();
    fine.samples_per_turn = 32;
    let (default, fine) = (f_a(&c), f_a(&fine));
    assert!((default / fine - 1.0).abs() < 1e-13, "{default} {fine}");
}
