//! The derived seed particle (`ep_systems::relativistic::seed_particle::SeedParticleUniform`) against
//! Thomas–BMT in a uniform magnetic field: the rest-frame spin precesses relative to the
//! momentum at `omega_a = -(e/m) a B` about +B, independently of gamma (Bargmann, Michel,
//! Telegdi 1959; Jackson, Classical Electrodynamics, eq. 11.171 with E = 0), and the integrated
//! BMT model (`relativistic::bmt::Bmt`) measured the same way agrees. BMT holds to O(lambda): with
//! `lambda = 1e-6` the corrections are far below the 1e-8 compared.

use ep_core::nalgebra::{Matrix4, Vector3, Vector4};
use ep_systems::relativistic::bmt::Bmt;
use ep_systems::relativistic::fields::UniformField;
use ep_systems::relativistic::g2::uniform_b_plan;
use ep_systems::relativistic::observe::measure_precession;
use ep_systems::relativistic::seed_particle::{group_state, SeedObserved, SeedParticleUniform};

/// Body frame of a particle moving along +x with Lorentz factor gamma, rest-frame spin (the
/// body 3-axis) along the momentum: a boost along x after the rotation taking e3 to e1.
fn frame(gamma: f64) -> Matrix4<f64> {
    let gb = (gamma * gamma - 1.0).sqrt();
    let mut boost = Matrix4::identity();
    boost[(0, 0)] = gamma;
    boost[(1, 1)] = gamma;
    boost[(0, 1)] = gb;
    boost[(1, 0)] = gb;
    // Rotation by +90 degrees about y: e3 -> e1, e1 -> -e3.
    let mut rot = Matrix4::identity();
    rot[(1, 1)] = 0.0;
    rot[(3, 3)] = 0.0;
    rot[(1, 3)] = 1.0;
    rot[(3, 1)] = -1.0;
    boost * rot
}

#[test]
fn spin_precession_agrees_with_bmt_in_a_uniform_field() {
    let (m, e, b, lambda) = (1.0, 1.0, 1.0, 1e-6);
    for (a, gamma) in [(0.2, 1.5), (0.2, 29.3), (0.0011659, 1.5)] {
        let g = 2.0 * (1.0 + a);
        let turns = (1.0 / (std::f64::consts::TAU * a * gamma)).ceil().max(4.0);
        let plan = uniform_b_plan(a, gamma, e * b / m, turns, 32).unwrap();
        let particle = SeedParticleUniform {
            m,
            lambda,
            e,
            g_factor: g,
            ex: 0.0,
            ey: 0.0,
            ez: 0.0,
            bx: 0.0,
            by: 0.0,
            bz: b,
        };
        let observed = SeedObserved::new(&particle).unwrap();
        let x0 = group_state(&frame(gamma), &Vector4::zeros());
        let derived = measure_precession(&observed, x0, &plan).unwrap();
        let bmt = Bmt::new(m, e, g, UniformField::magnetic(Vector3::z() * b)).unwrap();
        let v = Vector3::x() * (gamma * gamma - 1.0).sqrt();
        let y0 = bmt
            .initial_state(&Vector4::zeros(), &v, &Vector3::x())
            .unwrap();
        let reference = measure_precession(&bmt, y0, &plan).unwrap();
        let closed_form = -(e / m) * a * b;
        let rel = (derived.omega_a / closed_form - 1.0).abs();
        let rel_bmt = (derived.omega_a / reference.omega_a - 1.0).abs();
        println!(
            "a {a}, gamma {gamma}: omega_a {:e} (closed form {closed_form:e}, BMT {:e}), relative {rel:e}, vs BMT {rel_bmt:e}",
            derived.omega_a, reference.omega_a
        );
        assert!(rel < 1e-7, "a {a}, gamma {gamma}: relative error {rel:e}");
        assert!(rel_bmt < 1e-7, "a {a}, gamma {gamma}: vs BMT {rel_bmt:e}");
        // The momentum turns clockwise at e B / (gamma m) (M = m: spin in the orbit plane); the
        // fit of 32 steps per turn resolves rates to about 1e-9.
        let rel_c = (derived.omega_c * gamma * m / (e * b) + 1.0).abs();
        assert!(
            rel_c < 1e-8,
            "a {a}, gamma {gamma}: cyclotron error {rel_c:e}"
        );
    }
}
