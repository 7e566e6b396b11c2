//! The beam-dynamics corrections to f_a measured by tracking in the pinned ring, against the
//! analytic estimates (Farley 1972; Fermilab Run-1 beam dynamics, PRAB 24, 044002 (2021)):
//! C_p = n A^2 / (4 R0^2), C_e = 2 n (1 - n) beta^2 rho_e^2 / R0^2, f_measured = f_a (1 - C_e -
//! C_p). The references are those closed forms (and, for the baseline, `a e B / 2 pi m`).

use ep_systems::relativistic::g2::{G2Model, Particle};
use ep_systems::relativistic::ring::{run, RingConfig, RingResult};

fn ring(delta: f64, amplitude: f64, turns: usize) -> RingResult {
    let mut c = RingConfig::new(Particle::muon());
    c.momentum_offset = delta;
    c.vertical_amplitude_m = amplitude;
    c.turns = turns;
    run(&c).unwrap()
}

#[test]
fn on_the_magic_orbit_f_a_is_a_e_b_over_2_pi_m() {
    let r = ring(0.0, 0.0, 200);
    assert!(r.measured_shift.abs() < 2e-10, "{}", r.measured_shift);
    // By hand from the constants: a e B c^2 / (2 pi m c^2) = 0.001165920705 * 1.4513 T *
    // c^2 / 105.6583755 MeV / 2 pi = 229 078.23 Hz; R0 = gamma_m beta_m m c / (e B0) = 7.11200 m.
    assert!(
        (r.f_a_theory_hz - 229_078.23).abs() < 0.01,
        "{}",
        r.f_a_theory_hz
    );
    assert!((r.radius_m - 7.111996).abs() < 1e-5, "{}", r.radius_m);
}

#[test]
fn pitch_shift_agrees_with_the_estimate_for_small_amplitudes() {
    for amplitude in [0.01, 0.045] {
        let r = ring(0.0, amplitude, 200);
        let ratio = r.measured_shift / r.pitch_correction;
        assert!((ratio - 1.0).abs() < 0.01, "A = {amplitude}: ratio {ratio}");
        assert_eq!(r.electric_correction, 0.0);
    }
}

#[test]
fn electric_field_shift_agrees_with_the_estimate_for_small_offsets() {
    for delta in [-1e-3, 1e-3, 2e-3] {
        let r = ring(delta, 0.0, 200);
        let ratio = r.measured_shift / r.electric_correction;
        assert!((ratio - 1.0).abs() < 0.01, "delta = {delta}: ratio {ratio}");
        // The first-order closed orbit rho_e = R0 delta / (1 - n): 7.97 mm per 1e-3.
        let first_order = r.radius_m * delta / (1.0 - r.field_index);
        assert!((r.closed_orbit_m / first_order - 1.0).abs() < 3.0 * delta.abs());
    }
}

#[test]
fn the_two_corrections_add() {
    let r = ring(1e-3, 0.04, 200);
    let ratio = r.measured_shift / (r.pitch_correction + r.electric_correction);
    assert!((ratio - 1.0).abs() < 0.01, "ratio {ratio}");
}

/// Where the electric-field estimate stops holding: the estimate is the leading term in delta;
/// the next term (from `a - 1/(gamma^2 - 1)` and the closed orbit beyond first order) changes the
/// shift by a fraction proportional to delta, so the estimate is low for delta < 0 and high for
/// delta > 0, by about 1.6 delta: 3 % at |delta| = 0.02.
#[test]
fn electric_estimate_fails_at_percent_momentum_offsets_with_an_odd_error() {
    let high = ring(0.02, 0.0, 200);
    let low = ring(-0.02, 0.0, 200);
    let (rh, rl) = (
        high.measured_shift / high.electric_correction - 1.0,
        low.measured_shift / low.electric_correction - 1.0,
    );
    assert!(rh < -0.02 && rl > 0.02, "{rh} {rl}");
    assert!(((rh + rl) / rh).abs() < 0.2, "odd in delta: {rh} {rl}");
}

/// The vertical force of the continuous quadrupole is exactly linear in y, so the pitch estimate
/// holds far beyond any aperture: its error grows like (A / R0)^2 (from cos psi beyond second
/// order and the kinetic energy the potential takes), 0.07 % at A = 1 m.
#[test]
fn pitch_estimate_holds_to_large_amplitudes() {
    let r = ring(0.0, 0.5, 200);
    let ratio = r.measured_shift / r.pitch_correction;
    assert!((ratio - 1.0).abs() < 1e-3, "ratio {ratio}");
    assert!(ratio > 1.0, "the error has a sign: {ratio}");
}

/// An independent path: the seed's model (force, torque and the velocity closure of the spin
/// tensor) gives the same shift as BMT.
#[test]
fn seed_model_measures_the_same_shift_as_bmt() {
    let mut c = RingConfig::new(Particle::muon());
    c.momentum_offset = 1e-3;
    c.vertical_amplitude_m = 0.04;
    c.turns = 100;
    let bmt = run(&c).unwrap();
    c.model = G2Model::Seed;
    let seed = run(&c).unwrap();
    assert!(
        (seed.measured_shift - bmt.measured_shift).abs() < 1e-3 * bmt.measured_shift,
        "{} {}",
        seed.measured_shift,
        bmt.measured_shift
    );
}

#[test]
fn the_reduced_model_is_refused_in_the_ring() {
    let mut c = RingConfig::new(Particle::muon());
    c.model = G2Model::Reduced;
    let e = run(&c).unwrap_err().to_string();
    assert!(e.contains("homogeneous"), "{e}");
}
