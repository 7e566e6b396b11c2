//! The nutation curve of a top: the path of the tip of a body axis on the unit sphere in space.
//!
//! The reduced state holds `Gamma = R^T e3`, the upward vertical seen in the body. That fixes
//! only the axis' height: for a unit body vector `d`, the tip `u = R d` in space has
//! `u . e3 = d . R^T e3 = d . Gamma`, the cosine of the nutation angle, but the azimuth (the
//! precession) is lost in the reduction. So the curve needs the attitude `R(t)`, reconstructed
//! from `dR/dt = R hat(Omega(t))` with `R(0) Gamma(0) = e3` (the one rotation left free, about
//! the vertical, only turns the picture). Plotting `Gamma(t)` instead would show the vertical
//! wandering in the body frame, a different curve.
//!
//! The picture is the tip seen from straight above (orthographic projection of the sphere onto
//! the horizontal plane, x to the right, y up): circles of latitude stay circles, of radius
//! `sin theta`, and the two between which the axis nods are drawn as guides. Where the tip
//! dips below the horizontal plane that part is drawn in a second colour, since the projection
//! puts it under the upper half.

use crate::figure::{Curve, LineStyle, Panel, Scale, Thinning};
use ep_core::groups::so3;
use ep_core::nalgebra::{Matrix3, Vector3};
use ep_core::reconstruction::{Reconstruction, Scheme};
use ep_core::{Error, LiePoisson, Trajectory};

/// The tip `R(t_n) d` of the unit body axis `d` at every recorded time of a top's trajectory
/// (state `(Pi, Gamma)`), reconstructed with the scheme that matches the run's method.
pub fn axis_tip<S: LiePoisson<6>>(
    sys: &S,
    traj: &Trajectory<6>,
    d: &Vector3<f64>,
) -> Result<Vec<Vector3<f64>>, Error> {
    let x0 = traj.first();
    let gamma0 = Vector3::new(x0[3], x0[4], x0[5]);
    let r0: Matrix3<f64> = so3::align(&gamma0, &Vector3::z()).ok_or_else(|| {
        Error::invalid(
            "gamma",
            "zero",
            "the vertical Gamma must be nonzero to place the top",
        )
    })?;
    let omega = |x: &ep_core::nalgebra::SVector<f64, 6>| {
        let w = sys.velocity(x);
        Vector3::new(w[0], w[1], w[2])
    };
    let d = d.normalize();
    let attitudes = if traj.len() > 1 {
        Reconstruction::new(sys, traj, Scheme::for_method(traj.method())).so3(omega, &r0)?
    } else {
        vec![r0]
    };
    Ok(attitudes.iter().map(|r| r * d).collect())
}

