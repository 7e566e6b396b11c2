//! Algebras declared by their brackets, for the tests and benchmarks of the coadjoint-orbit
//! method `Rkmk4`: so(5) (dimension 10, Casimirs `tr M^2` and `tr M^4`) and sl(3) (dimension 8,
//! Casimirs `tr X^2` and `tr X^3`). The brackets were computed from the defining matrices
//! (commutators of `E_ab = e_a e_b^T - e_b e_a^T`, and of `E_11 - E_22, E_22 - E_33, E_ij`), and
//! [`so5_matrix`] and [`sl3_matrix`] rebuild the matrices from the momenta, so the tests compute
//! the Casimirs without any code of ep.

use ep_core::nalgebra::Matrix3;
use ep_core::prelude::*;

/// A free rigid body on so(5) with the inertia `I_ab = j_a j_b` (not Manakov's integrable
/// `j_a + j_b`), declared by brackets;
/// state `m_ab`, `a < b`, lexicographic.
#[euler_poincare(
    algebra(
        basis = [e12, e13, e14, e15, e23, e24, e25, e34, e35, e45],
        brackets = [
            [e12, e13] = -e23, [e12, e14] = -e24, [e12, e15] = -e25,
            [e12, e23] = e13, [e12, e24] = e14, [e12, e25] = e15,
            [e13, e14] = -e34, [e13, e15] = -e35, [e13, e23] = -e12,
            [e13, e34] = e14, [e13, e35] = e15, [e14, e15] = -e45,
            [e14, e24] = -e12, [e14, e34] = -e13, [e14, e45] = e15,
            [e15, e25] = -e12, [e15, e35] = -e13, [e15, e45] = -e14,
            [e23, e24] = -e34, [e23, e25] = -e35, [e23, e34] = e24,
            [e23, e35] = e25, [e24, e25] = -e45, [e24, e34] = -e23,
            [e24, e45] = e25, [e25, e35] = -e23, [e25, e45] = -e24,
            [e34, e35] = -e45, [e34, e45] = e35, [e35, e45] = -e34,
        ],
    ),
    velocity = [w12, w13, w14, w15, w23, w24, w25, w34, w35, w45],
    momentum = [m12, m13, m14, m15, m23, m24, m25, m34, m35, m45],
    lagrangian = 0.5 * (j1 * j2 * w12 * w12 + j1 * j3 * w13 * w13 + j1 * j4 * w14 * w14 + j1 * j5 * w15 * w15 + j2 * j3 * w23 * w23 + j2 * j4 * w24 * w24 + j2 * j5 * w25 * w25 + j3 * j4 * w34 * w34 + j3 * j5 * w35 * w35 + j4 * j5 * w45 * w45),
    conserved(casimir = m12 * m12 + m13 * m13 + m14 * m14 + m15 * m15 + m23 * m23 + m24 * m24 + m25 * m25 + m34 * m34 + m35 * m35 + m45 * m45),
)]
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct So5Body {
    /// `J_11`.
    pub j1: f64,
    /// `J_22`.
    pub j2: f64,
    /// `J_33`.
    pub j3: f64,
    /// `J_44`.
    pub j4: f64,
    /// `J_55`.
    pub j5: f64,
}

impl Default for So5Body {
    fn default() -> Self {
        So5Body {
            j1: 0.5,
            j2: 0.9,
            j3: 1.4,
            j4: 2.0,
            j5: 2.7,
        }
    }
}

/// The antisymmetric `5 x 5` matrix `M` with `M_ab = m_ab` for `a < b`.
pub fn so5_matrix(x: &SVector<f64, 10>) -> SMatrix<f64, 5, 5> {
    let mut m = SMatrix::<f64, 5, 5>::zeros();
    let mut k = 0;
    for a in 0..5 {
        for b in a + 1..5 {
            m[(a, b)] = x[k];
            m[(b, a)] = -x[k];
            k += 1;
        }
    }
    m
}

/// A body on sl(3) with the positive definite kinetic energy `l = 1/2 sum_i k_i xi_i^2` (no
/// physical system; it exercises a non-compact algebra whose cubic Casimir no Runge–Kutta method
/// keeps). Basis `E_11 - E_22, E_22 - E_33, E_12, E_13, E_23, E_21, E_31, E_32`.
#[euler_poincare(
    algebra(
        basis = [h1, h2, x12, x13, x23, y21, y31, y32],
        brackets = [
            [h1, x12] = 2.0 * x12, [h1, x13] = x13, [h1, x23] = -x23,
            [h1, y21] = -2.0 * y21, [h1, y31] = -y31, [h1, y32] = y32,
            [h2, x12] = -x12, [h2, x13] = x13, [h2, x23] = 2.0 * x23,
            [h2, y21] = y21, [h2, y31] = -y31, [h2, y32] = -2.0 * y32,
            [x12, x23] = x13, [x12, y21] = h1, [x12, y31] = -y32,
            [x13, y21] = -x23, [x13, y31] = h1 + h2, [x13, y32] = x12,
            [x23, y31] = y21, [x23, y32] = h2, [y21, y32] = -y31,
        ],
    ),
    velocity = [u1, u2, u3, u4, u5, u6, u7, u8],
    momentum = [n1, n2, n3, n4, n5, n6, n7, n8],
    lagrangian = 0.5 * (k1 * u1 * u1 + k2 * u2 * u2 + k3 * u3 * u3 + k4 * u4 * u4
        + k5 * u5 * u5 + k6 * u6 * u6 + k7 * u7 * u7 + k8 * u8 * u8),
)]
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Sl3Body {
    /// Inertia of `h1`.
    pub k1: f64,
    /// Inertia of `h2`.
    pub k2: f64,
    /// Inertia of `x12`.
    pub k3: f64,
    /// Inertia of `x13`.
    pub k4: f64,
    /// Inertia of `x23`.
    pub k5: f64,
    /// Inertia of `y21`.
    pub k6: f64,
    /// Inertia of `y31`.
    pub k7: f64,
    /// Inertia of `y32`.
    pub k8: f64,
}

