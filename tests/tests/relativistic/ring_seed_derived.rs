//! The seed's particle derived by the macro in the storage ring
//! (`ep_systems::relativistic::ring::SeedParticleRing`, the field as expressions of the event)
//! against the hand-derived `ChargedSpinningParticle` in the same `RingField` (force and torque
//! from the paper, the field's gradients written out by hand): the magic-momentum muon on its
//! closed orbit with a vertical betatron amplitude, over three turns.
//!
//! Both models use the gauge `u.zdot = -1` and are compared at equal proper time, the derived
//! group state mapped to `(z, p, S / lambda)` by `seed_particle::spacetime_state`. Each block
//! (lab time, position, momentum, spin tensor) is compared relative to its own largest entry,
//! and the spin precession phase advance (the angle between the horizontal projections of the
//! momentum direction and the rest-frame spin, the quantity `f_a` is the rate of) relative to
//! itself. Gauss6 at 1024 steps per turn integrates both far below the 1e-10 compared (the
//! derived model at half the step moves by less than the printed difference).

use ep_core::nalgebra::{SVector, Vector3};
use ep_core::prelude::*;
use ep_core::Trajectory;
use ep_systems::relativistic::charged::ChargedSpinningParticle;
use ep_systems::relativistic::g2::Particle;
use ep_systems::relativistic::observe::{relative_angle, unwrap};
use ep_systems::relativistic::ring::{
    track, BeamParticle, RingConfig, RingField, RingUnits, SeedColumns, SeedParticleRing,
    TrackPlan, SAMPLES_PER_TURN,
};
use ep_systems::relativistic::seed_particle::{
    group_state_of_spacetime, spacetime_state, SeedObserved,
};

const TURNS: f64 = 3.0;
const STEPS_PER_TURN: f64 = 1024.0;
/// A vertical betatron amplitude of 1 cm.
const AMPLITUDE_M: f64 = 0.01;

struct Setup {
    hand: ChargedSpinningParticle<RingField>,
    derived: SeedParticleRing,
    x0: SVector<f64, 20>,
    anomaly: f64,
    gamma: f64,
}

/// The magic muon in the pinned ring (1.4513 T, n = 0.108) at a vertical turning point `A`
/// above its closed orbit, spin along the momentum; the natural units of `ring::measure`.
fn setup(g_offset: f64) -> Setup {
    let muon = Particle::muon();
    let units = RingUnits::new(&RingConfig::new(muon.clone())).unwrap();
    let ring = units.ring;
    let lambda = units.spin_natural(muon.mass_mev);
    let g = muon.g();
    let hand =
        ChargedSpinningParticle::new(1.0, ring.charge, g + g_offset, lambda, ring.field).unwrap();
    let derived = SeedParticleRing::in_field(1.0, ring.charge, g, lambda, &ring.field);
    let launch = BeamParticle::with_amplitudes(0.0, 0.0, AMPLITUDE_M / units.length_m)
        .launch(&ring)
        .unwrap();
    let h0 = hand
        .initial_state(
            &launch.position,
            &launch.proper_velocity,
            &launch.proper_velocity,
        )
        .unwrap();
    Setup {
        hand,
        derived,
        x0: group_state_of_spacetime(&h0).unwrap(),
        anomaly: muon.anomaly,
        gamma: ring.gamma_magic,
    }
}

fn run<const N: usize>(
    sys: &impl VectorField<N>,
    x0: SVector<f64, N>,
    refine: f64,
) -> Trajectory<N> {
    let steps = (TURNS * STEPS_PER_TURN * refine) as usize;
    Simulation::new(sys, x0)
        .method(Method::Gauss6)
        .dt(TURNS * std::f64::consts::TAU / steps as f64)
        .t_end(TURNS * std::f64::consts::TAU)
        .record_every(64 * refine as usize)
        .run()
        .unwrap()
}

/// The unwrapped advance of the spin-momentum angle about the vertical over a run.
fn phase_advance(angles: Vec<f64>) -> f64 {
    let a = unwrap(&angles);
    a[a.len() - 1] - a[0]
}

/// The largest blockwise relative difference of the mapped derived run from the hand run, and
/// the two phase advances.
fn compare(s: &Setup, derived_refine: f64) -> (f64, f64, f64) {
    let flow = SeedObserved::new(&s.derived).unwrap();
    let d = run(&flow, s.x0, derived_refine);
    let h = run(&s.hand, spacetime_state(&s.hand, &s.x0), 1.0);
    assert_eq!(d.len(), h.len());
    let vertical = Vector3::y();
    let mut worst: f64 = 0.0;
    let (mut angle_d, mut angle_h) = (Vec::new(), Vec::new());
    for ((td, xd), (th, xh)) in d.iter().zip(h.iter()) {
        assert!((td - th).abs() < 1e-12 * th.max(1.0));
        let mapped = spacetime_state(&s.hand, xd);
        for (start, len) in [(0, 1), (1, 3), (4, 4), (8, 6)] {
            let diff = (mapped.rows(start, len) - xh.rows(start, len)).amax();
            worst = worst.max(diff / xh.rows(start, len).amax());
        }
        let xd: [f64; 20] = std::array::from_fn(|i| xd[i]);
        let xh: [f64; 14] = std::array::from_fn(|i| xh[i]);
        angle_d.push(relative_angle(&flow, &xd, &vertical));
        angle_h.push(relative_angle(&s.hand, &xh, &vertical));
    }
    (worst, phase_advance(angle_d), phase_advance(angle_h))
}

