use ep_core::nalgebra::{Vector3, Vector4};
use ep_core::Method;
use ep_systems::relativistic::observe::{instantaneous_rates, measure_precession, RunPlan};
use ep_systems::relativistic::*;

#[test]
fn scratch() {
    let a = 0.2;
    let g = 2.0 * (1.0 + a);
    for &gamma in &[1.5f64, 29.3, 100.0] {
        let field = UniformField::magnetic(Vector3::z());
        let v = Vector3::x() * (gamma * gamma - 1.0).sqrt();
        let bmt = Bmt::new(1.0, 1.0, g, field).unwrap();
        let xb = bmt.initial_state(&Vector4::zeros(), &v, &Vector3::x()).unwrap();
        let rb = instantaneous_rates(&bmt, &xb, &Vector3::z());
        let seed = ChargedSpinningParticle::new(1.0, 1.0, g, 1e-3, field).unwrap();
        let xs = seed.initial_state(&Vector4::zeros(), &v, &Vector3::x()).unwrap();
        let rs = instantaneous_rates(&seed, &xs, &Vector3::z());
        let typ = seed.clone().with_equations(Equations::SeedTypeset);
        let rt = instantaneous_rates(&typ, &xs, &Vector3::z());
        println!("gamma {gamma}: bmt {:?}\n seed {:?}\n typeset {:?}", rb, rs, rt);
        let fastest = (1.0f64 + a * gamma).max(1.0);
        let dt = std::f64::consts::TAU / (64.0 * fastest);
        let plan = RunPlan { axis: Vector3::z(), tau_end: 10.0 * std::f64::consts::TAU, dt, record_every: 4, method: Method::Gauss6 };
        let t0 = std::time::Instant::now();
        let mb = measure_precession(&bmt, xb, &plan).unwrap();
        let t1 = t0.elapsed();
        let ms = measure_precession(&seed, xs, &plan).unwrap();
        let t2 = t0.elapsed();
        println!(" meas bmt {:e} {:e} ({t1:?}) seed {:e} {:e} ({:?})", mb.omega_a / -a - 1.0, mb.omega_c * gamma + 1.0, ms.omega_a / -a - 1.0, ms.omega_c * gamma + 1.0, t2 - t1);
        let fin = seed.constraint_residuals(&xs);
        println!(" {:?} steps {}", fin, ms.steps);
    }
}
