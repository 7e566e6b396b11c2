//! Linear stability of relative equilibria of the macro-declared systems, from their generated
//! Jacobians (`ep_core::stability`): the intermediate-axis ("tennis racket") instability of
//! `FreeRigidBody`, the neutral stability of its other two axes, and the sleeping
//! `LagrangeTop`, whose loss of stability at `omega_c = 2 sqrt(I1 m g l) / I3` (Kibble &
//! Berkshire, *Classical Mechanics*, eq. 12.26; reference.json /sleeping_top) is found by
//! bisection, both in the spin (a state coordinate) and in a declared parameter (`l`, `i3`)
//! through `loss_of_stability_in_parameter`.
//!
//! Closed forms used as references: steady rotation `Omega` about axis `a` has
//! `lambda^2 = Omega^2 (I_a - I_b)(I_c - I_a) / (I_b I_c)`; for the middle axis 2 of
//! `I1 < I2 < I3` this is the brief's `Omega2^2 (I2 - I1)(I3 - I2) / (I1 I3)`.

use ep_core::prelude::*;
use ep_core::stability::{
    linearization_eigenvalues, loss_of_stability, loss_of_stability_in_parameter, spectrum,
};
use ep_systems::{FreeRigidBody, LagrangeTop};

/// Principal inertias in increasing order on the axes, one nearly degenerate, one far from
/// symmetric, and the HLW body `(2, 1, 2/3)` in decreasing order.
fn inertias() -> Vec<[f64; 3]> {
    vec![
        [1.0, 2.0, 3.0],
        [0.7, 1.9, 2.05],
        [3.0, 3.1, 7.5],
        [0.2, 1.0, 40.0],
        [2.0, 1.0, 2.0 / 3.0],
    ]
}

fn steady(i: [f64; 3], axis: usize, omega: f64) -> (FreeRigidBody, SVector<f64, 3>) {
    let mut x = SVector::<f64, 3>::zeros();
    x[axis] = i[axis] * omega;
    (
        FreeRigidBody {
            i1: i[0],
            i2: i[1],
            i3: i[2],
        },
        x,
    )
}

fn sorted_axes(i: [f64; 3]) -> [usize; 3] {
    let mut order = [0, 1, 2];
    order.sort_by(|&a, &b| i[a].total_cmp(&i[b]));
    order
}

#[test]
fn middle_axis_growth_rate_is_omega2_sqrt_of_the_inertia_ratio() {
    let mut worst: f64 = 0.0;
    for i in inertias() {
        let mid = sorted_axes(i)[1];
        let (b, c) = ((mid + 1) % 3, (mid + 2) % 3);
        for omega in [0.3, 1.0, -2.5, 7.0] {
            let (body, x) = steady(i, mid, omega);
            let eig = linearization_eigenvalues(&body, &x).unwrap();
            let lambda = omega.abs() * ((i[mid] - i[b]) * (i[c] - i[mid]) / (i[b] * i[c])).sqrt();
            if mid == 1 {
                // The brief's form, with I1 < I2 < I3.
                let brief = omega.abs() * ((i[1] - i[0]) * (i[2] - i[1]) / (i[0] * i[2])).sqrt();
                assert!((brief - lambda).abs() <= 1e-15 * lambda);
            }
            let err = (eig[0].re - lambda).abs();
            worst = worst.max(err / lambda);
            assert!(
                err <= 1e-12 * lambda,
                "I = {i:?}, Omega = {omega}: {} vs {lambda}",
                eig[0].re
            );
            // The spectrum is {lambda, 0, -lambda}: the Casimir gives the zero.
            assert!((eig[2].re + lambda).abs() <= 1e-12 * lambda);
            assert!(eig[1].norm() <= 1e-12 * lambda);
            assert!(eig.iter().all(|z| z.im.abs() <= 1e-12 * lambda));
        }
    }
    println!("largest eigenvalue vs Omega2 sqrt(..): worst relative error {worst:.2e}");
}

#[test]
fn rotation_about_the_largest_and_smallest_axes_is_neutral() {
    let mut worst_re: f64 = 0.0;
    for i in inertias() {
        let order = sorted_axes(i);
        for axis in [order[0], order[2]] {
            let (b, c) = ((axis + 1) % 3, (axis + 2) % 3);
            for omega in [0.3, 1.0, -2.5, 7.0] {
                let (body, x) = steady(i, axis, omega);
                let s = spectrum(&body, &x).unwrap();
                // Purely imaginary pair ±i mu, mu^2 = -lambda^2 > 0, and the Casimir's zero.
                let mu = omega.abs() * ((i[axis] - i[b]) * (i[axis] - i[c]) / (i[b] * i[c])).sqrt();
                assert!(
                    s.is_spectrally_stable(),
                    "I = {i:?}, axis {axis}: {:?}",
                    s.eigenvalues
                );
                worst_re = worst_re.max(s.largest_real_part().abs() / mu);
                assert!(s.largest_real_part().abs() <= 1e-13 * mu);
                let mut im: Vec<f64> = s.eigenvalues.iter().map(|z| z.im).collect();
                im.sort_by(f64::total_cmp);
                assert!(
                    (im[2] - mu).abs() <= 1e-12 * mu
                        && (im[0] + mu).abs() <= 1e-12 * mu
                        && im[1].abs() <= 1e-12 * mu,
                    "I = {i:?}, axis {axis}: {im:?} vs ±{mu}"
                );
            }
        }
    }
    println!("extreme axes: largest |Re| / mu = {worst_re:.2e}");
}

