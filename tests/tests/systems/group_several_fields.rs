//! A top in several fields, declared through its attitude R (`group = [..]`): gravity along e3
//! on the centre of mass, a body dipole `d` in a uniform field along e1, and a term quadratic
//! in the vertical. Its reduction with two advected vectors (Gamma = R^T e3, R's third row, and
//! B = R^T e1, R's first row) is an independent derivation by the same macro through the
//! diamond terms instead of the group torque: the two agree pointwise and along trajectories.

use ep_core::groups::so3;
use ep_core::nalgebra::{Matrix3, SVector, Vector3};
use ep_core::prelude::*;
use ep_core::self_test::SplitMix;

/// The struct both declarations share: inertia, weight and centre of mass, dipole strength and
/// direction, and the quadratic term's strength and axis.
macro_rules! top_struct {
    ($(#[$attr:meta])* $name:ident) => {
        $(#[$attr])*
        struct $name {
            i1: f64, i2: f64, i3: f64, mg: f64, x1: f64, x2: f64, x3: f64,
            b: f64, d1: f64, d2: f64, d3: f64, k: f64, n1: f64, n2: f64, n3: f64,
        }
    };
}

top_struct! {
#[euler_poincare(
    algebra = so3,
    group = [r11, r12, r13, r21, r22, r23, r31, r32, r33],
    velocity = [w1, w2, w3],
    momentum = [p1, p2, p3],
    lagrangian = 0.5 * (i1 * w1 * w1 + i2 * w2 * w2 + i3 * w3 * w3)
        - mg * (x1 * r31 + x2 * r32 + x3 * r33)
        - b * (d1 * r11 + d2 * r12 + d3 * r13)
        - 0.5 * k * (n1 * r31 + n2 * r32 + n3 * r33).powi(2),
    conserved(rows_orthogonal = r11 * r31 + r12 * r32 + r13 * r33),
)]
TopInFields
}

top_struct! {
#[euler_poincare(
    algebra = so3,
    velocity = [w1, w2, w3],
    momentum = [p1, p2, p3],
    advected(gamma = [g1, g2, g3], rep = vector),
    advected(field = [f1, f2, f3], rep = vector),
    lagrangian = 0.5 * (i1 * w1 * w1 + i2 * w2 * w2 + i3 * w3 * w3)
        - mg * (x1 * g1 + x2 * g2 + x3 * g3)
        - b * (d1 * f1 + d2 * f2 + d3 * f3)
        - 0.5 * k * (n1 * g1 + n2 * g2 + n3 * g3).powi(2),
    conserved(orthogonal = f1 * g1 + f2 * g2 + f3 * g3),
)]
TopInFieldsReduced
}

macro_rules! parameters {
    ($ty:ident) => {
        $ty {
            i1: 1.0,
            i2: 1.7,
            i3: 2.3,
            mg: 0.8,
            x1: 0.1,
            x2: -0.2,
            x3: 0.6,
            b: 1.3,
            d1: 0.4,
            d2: 0.9,
            d3: -0.1,
            k: 0.7,
            n1: 0.3,
            n2: 0.5,
            n3: 0.8,
        }
    };
}

fn state(pi: Vector3<f64>, r: &Matrix3<f64>) -> SVector<f64, 12> {
    let mut x = SVector::<f64, 12>::zeros();
    x.fixed_rows_mut::<3>(0).copy_from(&pi);
    for a in 0..3 {
        for c in 0..3 {
            x[3 + 3 * a + c] = r[(a, c)];
        }
    }
    x
}

/// `(Pi, Gamma, B)` = (momenta, R's third row, R's first row).
fn reduced(x: &SVector<f64, 12>) -> SVector<f64, 9> {
    SVector::<f64, 9>::from([x[0], x[1], x[2], x[9], x[10], x[11], x[3], x[4], x[5]])
}

/// The state indices of `reduced`'s components.
const REDUCED: [usize; 9] = [0, 1, 2, 9, 10, 11, 3, 4, 5];

#[test]
fn group_form_equals_the_two_vector_reduction_pointwise() {
    let full = parameters!(TopInFields);
    let red = parameters!(TopInFieldsReduced);
    let mut rng = SplitMix::new(11);
    for sample in 0..100 {
        let pi = Vector3::from_fn(|_, _| rng.uniform(-2.0, 2.0));
        let r = so3::exp(&Vector3::from_fn(|_, _| rng.uniform(-3.0, 3.0)));
        let x = state(pi, &r);
        let (f, g) = (full.rhs(&x), red.rhs(&reduced(&x)));
        let err = (reduced(&f) - g).amax();
        assert!(err < 1e-13 * g.amax().max(1.0), "sample {sample}: {err:e}");
        let (jf, jr) = (full.jacobian(&x), red.jacobian(&reduced(&x)));
        for (a, &ra) in REDUCED.iter().enumerate() {
            for (c, &rc) in REDUCED.iter().enumerate() {
                let d = (jf[(ra, rc)] - jr[(a, c)]).abs();
                assert!(
                    d < 1e-12,
                    "sample {sample}: Jacobian ({ra}, {rc}) differs by {d:e}"
                );
            }
        }
        assert!((full.energy(&x) - red.energy(&reduced(&x))).abs() < 1e-13);
    }
}

#[test]
fn group_form_equals_the_two_vector_reduction_along_a_run() {
    let full = parameters!(TopInFields);
    let red = parameters!(TopInFieldsReduced);
    let x0 = state(
        Vector3::new(0.5, -1.0, 1.5),
        &so3::exp(&Vector3::new(0.4, 1.2, -0.3)),
    );
    let a = Simulation::new(&full, x0)
        .method(Method::Gauss6)
        .dt(0.01)
        .t_end(20.0)
        .run()
        .unwrap();
    let b = Simulation::new(&red, reduced(&x0))
        .method(Method::Gauss6)
        .dt(0.01)
        .t_end(20.0)
        .run()
        .unwrap();
    let worst = a
        .states()
        .iter()
        .zip(b.states())
        .map(|(x, y)| (reduced(x) - y).amax())
        .fold(0.0, f64::max);
    println!("max difference over 2000 Gauss6 steps: {worst:.3e}");
    assert!(worst < 1e-10, "{worst:e}");
    // The field along e1 breaks the symmetry about the vertical: the vertical spin is not
    // conserved (so the comparison is not of two trivially steady quantities).
    let spin = |x: &SVector<f64, 12>| x[0] * x[9] + x[1] * x[10] + x[2] * x[11];
    assert!((spin(a.last()) - spin(&x0)).abs() > 1e-2);
}
