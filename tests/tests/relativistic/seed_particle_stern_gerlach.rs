//! Stern–Gerlach from the derived seed particle (`SeedParticleGradient`, the field
//! `B = (-b1 x / 2, -b1 y / 2, b0 + b1 z)`): a particle at rest with its spin along +-z feels
//! the force `grad(mu.B) = +-(g e / 2m) lambda b1 e_z`, `mu = (g e / 2m) s` (the closed form of
//! the nonrelativistic limit; at rest with `E = 0` and `F_{3 nu} = 0` on the axis the seed's
//! force `dp/dtau = e F zdot + alpha grad(Phi)` is exactly this, so the check is tight).
//!
//! `p = M Lambda e0` with `M = m - (g e / 2m) lambda (Lambda^-1 F Lambda)^1_2` is computed here
//! from the closed-form field, and `dp/dtau` at tau = 0 by the one-sided three-point stencil on
//! a Gauss6 run (error `O(h^2 p''')`, about 1e-12 at h = 1e-3).

use ep_core::nalgebra::{Matrix4, SVector, Vector3, Vector4};
use ep_core::prelude::*;
use ep_systems::relativistic::seed_particle::{
    frame_and_event, group_state, SeedFlow, SeedParticleGradient,
};

const PARTICLE: SeedParticleGradient = SeedParticleGradient {
    m: 1.3,
    lambda: 1e-3,
    e: 0.7,
    g_factor: 2.4,
    b0: 0.5,
    b1: 0.2,
};

/// The field at `z`, in closed form.
fn field(z: &Vector4<f64>) -> Vector3<f64> {
    let p = PARTICLE;
    Vector3::new(-p.b1 * z[1] / 2.0, -p.b1 * z[2] / 2.0, p.b0 + p.b1 * z[3])
}

/// `p = M Lambda e0` of a state.
fn momentum(x: &SVector<f64, 20>) -> Vector4<f64> {
    let p = PARTICLE;
    let (l, z) = frame_and_event(x);
    let (u1, u2) = (
        Vector3::new(l[(1, 1)], l[(2, 1)], l[(3, 1)]),
        Vector3::new(l[(1, 2)], l[(2, 2)], l[(3, 2)]),
    );
    // E = 0: (Lambda^-1 F Lambda)^1_2 = B.(u1 x u2).
    let f12 = field(&z).dot(&u1.cross(&u2));
    let mass = p.m - p.g_factor * p.e / (2.0 * p.m) * p.lambda * f12;
    l.column(0).into_owned() * mass
}

/// `dp/dtau` at tau = 0 from the frame `l` at the origin.
fn force(l: &Matrix4<f64>) -> Vector4<f64> {
    let flow = SeedFlow::new(&PARTICLE).unwrap();
    let h = 1e-3;
    let traj = Simulation::new(&flow, group_state(l, &Vector4::zeros()))
        .method(Method::Gauss6)
        .dt(h)
        .t_end(2.0 * h)
        .run()
        .unwrap();
    let p: Vec<Vector4<f64>> = traj.states().iter().map(momentum).collect();
    assert_eq!(p.len(), 3);
    (p[1] * 4.0 - p[0] * 3.0 - p[2]) / (2.0 * h)
}

#[test]
fn the_force_at_rest_is_the_gradient_of_mu_dot_b() {
    let p = PARTICLE;
    let expected = p.g_factor * p.e / (2.0 * p.m) * p.lambda * p.b1;
    // Spin along +z (the body 3-axis at Lambda = 1), then along -z (rotated by pi about x).
    let flipped = Matrix4::from_diagonal(&Vector4::new(1.0, 1.0, -1.0, -1.0));
    for (l, sign) in [(Matrix4::identity(), 1.0), (flipped, -1.0)] {
        let f = force(&l);
        println!(
            "spin {sign:+}: dp/dtau = {f:?}, grad(mu.B) = {:e}",
            sign * expected
        );
        assert!(
            (f[3] / (sign * expected) - 1.0).abs() < 1e-8,
            "F_z = {:e}, expected {:e}",
            f[3],
            sign * expected
        );
        // The stencil's round-off is about 8 eps |p| / 2h = 1e-12 (p^0 = M = 1.3).
        for k in 0..3 {
            assert!(f[k].abs() < 1e-11, "component {k}: {:e}", f[k]);
        }
    }
}
