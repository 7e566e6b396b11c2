//! The seed's charged spinning particle derived by the macro (`ep_systems::relativistic::seed_particle`)
//! against the hand-derived `ChargedSpinningParticle` (`Equations::Corrected`) along
//! trajectories: uniform E and B, a magnetic quadrupole and a plane wave.
//!
//! The two are independent: the hand model integrates `(z, p, S / lambda)` with the force and
//! torque derived on paper (relativistic module docs), the macro derives the EP constraint on
//! the Poincaré group from the Lagrangian alone and integrates `g = (Lambda, z)`. Both use the
//! gauge `u.zdot = -1`, so they share the parameter tau and are compared at equal tau, the
//! derived state mapped to `z`, `p = M Lambda e0` (M from the hand model at that event and spin)
//! and `S / lambda = Lambda e1 ^ Lambda e2` (`seed_particle::spacetime_state`, whose inverse
//! up to the spin phase is checked on the way). Gauss6 at `dt = 0.01` over many cyclotron periods
//! integrates each to well below the 1e-10 compared.

use ep_core::nalgebra::{Matrix4, SVector, Vector3, Vector4};
use ep_core::prelude::*;
use ep_core::FirstOrder;
use ep_systems::relativistic::charged::ChargedSpinningParticle;
use ep_systems::relativistic::fields::{
    ExternalField, MagneticQuadrupole, PlaneWave, UniformField,
};
use ep_systems::relativistic::seed_particle::{
    group_state, group_state_of_spacetime, spacetime_state, SeedFlow, SeedParticlePlaneWave,
    SeedParticleQuadrupole, SeedParticleUniform,
};

const M: f64 = 1.0;
const E: f64 = 1.0;
const G: f64 = 2.4;
const LAMBDA: f64 = 0.05;

/// A boost of rapidity `r` along the unit `n` after a rotation by `theta` about the unit `u`
/// (closed forms, independent of ep's exponentials).
fn frame(r: f64, n: Vector3<f64>, theta: f64, u: Vector3<f64>) -> Matrix4<f64> {
    let (n, u) = (n.normalize(), u.normalize());
    let mut boost = Matrix4::identity();
    boost[(0, 0)] = r.cosh();
    for i in 0..3 {
        boost[(0, i + 1)] = r.sinh() * n[i];
        boost[(i + 1, 0)] = r.sinh() * n[i];
        for j in 0..3 {
            boost[(i + 1, j + 1)] += (r.cosh() - 1.0) * n[i] * n[j];
        }
    }
    let k = ep_core::nalgebra::Matrix3::new(0.0, -u[2], u[1], u[2], 0.0, -u[0], -u[1], u[0], 0.0);
    let rot3 =
        ep_core::nalgebra::Matrix3::identity() + k * theta.sin() + k * k * (1.0 - theta.cos());
    let mut rot = Matrix4::identity();
    rot.fixed_view_mut::<3, 3>(1, 1).copy_from(&rot3);
    boost * rot
}

/// The largest difference of the two trajectories' `(z, p, S / lambda)` over the run, relative
/// to the largest entry of the hand state; and the number of recorded times.
fn compare<S: FirstOrder<20, 10>, F: ExternalField>(
    derived: &S,
    hand: &ChargedSpinningParticle<F>,
    x0: SVector<f64, 20>,
    t_end: f64,
) -> f64 {
    let flow = SeedFlow::new(derived).unwrap();
    flow.velocity(&x0).expect("a solvable initial state");
    let run = |t_end: f64| {
        let d = Simulation::new(&flow, x0)
            .method(Method::Gauss6)
            .dt(0.01)
            .t_end(t_end)
            .record_every(100)
            .run()
            .unwrap();
        let h = Simulation::new(hand, spacetime_state(hand, &x0))
            .method(Method::Gauss6)
            .dt(0.01)
            .t_end(t_end)
            .record_every(100)
            .run()
            .unwrap();
        (d, h)
    };
    let (d, h) = run(t_end);
    assert_eq!(d.len(), h.len());
    let mut worst: f64 = 0.0;
    for ((td, xd), (th, xh)) in d.iter().zip(h.iter()) {
        assert_eq!(td, th);
        let mapped = spacetime_state(hand, xd);
        worst = worst.max((mapped - xh).amax() / xh.amax());
        // The way back (the command line's `--state`) gives the same spacetime state.
        let back = spacetime_state(hand, &group_state_of_spacetime(&mapped).unwrap());
        assert!(
            (back - mapped).amax() < 1e-12 * mapped.amax(),
            "{back} vs {mapped}"
        );
    }
    worst
}

fn initial_state() -> SVector<f64, 20> {
    let l = frame(
        0.6,
        Vector3::new(1.0, 0.2, -0.1),
        0.9,
        Vector3::new(0.3, -0.5, 0.8),
    );
    group_state(&l, &Vector4::new(0.0, 0.3, -0.2, 0.1))
}

