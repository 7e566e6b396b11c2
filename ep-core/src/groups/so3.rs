//! The rotation group SO(3) and its algebra so(3), in the basis docs/ARCHITECTURE.md pins:
//! `e_i = hat(E_i)` with `[e_i, e_j] = eps_ijk e_k`, so that `hat(a) b = a x b` and
//! `[hat a, hat b] = hat(a x b)`.
//!
//! Closed forms replace the general matrix exponential here because they are exact to round-off
//! for every angle and cost a handful of flops: Rodrigues' formula for `exp`, the rational
//! formula for the Cayley transform, and a logarithm that stays accurate up to the angle `pi`.

use nalgebra::{Matrix3, Vector3};

/// The matrix of `v -> w x v`: `[[0, -w3, w2], [w3, 0, -w1], [-w2, w1, 0]]`.
pub fn hat(w: &Vector3<f64>) -> Matrix3<f64> {
    Matrix3::new(0.0, -w[2], w[1], w[2], 0.0, -w[0], -w[1], w[0], 0.0)
}

/// The inverse of [`hat`] on skew matrices. For a general matrix it returns the vector of its
/// skew-symmetric part `(m - m^T) / 2`, so round-off asymmetry does not bias the result.
pub fn vee(m: &Matrix3<f64>) -> Vector3<f64> {
    Vector3::new(
        0.5 * (m[(2, 1)] - m[(1, 2)]),
        0.5 * (m[(0, 2)] - m[(2, 0)]),
        0.5 * (m[(1, 0)] - m[(0, 1)]),
    )
}

/// The basis `e_1, e_2, e_3 = hat(E_1), hat(E_2), hat(E_3)` of so(3) (docs/ARCHITECTURE.md order).
pub fn basis() -> [Matrix3<f64>; 3] {
    [hat(&Vector3::x()), hat(&Vector3::y()), hat(&Vector3::z())]
}

/// The three coefficients `a = sin t / t`, `b = (1 - cos t) / t^2`, `c = (t - sin t) / t^3` of
/// Rodrigues-type formulas, given `t^2`.
///
/// Below `t = 0.1` the closed forms lose digits to cancellation (`t - sin t` at `t = 1e-3` keeps
/// only ten), so a Taylor series is used there; its first omitted term is below `t^10 / 10!`,
/// i.e. `3e-17` at the switch. Above it, `1 - cos t` is computed as `2 sin^2(t/2)`, which has no
/// cancellation.
pub(crate) fn rodrigues_coefficients(theta2: f64) -> (f64, f64, f64) {
    if theta2 < 1e-2 {
        let t2 = theta2;
        let a = 1.0 - t2 / 6.0 * (1.0 - t2 / 20.0 * (1.0 - t2 / 42.0 * (1.0 - t2 / 72.0)));
        let b = 0.5 * (1.0 - t2 / 12.0 * (1.0 - t2 / 30.0 * (1.0 - t2 / 56.0 * (1.0 - t2 / 90.0))));
        let c =
            (1.0 - t2 / 20.0 * (1.0 - t2 / 42.0 * (1.0 - t2 / 72.0 * (1.0 - t2 / 110.0)))) / 6.0;
        (a, b, c)
    } else {
        let t = theta2.sqrt();
        let s = t.sin();
        let half = (0.5 * t).sin();
        (s / t, 2.0 * half * half / theta2, (t - s) / (theta2 * t))
    }
}

/// `exp(hat w)` by Rodrigues' formula `I + (sin t / t) W + ((1 - cos t) / t^2) W^2`, `t = |w|`.
pub fn exp(w: &Vector3<f64>) -> Matrix3<f64> {
    let (a, b, _) = rodrigues_coefficients(w.norm_squared());
    let k = hat(w);
    Matrix3::identity() + k * a + k * k * b
}

