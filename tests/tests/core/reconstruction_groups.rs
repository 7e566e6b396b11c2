//! Reconstruction on SE(3), the Poincaré group and a general matrix algebra, against closed
//! forms: a body moving on a circle (constant se(3) velocity), hyperbolic motion (a uniformly
//! accelerated frame: constant boost), commuting velocities polynomial in time (for which
//! Magnus4 is exact), and Kirchhoff's equations for a body in ideal fluid (whose spatial
//! impulse `R P` the Cayley-midpoint scheme keeps exactly). Errors are reported, not panicked.

use ep_core::groups::{lorentz, poincare, se3, so3};
use ep_core::nalgebra::{Matrix3, Matrix4, Matrix5, SMatrix, SVector, Vector3, Vector4};
use ep_core::prelude::*;
use ep_core::reconstruction::{orthogonality_error, Reconstruction, Scheme};
use ep_core::FnField;

const SCHEMES: [Scheme; 3] = [
    Scheme::CayleyMidpoint,
    Scheme::ExponentialMidpoint,
    Scheme::Magnus4,
];

/// Samples of the clock `x(t) = t` (field dx/dt = 1) at `t = k h`, k = 0..=n.
fn clock(h: f64, n: usize) -> (Vec<f64>, Vec<SVector<f64, 1>>) {
    let times: Vec<f64> = (0..=n).map(|k| k as f64 * h).collect();
    let states = times.iter().map(|&t| SVector::<f64, 1>::new(t)).collect();
    (times, states)
}

fn unit_clock() -> FnField<impl Fn(f64, &SVector<f64, 1>) -> SVector<f64, 1>> {
    FnField::new(|_t, _x: &SVector<f64, 1>| SVector::<f64, 1>::new(1.0))
}

#[test]
fn se3_constant_velocity_is_a_circle() {
    // Body-frame velocity v e1 while turning at rate w about e3:
    // R(t) = rot_z(w t), x(t) = (v / w) (sin w t, 1 - cos w t, 0).
    let (w, v) = (0.8, 1.5);
    let (times, states) = clock(0.05, 400);
    let field = unit_clock();
    let xi = |_x: &SVector<f64, 1>| SVector::<f64, 6>::new(0.0, 0.0, w, v, 0.0, 0.0);
    for scheme in SCHEMES {
        let g = Reconstruction::from_samples(&field, &times, &states, scheme)
            .se3(xi, &Matrix4::identity())
            .unwrap();
        let t = times[400];
        let x = se3::translation(&g[400]);
        let exact = Vector3::new((w * t).sin(), 1.0 - (w * t).cos(), 0.0) * (v / w);
        let err = (x - exact).amax();
        match scheme {
            // Exact for constant xi, up to round-off accumulated over 400 products.
            Scheme::ExponentialMidpoint | Scheme::Magnus4 => {
                assert!(err < 1e-13, "{scheme:?}: {err:e}")
            }
            // cay != exp: a second-order phase error.
            Scheme::CayleyMidpoint => assert!(err > 1e-6 && err < 1e-2, "{err:e}"),
        }
        assert!(orthogonality_error(&se3::rotation(&g[400])) < 1e-14);
        assert_eq!(
            g[400].row(3).into_owned(),
            Matrix4::identity().row(3).into_owned()
        );
    }
}