#[test]
fn derived_model_agrees_with_the_hand_model_in_the_ring() {
    let s = setup(0.0);
    let (worst, advance_d, advance_h) = compare(&s, 1.0);
    let phase_err = ((advance_d - advance_h) / advance_h).abs();
    println!(
        "ring, {TURNS} turns, A = {AMPLITUDE_M} m: state {worst:e}, phase advance {advance_d} \
         vs {advance_h} (relative {phase_err:e})"
    );
    assert!(worst < 1e-10, "state: relative difference {worst:e}");
    assert!(
        phase_err < 1e-10,
        "phase advance: relative difference {phase_err:e}"
    );
    // Independent closed form: a gamma per turn of proper time 2 pi (the pitch correction,
    // n A^2 / (4 R0^2) ~ 5e-8 here, and the betatron modulation are far below 1e-4).
    let closed_form = -s.anomaly * s.gamma * std::f64::consts::TAU * TURNS;
    assert!(
        ((advance_h - closed_form) / closed_form).abs() < 1e-4,
        "{advance_h} vs a gamma 2 pi turns = {closed_form}"
    );
    // The derived run is converged: at half the step it moves by less than the tolerance.
    let (worst_fine, advance_fine, _) = compare(&s, 2.0);
    println!(
        "derived at half the step: state {worst_fine:e}, phase advance {advance_fine} \
         (relative change {:e})",
        ((advance_fine - advance_d) / advance_d).abs()
    );
    assert!(worst_fine < 1e-10 && ((advance_fine - advance_d) / advance_d).abs() < 1e-10);
}

/// The comparison sees the spin coupling: a hand model with g off by 1e-9 (a off by 4e-7
/// relative) moves the phase advance by far more than the agreement above.
#[test]
fn comparison_detects_a_wrong_g_factor() {
    let s = setup(1e-9);
    let (_, advance_d, advance_h) = compare(&s, 1.0);
    let phase_err = ((advance_d - advance_h) / advance_h).abs();
    println!("hand model with g + 1e-9: phase advance relative difference {phase_err:e}");
    assert!(phase_err > 1e-8, "relative difference {phase_err:e}");
}

/// The derived flow's exact Jacobian (the macro's partials of the potential's expressions and
/// the implicit-function theorem) against central differences of its own derivative at the
/// ring state (step 1e-5 relative; truncation and round-off about 3e-9 at positions near R0 = 29).
#[test]
fn exact_jacobian_matches_central_differences_in_the_ring() {
    let s = setup(0.0);
    let flow = SeedObserved::new(&s.derived).unwrap();
    // An event off the midplane and off the closed orbit (the frame is unchanged, still a
    // Lorentz transformation): every field term is nonzero.
    let mut x = s.x0;
    x[9] += 0.3;
    x[14] += 0.2;
    x[19] += 1.5;
    let exact = flow.exact_jacobian(0.0, &x).expect("generated partials");
    let reference = ep_tests::differences::central_jacobian(&flow, &x, 1e-5);
    let err = (exact - reference).amax() / reference.amax();
    println!("ring: exact Jacobian vs central differences {err:e}");
    assert!(err < 1e-8, "relative error {err:e}");
}

/// What `ep g2 --ring --model seed` runs: the ring tracker (turning frame, DOP853, windowed mean
/// of the precession rate) with the derived model in its column layout measures the same
/// `omega_a`, revolution and vertical betatron frequencies as with the hand model, started from
/// the same `(z, p, S / lambda)`.
#[test]
fn tracker_measures_the_same_rates_with_the_derived_and_the_hand_model() {
    let s = setup(0.0);
    let h0 = spacetime_state(&s.hand, &s.x0);
    let columns = SeedColumns::new(&s.derived).unwrap();
    let plan = TrackPlan {
        turns: 40,
        steps_per_turn: 64,
        samples_per_turn: SAMPLES_PER_TURN,
        turn_duration: std::f64::consts::TAU * s.gamma,
        method: Method::Dop853,
        rtol: 1e-12,
        atol: 1e-12 * s.gamma,
        aperture: None,
    };
    let radius = s.derived.r0;
    let hand = track(&s.hand, h0, radius, 0.0, &plan).unwrap();
    let x0 = columns.state_of_spacetime(&h0).unwrap();
    let derived = track(&columns, x0, radius, 0.0, &plan).unwrap();
    let rel = |a: f64, b: f64| ((a - b) / b).abs();
    let (vd, vh) = (derived.vertical.unwrap(), hand.vertical.unwrap());
    println!(
        "tracker, {} turns: omega_a {:e} vs {:e} (relative {:e}), revolution relative {:e}, \
         vertical relative {:e}; evaluations per turn derived {}, hand {}",
        plan.turns,
        derived.omega_a,
        hand.omega_a,
        rel(derived.omega_a, hand.omega_a),
        rel(derived.revolution, hand.revolution),
        rel(vd, vh),
        derived.stats.evaluations / plan.turns,
        hand.stats.evaluations / plan.turns,
    );
    assert!(rel(derived.omega_a, hand.omega_a) < 1e-10);
    assert!(rel(derived.revolution, hand.revolution) < 1e-10);
    assert!(rel(vd, vh) < 1e-8);
}
