//! Linear stability from the exact Jacobian (`ep_core::stability`) on the hand-written oracles:
//! the intermediate-axis instability of the free rigid body, the neutral stability of the other
//! two axes, and the sleeping Lagrange top, whose loss of stability at
//! `omega_c = 2 sqrt(I1 m g l) / I3` (Kibble & Berkshire, *Classical Mechanics*, eq. 12.26) is
//! found by bisection.
//!
//! Closed forms used as references (derived in the comments below, independent of the code
//! under test): for steady rotation `Omega` about axis `a` of a free body,
//! `lambda^2 = Omega^2 (I_a - I_b)(I_c - I_a) / (I_b I_c)` (`b, c` the other two axes);
//! for the sleeping top, the transverse modes `s` solve `(s - i a)(s + i omega) = m g l / I1`
//! with `a = (I3 / I1 - 1) omega`.

use ep_core::nalgebra::{SMatrix, SVector};
use ep_core::stability::{
    linearization_eigenvalues, loss_of_stability, loss_of_stability_jacobian, spectrum,
    NEUTRAL_TOLERANCE,
};
use ep_core::{Error, LiePoisson};
use ep_tests::oracles::{HeavyTop, RigidBody};

fn inertias() -> Vec<[f64; 3]> {
    vec![
        [1.0, 2.0, 3.0],
        [2.0, 1.0, 2.0 / 3.0],
        [0.7, 1.9, 2.05],
        [3.0, 3.1, 7.5],
        [10.0, 4.0, 1.0],
    ]
}

/// Steady rotation `Omega` about axis `a`: `Pi = I_a Omega e_a`.
fn steady(i: [f64; 3], axis: usize, omega: f64) -> (RigidBody, SVector<f64, 3>) {
    let mut x = SVector::<f64, 3>::zeros();
    x[axis] = i[axis] * omega;
    (
        RigidBody {
            i1: i[0],
            i2: i[1],
            i3: i[2],
        },
        x,
    )
}

/// `lambda^2` for rotation about `axis` (linearize `I_b dW_b = (I_c - I_a) Omega W_c` and
/// `I_c dW_c = (I_a - I_b) Omega W_b`).
fn lambda_squared(i: [f64; 3], axis: usize, omega: f64) -> f64 {
    let (b, c) = ((axis + 1) % 3, (axis + 2) % 3);
    omega * omega * (i[axis] - i[b]) * (i[c] - i[axis]) / (i[b] * i[c])
}

#[test]
fn rotation_about_the_middle_axis_is_unstable_at_the_predicted_rate() {
    for i in inertias() {
        // The middle moment of inertia, wherever it sits.
        let mut order = [0, 1, 2];
        order.sort_by(|&a, &b| i[a].total_cmp(&i[b]));
        let mid = order[1];
        for omega in [0.3, 1.0, -2.5, 7.0] {
            let (body, x) = steady(i, mid, omega);
            let eig = linearization_eigenvalues(&body, &x).unwrap();
            let lambda = lambda_squared(i, mid, omega).sqrt();
            assert!(lambda > 0.0);
            // The design brief's form for the middle axis 2 of I1 < I2 < I3.
            if mid == 1 && i[0] < i[1] {
                let brief = omega.abs() * ((i[1] - i[0]) * (i[2] - i[1]) / (i[0] * i[2])).sqrt();
                assert!((brief - lambda).abs() <= 1e-15 * lambda);
            }
            assert!(
                (eig[0].re - lambda).abs() <= 1e-12 * lambda,
                "I = {i:?}, Omega = {omega}: {} vs {lambda}",
                eig[0].re
            );
            assert!(
                (eig[2].re + lambda).abs() <= 1e-12 * lambda,
                "the pair -lambda"
            );
            assert!(
                eig[1].norm() <= 1e-12 * lambda,
                "the Casimir direction gives 0"
            );
            assert!(eig.iter().all(|z| z.im.abs() <= 1e-12 * lambda));
        }
    }
}