#[test]
fn uniform_field_agrees_with_the_hand_derived_model() {
    let (e, b) = (Vector3::new(0.05, -0.03, 0.02), Vector3::new(0.1, 0.2, 1.0));
    let derived = SeedParticleUniform {
        m: M,
        lambda: LAMBDA,
        e: E,
        g_factor: G,
        ex: e[0],
        ey: e[1],
        ez: e[2],
        bx: b[0],
        by: b[1],
        bz: b[2],
    };
    let hand = ChargedSpinningParticle::new(M, E, G, LAMBDA, UniformField::new(e, b)).unwrap();
    // |B| ~ 1: a cyclotron period is about 2 pi gamma M / (e B) ~ 8; 80 is ten periods.
    let err = compare(&derived, &hand, initial_state(), 80.0);
    println!("uniform field: relative difference {err:e}");
    assert!(err < 1e-10, "relative difference {err:e}");
    // The comparison sees the spin coupling: g off by 1e-3 in the oracle is visible.
    let off =
        ChargedSpinningParticle::new(M, E, G + 1e-3, LAMBDA, UniformField::new(e, b)).unwrap();
    let err_off = compare(&derived, &off, initial_state(), 80.0);
    println!("uniform field, oracle with g + 1e-3: relative difference {err_off:e}");
    assert!(err_off > 1e-6, "relative difference {err_off:e}");
}

#[test]
fn magnetic_quadrupole_agrees_with_the_hand_derived_model() {
    let (b0, grad) = (Vector3::new(0.0, 0.1, 1.0), 0.3);
    let derived = SeedParticleQuadrupole {
        m: M,
        lambda: LAMBDA,
        e: E,
        g_factor: G,
        b0x: b0[0],
        b0y: b0[1],
        b0z: b0[2],
        grad,
    };
    let field = MagneticQuadrupole { b0, gradient: grad };
    let hand = ChargedSpinningParticle::new(M, E, G, LAMBDA, field).unwrap();
    let err = compare(&derived, &hand, initial_state(), 80.0);
    println!("quadrupole: relative difference {err:e}");
    assert!(err < 1e-10, "relative difference {err:e}");
}

#[test]
fn plane_wave_agrees_with_the_hand_derived_model() {
    let (n, pol) = (Vector3::new(0.0, 0.6, 0.8), Vector3::new(1.0, 0.0, 0.0));
    let (amplitude, omega, phase0) = (0.4, 1.3, 0.2);
    let derived = SeedParticlePlaneWave {
        m: M,
        lambda: LAMBDA,
        e: E,
        g_factor: G,
        amplitude,
        omega,
        dir1: n[0],
        dir2: n[1],
        dir3: n[2],
        pol1: pol[0],
        pol2: pol[1],
        pol3: pol[2],
        phase0,
    };
    let wave = PlaneWave::new(amplitude, omega, n, pol, phase0).unwrap();
    let hand = ChargedSpinningParticle::new(M, E, G, LAMBDA, wave).unwrap();
    let err = compare(&derived, &hand, initial_state(), 60.0);
    println!("plane wave: relative difference {err:e}");
    assert!(err < 1e-10, "relative difference {err:e}");
}

/// The flow's exact Jacobian (generated partial derivatives and the implicit-function theorem on
/// `K(g) xi = b(g)`) against central differences of the flow's own derivative (step 1e-5,
/// truncation and round-off about 1e-10), for each field family at the test's state.
fn jacobian_error<S: FirstOrder<20, 10>>(derived: &S) -> f64 {
    let flow = SeedFlow::new(derived).unwrap();
    let x = initial_state();
    let exact = flow.exact_jacobian(0.0, &x).expect("generated partials");
    let reference = ep_tests::differences::central_jacobian(&flow, &x, 1e-5);
    (exact - reference).amax() / reference.amax()
}

#[test]
fn exact_jacobians_match_central_differences() {
    let uniform = SeedParticleUniform {
        m: M,
        lambda: LAMBDA,
        e: E,
        g_factor: G,
        ex: 0.05,
        ey: -0.03,
        ez: 0.02,
        bx: 0.1,
        by: 0.2,
        bz: 1.0,
    };
    let quadrupole = SeedParticleQuadrupole {
        m: M,
        lambda: LAMBDA,
        e: E,
        g_factor: G,
        b0x: 0.0,
        b0y: 0.1,
        b0z: 1.0,
        grad: 0.3,
    };
    let wave = SeedParticlePlaneWave {
        m: M,
        lambda: LAMBDA,
        e: E,
        g_factor: G,
        amplitude: 0.4,
        omega: 1.3,
        dir1: 0.0,
        dir2: 0.6,
        dir3: 0.8,
        pol1: 1.0,
        pol2: 0.0,
        pol3: 0.0,
        phase0: 0.2,
    };
    for (name, err) in [
        ("uniform", jacobian_error(&uniform)),
        ("quadrupole", jacobian_error(&quadrupole)),
        ("plane wave", jacobian_error(&wave)),
    ] {
        println!("{name}: exact Jacobian vs central differences {err:e}");
        assert!(err < 1e-8, "{name}: relative error {err:e}");
    }
}