#[test]
fn poincare_constant_boost_is_hyperbolic_motion() {
    // xi = a K1 + P0: a frame with proper acceleration a along x. With the proper time as the
    // parameter, Lambda(t) = boost(a t e1) and z(t) = (sinh(a t) / a, (cosh(a t) - 1) / a, 0, 0).
    let a = 0.7;
    let n = 200;
    let field = unit_clock();
    let mut errors = Vec::new();
    for &h in &[0.02, 0.01] {
        let (times, states) = clock(h, (n as f64 * 0.02 / h) as usize);
        let xi = |_x: &SVector<f64, 1>| {
            SVector::<f64, 10>::from_column_slice(&[0.0, 0.0, 0.0, a, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0])
        };
        for scheme in SCHEMES {
            let g = Reconstruction::from_samples(&field, &times, &states, scheme)
                .poincare(xi, &Matrix5::identity())
                .unwrap();
            let last = g.last().unwrap();
            let t = *times.last().unwrap();
            let z = poincare::translation(last);
            let exact = Vector4::new((a * t).sinh() / a, ((a * t).cosh() - 1.0) / a, 0.0, 0.0);
            let lam = poincare::lorentz_part(last);
            // Every scheme stays in the Lorentz group (exp and cay of so(3,1) both do).
            assert!(
                lorentz::defect(&lam) < 1e-12,
                "{scheme:?}: defect {:e}",
                lorentz::defect(&lam)
            );
            let err = (z - exact).amax();
            match scheme {
                Scheme::ExponentialMidpoint | Scheme::Magnus4 => {
                    assert!(err < 1e-12, "{scheme:?}: {err:e}");
                    assert!((lam - lorentz::boost(&Vector3::new(a * t, 0.0, 0.0))).amax() < 1e-12);
                }
                Scheme::CayleyMidpoint => errors.push(err),
            }
        }
    }
    // Cayley midpoint: second order.
    let order = (errors[0] / errors[1]).log2();
    assert!((order - 2.0).abs() < 0.05, "order {order}");
}

#[test]
fn poincare_with_a_time_dependent_rotation_rate_converges_with_order_four() {
    // xi(t) = (0, 0, w t, a, 0, 0, 1, 0, 0, 0): boost and a growing spin that do not commute.
    let (w, a, t_end) = (0.9, 0.5, 2.0);
    let field = unit_clock();
    let run = |h: f64, scheme: Scheme| -> Matrix5<f64> {
        let (times, states) = clock(h, (t_end / h).round() as usize);
        let xi = |x: &SVector<f64, 1>| {
            SVector::<f64, 10>::from_column_slice(&[
                0.0,
                0.0,
                w * x[0],
                a,
                0.0,
                0.0,
                1.0,
                0.0,
                0.0,
                0.0,
            ])
        };
        *Reconstruction::from_samples(&field, &times, &states, scheme)
            .poincare(xi, &Matrix5::identity())
            .unwrap()
            .last()
            .unwrap()
    };
    let reference = run(t_end / 3200.0, Scheme::Magnus4);
    let e: Vec<f64> = [0.1, 0.05, 0.025]
        .iter()
        .map(|&h| (run(h, Scheme::Magnus4) - reference).amax())
        .collect();
    for pair in e.windows(2) {
        let order = (pair[0] / pair[1]).log2();
        assert!((order - 4.0).abs() < 0.15, "orders from {e:?}");
    }
    assert!(lorentz::defect(&poincare::lorentz_part(&reference)) < 1e-12);
}

#[test]
fn magnus4_is_exact_for_commuting_velocities_cubic_in_time() {
    // x(t) = t^3 - 2t (a time-dependent field, cubic: the Hermite interpolant is exact), and
    // omega = (0, 0, x): R(t) = rot_z(t^4 / 4 - t^2), exact for the two-point Gauss rule.
    let field =
        FnField::new(|t: f64, _x: &SVector<f64, 1>| SVector::<f64, 1>::new(3.0 * t * t - 2.0));
    let times: Vec<f64> = (0..=30).map(|k| k as f64 * 0.1).collect();
    let states: Vec<SVector<f64, 1>> = times
        .iter()
        .map(|&t| SVector::<f64, 1>::new(t * t * t - 2.0 * t))
        .collect();
    let r = Reconstruction::from_samples(&field, &times, &states, Scheme::Magnus4)
        .so3(|x| Vector3::new(0.0, 0.0, x[0]), &Matrix3::identity())
        .unwrap();
    for (k, &t) in times.iter().enumerate() {
        let exact = so3::exp(&Vector3::new(0.0, 0.0, t.powi(4) / 4.0 - t * t));
        assert!(
            (r[k] - exact).amax() < 1e-13,
            "t = {t}: {:e}",
            (r[k] - exact).amax()
        );
    }
}

/// Kirchhoff's equations (docs/ARCHITECTURE.md se3 convention) for a body in ideal fluid with diagonal
/// inertia `i` and added-mass matrix `m`: dPi/dt = Pi x Omega + P x v, dP/dt = P x Omega,
/// Omega = Pi / i, v = P / m, with its exact Jacobian.
struct Kirchhoff {
    i: Vector3<f64>,
    m: Vector3<f64>,
}

