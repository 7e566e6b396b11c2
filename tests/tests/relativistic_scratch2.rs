use ep_core::nalgebra::{Vector3, Vector4};
use ep_systems::relativistic::observe::{instantaneous_rates, measure_precession, RunPlan};
use ep_systems::relativistic::*;

#[test]
fn scratch2() {
    for &a in &[0.2f64, 0.001165920705] {
    let g = 2.0 * (1.0 + a);
    let gamma = 29.3f64;
    let field = UniformField::magnetic(Vector3::z());
    let v = Vector3::x() * (gamma * gamma - 1.0).sqrt();
    for &lam in &[1e-3, 1e-9, 1e-15, 0.0] {
        let seed = ChargedSpinningParticle::new(1.0, 1.0, g, lam, field).unwrap();
        let xs = seed.initial_state(&Vector4::zeros(), &v, &Vector3::x()).unwrap();
        let r = instantaneous_rates(&seed, &xs, &Vector3::z());
        let fastest = 1.0f64.max(1.0 + a * gamma);
        let dt = std::f64::consts::TAU / (64.0 * fastest);
        let plan = RunPlan::new(Vector3::z(), 20.0 * std::f64::consts::TAU * gamma, dt * gamma, 4);
        println!("a {a} lam {lam:e}: inst {:e} c {:e} resid {:?}", r.precession / -a - 1.0, r.cyclotron*gamma + 1.0, seed.constraint_residuals(&xs));
        match measure_precession(&seed, xs, &plan) { Ok(m) =>
        println!("   meas {:e} c {:e}", m.omega_a / -a - 1.0, m.omega_c * gamma + 1.0), Err(e) => println!("   {e}") }
    }
    }
}