impl Default for Sl3Body {
    fn default() -> Self {
        Sl3Body {
            k1: 1.0,
            k2: 1.3,
            k3: 0.8,
            k4: 1.7,
            k5: 1.1,
            k6: 0.9,
            k7: 1.5,
            k8: 1.2,
        }
    }
}

/// The basis of [`Sl3Body`] as `3 x 3` matrices.
pub fn sl3_basis() -> [Matrix3<f64>; 8] {
    let e = |i: usize, j: usize| {
        let mut m = Matrix3::zeros();
        m[(i, j)] = 1.0;
        m
    };
    [
        e(0, 0) - e(1, 1),
        e(1, 1) - e(2, 2),
        e(0, 1),
        e(0, 2),
        e(1, 2),
        e(1, 0),
        e(2, 0),
        e(2, 1),
    ]
}

/// The matrix `X` in sl(3) with `tr(X e_i) = n_i`: the momentum carried to the algebra by the
/// invariant trace form, so that `tr X^2` and `tr X^3` are the Casimirs.
pub fn sl3_matrix(x: &SVector<f64, 8>) -> Matrix3<f64> {
    let basis = sl3_basis();
    let gram = SMatrix::<f64, 8, 8>::from_fn(|i, j| (basis[i] * basis[j]).trace());
    let coefficients = gram.lu().solve(x).unwrap_or_else(SVector::zeros);
    basis
        .iter()
        .zip(coefficients.iter())
        .fold(Matrix3::zeros(), |acc, (b, c)| acc + b * *c)
}

/// A free rigid body on so(4) declared by its brackets, basis `E_ij = e_i e_j^T - e_j e_i^T`,
/// `i < j` lexicographic (the brackets computed from those matrices' commutators), inertia
/// `I_ab = j_a j_b` (not Manakov's integrable `j_a + j_b`); Casimirs `tr M^2` and `tr M^4`
/// of `M = so4_matrix(m)`, computed without any code of ep.
#[euler_poincare(
    algebra(
        basis = [e12, e13, e14, e23, e24, e34],
        brackets = [
            [e12, e13] = -e23, [e12, e14] = -e24, [e12, e23] = e13, [e12, e24] = e14,
            [e13, e14] = -e34, [e13, e23] = -e12, [e13, e34] = e14, [e14, e24] = -e12,
            [e14, e34] = -e13, [e23, e24] = -e34, [e23, e34] = e24, [e24, e34] = -e23,
        ],
    ),
    velocity = [w12, w13, w14, w23, w24, w34],
    momentum = [m12, m13, m14, m23, m24, m34],
    lagrangian = 0.5 * (j1 * j2 * w12 * w12 + j1 * j3 * w13 * w13 + j1 * j4 * w14 * w14 + j2 * j3 * w23 * w23 + j2 * j4 * w24 * w24 + j3 * j4 * w34 * w34),
)]
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct So4Body {
    /// `J_11`.
    pub j1: f64,
    /// `J_22`.
    pub j2: f64,
    /// `J_33`.
    pub j3: f64,
    /// `J_44`.
    pub j4: f64,
}

impl Default for So4Body {
    fn default() -> Self {
        So4Body {
            j1: 0.6,
            j2: 1.1,
            j3: 1.7,
            j4: 2.4,
        }
    }
}

/// The antisymmetric `4 x 4` matrix `M` with `M_ab = m_ab` for `a < b`.
pub fn so4_matrix(x: &SVector<f64, 6>) -> SMatrix<f64, 4, 4> {
    let mut m = SMatrix::<f64, 4, 4>::zeros();
    let mut k = 0;
    for a in 0..4 {
        for b in a + 1..4 {
            m[(a, b)] = x[k];
            m[(b, a)] = -x[k];
            k += 1;
        }
    }
    m
}

/// `(tr M^2, tr M^4)` of an so(4) state.
pub fn so4_casimirs(x: &SVector<f64, 6>) -> [f64; 2] {
    let m = so4_matrix(x);
    let m2 = m * m;
    [m2.trace(), (m2 * m2).trace()]
}
