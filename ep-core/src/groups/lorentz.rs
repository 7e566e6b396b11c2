//! The Lorentz group SO(3,1) as 4x4 matrices on `(t, x, y, z)` with the metric
//! `eta = diag(-1, 1, 1, 1)`, and its algebra so(3,1) in docs/ARCHITECTURE.md's basis: rotations
//! `J_1..J_3` with `(J_i)_{jk} = -eps_ijk` on the spatial block, then boosts `K_1..K_3` with
//! `(K_i)_{0i} = (K_i)_{i0} = 1`. Then `[J_i, J_j] = eps_ijk J_k`, `[J_i, K_j] = eps_ijk K_k`,
//! `[K_i, K_j] = -eps_ijk J_k`.
//!
//! Algebra elements satisfy `w^T eta + eta w = 0`, so both the exponential and the Cayley
//! transform ([`cayley`](super::cayley)) land exactly in the group; [`defect`] measures how far a
//! computed `Lambda` is from it.

use super::matrix::expm;
use nalgebra::{Matrix3, Matrix4, SVector, Vector3};

/// The Minkowski metric `diag(-1, 1, 1, 1)`.
pub fn metric() -> Matrix4<f64> {
    Matrix4::from_diagonal(&nalgebra::Vector4::new(-1.0, 1.0, 1.0, 1.0))
}

/// The algebra element `sum_i xi^i E_i` for `xi = (j1, j2, j3, k1, k2, k3)`:
/// `[[0, k^T], [k, hat(j)]]`.
pub fn hat(xi: &SVector<f64, 6>) -> Matrix4<f64> {
    let j = Vector3::new(xi[0], xi[1], xi[2]);
    let mut m = Matrix4::zeros();
    m.fixed_view_mut::<3, 3>(1, 1)
        .copy_from(&super::so3::hat(&j));
    for i in 0..3 {
        m[(0, i + 1)] = xi[3 + i];
        m[(i + 1, 0)] = xi[3 + i];
    }
    m
}

/// The basis `J_1, J_2, J_3, K_1, K_2, K_3` of so(3,1).
pub fn basis() -> [Matrix4<f64>; 6] {
    std::array::from_fn(|i| hat(&SVector::<f64, 6>::ith(i, 1.0)))
}

/// `exp(hat(xi))` by the general matrix exponential; `None` only for non-finite input or
/// overflow.
pub fn exp(xi: &SVector<f64, 6>) -> Option<Matrix4<f64>> {
    expm(&hat(xi))
}

/// The pure boost with rapidity vector `r` (direction times rapidity): in closed form,
/// `[[cosh |r|, sinh |r| n^T], [sinh |r| n, I + (cosh |r| - 1) n n^T]]`, `n = r / |r|`.
pub fn boost(r: &Vector3<f64>) -> Matrix4<f64> {
    let phi = r.norm();
    if phi == 0.0 {
        return Matrix4::identity();
    }
    let n = r / phi;
    let (sh, ch) = (phi.sinh(), phi.cosh());
    let mut m = Matrix4::zeros();
    m[(0, 0)] = ch;
    for i in 0..3 {
        m[(0, i + 1)] = sh * n[i];
        m[(i + 1, 0)] = sh * n[i];
    }
    let spatial = Matrix3::identity() + n * n.transpose() * (ch - 1.0);
    m.fixed_view_mut::<3, 3>(1, 1).copy_from(&spatial);
    m
}

/// The Frobenius norm of `Lambda^T eta Lambda - eta`, zero exactly on the Lorentz group.
pub fn defect(lambda: &Matrix4<f64>) -> f64 {
    let eta = metric();
    (lambda.transpose() * eta * lambda - eta).norm()
}
