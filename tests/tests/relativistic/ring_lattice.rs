//! The ring element by element: discrete quadrupole stations (`--quads K --quad-coverage F`),
//! the spin tune, and the electric dipole moment. References: the continuous ring's run for
//! coverage 1 (an independent path: no edges at all), the one-turn transfer matrix of the
//! lattice's thick lenses for the tunes (`ring::Lattice`, checked against its closed forms in
//! its own unit tests), `a gamma` for the spin tune, and for the EDM the closed forms of the
//! tilted precession on the magic orbit, `tan(tilt) = eta beta / (2 a)` and `f_a = f_a(0) /
//! cos(tilt)`.

use ep_systems::relativistic::g2::{G2Model, Particle};
use ep_systems::relativistic::ring::{run, RingConfig, RingResult};

fn config(quads: usize, coverage: f64, turns: usize) -> RingConfig {
    let mut c = RingConfig::new(Particle::muon());
    c.quads = quads;
    c.quad_coverage = coverage;
    c.turns = turns;
    c
}

fn rel(a: f64, b: f64) -> f64 {
    (a / b - 1.0).abs()
}

/// Four stations covering the whole ring stop the integrator at four edges a turn where the
/// field does not change: the same f_a as the continuous ring without edges.
#[test]
fn four_full_stations_reproduce_the_continuous_ring() {
    for (delta, amplitude) in [(1e-3, 0.04), (0.0, 0.0)] {
        let mut continuous = config(1, 1.0, 100);
        continuous.momentum_offset = delta;
        continuous.vertical_amplitude_m = amplitude;
        let mut stations = continuous.clone();
        stations.quads = 4;
        let (a, b) = (run(&continuous).unwrap(), run(&stations).unwrap());
        println!(
            "delta {delta}, A {amplitude}: f_a {} vs {} ({:e}); steps {} vs {}",
            a.f_a_hz,
            b.f_a_hz,
            rel(b.f_a_hz, a.f_a_hz),
            a.tracked.stats.steps,
            b.tracked.stats.steps
        );
        assert!(rel(b.f_a_hz, a.f_a_hz) < 1e-9);
        // 400 edges in 100 nominal turns; the off-momentum particle goes round 0.1 % slower.
        assert!(b.tracked.edges >= 399, "{} edges", b.tracked.edges);
        assert_eq!(a.tracked.edges, 0);
    }
}

/// The Fermilab lattice: tunes measured by tracking against the transfer-matrix theory.
#[test]
fn fermilab_lattice_tunes_are_the_transfer_matrix_tunes() {
    let mut c = config(4, 0.43, 100);
    c.vertical_amplitude_m = 0.005;
    c.radial_amplitude_m = 0.005;
    let r = run(&c).unwrap();
    let (nu_x, nu_y) = (r.tune_radial.unwrap(), r.tune_vertical.unwrap());
    let (tx, ty) = r.tunes_theory;
    println!("nu_x {nu_x} vs {tx}, nu_y {nu_y} vs {ty}");
    assert!((nu_x - tx).abs() < 2e-4, "{nu_x} {tx}");
    assert!((nu_y - ty).abs() < 2e-4, "{nu_y} {ty}");
    // Discrete focusing moves the tunes off the continuous closed forms.
    assert!((ty - 0.108f64.sqrt()).abs() > 1e-3);
}

/// On the ideal orbit the spin turns `a gamma` times a turn relative to the momentum.
#[test]
fn spin_tune_is_a_gamma_on_the_ideal_orbit() {
    for (quads, coverage) in [(1, 1.0), (4, 0.43)] {
        let r = run(&config(quads, coverage, 100)).unwrap();
        println!(
            "{quads} x {coverage}: spin tune {} vs {} ({:e})",
            r.spin_tune,
            r.spin_tune_theory,
            rel(r.spin_tune, r.spin_tune_theory)
        );
        assert!(rel(r.spin_tune, r.spin_tune_theory) < 1e-10);
    }
}

fn edm(model: G2Model, eta: f64, quads: usize, coverage: f64, turns: usize) -> RingResult {
    let mut c = config(quads, coverage, turns);
    c.model = model;
    c.edm = eta;
    run(&c).unwrap()
}

/// The window must span many g-2 periods: the tilted precession's horizontal projection turns
/// unevenly (at twice f_a, with a relative depth of about tilt^2 / 2), and the window's leak of
/// that modulation falls as (2 f_a T)^-5; 1000 turns (34 periods) bring it below 1e-10 at
/// eta = 1e-3 (tilt 0.4 rad).
#[test]
fn edm_tilts_the_precession_plane_by_the_closed_form() {
    let turns = 1000;
    let f0 = edm(G2Model::Bmt, 0.0, 1, 1.0, turns).f_a_hz;
    for eta in [1e-6, 1e-5, 1e-4, 1e-3, -1e-4] {
        let r = edm(G2Model::Bmt, eta, 1, 1.0, turns);
        let tilt = r.spin_tilt_theory_rad;
        println!(
            "eta {eta}: tilt {} vs {tilt} ({:e}); f_a {:e}",
            r.spin_tilt_rad,
            rel(r.spin_tilt_rad, tilt),
            rel(r.f_a_hz, f0 / tilt.cos())
        );
        assert!(rel(r.spin_tilt_rad, tilt) < 0.01);
        assert!(rel(r.f_a_hz, f0 / tilt.cos()) < 1e-9);
    }
}

