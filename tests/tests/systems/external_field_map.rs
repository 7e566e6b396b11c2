//! `external(..)` functions backed by a field map: the dipole on SE(3) in the quadrupole
//! `B = b (x2, x1, 0)`, declared once with the analytic field (`DipoleInQuadrupole`) and once
//! with `bx, by, bz` supplied at run time by a tricubic `FieldMap` sampled from the same
//! quadrupole (`DipoleInFieldMap`). The interpolant reproduces a linear field exactly, so the
//! two derivations (the analytic one, and the one through opaque calls with the chain rule) must
//! agree to round-off: pointwise (rhs, energy) and along trajectories. The exact Jacobian of the
//! field-map system, built from second partials of the interpolant, is checked against central
//! differences of its own rhs.

use ep_core::groups::so3;
use ep_core::nalgebra::{SVector, Vector3};
use ep_core::prelude::*;
use ep_core::self_test::SplitMix;
use ep_systems::dipole_in_field::{DipoleInFieldMap, DipoleInQuadrupole};
use ep_systems::field_map::FieldMap;

const B: f64 = 1.7;

fn pair() -> (DipoleInQuadrupole, DipoleInFieldMap) {
    let (i1, i2, i3, m, d1, d2, d3) = (1.0, 1.4, 2.1, 0.9, 0.3, -0.5, 0.8);
    let field = FieldMap::<3>::sample([-3.0; 3], [0.25; 3], [25; 3], |[x, y, _]| {
        [B * y, B * x, 0.0]
    })
    .unwrap();
    (
        DipoleInQuadrupole {
            i1,
            i2,
            i3,
            m,
            d1,
            d2,
            d3,
            b: B,
        },
        DipoleInFieldMap {
            i1,
            i2,
            i3,
            m,
            d1,
            d2,
            d3,
            field,
        },
    )
}

/// A state with R a rotation and the position inside `[-0.8, 0.8]^3`.
fn state(rng: &mut SplitMix) -> SVector<f64, 18> {
    let mut x = SVector::<f64, 18>::zeros();
    for k in 0..6 {
        x[k] = rng.uniform(-1.0, 1.0);
    }
    let r = so3::exp(&Vector3::from_fn(|_, _| rng.uniform(-3.0, 3.0)));
    for a in 0..3 {
        for c in 0..3 {
            x[6 + 4 * a + c] = r[(a, c)];
        }
        x[6 + 4 * a + 3] = rng.uniform(-0.8, 0.8);
    }
    x
}

#[test]
fn grid_field_equals_the_analytic_quadrupole_pointwise() {
    let (analytic, grid) = pair();
    let mut rng = SplitMix::new(21);
    for sample in 0..40 {
        let x = state(&mut rng);
        let df = (analytic.rhs(&x) - grid.rhs(&x)).amax();
        let de = (analytic.energy(&x) - grid.energy(&x)).abs();
        let dj = (analytic.jacobian(&x) - grid.jacobian(&x)).amax();
        assert!(df < 1e-12, "sample {sample}: rhs differs by {df:e}");
        assert!(de < 1e-12, "sample {sample}: energy differs by {de:e}");
        assert!(dj < 1e-11, "sample {sample}: Jacobian differs by {dj:e}");
    }
}