#[test]
fn rotation_about_the_extreme_axes_is_neutrally_stable() {
    for i in inertias() {
        let mut order = [0, 1, 2];
        order.sort_by(|&a, &b| i[a].total_cmp(&i[b]));
        for axis in [order[0], order[2]] {
            for omega in [0.3, 1.0, -2.5, 7.0] {
                let (body, x) = steady(i, axis, omega);
                let s = spectrum(&body, &x).unwrap();
                let mu = (-lambda_squared(i, axis, omega)).sqrt();
                assert!(
                    s.is_spectrally_stable(),
                    "I = {i:?}, axis {axis}: {:?}",
                    s.eigenvalues
                );
                // Much better than the threshold: simple eigenvalues are found to round-off.
                assert!(
                    s.largest_real_part().abs() <= 1e-13 * mu,
                    "{:?}",
                    s.eigenvalues
                );
                // Eigenvalues 0 and ±i mu, sorted by imaginary part among equal real parts.
                let mut im: Vec<f64> = s.eigenvalues.iter().map(|z| z.im).collect();
                im.sort_by(f64::total_cmp);
                assert!(
                    (im[2] - mu).abs() <= 1e-12 * mu
                        && (im[0] + mu).abs() <= 1e-12 * mu
                        && im[1].abs() <= 1e-12 * mu
                );
            }
        }
    }
}

#[test]
fn non_equilibria_and_non_finite_states_are_errors() {
    let body = RigidBody {
        i1: 1.0,
        i2: 2.0,
        i3: 3.0,
    };
    let err = linearization_eigenvalues(&body, &SVector::<f64, 3>::new(1.0, 0.5, 0.2)).unwrap_err();
    assert!(
        matches!(err, Error::NotAnEquilibrium { residual, .. } if residual > 0.1),
        "{err:?}"
    );
    let err =
        linearization_eigenvalues(&body, &SVector::<f64, 3>::new(f64::NAN, 0.0, 0.0)).unwrap_err();
    assert!(matches!(err, Error::InvalidSetting { .. }), "{err:?}");
    // A round-off-sized residual is accepted.
    let x = SVector::<f64, 3>::new(1e-15, 2.0, 0.0);
    assert!(linearization_eigenvalues(&body, &x).is_ok());
}

/// The Lagrange top (oracle `HeavyTop` with I1 = I2, centre of mass at distance `l` on the
/// symmetry axis) sleeping upright with spin `omega`: `Pi = (0, 0, I3 omega)`, `Gamma = e3`.
fn sleeping(i1: f64, i3: f64, m: f64, g: f64, l: f64, omega: f64) -> (HeavyTop, SVector<f64, 6>) {
    let top = HeavyTop {
        i1,
        i2: i1,
        i3,
        m,
        g,
        chi1: 0.0,
        chi2: 0.0,
        chi3: l,
    };
    (
        top,
        SVector::<f64, 6>::new(0.0, 0.0, i3 * omega, 0.0, 0.0, 1.0),
    )
}

/// `(i1, i3, m, g, l)`: the reference.json case first.
fn tops() -> Vec<[f64; 5]> {
    vec![
        [1.0, 0.5, 1.0, 1.0, 1.0],
        [2.0, 1.2, 0.3, 9.81, 0.05],
        [0.04, 0.06, 1.5, 9.81, 0.02],
        [5.0, 2.0, 3.0, 1.0, 0.7],
    ]
}

#[test]
fn sleeping_top_loses_stability_at_the_textbook_spin() {
    let reference = ep_tests::reference::number("/sleeping_top/omega_critical");
    for (n, [i1, i3, m, g, l]) in tops().into_iter().enumerate() {
        let omega_c = 2.0 * (i1 * m * g * l).sqrt() / i3;
        if n == 0 {
            assert_eq!(omega_c, reference, "reference.json /sleeping_top");
        }
        // One wide interval for every top, not built from the answer.
        let t = loss_of_stability(|w| sleeping(i1, i3, m, g, l, w), 0.01, 100.0, 1e-12).unwrap();
        let err = (t.critical - omega_c).abs() / omega_c;
        assert!(
            err < 1e-8,
            "top {n}: found {} vs {omega_c} (relative {err:e})",
            t.critical
        );
        assert!(
            t.stable_side > t.unstable_side,
            "fast tops are the stable ones"
        );
        assert!((t.stable_side - t.unstable_side).abs() <= 1e-12 * t.stable_side);
    }
}

