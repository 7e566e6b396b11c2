//! The sign finding. Read with the natural index order, the seed's boxed torque equation has
//! the opposite sign on its alpha term, and its boxed force equation has no factor e. The
//! equations derived from the seed's Lagrangian (`Equations::Corrected`, derivation in the
//! `relativistic` module docs) reproduce BMT; the typeset ones (`Equations::SeedTypeset`) do
//! not: the spin turns as for g -> -g, a charge e != 1 circles at B/(gamma M) instead of
//! e B/(gamma M), the mass shell p^2 = -M^2 is lost in a field gradient, and the deviation from
//! BMT is of first order in the field instead of second.

use ep_core::nalgebra::{SVector, Vector3, Vector4};
use ep_core::{Method, Simulation};
use ep_systems::relativistic::bmt::Bmt;
use ep_systems::relativistic::charged::{ChargedSpinningParticle, Equations};
use ep_systems::relativistic::fields::{MagneticQuadrupole, UniformField};
use ep_systems::relativistic::g2::uniform_b_plan;
use ep_systems::relativistic::observe::{measure_precession, proper_rates};

const ORIGIN: Vector4<f64> = Vector4::new(0.0, 0.0, 0.0, 0.0);

#[test]
fn typeset_torque_fails_the_bmt_check_and_acts_as_g_to_minus_g() {
    let (a, gamma, e) = (0.2, 1.5, 1.0);
    let g = 2.0 * (1.0 + a);
    let field = UniformField::magnetic(Vector3::z());
    let v = Vector3::x() * (gamma * gamma - 1.0f64).sqrt();
    let plan = uniform_b_plan(a, gamma, 1.0, 4.0, 32).unwrap();
    let bmt_rate = -(e * a); // BMT: d theta/dt = -(e/m) a B
    let minus_g_rate = -(e * (-g / 2.0 - 1.0)); // BMT with g -> -g: a -> -(a + 2)
    let corrected = ChargedSpinningParticle::new(1.0, e, g, 1e-6, field).unwrap();
    let typeset = corrected.clone().with_equations(Equations::SeedTypeset);
    let x0 = corrected.initial_state(&ORIGIN, &v, &Vector3::x()).unwrap();
    let ok = measure_precession(&corrected, x0, &plan).unwrap().omega_a;
    let bad = measure_precession(
        &typeset,
        x0,
        &uniform_b_plan(-(a + 2.0), gamma, 1.0, 4.0, 32).unwrap(),
    )
    .unwrap()
    .omega_a;
    assert!(
        (ok / bmt_rate - 1.0).abs() < 1e-8,
        "corrected: {ok} vs BMT {bmt_rate}"
    );
    assert!(
        (bad / bmt_rate - 1.0).abs() > 1.0,
        "typeset passes BMT?! {bad}"
    );
    assert!(
        (bad / minus_g_rate - 1.0).abs() < 1e-8,
        "typeset: {bad} vs g -> -g {minus_g_rate}"
    );
}

#[test]
fn typeset_force_drops_the_charge() {
    // With e = 2 the corrected particle circles at e B/(gamma M), the typeset one at B/(gamma M).
    let (gamma, e) = (1.5f64, 2.0);
    let field = UniformField::magnetic(Vector3::z());
    let v = Vector3::x() * (gamma * gamma - 1.0).sqrt();
    let corrected = ChargedSpinningParticle::new(1.0, e, 2.0, 1e-6, field).unwrap();
    let typeset = corrected.clone().with_equations(Equations::SeedTypeset);
    let x0 = corrected.initial_state(&ORIGIN, &v, &Vector3::x()).unwrap();
    let wc = measure_precession(
        &corrected,
        x0,
        &uniform_b_plan(0.0, gamma, e, 4.0, 32).unwrap(),
    )
    .unwrap()
    .omega_c;
    let wt = measure_precession(
        &typeset,
        x0,
        &uniform_b_plan(0.0, gamma, 1.0, 4.0, 32).unwrap(),
    )
    .unwrap()
    .omega_c;
    assert!((wc * gamma / -e - 1.0).abs() < 1e-9, "corrected {wc}");
    assert!((wt * gamma / -1.0 - 1.0).abs() < 1e-9, "typeset {wt}");
}

#[test]
fn typeset_equations_lose_the_mass_shell_in_a_gradient() {
    let quad = MagneticQuadrupole {
        b0: Vector3::new(0.0, 0.0, 0.5),
        gradient: 0.3,
    };
    let corrected = ChargedSpinningParticle::new(1.0, 1.0, 2.4, 1e-2, quad).unwrap();
    let x0 = corrected
        .initial_state(
            &Vector4::new(0.0, 1.0, 0.5, 0.0),
            &Vector3::new(0.3, 0.2, 0.1),
            &Vector3::new(0.2, 0.5, 0.9),
        )
        .unwrap();
    let shell = |sys: &ChargedSpinningParticle<MagneticQuadrupole>| {
        let traj = Simulation::new(sys, x0)
            .method(Method::Gauss6)
            .dt(0.05)
            .t_end(50.0)
            .run()
            .unwrap();
        traj.states()
            .iter()
            .map(|x| sys.constraint_residuals(x).1)
            .fold(0.0, f64::max)
    };
    let good = shell(&corrected);
    let bad = shell(&corrected.clone().with_equations(Equations::SeedTypeset));
    assert!(good < 1e-12, "corrected: {good:e}");
    assert!(bad > 1e-6, "typeset: {bad:e}");
}

/// |dW/dtau - BMT| / |W| at a generic state in a generic uniform field scaled by `k`.
fn deviation_from_bmt(eq: Equations, k: f64) -> f64 {
    let field = UniformField::new(
        Vector3::new(0.2, -0.1, 0.3) * k,
        Vector3::new(0.1, 0.4, -0.2) * k,
    );
    let sys = ChargedSpinningParticle::new(1.0, 1.0, 2.4, 0.05, field)
        .unwrap()
        .with_equations(eq);
    let x = sys
        .initial_state(
            &ORIGIN,
            &Vector3::new(0.5, -0.3, 0.6),
            &Vector3::new(0.3, 0.5, -0.8),
        )
        .unwrap();
    bmt_gap(
        &proper_rates(&sys, &x),
        &Bmt::new(1.0, 1.0, 2.4, field).unwrap(),
    )
}

fn bmt_gap(r: &ep_systems::relativistic::observe::ProperRates, bmt: &Bmt<UniformField>) -> f64 {
    let xb: SVector<f64, 12> =
        Bmt::<UniformField>::state(&Vector4::zeros(), &r.u.into(), &r.w.into());
    let f = ep_core::VectorField::derivative(bmt, 0.0, &xb);
    let d: f64 = (0..4)
        .map(|i| (r.dw[i] - f[8 + i]).powi(2))
        .sum::<f64>()
        .sqrt();
    let w: f64 = r.w.iter().map(|x| x * x).sum::<f64>().sqrt();
    d / w
}

#[test]
fn corrected_deviation_from_bmt_is_second_order_typeset_first() {
    let (c1, c2) = (
        deviation_from_bmt(Equations::Corrected, 0.25),
        deviation_from_bmt(Equations::Corrected, 0.125),
    );
    let (t1, t2) = (
        deviation_from_bmt(Equations::SeedTypeset, 0.25),
        deviation_from_bmt(Equations::SeedTypeset, 0.125),
    );
    assert!((c1 / c2 - 4.0).abs() < 0.2, "corrected ratio {}", c1 / c2);
    assert!((t1 / t2 - 2.0).abs() < 0.1, "typeset ratio {}", t1 / t2);
    assert!(t1 > 50.0 * c1);
}
