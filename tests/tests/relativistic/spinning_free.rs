//! The free relativistic spinning particle, declared from the seed's `L_0` on
//! `poincare` with the first-order path: what the seed says must come out of the derived
//! equations — momentum and spin conserved separately, `S^{mu nu} p_nu = 0`, a straight
//! worldline, total angular momentum `z ∧ p + S` conserved — checked along a Gauss6 run from a
//! boosted, rotated, displaced initial frame; and the kernel dimension 2 of `K`.

use ep_core::nalgebra::{Matrix4, SMatrix, SVector, Vector4};
use ep_core::prelude::*;
use ep_core::{first_order, FirstOrder, FirstOrderFlow};
use ep_systems::relativistic::spinning::{metric, split_group};
use ep_systems::FreeSpinningParticle;

/// A Lorentz transformation: a boost of rapidity `r` along `n`, then a rotation by `theta`
/// about `e3`, built in closed form (independent of ep's exponentials).
fn frame(r: f64, n: [f64; 3], theta: f64) -> Matrix4<f64> {
    let norm = (n[0] * n[0] + n[1] * n[1] + n[2] * n[2]).sqrt();
    let n = [n[0] / norm, n[1] / norm, n[2] / norm];
    let (ch, sh) = (r.cosh(), r.sinh());
    let mut boost = Matrix4::identity();
    boost[(0, 0)] = ch;
    for i in 0..3 {
        boost[(0, i + 1)] = sh * n[i];
        boost[(i + 1, 0)] = sh * n[i];
        for j in 0..3 {
            boost[(i + 1, j + 1)] += (ch - 1.0) * n[i] * n[j];
        }
    }
    let mut rot = Matrix4::identity();
    rot[(1, 1)] = theta.cos();
    rot[(1, 2)] = -theta.sin();
    rot[(2, 1)] = theta.sin();
    rot[(2, 2)] = theta.cos();
    boost * rot
}

fn group(l: &Matrix4<f64>, z: &Vector4<f64>) -> SMatrix<f64, 5, 5> {
    let mut g = SMatrix::<f64, 5, 5>::identity();
    g.fixed_view_mut::<4, 4>(0, 0).copy_from(l);
    g.fixed_view_mut::<4, 1>(0, 4).copy_from(z);
    g
}

#[test]
fn the_constraint_has_the_two_dimensional_gauge_kernel() {
    let particle = FreeSpinningParticle {
        m: 1.3,
        lambda: 0.7,
    };
    let none = SVector::<f64, 0>::zeros();
    assert_eq!(first_order::kernel_dimension(&particle, &none), 2);
    // K is antisymmetric (it is -ad*_(.) mu for a constant mu).
    let (k, b) = particle.constraint(&none);
    assert!((k + k.transpose()).amax() < 1e-15);
    assert!(b.amax() == 0.0);
    // The gauge fixes xi to P0: the body moves along its own time axis.
    let xi = first_order::solve_velocity(&particle, &none).unwrap();
    let mut expected = SVector::<f64, 10>::zeros();
    expected[6] = 1.0;
    assert!((xi - expected).amax() < 1e-14, "xi = {xi}");
    // The momentum is the seed's: mu_J3 = lambda, mu_P0 = -m (p^0 = +m).
    let mu = particle.momentum(&none);
    assert_eq!(mu[2], 0.7);
    assert_eq!(mu[6], -1.3);
}

#[test]
fn momentum_spin_and_total_angular_momentum_are_conserved_on_a_straight_worldline() {
    let particle = FreeSpinningParticle {
        m: 1.3,
        lambda: 0.7,
    };
    let flow = FirstOrderFlow::<_, 0, 10, 5, 25>::new(&particle).unwrap();
    let l0 = frame(0.8, [1.0, -2.0, 0.5], 0.4);
    let z0 = Vector4::new(0.3, -1.0, 2.0, 0.5);
    let x0 = flow.join(&SVector::<f64, 0>::zeros(), &group(&l0, &z0));
    let traj = Simulation::new(&flow, x0)
        .method(Method::Gauss6)
        .dt(0.05)
        .t_end(100.0)
        .run()
        .unwrap();
    let eta = metric();
    let p0 = particle.four_momentum(&l0);
    let s0 = particle.spin(&l0);
    let j0 = particle.total_angular_momentum(&group(&l0, &z0));
    // The mass shell and the spin supplementary condition at the start (exact by construction).
    assert!(((p0.transpose() * eta * p0)[0] + 1.3 * 1.3).abs() < 1e-12);
    let mut worst = [0.0f64; 5];
    for (t, x) in traj.iter() {
        let (_, g) = flow.split(x);
        let (l, z) = split_group(&g);
        let p = particle.four_momentum(&l);
        let s = particle.spin(&l);
        worst[0] = worst[0].max((p - p0).amax());
        worst[1] = worst[1].max((s - s0).amax());
        worst[2] = worst[2].max((particle.total_angular_momentum(&g) - j0).amax());
        // S^{mu nu} p_nu = 0
        worst[3] = worst[3].max((s * eta * p).amax());
        // straight worldline at the 4-velocity Lambda e0, proper time t
        let straight = z0 + l0.column(0) * t;
        worst[4] = worst[4].max((z - straight).amax());
        // Lambda stays a Lorentz transformation
        assert!((l.transpose() * eta * l - eta).amax() < 1e-12);
    }
    println!(
        "max deviations over t = 100: p {:e}, S {:e}, J {:e}, S.p {:e}, worldline {:e}",
        worst[0], worst[1], worst[2], worst[3], worst[4]
    );
    assert!(worst[0] < 1e-12, "momentum {:e}", worst[0]);
    assert!(worst[1] < 1e-12, "spin {:e}", worst[1]);
    assert!(worst[2] < 1e-10, "total angular momentum {:e}", worst[2]);
    assert!(worst[3] < 1e-12, "S.p {:e}", worst[3]);
    assert!(worst[4] < 1e-10, "worldline {:e}", worst[4]);
}

#[test]
fn the_derived_equations_say_what_the_seed_says() {
    let particle = FreeSpinningParticle::default();
    let text = particle.info().equations_unicode;
    assert!(text.contains("kernel dimension 2"), "{text}");
    assert!(text.contains("gauge: v0 = 1, wj3 = 0"), "{text}");
    assert!(particle.equations_latex().contains(r"K(a)\,\xi = b(a)"));
}