impl Kirchhoff {
    fn split(x: &SVector<f64, 6>) -> (Vector3<f64>, Vector3<f64>) {
        (
            Vector3::new(x[0], x[1], x[2]),
            Vector3::new(x[3], x[4], x[5]),
        )
    }
    fn xi(&self, x: &SVector<f64, 6>) -> SVector<f64, 6> {
        let (pi, p) = Self::split(x);
        let (w, v) = (pi.component_div(&self.i), p.component_div(&self.m));
        SVector::<f64, 6>::new(w[0], w[1], w[2], v[0], v[1], v[2])
    }
}

impl VectorField<6> for Kirchhoff {
    fn derivative(&self, _t: f64, x: &SVector<f64, 6>) -> SVector<f64, 6> {
        let (pi, p) = Self::split(x);
        let (w, v) = (pi.component_div(&self.i), p.component_div(&self.m));
        let dpi = pi.cross(&w) + p.cross(&v);
        let dp = p.cross(&w);
        SVector::<f64, 6>::new(dpi[0], dpi[1], dpi[2], dp[0], dp[1], dp[2])
    }
    fn exact_jacobian(&self, _t: f64, x: &SVector<f64, 6>) -> Option<SMatrix<f64, 6, 6>> {
        let (pi, p) = Self::split(x);
        let (w, v) = (pi.component_div(&self.i), p.component_div(&self.m));
        let ii = Matrix3::from_diagonal(&self.i.map(|c| 1.0 / c));
        let mi = Matrix3::from_diagonal(&self.m.map(|c| 1.0 / c));
        let mut j = SMatrix::<f64, 6, 6>::zeros();
        j.fixed_view_mut::<3, 3>(0, 0)
            .copy_from(&(-so3::hat(&w) + so3::hat(&pi) * ii));
        j.fixed_view_mut::<3, 3>(0, 3)
            .copy_from(&(-so3::hat(&v) + so3::hat(&p) * mi));
        j.fixed_view_mut::<3, 3>(3, 0)
            .copy_from(&(so3::hat(&p) * ii));
        j.fixed_view_mut::<3, 3>(3, 3).copy_from(&(-so3::hat(&w)));
        Some(j)
    }
}

/// Spatial impulse `R P` and spatial angular momentum `R Pi + x x R P` of a rigid motion.
fn spatial(g: &Matrix4<f64>, state: &SVector<f64, 6>) -> (Vector3<f64>, Vector3<f64>) {
    let (pi, p) = Kirchhoff::split(state);
    let (r, x) = (se3::rotation(g), se3::translation(g));
    (r * p, r * pi + x.cross(&(r * p)))
}

#[test]
fn kirchhoff_body_keeps_its_spatial_impulse_and_angular_momentum() {
    let body = Kirchhoff {
        i: Vector3::new(1.0, 2.0, 3.0),
        m: Vector3::new(1.5, 2.5, 4.0),
    };
    let x0 = SVector::<f64, 6>::new(0.3, -0.8, 0.5, 1.0, 0.4, -0.6);
    let g0 = se3::compose(
        &so3::exp(&Vector3::new(0.2, 0.1, -0.3)),
        &Vector3::new(1.0, -2.0, 0.5),
    );
    let (p0, l0) = spatial(&g0, &x0);
    // Implicit midpoint + Cayley midpoint: R P is kept to round-off (P is advected like Gamma).
    let traj = Simulation::new(&body, x0)
        .method(Method::ImplicitMidpoint)
        .dt(0.1)
        .t_end(50.0)
        .run()
        .unwrap();
    let g = Reconstruction::new(&body, &traj, Scheme::CayleyMidpoint)
        .se3(|x| body.xi(x), &g0)
        .unwrap();
    let drift_p = g
        .iter()
        .zip(traj.states())
        .map(|(g, x)| (spatial(g, x).0 - p0).amax())
        .fold(0.0, f64::max);
    assert!(drift_p < 1e-12, "R P drifted by {drift_p:e}");
    // Gauss6 + Magnus4: the spatial angular momentum to O(h^4).
    let traj = Simulation::new(&body, x0)
        .method(Method::Gauss6)
        .dt(0.01)
        .t_end(50.0)
        .run()
        .unwrap();
    let g = Reconstruction::new(&body, &traj, Scheme::Magnus4)
        .se3(|x| body.xi(x), &g0)
        .unwrap();
    let drift_l = g
        .iter()
        .zip(traj.states())
        .map(|(g, x)| (spatial(g, x).1 - l0).amax())
        .fold(0.0, f64::max);
    assert!(drift_l < 1e-9, "R Pi + x x R P drifted by {drift_l:e}");
    // The general path with se(3)'s basis matrices gives the same motion.
    let general = Reconstruction::new(&body, &traj, Scheme::Magnus4)
        .matrix(&se3::basis(), |x| body.xi(x), &g0)
        .unwrap();
    let diff = general
        .iter()
        .zip(&g)
        .map(|(a, b)| (a - b).amax())
        .fold(0.0, f64::max);
    assert!(diff < 1e-11, "general vs closed-form exponential: {diff:e}");
}

