//! The f_a window is long enough: the windowed mean rate (weight sin^4(pi t / T)) is converged in
//! the number of turns and in the integrator's tolerance. Reference: the longest run.

use ep_systems::relativistic::g2::Particle;
use ep_systems::relativistic::ring::{run, RingConfig};

fn f_a(turns: usize, rtol: f64) -> f64 {
    let mut c = RingConfig::new(Particle::muon());
    c.momentum_offset = 1e-3;
    c.vertical_amplitude_m = 0.04;
    c.turns = turns;
    c.rtol = rtol;
    run(&c).unwrap().f_a_hz
}

#[test]
fn windowed_f_a_converges_once_the_window_spans_several_g2_periods() {
    let reference = f_a(400, 1e-12);
    let rel = |f: f64| (f / reference - 1.0).abs();
    // 20 turns is less than one g-2 period (29.3 turns): the modulation of the projected angle
    // at twice the g-2 frequency is not averaged out.
    assert!(rel(f_a(20, 1e-12)) > 1e-8);
    assert!(rel(f_a(100, 1e-12)) < 1e-10, "{}", rel(f_a(100, 1e-12)));
    assert!(rel(f_a(200, 1e-12)) < 1e-10);
}

#[test]
fn f_a_is_converged_in_the_integrator_tolerance() {
    let (default, tight) = (f_a(100, 1e-12), f_a(100, 1e-13));
    assert!((default / tight - 1.0).abs() < 2e-10, "{default} {tight}");
}