/// The Cayley transform `cay(hat w) = (I - W/2)^{-1} (I + W/2)`, in closed form
/// `I + 4 / (4 + |w|^2) (W + W^2 / 2)`.
///
/// It is a rotation for every `w` (no singularity on so(3)), agrees with `exp(hat w)` to second
/// order, and is the map under which the implicit midpoint rule's update of `Pi` and `Gamma` is
/// exactly a rotation; see [`crate::reconstruction`].
pub fn cayley(w: &Vector3<f64>) -> Matrix3<f64> {
    let k = hat(w);
    let c = 4.0 / (4.0 + w.norm_squared());
    Matrix3::identity() + (k + k * k * 0.5) * c
}

/// The rotation vector `w` with `exp(hat w) = r` and `|w| <= pi`, for `r` in SO(3).
///
/// The angle is `atan2(|s|, (tr r - 1) / 2)` with `s = vee(r)` (the skew part carries
/// `sin t` times the axis), which is accurate at every angle. Below `pi / 2` the axis comes from
/// `s`; above it `s` shrinks with `sin t`, so the axis is read from the symmetric part
/// `(r + r^T)/2 - cos t I = (1 - cos t) n n^T` instead (its largest column), with the sign taken
/// from `s`. At exactly `pi` both `w` and `-w` are logarithms; one is returned.
pub fn log(r: &Matrix3<f64>) -> Vector3<f64> {
    let s = vee(r);
    let sin_t = s.norm();
    let cos_t = 0.5 * (r.trace() - 1.0);
    let t = sin_t.atan2(cos_t);
    if t < std::f64::consts::FRAC_PI_2 {
        let (a, _, _) = rodrigues_coefficients(t * t);
        // s = sin(t) n, so w = t n = s / (sin t / t).
        s / a
    } else {
        let sym = (r + r.transpose()) * 0.5 - Matrix3::identity() * cos_t;
        let mut k = 0;
        for i in 1..3 {
            if sym[(i, i)] > sym[(k, k)] {
                k = i;
            }
        }
        let col: Vector3<f64> = sym.column(k).into_owned();
        let mut n = col / col.norm();
        if n.dot(&s) < 0.0 {
            n = -n;
        }
        n * t
    }
}

/// The rotation by the smallest angle that takes the direction of `from` to that of `to`, or
/// `None` if either vector is zero or non-finite.
///
/// Used to pick an initial attitude `R0` with `R0 Gamma0 = e3` for the heavy top. When the two
/// directions are more than a right angle apart, the rotation is composed of a half-turn about
/// an axis orthogonal to `from` and a small rotation, so the axis never comes from the cross
/// product of nearly opposite vectors (whose direction is then mostly round-off).
pub fn align(from: &Vector3<f64>, to: &Vector3<f64>) -> Option<Matrix3<f64>> {
    let (na, nb) = (from.norm(), to.norm());
    if !(na.is_finite() && nb.is_finite()) || na == 0.0 || nb == 0.0 {
        return None;
    }
    let (a, b) = (from / na, to / nb);
    if a.dot(&b) >= 0.0 {
        return Some(align_acute(&a, &b));
    }
    // Half-turn about the unit vector orthogonal to `a` built from the coordinate axis least
    // aligned with it: it takes `a` to `-a`, which is within a right angle of `b`.
    let k = (0..3)
        .min_by(|&i, &j| a[i].abs().total_cmp(&a[j].abs()))
        .unwrap_or(0);
    let e = Vector3::ith(k, 1.0);
    let o = e - a * a.dot(&e);
    let half_turn = exp(&(o / o.norm() * std::f64::consts::PI));
    Some(align_acute(&-a, &b) * half_turn)
}

/// [`align`] for unit vectors at most a right angle apart.
fn align_acute(a: &Vector3<f64>, b: &Vector3<f64>) -> Matrix3<f64> {
    let axis = a.cross(b);
    let sin_t = axis.norm();
    if sin_t == 0.0 {
        return Matrix3::identity();
    }
    exp(&(axis / sin_t * sin_t.atan2(a.dot(b))))
}
