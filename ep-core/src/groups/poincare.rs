//! The Poincaré group as 5x5 affine matrices `g = [[Lambda, z], [0, 1]]` (`Lambda` in SO(3,1),
//! `z` an event), and its algebra as `[[w, v], [0, 0]]`, in docs/ARCHITECTURE.md's basis order
//! `J_1..J_3, K_1..K_3, P_0..P_3`: the semidirect product so(3,1) ⋉ R^{3,1} with the vector
//! representation, `[X, P_v] = P_{X v}` for `X` in so(3,1), `[P, P] = 0`.
//!
//! With `dg/dt = g xi` and `xi = (w, v)`: `dLambda/dt = Lambda w` and `dz/dt = Lambda v`, the
//! worldline of a particle whose body-frame velocity is `v`.

use super::lorentz;
use nalgebra::{Matrix4, Matrix5, SVector, Vector4};

/// The algebra element for `xi = (j1, j2, j3, k1, k2, k3, p0, p1, p2, p3)`.
pub fn hat(xi: &SVector<f64, 10>) -> Matrix5<f64> {
    let w = SVector::<f64, 6>::from_fn(|i, _| xi[i]);
    let mut m = Matrix5::zeros();
    m.fixed_view_mut::<4, 4>(0, 0).copy_from(&lorentz::hat(&w));
    for i in 0..4 {
        m[(i, 4)] = xi[6 + i];
    }
    m
}

/// The basis `J_1..J_3, K_1..K_3, P_0..P_3` as 5x5 matrices.
pub fn basis() -> [Matrix5<f64>; 10] {
    std::array::from_fn(|i| hat(&SVector::<f64, 10>::ith(i, 1.0)))
}

/// The group element `[[lambda, z], [0, 1]]`.
pub fn compose(lambda: &Matrix4<f64>, z: &Vector4<f64>) -> Matrix5<f64> {
    let mut g = Matrix5::identity();
    g.fixed_view_mut::<4, 4>(0, 0).copy_from(lambda);
    g.fixed_view_mut::<4, 1>(0, 4).copy_from(z);
    g
}

/// The Lorentz block `Lambda` of `g`.
pub fn lorentz_part(g: &Matrix5<f64>) -> Matrix4<f64> {
    g.fixed_view::<4, 4>(0, 0).into_owned()
}

/// The translation (event) `z` of `g`.
pub fn translation(g: &Matrix5<f64>) -> Vector4<f64> {
    g.fixed_view::<4, 1>(0, 4).into_owned()
}