/// The nutation panel: the tip of `d` seen from above, with the extreme circles of latitude.
pub fn panel<S: LiePoisson<6>>(
    sys: &S,
    traj: &Trajectory<6>,
    d: Vector3<f64>,
    axis_name: &str,
) -> Result<Panel, Error> {
    let tips = axis_tip(sys, traj, &d)?;
    let (zmin, zmax) = tips
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), u| {
            (lo.min(u.z), hi.max(u.z))
        });
    let circle = |z: f64| {
        let r = (1.0 - z * z).max(0.0).sqrt();
        Curve {
            label: String::new(),
            points: (0..=360)
                .map(|k| (k as f64).to_radians())
                .map(|a| (r * a.cos(), r * a.sin()))
                .collect(),
            style: LineStyle::Guide,
        }
    };
    let mut curves = vec![circle(zmin), circle(zmax)];
    // Seen from above, the lower hemisphere lies under the upper one: draw it as its own
    // curve (a second colour), breaking each at the horizon.
    let hemisphere = |upper: bool| -> Vec<(f64, f64)> {
        tips.iter()
            .map(|u| {
                if (u.z >= 0.0) == upper {
                    (u.x, u.y)
                } else {
                    (f64::NAN, f64::NAN)
                }
            })
            .collect()
    };
    let crosses = zmin < 0.0 && zmax >= 0.0;
    let label = |s: &str| {
        if crosses {
            s.to_string()
        } else {
            String::new()
        }
    };
    curves.push(Curve {
        label: label("above the horizon"),
        points: hemisphere(true),
        style: LineStyle::Solid,
    });
    curves.push(Curve {
        label: label("below the horizon"),
        points: hemisphere(false),
        style: LineStyle::Solid,
    });
    Ok(Panel {
        title: format!("Nutation: tip of {axis_name}, from above"),
        x_label: "e_x · R(t) d".to_string(),
        y_label: "e_y · R(t) d".to_string(),
        curves,
        y_scale: Scale::Linear,
        equal_aspect: true,
        thinning: Thinning::Stride,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use ep_core::prelude::*;
    use ep_systems::LagrangeTop;

    /// The reconstructed tip's height must equal `d . Gamma` from the reduced run (the identity
    /// `e3 . R d = d . R^T e3`), and the tip must stay on the unit sphere.
    fn worst_height_error(method: Method, h: f64) -> f64 {
        let top = LagrangeTop::default();
        let tilt = 0.5f64;
        let x0 = SVector::<f64, 6>::from([0.0, 0.0, 3.0, tilt.sin(), 0.0, tilt.cos()]);
        let traj = Simulation::new(&top, x0)
            .method(method)
            .dt(h)
            .t_end(5.0)
            .run()
            .unwrap();
        let tips = axis_tip(&top, &traj, &Vector3::z()).unwrap();
        tips.iter()
            .zip(traj.states())
            .map(|(u, x)| (u.z - x[5]).abs().max((u.norm() - 1.0).abs()))
            .fold(0.0, f64::max)
    }

    /// With implicit midpoint the Cayley reconstruction keeps `R Gamma = e3` exactly (see
    /// `ep_core::reconstruction`), so the height matches to round-off at any step.
    #[test]
    fn tip_height_is_exact_with_the_midpoint_pair() {
        let e = worst_height_error(Method::ImplicitMidpoint, 0.01);
        assert!(e < 1e-12, "{e:e}");
    }

    /// With Gauss4 the Magnus4 reconstruction is fourth order: halving the step divides the
    /// height defect by about 16.
    #[test]
    fn tip_height_converges_at_fourth_order_with_gauss4() {
        let (coarse, fine) = (
            worst_height_error(Method::Gauss4, 0.01),
            worst_height_error(Method::Gauss4, 0.005),
        );
        assert!(fine < 1e-8, "{fine:e}");
        let ratio = coarse / fine;
        assert!((12.0..20.0).contains(&ratio), "ratio {ratio}");
    }

    /// A fast top precesses: the tip's azimuth turns (here by more than a radian in t = 10,
    /// slow precession rate ~ m g l / (I3 omega3) = 1/3), which Gamma alone cannot show.
    #[test]
    fn fast_top_precesses() {
        let top = LagrangeTop::default();
        let x0 = SVector::<f64, 6>::from([0.0, 0.0, 3.0, 0.5f64.sin(), 0.0, 0.5f64.cos()]);
        let traj = Simulation::new(&top, x0)
            .method(Method::Gauss4)
            .dt(0.005)
            .t_end(10.0)
            .run()
            .unwrap();
        let tips = axis_tip(&top, &traj, &Vector3::z()).unwrap();
        // The azimuth, unwrapped step by step (it moves far less than pi per step).
        let mut turned = 0.0;
        for w in tips.windows(2) {
            let mut d = w[1].y.atan2(w[1].x) - w[0].y.atan2(w[0].x);
            if d > std::f64::consts::PI {
                d -= 2.0 * std::f64::consts::PI;
            } else if d < -std::f64::consts::PI {
                d += 2.0 * std::f64::consts::PI;
            }
            turned += d;
        }
        // Counterclockwise seen from above (spin about +e3), by more than a radian.
        assert!(turned > 1.0, "{turned}");
    }
}
