use ep_core::nalgebra::{Vector3, Vector4, SVector};
use ep_core::{Method, Simulation, VectorField};
use ep_systems::relativistic::g2::*;
use ep_systems::relativistic::observe::*;
use ep_systems::relativistic::*;
use ep_tests::reference;
const O: Vector4<f64> = Vector4::new(0.0, 0.0, 0.0, 0.0);
#[test]
fn numbers() {
    let amu = reference::number("/muon_g2/a_mu");
    for &a in &[0.2, amu] {
        for &gamma in &[1.5f64, 29.3, 100.0] {
            let turns = (1.0 / (std::f64::consts::TAU * a * gamma)).ceil().max(4.0);
            let v = Vector3::x() * (gamma * gamma - 1.0).sqrt();
            let field = UniformField::magnetic(Vector3::z());
            let plan = uniform_b_plan(a, gamma, 1.0, turns, 32).unwrap();
            let b = Bmt::new(1.0, 1.0, 2.0 * (1.0 + a), field).unwrap();
            let mb = measure_precession(&b, b.initial_state(&O, &v, &Vector3::x()).unwrap(), &plan).unwrap();
            let s = ChargedSpinningParticle::new(1.0, 1.0, 2.0 * (1.0 + a), 1e-6, field).unwrap();
            let ms = measure_precession(&s, s.initial_state(&O, &v, &Vector3::x()).unwrap(), &plan).unwrap();
            println!("B a={a} gamma={gamma} turns={turns}: bmt {:.2e} (c {:.1e}) seed {:.2e} (c {:.1e}) steps {}", (mb.omega_a / -a - 1.0).abs(), (mb.omega_c*gamma+1.0).abs(), (ms.omega_a / -a - 1.0).abs(), (ms.omega_c*gamma+1.0).abs(), ms.steps);
        }
    }
    for gamma in [1.5f64, 29.3] {
        let v = Vector3::x() * (gamma * gamma - 1.0).sqrt();
        let field = UniformField::magnetic(Vector3::z());
        let plan = uniform_b_plan(0.0, gamma, 1.0, 4.0, 32).unwrap();
        let b = Bmt::new(1.0, 1.0, 2.0, field).unwrap();
        let mb = measure_precession(&b, b.initial_state(&O, &v, &Vector3::x()).unwrap(), &plan).unwrap();
        let s = ChargedSpinningParticle::new(1.0, 1.0, 2.0, 1e-6, field).unwrap();
        let ms = measure_precession(&s, s.initial_state(&O, &v, &Vector3::x()).unwrap(), &plan).unwrap();
        println!("g=2 gamma {gamma}: |omega_a|/omega_c bmt {:.1e} seed {:.1e}", (mb.omega_a/mb.omega_c).abs(), (ms.omega_a/ms.omega_c).abs());
    }
    // E
    let mut worst = [0.0f64; 2]; let mut magic = [0.0f64; 2];
    for (e, m, ef) in [(1.0f64, 1.0f64, 0.7f64), (-0.6, 1.7, 2.3)] { for a in [0.2, amu] { for gamma in [1.5, 29.3, 100.0, (1.0f64 + 1.0/a).sqrt()] {
        let g = 2.0 * (1.0 + a); let field = UniformField::electric(Vector3::x() * ef);
        let v = Vector3::y() * (gamma * gamma - 1.0f64).sqrt(); let sp = Vector3::new(1.1f64.cos(), 1.1f64.sin(), 0.0);
        let beta = (1.0 - 1.0 / (gamma * gamma)).sqrt(); let th = (e / m) * (a - 1.0 / (gamma * gamma - 1.0)) * (-beta * ef);
        let b = Bmt::new(m, e, g, field).unwrap(); let rb = instantaneous_rates(&b, &b.initial_state(&O, &v, &sp).unwrap(), &Vector3::z()).precession;
        let s = ChargedSpinningParticle::new(m, e, g, 1e-6, field).unwrap(); let rs = instantaneous_rates(&s, &s.initial_state(&O, &v, &sp).unwrap(), &Vector3::z()).precession;
        if (gamma - (1.0f64 + 1.0/a).sqrt()).abs() < 1e-9 { magic[0] = magic[0].max(rb.abs()/(e*ef/m).abs()); magic[1] = magic[1].max(rs.abs()/(e*ef/m).abs()); }
        else { worst[0] = worst[0].max((rb/th-1.0).abs()); worst[1] = worst[1].max((rs/th-1.0).abs()); }
    }}}
    println!("E: worst rel err bmt {:.1e} seed {:.1e}; magic residual /(eE/m): bmt {:.1e} seed {:.1e}", worst[0], worst[1], magic[0], magic[1]);
    // constraints
    let wave = PlaneWave::new(0.3, 0.7, Vector3::new(0.2, 0.1, 1.0), Vector3::x(), 0.4).unwrap();
    let quad = MagneticQuadrupole { b0: Vector3::new(0.0, 0.0, 0.5), gradient: 0.3 };
    fn worst_r<F: ExternalField>(s: &ChargedSpinningParticle<F>, x0: SVector<f64,14>, t: f64) -> (f64, f64) {
        let traj = Simulation::new(s, x0).method(Method::Gauss6).dt(0.05).t_end(t).run().unwrap();
        traj.states().iter().fold((0.0f64,0.0f64), |a, x| { let r = s.constraint_residuals(x); (a.0.max(r.0), a.1.max(r.1)) }) }
    for eq in [Equations::Corrected, Equations::SeedTypeset] {
        let s = ChargedSpinningParticle::new(1.0, 1.0, 2.4, 1e-2, wave).unwrap().with_equations(eq);
        let x0 = s.initial_state(&Vector4::new(0.0, 0.1, -0.2, 0.3), &Vector3::new(0.3, -0.4, 0.5), &Vector3::new(0.2, 0.5, 0.9)).unwrap();
        let q = ChargedSpinningParticle::new(1.0, 1.0, 2.4, 1e-2, quad).unwrap().with_equations(eq);
        let xq = q.initial_state(&Vector4::new(0.0, 1.0, 0.5, 0.0), &Vector3::new(0.3, 0.2, 0.1), &Vector3::new(0.2, 0.5, 0.9)).unwrap();
        println!("{eq:?}: wave (S.p, shell) {:?} quad {:?}", worst_r(&s, x0, 200.0), worst_r(&q, xq, 50.0));
    }
    // SG
    let q0 = MagneticQuadrupole { b0: Vector3::zeros(), gradient: 0.3 };
    for lam in [1e-3, 1e-5] {
        let s = ChargedSpinningParticle::new(1.0, 1.0, 2.4, lam, q0).unwrap();
        let x0 = s.initial_state(&Vector4::new(0.0, 1.0, 0.0, 0.0), &Vector3::zeros(), &Vector3::y()).unwrap();
        let f = s.derivative(0.0, &x0); let exp = 1.2 * lam * 0.3;
        println!("SG lam {lam:e}: force {:?} vs grad(mu.B) = ({exp:e},0,0): rel {:.1e}", &f.as_slice()[5..8], ((f[5]-exp)/exp).abs());
    }
    // g2
    for model in [G2Model::Bmt, G2Model::Seed] {
        let r = run(&G2Config::new(Particle::muon(), 1.4513, Energy::Magic).model(model)).unwrap();
        let e = run(&G2Config::new(Particle::electron(), 1.0, Energy::Magic).model(model)).unwrap();
        println!("{model}: muon f_a {} Hz (vs ref {:.1e}), f_c {}; electron {} Hz/T (vs ref 32461600: {:.1e}; vs theory {:.1e}) steps {}", r.f_a_hz, r.f_a_hz/229078.22979765676-1.0, r.f_cyclotron_hz, e.f_a_hz, e.f_a_hz/32461600.0-1.0, e.relative_error.unwrap(), r.steps);
    }
    // alternative / scaling
    for k in [1.0, 0.5, 0.25, 0.125] {
        let field = UniformField::new(Vector3::new(0.2, -0.1, 0.3) * k, Vector3::new(0.1, 0.4, -0.2) * k);
        let bmt = Bmt::new(1.0, 1.0, 2.4, field).unwrap();
        let gap = |r: ProperRates| { let f = bmt.derivative(0.0, &Bmt::<UniformField>::state(&O, &r.u.into(), &r.w.into()));
            let d: f64 = (0..4).map(|i| (r.dw[i]-f[8+i]).powi(2)).sum::<f64>().sqrt(); let n: f64 = (0..4).map(|i| f[8+i].powi(2)).sum::<f64>().sqrt(); (d, d/n) };
        let pv = Vector3::new(0.5, -0.3, 0.6); let sd = Vector3::new(0.3, 0.5, -0.8);
        let c = ChargedSpinningParticle::new(1.0, 1.0, 2.4, 0.05, field).unwrap();
        let t = c.clone().with_equations(Equations::SeedTypeset);
        let a = AlternativeSpinningParticle::new(1.0, 1.0, 2.4, 0.05, field).unwrap();
        println!("field x{k}: |dW-BMT|(rel): corrected {:?} typeset {:?} alt {:?}", gap(proper_rates(&c, &c.initial_state(&O,&pv,&sd).unwrap())), gap(proper_rates(&t, &t.initial_state(&O,&pv,&sd).unwrap())), gap(proper_rates(&a, &a.initial_state(&O,&pv,&sd).unwrap())));
    }
}