/// The translational force in space, `m dv_space/dt`, is the gradient force
/// `grad((R d) · B) = b ((R d)_2, (R d)_1, 0)` (closed form for the quadrupole): read off the
/// field-map system with the body at rest (no velocity terms) as `R dq/dt`.
#[test]
fn the_force_is_the_gradient_of_mu_dot_b() {
    let (_, grid) = pair();
    let mut rng = SplitMix::new(8);
    for sample in 0..20 {
        let mut x = state(&mut rng);
        for k in 0..6 {
            x[k] = 0.0;
        }
        let r = ep_core::nalgebra::Matrix3::from_fn(|a, c| x[6 + 4 * a + c]);
        let mu = r * Vector3::new(grid.d1, grid.d2, grid.d3);
        let f = grid.rhs(&x);
        let force_space = r * Vector3::new(f[3], f[4], f[5]);
        let expected = Vector3::new(B * mu.y, B * mu.x, 0.0);
        let err = (force_space - expected).amax();
        assert!(err < 1e-12, "sample {sample}: force differs by {err:e}");
        // And the torque is d × (R^T B) in the body.
        let pos = Vector3::new(x[9], x[13], x[17]);
        let b_body = r.transpose() * Vector3::new(B * pos.y, B * pos.x, 0.0);
        let torque = Vector3::new(grid.d1, grid.d2, grid.d3).cross(&b_body);
        let err = (Vector3::new(f[0], f[1], f[2]) - torque).amax();
        assert!(err < 1e-12, "sample {sample}: torque differs by {err:e}");
    }
}

#[test]
fn grid_field_trajectory_equals_the_analytic_one() {
    let (analytic, grid) = pair();
    let mut x0 = state(&mut SplitMix::new(2));
    for k in 3..6 {
        x0[k] *= 0.2;
    }
    let a = Simulation::new(&analytic, x0)
        .method(Method::Gauss6)
        .dt(0.01)
        .t_end(1.2)
        .run()
        .unwrap();
    let b = Simulation::new(&grid, x0)
        .method(Method::Gauss6)
        .dt(0.01)
        .t_end(1.2)
        .run()
        .unwrap();
    let worst = a
        .states()
        .iter()
        .zip(b.states())
        .map(|(x, y)| (x - y).amax())
        .fold(0.0, f64::max);
    let reach = b
        .states()
        .iter()
        .map(|x| x[9].abs().max(x[13].abs()).max(x[17].abs()))
        .fold(0.0, f64::max);
    println!("max |grid - analytic| over 120 Gauss6 steps: {worst:.3e}; max |x_i| {reach:.3}");
    assert!(reach < 3.0, "the trajectory left the grid");
    assert!(worst < 1e-10, "trajectories differ by {worst:e}");
    let (e0, e1) = (grid.energy(&x0), grid.energy(b.last()));
    assert!(
        (e1 - e0).abs() < 1e-9 * e0.abs().max(1.0),
        "energy drift {}",
        e1 - e0
    );
}

/// The exact Jacobian against central differences of the rhs, for a field that is not
/// reproduced exactly by the grid (so the second partials of the interpolant itself are used).
#[test]
fn exact_jacobian_matches_central_differences() {
    let field = FieldMap::<3>::sample([-1.5; 3], [0.25; 3], [13; 3], |[x, y, z]| {
        [
            (x * y).sin() + z,
            (2.0 * z).cos() * x,
            (x + y * y).exp() * 0.1,
        ]
    })
    .unwrap();
    let (_, mut grid) = pair();
    grid.field = field;
    let mut rng = SplitMix::new(17);
    for sample in 0..10 {
        let x = state(&mut rng);
        let j = grid.jacobian(&x);
        let fd = ep_tests::differences::central_jacobian(&grid, &x, 1e-6);
        for l in 0..18 {
            let err = (j.column(l) - fd.column(l)).amax();
            assert!(
                err < 1e-6,
                "sample {sample}, column {l}: Jacobian differs by {err:e}"
            );
        }
    }
}

/// The printed equations show the field's partial derivatives as calls of the declared names.
#[test]
fn printed_equations_show_the_partial_derivatives() {
    let (_, grid) = pair();
    let latex = grid.equations_latex();
    // The force on the dipole, R^T grad((R d) · B), differentiates each component once.
    for call in [
        "\\partial_{1}\\mathrm{by}\\left(x_{1}, x_{2}, x_{3}\\right)",
        "\\partial_{3}\\mathrm{bz}",
    ] {
        assert!(latex.contains(call), "{call} missing in {latex}");
    }
    assert!(
        !latex.contains("\\partial_{1}^{2}"),
        "no second partials in the equations"
    );
}
