//! A rigid body in a gravity gradient (`ep_systems::GravityGradientBody`, potential through the
//! attitude R): its relative equilibria at rest with a principal axis along the vertical, and
//! their stability by `ep_core::stability` against the closed-form linearization.
//!
//! Reference for the statement: without orbital motion, the attitude with the minimum-inertia
//! axis along the local vertical is the stable one and the other two are not (Hughes,
//! "Spacecraft Attitude Dynamics", the chapter on gravity-gradient stabilization; the orbiting
//! case adds the orbital-rate terms and the pitch/roll conditions there). The closed form used
//! here is derived in `ep-systems/src/gravity_gradient.rs`: with body axis j along e and a, b the
//! other two, the nonzero eigenvalues are `lambda^2 = (3 mu / r^3)(i_j - i_b) / i_a` and
//! `(3 mu / r^3)(i_j - i_a) / i_b`, each a `±` pair.

use ep_core::nalgebra::{Matrix3, SVector, Vector3};
use ep_core::prelude::*;
use ep_core::stability;
use ep_systems::GravityGradientBody;

/// At rest, with body axis `j` along the unit vertical `e`: R's column j is e (R body-to-space).
fn axis_along(e: Vector3<f64>, j: usize) -> SVector<f64, 12> {
    let u = e.cross(&Vector3::new(0.3, -0.5, 0.7)).normalize();
    let v = e.cross(&u);
    let mut r = Matrix3::zeros();
    r.set_column(j, &e);
    r.set_column((j + 1) % 3, &u);
    r.set_column((j + 2) % 3, &v);
    let mut x = SVector::<f64, 12>::zeros();
    for a in 0..3 {
        for b in 0..3 {
            x[3 + 3 * a + b] = r[(a, b)];
        }
    }
    x
}

fn body(inertia: [f64; 3], e: Vector3<f64>) -> GravityGradientBody {
    GravityGradientBody {
        i1: inertia[0],
        i2: inertia[1],
        i3: inertia[2],
        mu: 2.0,
        r: 1.5,
        e1: e.x,
        e2: e.y,
        e3: e.z,
    }
}

/// The closed-form `lambda^2` of the two attitude modes with axis `j` along the vertical.
fn closed_form(b: &GravityGradientBody, j: usize) -> [f64; 2] {
    let i = [b.i1, b.i2, b.i3];
    let (a, c) = ((j + 1) % 3, (j + 2) % 3);
    let k = 3.0 * b.mu / b.r.powi(3);
    [k * (i[j] - i[c]) / i[a], k * (i[j] - i[a]) / i[c]]
}

#[test]
fn principal_axes_along_the_vertical_are_relative_equilibria() {
    let e = Vector3::new(0.6, 0.0, 0.8);
    let b = body([1.0, 2.0, 3.5], e);
    for j in 0..3 {
        let x = axis_along(e, j);
        let f = b.rhs(&x);
        assert!(f.amax() < 1e-14, "axis {j}: |f| = {:e}", f.amax());
    }
    // A non-principal direction along the vertical is not: the gradient torque turns it.
    let tilted = {
        let mut x = axis_along(e, 0);
        let r = ep_core::groups::so3::exp(&Vector3::new(0.0, 0.2, 0.0));
        let r0 = Matrix3::from_fn(|a, c| x[3 + 3 * a + c]) * r;
        for a in 0..3 {
            for c in 0..3 {
                x[3 + 3 * a + c] = r0[(a, c)];
            }
        }
        x
    };
    assert!(b.rhs(&tilted).amax() > 1e-3);
}

/// Minimum-inertia axis along the vertical: spectrally stable, eigenvalues `±i omega` with the
/// closed-form omegas; the intermediate and maximum axes: a real positive eigenvalue.
#[test]
fn minimum_inertia_axis_is_the_stable_one() {
    let e = Vector3::new(0.6, 0.0, 0.8);
    for inertia in [[1.0, 2.0, 3.5], [2.5, 0.7, 1.9], [3.0, 2.0, 1.2]] {
        let b = body(inertia, e);
        let min_axis = (0..3)
            .min_by(|&p, &q| inertia[p].total_cmp(&inertia[q]))
            .unwrap();
        for j in 0..3 {
            let x = axis_along(e, j);
            let spectrum = stability::spectrum(&b, &x).unwrap();
            let expected = closed_form(&b, j);
            let scale = spectrum.jacobian_norm;
            // The attitude modes: eigenvalues away from zero (the others are the zero modes of
            // the rotation about e and of R's directions off the group).
            let mut squares: Vec<f64> = spectrum
                .eigenvalues
                .iter()
                .filter(|z| z.norm() > 1e-4 * scale)
                .map(|z| (z * z).re)
                .collect();
            squares.sort_by(f64::total_cmp);
            let mut want = vec![expected[0], expected[0], expected[1], expected[1]];
            want.sort_by(f64::total_cmp);
            assert_eq!(
                squares.len(),
                4,
                "I = {inertia:?}, axis {j}: {:?}",
                spectrum.eigenvalues
            );
            for (got, w) in squares.iter().zip(&want) {
                assert!(
                    (got - w).abs() < 1e-9 * w.abs().max(1.0),
                    "I = {inertia:?}, axis {j}: lambda^2 {got} vs closed form {w}"
                );
            }
            let stable = spectrum.is_spectrally_stable();
            assert_eq!(
                stable,
                j == min_axis,
                "I = {inertia:?}, axis {j}: stable = {stable}, spectrum {:?}",
                spectrum.eigenvalues
            );
        }
    }
}

/// Along a Gauss6 run near the stable attitude the declared invariants and the energy are kept,
/// and the vertical stays close to the minimum axis (a bounded libration, not a tumble).
#[test]
fn libration_about_the_stable_attitude_stays_bounded() {
    let e = Vector3::new(0.0, 0.0, 1.0);
    let b = body([1.0, 2.0, 3.5], e);
    let mut x0 = axis_along(e, 0);
    x0[1] = 0.05;
    x0[2] = -0.03;
    let traj = Simulation::new(&b, x0)
        .method(Method::Gauss6)
        .dt(0.01)
        .t_end(50.0)
        .run()
        .unwrap();
    let (e0, c0) = (b.energy(&x0), b.conserved(&x0));
    let mut worst_tilt: f64 = 0.0;
    for x in traj.states() {
        assert!((b.energy(x) - e0).abs() < 1e-12);
        for (c, c_ref) in b.conserved(x).iter().zip(&c0) {
            assert!((c - c_ref).abs() < 1e-12);
        }
        // gamma = R^T e = R's third row; its first component is cos(axis 1, vertical).
        worst_tilt = worst_tilt.max(1.0 - x[9].abs());
    }
    println!("largest 1 - cos(tilt) over the run: {worst_tilt:.3e}");
    assert!(
        worst_tilt < 0.05,
        "the minimum axis left the vertical: {worst_tilt}"
    );
}