/// The seed's Lagrangian with the dual-tensor coupling, derived by the macro, against BMT with
/// the EDM term: the same f_a and tilt. The seed model's fast spin-boost modes need a tighter
/// tolerance once the spin leaves the midplane: at the default `rtol` the two differ by 2.7e-7
/// at eta = 1e-3, at 1e-12 by 2.7e-10 (continuous ring), and on the Fermilab lattice (restarted
/// at every edge) by 3e-9 at 1e-12 and 1.6e-9 at 1e-13: there the agreement falls short of
/// 1e-9, and is asserted to 2e-9.
#[test]
fn the_seed_model_with_an_edm_agrees_with_bmt() {
    for (eta, quads, coverage, rtol, f_a_tolerance) in [
        (1e-6, 1, 1.0, 1e-12, 1e-9),
        (1e-4, 1, 1.0, 1e-12, 1e-9),
        (1e-3, 1, 1.0, 1e-12, 1e-9),
        (1e-3, 4, 0.43, 1e-13, 2e-9),
    ] {
        let bmt = edm(G2Model::Bmt, eta, quads, coverage, 60);
        let mut c = config(quads, coverage, 60);
        c.model = G2Model::Seed;
        c.edm = eta;
        c.rtol = rtol;
        let seed = run(&c).unwrap();
        println!(
            "eta {eta}, {quads} x {coverage}, rtol {rtol:e}: f_a seed/bmt - 1 = {:e}, tilt {} vs {}",
            seed.f_a_hz / bmt.f_a_hz - 1.0,
            seed.spin_tilt_rad,
            bmt.spin_tilt_rad
        );
        assert!(rel(seed.f_a_hz, bmt.f_a_hz) < f_a_tolerance);
        assert!(rel(seed.spin_tilt_rad, bmt.spin_tilt_rad) < 0.01);
    }
}

/// The accuracy the Fermilab lattice's throughput is quoted at: at the default tolerance f_a
/// agrees with a run at `rtol = 1e-13` to better than 1e-11 (one DOP853 step an element).
#[test]
fn fermilab_f_a_is_converged_in_the_integrator_tolerance() {
    for (delta, vertical, radial) in [(1e-3, 0.04, 0.0), (2e-3, 0.01, 0.005), (-1e-3, 0.02, 0.0)] {
        let mut c = config(4, 0.43, 100);
        c.momentum_offset = delta;
        c.vertical_amplitude_m = vertical;
        c.radial_amplitude_m = radial;
        let default = run(&c).unwrap();
        c.rtol = 1e-13;
        let tight = run(&c).unwrap();
        let r = rel(default.f_a_hz, tight.f_a_hz);
        println!(
            "delta {delta}, A {vertical}, x {radial}: {r:e}, {:.2} steps a turn",
            default.tracked.stats.steps as f64 / 100.0
        );
        assert!(r < 1e-11, "{r:e}");
    }
}

/// A particle launched at a vertical offset with the slope of the matched beam's largest
/// excursion crosses the aperture where the linear motion says (the continuous ring:
/// `y = y0 cos(nu s / R0) + y0' (R0 / nu) sin(nu s / R0)`), is counted lost there, and has no
/// rates.
#[test]
fn a_particle_is_lost_where_it_crosses_the_aperture() {
    use ep_systems::relativistic::ring::{track_particle, BeamParticle, RingUnits};
    let mut c = config(1, 1.0, 20);
    c.aperture_m = Some(0.045);
    let units = RingUnits::new(&c).unwrap();
    let l = units.length_m;
    let r0 = units.ring.radius();
    let nu = 0.108f64.sqrt();
    // y0 = 3 cm, y0' so that the amplitude is 6 cm: y = A sin(nu s / R0 + phi0).
    let (y0, amplitude) = (0.03 / l, 0.06 / l);
    let phi0 = (y0 / amplitude).asin();
    let start = BeamParticle {
        y: y0,
        y_slope: (amplitude * amplitude - y0 * y0).sqrt() * nu / r0,
        ..BeamParticle::default()
    };
    let tracked = track_particle(&c, &units, &start).unwrap();
    let loss = tracked.loss.expect("lost");
    // y reaches 4.5 cm at nu theta + phi0 = asin(0.75).
    let theta = ((0.045f64 / 0.06).asin() - phi0) / nu;
    println!("lost at azimuth {} (linear motion: {theta})", loss.azimuth);
    assert_eq!(loss.turn, 0);
    assert!(
        (loss.azimuth - theta).abs() < 2e-3 * theta,
        "{}",
        loss.azimuth
    );
    assert!(tracked.omega_a.is_nan() && tracked.vertical.is_none());
    // Started outside: lost at once.
    let outside = BeamParticle::with_amplitudes(0.0, 0.0, 0.05 / l);
    let tracked = track_particle(&c, &units, &outside).unwrap();
    assert_eq!(tracked.loss.map(|l| l.turn), Some(0));
}