#[test]
fn sleeping_top_spectrum_matches_the_transverse_mode_equation() {
    for [i1, i3, m, g, l] in tops() {
        let omega_c = 2.0 * (i1 * m * g * l).sqrt() / i3;
        let mgl = m * g * l;
        // Below threshold: s = i sigma with complex sigma; the growth rate is
        // sqrt(4 I1 m g l - I3^2 omega^2) / (2 I1).
        // (omega = 0.01 gives a Jacobian on which plain nalgebra Schur cycles without
        // converging; the Householder retry in `ep_core::stability` must handle it.)
        for slow in [0.6 * omega_c, 0.01] {
            let (top, x) = sleeping(i1, i3, m, g, l, slow);
            let s = spectrum(&top, &x).unwrap();
            let rate = (4.0 * i1 * mgl - i3 * i3 * slow * slow).sqrt() / (2.0 * i1);
            assert!(
                (s.largest_real_part() - rate).abs() <= 1e-12 * rate,
                "{} vs {rate}",
                s.largest_real_part()
            );
        }
        // Above threshold: purely imaginary, frequencies the real roots of
        // sigma^2 + (omega - a) sigma - a omega + m g l / I1 = 0 (and their negatives).
        let fast = 1.7 * omega_c;
        let (top, x) = sleeping(i1, i3, m, g, l, fast);
        let s = spectrum(&top, &x).unwrap();
        assert!(s.is_spectrally_stable());
        let a = (i3 / i1 - 1.0) * fast;
        let (p, q) = (fast - a, -a * fast + mgl / i1);
        let disc = (p * p - 4.0 * q).sqrt();
        let roots = [(-p + disc) / 2.0, (-p - disc) / 2.0];
        let scale = s.jacobian_norm;
        for r in roots {
            for sign in [1.0, -1.0] {
                let target = sign * r;
                let hit = s
                    .eigenvalues
                    .iter()
                    .any(|z| (z.im - target).abs() <= 1e-12 * scale && z.re.abs() <= 1e-12 * scale);
                assert!(hit, "no eigenvalue near {target}i in {:?}", s.eigenvalues);
            }
        }
    }
}

#[test]
fn a_family_given_by_its_jacobian_and_the_intermediate_axis_threshold() {
    // Body (1, p, 3) spinning about axis 2: for p < 1 axis 2 has the least inertia (stable),
    // for 1 < p < 3 it is the middle one (unstable): the threshold is p = 1.
    let family = |p: f64| {
        let (body, x) = steady([1.0, p, 3.0], 1, 2.0);
        Ok::<SMatrix<f64, 3, 3>, Error>(body.jacobian(&x))
    };
    // Here lambda = 2 sqrt((p - 1)(3 - p) / 3) crosses the neutral threshold 1e-6 |J| at
    // p - 1 ~ 1e-11, the bias of the threshold; it is far inside the tolerance asserted.
    let t = loss_of_stability_jacobian(family, 0.4, 2.0, 1e-13, NEUTRAL_TOLERANCE).unwrap();
    assert!((t.critical - 1.0).abs() < 1e-9, "{}", t.critical);
    assert!(t.stable_side < t.unstable_side);
}

#[test]
fn bisection_reports_intervals_without_a_change_of_stability() {
    let [i1, i3, m, g, l] = tops()[0];
    let omega_c = 4.0;
    let stable = loss_of_stability(
        |w| sleeping(i1, i3, m, g, l, w),
        2.0 * omega_c,
        3.0 * omega_c,
        1e-10,
    )
    .unwrap_err();
    assert!(
        matches!(
            stable,
            Error::NoStabilityChange {
                unstable: false,
                ..
            }
        ),
        "{stable:?}"
    );
    let unstable =
        loss_of_stability(|w| sleeping(i1, i3, m, g, l, w), 0.1, 0.5 * omega_c, 1e-10).unwrap_err();
    assert!(
        matches!(unstable, Error::NoStabilityChange { unstable: true, re_from, .. } if re_from > 0.1),
        "{unstable:?}"
    );
    assert!(
        unstable.to_string().contains("unstable at both ends"),
        "{unstable}"
    );
    for (from, to, rtol) in [
        (1.0, 1.0, 1e-8),
        (f64::NAN, 2.0, 1e-8),
        (1.0, 8.0, 0.0),
        (1.0, 8.0, f64::NAN),
    ] {
        let e = loss_of_stability(|w| sleeping(i1, i3, m, g, l, w), from, to, rtol).unwrap_err();
        assert!(matches!(e, Error::InvalidSetting { .. }), "{e:?}");
    }
    // A family whose "equilibrium" is not one is reported, not silently analysed.
    let e = loss_of_stability(
        |w| {
            (
                HeavyTop::reference(),
                SVector::<f64, 6>::new(0.0, 0.0, w, 0.0, 0.0, 1.0),
            )
        },
        1.0,
        8.0,
        1e-8,
    )
    .unwrap_err();
    assert!(matches!(e, Error::NotAnEquilibrium { .. }), "{e:?}");
}
