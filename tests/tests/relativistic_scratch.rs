use ep_core::nalgebra::{Vector3, Vector4, SVector};
use ep_core::{Method, Simulation, VectorField};
use ep_systems::relativistic::observe::instantaneous_rates;
use ep_systems::relativistic::g2::*;
use ep_systems::relativistic::*;

#[test]
fn scratch() {
    // E field instantaneous rates
    let a: f64 = 0.2;
    let g = 2.0 * (1.0 + a);
    for &gamma in &[1.5f64, 29.3, (1.0f64 + 1.0 / a).sqrt()] {
        let field = UniformField::electric(Vector3::x() * 0.7);
        let v = Vector3::y() * (gamma * gamma - 1.0).sqrt();
        let beta = (1.0 - 1.0 / (gamma * gamma)).sqrt();
        let theory = (a - 1.0 / (gamma * gamma - 1.0)) * beta * 0.7 * (-1.0); // (beta x E).z = (y x x).z = -1
        let bmt = Bmt::new(1.0, 1.0, g, field).unwrap();
        let spin = Vector3::new(0.3, 0.8, 0.0);
        let xb = bmt.initial_state(&Vector4::zeros(), &v, &spin).unwrap();
        let rb = instantaneous_rates(&bmt, &xb, &Vector3::z());
        let seed = ChargedSpinningParticle::new(1.0, 1.0, g, 1e-3, field).unwrap();
        let xs = seed.initial_state(&Vector4::zeros(), &v, &spin).unwrap();
        let rs = instantaneous_rates(&seed, &xs, &Vector3::z());
        let alt = AlternativeSpinningParticle::new(1.0, 1.0, g, 1e-3, field).unwrap();
        let xa = alt.initial_state(&Vector4::zeros(), &v, &spin).unwrap();
        let ra = instantaneous_rates(&alt, &xa, &Vector3::z());
        println!("E gamma {gamma}: theory {theory:e} bmt {:e} seed {:e} alt {:e}", rb.precession - theory, rs.precession - theory, ra.precession - theory);
    }
    // g2
    for model in [G2Model::Bmt, G2Model::Seed] {
        let t0 = std::time::Instant::now();
        let r = run(&G2Config::new(Particle::muon(), 1.4513, Energy::Magic).model(model)).unwrap();
        println!("{:?} {:?}", r, t0.elapsed());
        let r = run(&G2Config::new(Particle::electron(), 1.0, Energy::Magic).model(model)).unwrap();
        println!("{}", r.to_json());
    }
    // invariants in plane wave
    let wave = PlaneWave::new(0.3, 0.7, Vector3::new(0.2, 0.1, 1.0), Vector3::x(), 0.4).unwrap();
    let seed = ChargedSpinningParticle::new(1.0, 1.0, g, 1e-2, wave).unwrap();
    let x0 = seed.initial_state(&Vector4::new(0.0, 0.1, -0.2, 0.3), &Vector3::new(0.3, -0.4, 0.5), &Vector3::new(0.2, 0.5, 0.9)).unwrap();
    let t0 = std::time::Instant::now();
    let traj = Simulation::new(&seed, x0).method(Method::Gauss6).dt(0.05).t_end(200.0).run().unwrap();
    let mut worst = (0.0f64, 0.0f64);
    for x in traj.states() { let r = seed.constraint_residuals(x); worst.0 = worst.0.max(r.0); worst.1 = worst.1.max(r.1); }
    println!("plane wave residuals {:?} {:?} stats {}", worst, t0.elapsed(), traj.stats());
    let typ = seed.clone().with_equations(Equations::SeedTypeset);
    let traj = Simulation::new(&typ, x0).method(Method::Gauss6).dt(0.05).t_end(200.0).run().unwrap();
    let mut worst = (0.0f64, 0.0f64);
    for x in traj.states() { let r = typ.constraint_residuals(x); worst.0 = worst.0.max(r.0); worst.1 = worst.1.max(r.1); }
    println!("typeset plane wave residuals {:?}", worst);
    // quadrupole + E: mass shell test for typeset
    let quad = MagneticQuadrupole { b0: Vector3::new(0.0, 0.0, 0.5), gradient: 0.3 };
    let seed = ChargedSpinningParticle::new(1.0, 1.0, g, 1e-2, quad).unwrap();
    let x0 = seed.initial_state(&Vector4::new(0.0, 1.0, 0.5, 0.0), &Vector3::new(0.3, 0.2, 0.1), &Vector3::new(0.2, 0.5, 0.9)).unwrap();
    for eq in [Equations::Corrected, Equations::SeedTypeset] {
        let s = seed.clone().with_equations(eq);
        let traj = Simulation::new(&s, x0).method(Method::Gauss6).dt(0.05).t_end(50.0).run().unwrap();
        let mut worst = (0.0f64, 0.0f64);
        for x in traj.states() { let r = s.constraint_residuals(x); worst.0 = worst.0.max(r.0); worst.1 = worst.1.max(r.1); }
        println!("quad {eq:?} residuals {:?}", worst);
    }
    // Jacobian FD check
    let x = x0;
    let j = seed.exact_jacobian(0.0, &x).unwrap();
    let mut jf = j * 0.0;
    for k in 0..14 { let h = 1e-6 * (1.0 + x[k].abs()); let mut p = x; p[k] += h; let mut m = x; m[k] -= h;
      let c = (seed.derivative(0.0, &p) - seed.derivative(0.0, &m)) / (2.0*h); jf.set_column(k, &c); }
    println!("jac err {:e} norm {:e}", (j - jf).amax(), j.amax());
    // Stern Gerlach
    let quad = MagneticQuadrupole { b0: Vector3::zeros(), gradient: 0.3 };
    let lam = 1e-3;
    let seed = ChargedSpinningParticle::new(1.0, 1.0, g, lam, quad).unwrap();
    let x0 = seed.initial_state(&Vector4::new(0.0, 1.0, 0.0, 0.0), &Vector3::zeros(), &Vector3::y()).unwrap();
    let f = seed.derivative(0.0, &x0);
    let sg = g / 2.0 * lam * 0.3; // grad(mu.B) = (g e/2m) lam G x-hat
    println!("SG pdot {:?} expected x {sg:e}", &f.as_slice()[4..8]);
    let _ = SVector::<f64, 1>::zeros();
}