#[test]
fn invalid_samples_and_failures_are_errors() {
    let field = unit_clock();
    let xi = |_x: &SVector<f64, 1>| Vector3::new(0.0, 0.0, 1.0);
    let (times, states) = clock(0.1, 10);
    let r0 = Matrix3::identity();
    let err = Reconstruction::from_samples(&field, &times[..5], &states, Scheme::Magnus4)
        .so3(xi, &r0)
        .unwrap_err();
    assert!(
        matches!(
            err,
            Error::InvalidSetting {
                name: "samples",
                ..
            }
        ),
        "{err:?}"
    );
    let err = Reconstruction::from_samples(&field, &[], &[], Scheme::Magnus4)
        .so3(xi, &r0)
        .unwrap_err();
    assert!(
        matches!(
            err,
            Error::InvalidSetting {
                name: "samples",
                ..
            }
        ),
        "{err:?}"
    );
    let mut bad_times = times.clone();
    bad_times[4] = bad_times[3];
    let err = Reconstruction::from_samples(&field, &bad_times, &states, Scheme::Magnus4)
        .so3(xi, &r0)
        .unwrap_err();
    assert!(
        matches!(err, Error::InvalidSetting { name: "times", .. }),
        "{err:?}"
    );
    let mut bad_r0 = r0;
    bad_r0[(0, 1)] = f64::INFINITY;
    let err = Reconstruction::from_samples(&field, &times, &states, Scheme::Magnus4)
        .so3(xi, &bad_r0)
        .unwrap_err();
    assert!(
        matches!(err, Error::InvalidSetting { name: "g0", .. }),
        "{err:?}"
    );
    // A velocity that blows up at x = 0.5 (the 6th sample): reported with the interval.
    let blow_up =
        |x: &SVector<f64, 1>| Vector3::new(0.0, 0.0, if x[0] > 0.5 { f64::NAN } else { 1.0 });
    for scheme in SCHEMES {
        let err = Reconstruction::from_samples(&field, &times, &states, scheme)
            .so3(blow_up, &r0)
            .unwrap_err();
        assert!(
            matches!(err, Error::NonFiniteState { step: 5 | 6, .. }),
            "{scheme:?}: {err:?}"
        );
    }
    // Cayley of a boost with h |K| = 2: I - h xi / 2 is singular.
    let boost = |_x: &SVector<f64, 1>| {
        SVector::<f64, 10>::from_column_slice(&[0.0, 0.0, 0.0, 20.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0])
    };
    let err = Reconstruction::from_samples(&field, &times, &states, Scheme::CayleyMidpoint)
        .poincare(boost, &Matrix5::identity())
        .unwrap_err();
    assert!(matches!(err, Error::Singular { .. }), "{err:?}");
    // A single sample is a valid (trivial) reconstruction.
    let one = Reconstruction::from_samples(&field, &times[..1], &states[..1], Scheme::Magnus4)
        .so3(xi, &r0)
        .unwrap();
    assert_eq!(one, vec![r0]);
}
