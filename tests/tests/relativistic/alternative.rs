//! The seed's closing claim: the alternative coupling alpha sqrt(-zdot^2) S.F, varied in
//! spacetime coordinates, also gives BMT at first order in e. Checked numerically: the
//! deviation of its spin rate from BMT's falls like the square of the field (halving the field
//! divides it by four), in a generic state and field, and at least as fast over a g-2 run; its
//! supplementary condition S.P = 0 holds along the flow.

use ep_core::nalgebra::{Vector3, Vector4};
use ep_core::{Method, Simulation, VectorField};
use ep_systems::relativistic::alternative::AlternativeSpinningParticle;
use ep_systems::relativistic::bmt::Bmt;
use ep_systems::relativistic::fields::{PlaneWave, UniformField};
use ep_systems::relativistic::g2::uniform_b_plan;
use ep_systems::relativistic::observe::{measure_precession, proper_rates};

const ORIGIN: Vector4<f64> = Vector4::new(0.0, 0.0, 0.0, 0.0);

/// |dW/dtau - BMT| / |W| and |dW/dtau|_BMT / |W| in the generic field scaled by `k`.
fn deviation(k: f64) -> (f64, f64) {
    let field = UniformField::new(
        Vector3::new(0.2, -0.1, 0.3) * k,
        Vector3::new(0.1, 0.4, -0.2) * k,
    );
    let alt = AlternativeSpinningParticle::new(1.0, 1.0, 2.4, 0.05, field).unwrap();
    let x = alt
        .initial_state(
            &ORIGIN,
            &Vector3::new(0.5, -0.3, 0.6),
            &Vector3::new(0.3, 0.5, -0.8),
        )
        .unwrap();
    let r = proper_rates(&alt, &x);
    let bmt = Bmt::new(1.0, 1.0, 2.4, field).unwrap();
    let f = bmt.derivative(
        0.0,
        &Bmt::<UniformField>::state(&ORIGIN, &r.u.into(), &r.w.into()),
    );
    let norm = |v: &mut dyn Iterator<Item = f64>| v.map(|x| x * x).sum::<f64>().sqrt();
    let w = norm(&mut r.w.iter().copied());
    (
        norm(&mut (0..4).map(|i| r.dw[i] - f[8 + i])) / w,
        norm(&mut (0..4).map(|i| f[8 + i])) / w,
    )
}

#[test]
fn spin_rate_agrees_with_bmt_to_first_order() {
    let (d1, rate1) = deviation(0.25);
    let (d2, _) = deviation(0.125);
    // Small compared with the rate itself ...
    assert!(d1 < 0.05 * rate1, "deviation {d1:e} vs rate {rate1:e}");
    // ... and quadratic in the field.
    assert!(
        (d1 / d2 - 4.0).abs() < 0.2,
        "halving the field divides the deviation by {}",
        d1 / d2
    );
}

#[test]
fn g2_precession_deviates_from_bmt_at_second_order_or_higher() {
    // Spin in the orbit plane: the alternative model's omega_a approaches a e B / m with a
    // deviation that falls at least like B^2 (here like B^3: relative deviation ~ B^2).
    let (a, gamma, lam) = (0.2, 1.5f64, 0.05);
    let v = Vector3::x() * (gamma * gamma - 1.0).sqrt();
    let dev = |b: f64| {
        let field = UniformField::magnetic(Vector3::z() * b);
        let alt = AlternativeSpinningParticle::new(1.0, 1.0, 2.4, lam, field).unwrap();
        let x0 = alt.initial_state(&ORIGIN, &v, &Vector3::x()).unwrap();
        let plan = uniform_b_plan(a, gamma, b, 10.0, 32).unwrap();
        let m = measure_precession(&alt, x0, &plan).unwrap();
        m.omega_a + a * b
    };
    let (d1, d2) = (dev(1.0), dev(0.5));
    assert!(d1.abs() < 1e-3 * a, "deviation at B = 1: {d1:e}");
    assert!((d1 / d2).abs() > 3.8, "ratio {}", d1 / d2);
}

#[test]
fn supplementary_condition_holds_along_the_flow() {
    let wave = PlaneWave::new(0.3, 0.7, Vector3::new(0.2, 0.1, 1.0), Vector3::x(), 0.4).unwrap();
    let alt = AlternativeSpinningParticle::new(1.0, 1.0, 2.4, 1e-2, wave).unwrap();
    let x0 = alt
        .initial_state(
            &Vector4::new(0.0, 0.1, -0.2, 0.3),
            &Vector3::new(0.3, -0.4, 0.5),
            &Vector3::new(0.2, 0.5, 0.9),
        )
        .unwrap();
    let traj = Simulation::new(&alt, x0)
        .method(Method::Gauss6)
        .dt(0.05)
        .t_end(100.0)
        .run()
        .unwrap();
    for x in traj.states() {
        let r = alt.constraint_residual(x);
        assert!(r < 1e-9, "S.P residual {r:e}");
        // Proper-time gauge: zdot^2 = -1.
        let f = alt.derivative(0.0, x);
        let z2 = -f[0] * f[0] + f[1] * f[1] + f[2] * f[2] + f[3] * f[3];
        assert!((z2 + 1.0).abs() < 1e-12);
    }
}
