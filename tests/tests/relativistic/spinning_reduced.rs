//! The charged spinning particle fully reduced in a homogeneous field: the
//! 10-dimensional representation on (F, c) is accepted by the macro (it checks the
//! representation property), the constraint's kernel has dimension 2 with F = 0 and with a
//! generic homogeneous field, and in a uniform magnetic field the momentum obeys the Lorentz
//! force on the actual velocity, `dp/dt = e F dz/dt` (the seed's force equation in a uniform
//! field): it turns at `omega = e B |u| / |p|` with `u = dz/dz^0`. (For a spinning particle `u`
//! is not `p / p^0`: the spin tensor's boost part turns with the momentum, so `p ∧ zdot ≠ 0` —
//! here a 0.37% effect at `lambda e B / m = 0.025` — which is why the test uses `|u|`, not
//! `e B / (gamma M)`.)

use ep_core::nalgebra::{Matrix4, SMatrix, SVector, Vector4};
use ep_core::prelude::*;
use ep_core::self_test::SplitMix;
use ep_core::{first_order, FirstOrder, FirstOrderFlow};
use ep_systems::relativistic::spinning::{field_components, field_tensor, metric, split_group};
use ep_systems::ReducedChargedParticle;

/// Boost of rapidity `r` along x (closed form).
fn boost_x(r: f64) -> Matrix4<f64> {
    let mut l = Matrix4::identity();
    l[(0, 0)] = r.cosh();
    l[(1, 1)] = r.cosh();
    l[(0, 1)] = r.sinh();
    l[(1, 0)] = r.sinh();
    l
}

/// The advected quantity `a = g^-1.(F, c)` for a uniform field `F`, `c = 0`, at `(Lambda, z)`.
fn advected(f: &Matrix4<f64>, l: &Matrix4<f64>, z: &Vector4<f64>) -> SVector<f64, 10> {
    let li = l.try_inverse().unwrap();
    let fb = li * f * l;
    let cb = li * (-0.5 * f * z);
    let comps = field_components(&fb);
    SVector::<f64, 10>::from_fn(|i, _| if i < 6 { comps[i] } else { cb[i - 6] })
}

#[test]
fn kernel_dimension_is_two_with_and_without_a_field() {
    let particle = ReducedChargedParticle::default();
    assert_eq!(
        first_order::kernel_dimension(&particle, &SVector::<f64, 10>::zeros()),
        2
    );
    let mut rng = SplitMix::new(7);
    for _ in 0..20 {
        let f = field_tensor(
            [
                rng.uniform(-0.3, 0.3),
                rng.uniform(-0.3, 0.3),
                rng.uniform(-0.3, 0.3),
            ],
            [
                rng.uniform(-0.3, 0.3),
                rng.uniform(-0.3, 0.3),
                rng.uniform(-0.3, 0.3),
            ],
        );
        let z = Vector4::new(
            rng.uniform(-1.0, 1.0),
            rng.uniform(-1.0, 1.0),
            rng.uniform(-1.0, 1.0),
            rng.uniform(-1.0, 1.0),
        );
        let a = advected(&f, &Matrix4::identity(), &z);
        assert_eq!(first_order::kernel_dimension(&particle, &a), 2);
        // The gauge fixes xi, and xi solves the constraint.
        let xi = first_order::solve_velocity(&particle, &a).unwrap();
        let (k, b) = particle.constraint(&a);
        assert!((k * xi - b).amax() < 1e-12);
        assert!((xi[6] - 1.0).abs() < 1e-14 && xi[2].abs() < 1e-14);
    }
}

#[test]
fn momentum_turns_at_the_cyclotron_frequency_in_a_uniform_magnetic_field() {
    let particle = ReducedChargedParticle {
        m: 1.0,
        lambda: 0.5,
        e: 1.0,
        g_factor: 2.4,
    };
    let b = 0.05;
    let f = field_tensor([0.0; 3], [0.0, 0.0, b]);
    let l0 = boost_x(0.6);
    let z0 = Vector4::zeros();
    let flow = FirstOrderFlow::<_, 10, 10, 5, 35>::new(&particle).unwrap();
    let mut g0 = SMatrix::<f64, 5, 5>::identity();
    g0.fixed_view_mut::<4, 4>(0, 0).copy_from(&l0);
    let x0 = flow.join(&advected(&f, &l0, &z0), &g0);
    let traj = Simulation::new(&flow, x0)
        .method(Method::Gauss6)
        .dt(0.2)
        .t_end(300.0)
        .run()
        .unwrap();
    let eta = metric();
    // Field-dependent mass in the body frame and the energy.
    let mass = |x: &SVector<f64, 35>| {
        particle.m + particle.e * particle.g_factor * particle.lambda * x[2] / (2.0 * particle.m)
    };
    let m0 = mass(&x0);
    // closed form: B'_z = gamma B in the body (rest) frame of a boost along x
    let gamma0 = 0.6f64.cosh();
    assert!((m0 - (1.0 - 2.4 * 0.5 * gamma0 * b / 2.0)).abs() < 1e-14);
    let mut times = Vec::new();
    let mut angles = Vec::new();
    let mut lorentz = Vec::new();
    let mut last = 0.0f64;
    let mut offset = 0.0;
    for x in traj.states() {
        let (_, g) = flow.split(x);
        let (l, z) = split_group(&g);
        let p = mass(x) * l.column(0).into_owned();
        // mass shell, and Lambda stays Lorentz
        assert!(((p.transpose() * eta * p)[0] + mass(x) * mass(x)).abs() < 1e-9);
        assert!((l.transpose() * eta * l - eta).amax() < 1e-10);
        // the actual velocity u = dz/dz^0 from the solved body velocity
        let xi = flow.velocity(x).unwrap();
        let zdot = l * Vector4::new(xi[6], xi[7], xi[8], xi[9]);
        let u = zdot / zdot[0];
        lorentz.push(
            -particle.e * b * (u[1] * u[1] + u[2] * u[2]).sqrt()
                / (p[1] * p[1] + p[2] * p[2]).sqrt(),
        );
        let phi = p[2].atan2(p[1]);
        if phi - last > std::f64::consts::PI {
            offset -= 2.0 * std::f64::consts::PI;
        } else if phi - last < -std::f64::consts::PI {
            offset += 2.0 * std::f64::consts::PI;
        }
        last = phi;
        times.push(z[0]);
        angles.push(phi + offset);
    }
    // least-squares slope d(phi)/d(z^0)
    let n = times.len() as f64;
    let (mt, ma) = (
        times.iter().sum::<f64>() / n,
        angles.iter().sum::<f64>() / n,
    );
    let slope = times
        .iter()
        .zip(&angles)
        .map(|(t, a)| (t - mt) * (a - ma))
        .sum::<f64>()
        / times.iter().map(|t| (t - mt) * (t - mt)).sum::<f64>();
    let energy = m0 * gamma0;
    let naive = -particle.e * b / energy;
    // a positive charge turns clockwise about +B: omega = -e B |u| / |p|, constant on the orbit
    let expected = lorentz.iter().sum::<f64>() / lorentz.len() as f64;
    let spread = lorentz
        .iter()
        .fold(0.0f64, |m, w| m.max((w - expected).abs()));
    println!("omega measured {slope:.15e}, e B |u|/|p| = {expected:.15e} (spread {spread:e}), e B / (gamma M) = {naive:.15e}");
    assert!(
        spread < 1e-10 * expected.abs(),
        "the orbit is circular: |u|/|p| constant"
    );
    assert!(
        ((slope - expected) / expected).abs() < 1e-8,
        "relative error {:e}",
        (slope - expected) / expected
    );
}