/// `(i1, i3, m, g, l)`; the reference.json sleeping top first.
fn tops() -> Vec<[f64; 5]> {
    let r = |p: &str| ep_tests::reference::number(&format!("/sleeping_top/{p}"));
    vec![
        [r("i1"), r("i3"), r("mgl"), 1.0, 1.0],
        [2.0, 1.2, 0.3, 9.81, 0.05],
        [0.04, 0.06, 1.5, 9.81, 0.02],
        [5.0, 2.0, 3.0, 1.0, 0.7],
        [1.0, 1.9, 0.1, 9.81, 0.3],
    ]
}

fn lagrange([i1, i3, m, g, l]: [f64; 5]) -> LagrangeTop {
    LagrangeTop { i1, i3, m, g, l }
}

/// The upright top spinning at `omega` about its axis: `Pi = (0, 0, I3 omega)`, `Gamma = e3`.
fn sleeping(top: &LagrangeTop, omega: f64) -> SVector<f64, 6> {
    SVector::<f64, 6>::new(0.0, 0.0, top.i3 * omega, 0.0, 0.0, 1.0)
}

#[test]
fn sleeping_lagrange_top_loses_stability_at_the_textbook_spin() {
    let reference = ep_tests::reference::number("/sleeping_top/omega_critical");
    for (n, p) in tops().into_iter().enumerate() {
        let top = lagrange(p);
        let omega_c = 2.0 * (top.i1 * top.m * top.g * top.l).sqrt() / top.i3;
        if n == 0 {
            assert_eq!(omega_c, reference, "reference.json /sleeping_top");
        }
        // One wide bracket for every top, not built from the answer.
        let t = loss_of_stability(|w| (top, sleeping(&top, w)), 0.01, 100.0, 1e-12).unwrap();
        let err = (t.critical - omega_c).abs() / omega_c;
        println!(
            "top {p:?}: omega_c found {:.12}, 2 sqrt(I1 m g l)/I3 = {omega_c:.12}, relative {err:.1e}",
            t.critical
        );
        assert!(err < 1e-8, "top {n}: {} vs {omega_c} ({err:e})", t.critical);
        assert!(
            t.stable_side > t.unstable_side,
            "fast tops are the stable ones"
        );
        // And either side really is what the bisection says.
        assert!(spectrum(&top, &sleeping(&top, 1.01 * omega_c))
            .unwrap()
            .is_spectrally_stable());
        assert!(!spectrum(&top, &sleeping(&top, 0.99 * omega_c))
            .unwrap()
            .is_spectrally_stable());
    }
}

#[test]
fn sleeping_top_threshold_in_a_declared_parameter() {
    // At fixed spin omega the top is stable while m g l < I3^2 omega^2 / (4 I1): sweeping the
    // field `l` finds l_c = I3^2 omega^2 / (4 I1 m g), and sweeping `i3` finds
    // I3_c = 2 sqrt(I1 m g l) / omega. The equilibrium depends on the swept field (Pi3 = I3 omega).
    for p in tops() {
        let base = lagrange(p);
        let omega = 3.0;
        let l_c = base.i3 * base.i3 * omega * omega / (4.0 * base.i1 * base.m * base.g);
        let t = loss_of_stability_in_parameter(
            &base,
            "l",
            |s: &LagrangeTop| sleeping(s, omega),
            1e-3 * l_c,
            1e3 * l_c,
            1e-12,
        )
        .unwrap();
        let err_l = (t.critical - l_c).abs() / l_c;
        assert!(err_l < 1e-8, "{p:?}: l_c {} vs {l_c}", t.critical);
        assert!(
            t.stable_side < t.unstable_side,
            "a low centre of mass is stable"
        );

        let i3_c = 2.0 * (base.i1 * base.m * base.g * base.l).sqrt() / omega;
        let t = loss_of_stability_in_parameter(
            &base,
            "i3",
            |s: &LagrangeTop| sleeping(s, omega),
            1e-2 * i3_c,
            1e2 * i3_c,
            1e-12,
        )
        .unwrap();
        let err_i3 = (t.critical - i3_c).abs() / i3_c;
        assert!(err_i3 < 1e-8, "{p:?}: I3_c {} vs {i3_c}", t.critical);
        println!("top {p:?} at omega = 3: l_c relative {err_l:.1e}, I3_c relative {err_i3:.1e}");
    }
}

#[test]
fn parameter_sweeps_report_unknown_names_and_non_equilibria() {
    let base = LagrangeTop::default();
    let e = loss_of_stability_in_parameter(
        &base,
        "mass",
        |s: &LagrangeTop| sleeping(s, 3.0),
        0.1,
        10.0,
        1e-8,
    )
    .unwrap_err();
    assert!(
        matches!(&e, Error::UnknownParameter { name } if name == "mass"),
        "{e:?}"
    );
    // A tilted top is not an equilibrium.
    let e = loss_of_stability_in_parameter(
        &base,
        "l",
        |s: &LagrangeTop| SVector::<f64, 6>::new(0.0, 0.0, s.i3 * 3.0, 0.6, 0.0, 0.8),
        0.1,
        10.0,
        1e-8,
    )
    .unwrap_err();
    assert!(matches!(e, Error::NotAnEquilibrium { .. }), "{e:?}");
}
