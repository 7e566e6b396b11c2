//! The Euclidean group SE(3) as 4x4 affine matrices `g = [[R, x], [0, 1]]`, and its algebra
//! se(3) as `[[hat w, v], [0, 0]]`, in docs/ARCHITECTURE.md's basis order: rotations `R_1..R_3` then
//! translations `T_1..T_3`, with `[R_i, R_j] = eps_ijk R_k`, `[R_i, T_j] = eps_ijk T_k`,
//! `[T_i, T_j] = 0`.
//!
//! With `dg/dt = g xi` and `xi = (Omega, v)` this gives `dR/dt = R hat(Omega)` and
//! `dx/dt = R v`: the body's attitude and the position of its reference point in space, e.g.
//! for Kirchhoff's body in ideal fluid.

use super::so3;
use nalgebra::{Matrix3, Matrix4, SVector, Vector3};

/// The algebra element `[[hat w, v], [0, 0]]`.
pub fn hat(w: &Vector3<f64>, v: &Vector3<f64>) -> Matrix4<f64> {
    let mut m = Matrix4::zeros();
    m.fixed_view_mut::<3, 3>(0, 0).copy_from(&so3::hat(w));
    m.fixed_view_mut::<3, 1>(0, 3).copy_from(v);
    m
}

/// The inverse of [`hat`]: `(w, v)` stacked as a 6-vector in basis order (skew part of the
/// rotation block, as in [`so3::vee`]).
pub fn vee(m: &Matrix4<f64>) -> SVector<f64, 6> {
    let w = so3::vee(&m.fixed_view::<3, 3>(0, 0).into_owned());
    SVector::<f64, 6>::new(w[0], w[1], w[2], m[(0, 3)], m[(1, 3)], m[(2, 3)])
}

/// The basis `R_1, R_2, R_3, T_1, T_2, T_3` of se(3) as 4x4 matrices.
pub fn basis() -> [Matrix4<f64>; 6] {
    let z = Vector3::zeros();
    [
        hat(&Vector3::x(), &z),
        hat(&Vector3::y(), &z),
        hat(&Vector3::z(), &z),
        hat(&z, &Vector3::x()),
        hat(&z, &Vector3::y()),
        hat(&z, &Vector3::z()),
    ]
}

/// `exp([[hat w, v], [0, 0]]) = [[exp(hat w), V v], [0, 1]]` in closed form, with
/// `V = I + ((1 - cos t) / t^2) W + ((t - sin t) / t^3) W^2`, `t = |w|`, `W = hat w`
/// (the series `sum W^k / (k+1)!` summed with `W^3 = -t^2 W`).
pub fn exp(w: &Vector3<f64>, v: &Vector3<f64>) -> Matrix4<f64> {
    let (a, b, c) = so3::rodrigues_coefficients(w.norm_squared());
    let k = so3::hat(w);
    let k2 = k * k;
    let r = Matrix3::identity() + k * a + k2 * b;
    let vv = Matrix3::identity() + k * b + k2 * c;
    compose(&r, &(vv * v))
}

/// The Cayley transform `(I - A/2)^{-1} (I + A/2)` of `A = [[hat w, v], [0, 0]]` in closed
/// form: `[[cay(hat w), (I - W/2)^{-1} v], [0, 1]]` with
/// `(I - W/2)^{-1} = I + 4 / (4 + |w|^2) (W/2 + W^2/4)` (from `W^3 = -|w|^2 W`). The rotation
/// block is [`so3::cayley`], orthogonal to round-off, which a general LU solve is not quite.
pub fn cayley(w: &Vector3<f64>, v: &Vector3<f64>) -> Matrix4<f64> {
    let k = so3::hat(w);
    let c = 4.0 / (4.0 + w.norm_squared());
    let inv = Matrix3::identity() + (k * 0.5 + k * k * 0.25) * c;
    compose(&so3::cayley(w), &(inv * v))
}

/// The affine matrix `[[r, x], [0, 1]]`.
pub fn compose(r: &Matrix3<f64>, x: &Vector3<f64>) -> Matrix4<f64> {
    let mut g = Matrix4::identity();
    g.fixed_view_mut::<3, 3>(0, 0).copy_from(r);
    g.fixed_view_mut::<3, 1>(0, 3).copy_from(x);
    g
}

/// The rotation block `R` of `g = [[R, x], [0, 1]]`.
pub fn rotation(g: &Matrix4<f64>) -> Matrix3<f64> {
    g.fixed_view::<3, 3>(0, 0).into_owned()
}

/// The translation `x` of `g = [[R, x], [0, 1]]`.
pub fn translation(g: &Matrix4<f64>) -> Vector3<f64> {
    g.fixed_view::<3, 1>(0, 3).into_owned()
}
