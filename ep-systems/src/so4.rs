//! The free rigid body in four dimensions, on so(4) declared by an explicit basis and brackets.
//!
//! Basis `e_ij = E_i E_j^T - E_j E_i^T` (`i < j`), ordered `e12, e13, e14, e23, e24, e34`, with
//! the commutators of those matrices as brackets (`[e12, e13] = -e23`, ...; all twelve nonzero
//! ones are listed in the declarations). The body angular velocity `Omega` and momentum `M` are
//! antisymmetric 4×4 matrices with components `w_ij`, `m_ij`.
//!
//! so(4)* has two Casimirs, `|M|^2 = sum m_ij^2` and the Pfaffian `m12 m34 - m13 m24 + m14 m23`;
//! both are declared and proved for every diagonal inertia.
//!
//! For an inertia of Manakov's form `M = J Omega + Omega J`, `J = diag(j1..j4)`, i.e.
//! `m_ij = (j_i + j_j) w_ij`, the equations have the Lax form with a spectral parameter
//! `d/dt (M + lambda J^2) = [M + lambda J^2, Omega + lambda J]`, so every coefficient of
//! `tr (M + lambda J^2)^k` is conserved (S. V. Manakov, *Note on the integration of Euler's
//! equations of the dynamics of an n-dimensional rigid body*, Funct. Anal. Appl. 10 (1976)
//! 328–329; T. Ratiu, Indiana Univ. Math. J. 29 (1980) 609–629). For so(4) the new ones are
//! the `lambda` coefficient of `tr(..)^3`, `3 tr(M^2 J^2)`, and the `lambda^2` coefficient of
//! `tr(..)^4`, `2 (2 tr(M^2 J^4) + tr(M J^2 M J^2))` (the other coefficients are Casimirs,
//! constants, or traces of an antisymmetric times a symmetric matrix, hence zero). In
//! components, for antisymmetric `M`: `manakov_quadratic = -tr(M^2 J^2) = sum_{a<b} (j_a^2 +
//! j_b^2) m_ab^2` and `manakov_quartic = -(2 tr(M^2 J^4) + tr(M J^2 M J^2)) / 2 = sum_{a<b}
//! (j_a^4 + j_b^4 + j_a^2 j_b^2) m_ab^2`, declared below and proved at compile time.
//!
//! How well Gauss6 keeps these integrals against RK4, and the reconstruction in the adjoint
//! representation built from the declared brackets
//! ([`Reconstruction::adjoint`](ep_core::reconstruction::Reconstruction::adjoint)):
//! docs/measurements.md, "The rigid body on so(4)".

use ep_core::prelude::*;

/// The free rigid body on so(4) with a diagonal inertia in the basis `e_ij`:
/// `l = 1/2 sum_{i<j} i_ij w_ij^2`. State `(m12, m13, m14, m23, m24, m34)`.
///
/// # Derived equations
///
/// What `#[euler_poincare]` derives from the declaration below (`info().equations_unicode`;
/// `equations_latex()` returns the same in LaTeX): the Lagrangian, the Legendre map and its
/// inverse, and the Lie–Poisson equations `dx/dt = (ad*_xi mu + dl/da ◇ a, -xi.a)`.
/// `tests/tests/systems/equations.rs` compares this block with the generated text.
///
/// ```text
/// l = (1/2)·i12·w12² + (1/2)·i13·w13² + (1/2)·i14·w14² + (1/2)·i23·w23² + (1/2)·i24·w24² + (1/2)·i34·w34²
/// m12 = ∂l/∂w12 = i12·w12
/// m13 = ∂l/∂w13 = i13·w13
/// m14 = ∂l/∂w14 = i14·w14
/// m23 = ∂l/∂w23 = i23·w23
/// m24 = ∂l/∂w24 = i24·w24
/// m34 = ∂l/∂w34 = i34·w34
/// w12 = i12⁻¹·m12
/// w13 = i13⁻¹·m13
/// w14 = i14⁻¹·m14
/// w23 = i23⁻¹·m23
/// w24 = i24⁻¹·m24
/// w34 = i34⁻¹·m34
/// dm12/dt = −m13·w23 − m14·w24 + m23·w13 + m24·w14
/// dm13/dt = m12·w23 − m14·w34 − m23·w12 + m34·w14
/// dm14/dt = m12·w24 + m13·w34 − m24·w12 − m34·w13
/// dm23/dt = −m12·w13 + m13·w12 − m24·w34 + m34·w24
/// dm24/dt = −m12·w14 + m14·w12 + m23·w34 − m34·w23
/// dm34/dt = −m13·w14 + m14·w13 − m23·w24 + m24·w23
/// ```
///
/// In matrix form this is `dM/dt = [M, Omega]` for the antisymmetric matrices `M = (m_ij)`,
/// `Omega = (w_ij)`, the n-dimensional Euler equation (for n = 3 it is `dPi/dt = Pi × Omega`).
///
/// # Example
///
/// ```
/// use ep_core::prelude::*;
/// use ep_systems::RigidBodySo4;
///
/// let body = RigidBodySo4 { i12: 1.0, i13: 1.3, i14: 1.7, i23: 2.0, i24: 2.4, i34: 3.1 };
/// let x0 = SVector::<f64, 6>::from([0.3, -0.5, 0.2, 0.7, 0.1, -0.4]);
/// let traj = Simulation::new(&body, x0).method(Method::Gauss6).dt(0.01).t_end(10.0).run()?;
/// let (c0, c1) = (body.conserved(&x0), body.conserved(traj.last()));
/// assert!((c0[0] - c1[0]).abs() < 1e-12 && (c0[1] - c1[1]).abs() < 1e-12);
/// # Ok::<(), ep_core::Error>(())
/// ```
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
    lagrangian = 0.5 * (i12 * w12 * w12 + i13 * w13 * w13 + i14 * w14 * w14
        + i23 * w23 * w23 + i24 * w24 * w24 + i34 * w34 * w34),
    conserved(
        casimir = m12 * m12 + m13 * m13 + m14 * m14 + m23 * m23 + m24 * m24 + m34 * m34,
        pfaffian = m12 * m34 - m13 * m24 + m14 * m23,
    ),
)]
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RigidBodySo4 {
    /// Inertia in the 12-plane.
    pub i12: f64,
    /// Inertia in the 13-plane.
    pub i13: f64,
    /// Inertia in the 14-plane.
    pub i14: f64,
    /// Inertia in the 23-plane.
    pub i23: f64,
    /// Inertia in the 24-plane.
    pub i24: f64,
    /// Inertia in the 34-plane.
    pub i34: f64,
}

impl Default for RigidBodySo4 {
    fn default() -> Self {
        RigidBodySo4 {
            i12: 1.0,
            i13: 1.3,
            i14: 1.7,
            i23: 2.0,
            i24: 2.4,
            i34: 3.1,
        }
    }
}

/// The so(4) rigid body with Manakov's inertia `M = J Omega + Omega J`, `J = diag(j1, j2, j3,
/// j4)`: `m_ij = (j_i + j_j) w_ij`. Besides the Casimirs it conserves Manakov's integrals.
///
/// # Derived equations
///
/// What `#[euler_poincare]` derives from the declaration below (`info().equations_unicode`;
/// `equations_latex()` returns the same in LaTeX): the Lagrangian, the Legendre map and its
/// inverse, and the Lie–Poisson equations `dx/dt = (ad*_xi mu + dl/da ◇ a, -xi.a)`.
/// `tests/tests/systems/equations.rs` compares this block with the generated text.
///
/// ```text
/// l = (1/2)·w12²·(j1 + j2) + (1/2)·w13²·(j1 + j3) + (1/2)·w14²·(j1 + j4) + (1/2)·w23²·(j2 + j3) + (1/2)·w24²·(j2 + j4) + (1/2)·w34²·(j3 + j4)
/// m12 = ∂l/∂w12 = w12·(j1 + j2)
/// m13 = ∂l/∂w13 = w13·(j1 + j3)
/// m14 = ∂l/∂w14 = w14·(j1 + j4)
/// m23 = ∂l/∂w23 = w23·(j2 + j3)
/// m24 = ∂l/∂w24 = w24·(j2 + j4)
/// m34 = ∂l/∂w34 = w34·(j3 + j4)
/// w12 = m12·(j1 + j2)⁻¹
/// w13 = m13·(j1 + j3)⁻¹
/// w14 = m14·(j1 + j4)⁻¹
/// w23 = m23·(j2 + j3)⁻¹
/// w24 = m24·(j2 + j4)⁻¹
/// w34 = m34·(j3 + j4)⁻¹
/// dm12/dt = −m13·w23 − m14·w24 + m23·w13 + m24·w14
/// dm13/dt = m12·w23 − m14·w34 − m23·w12 + m34·w14
/// dm14/dt = m12·w24 + m13·w34 − m24·w12 − m34·w13
/// dm23/dt = −m12·w13 + m13·w12 − m24·w34 + m34·w24
/// dm24/dt = −m12·w14 + m14·w12 + m23·w34 − m34·w23
/// dm34/dt = −m13·w14 + m14·w13 − m23·w24 + m24·w23
/// ```
///
/// The same bracket as [`RigidBodySo4`], `dM/dt = [M, Omega]`, with Manakov's inertia in the
/// inverse Legendre map.
///
/// # Example
///
/// ```
/// use ep_core::prelude::*;
/// use ep_systems::ManakovTop;
///
/// let body = ManakovTop { j1: 0.5, j2: 0.9, j3: 1.4, j4: 2.0 };
/// let x0 = SVector::<f64, 6>::from([0.3, -0.5, 0.2, 0.7, 0.1, -0.4]);
/// let traj = Simulation::new(&body, x0).method(Method::Gauss6).dt(0.01).t_end(10.0).run()?;
/// let (c0, c1) = (body.conserved(&x0), body.conserved(traj.last()));
/// for k in 0..4 {
///     assert!((c0[k] - c1[k]).abs() < 1e-11 * c0[k].abs().max(1.0));
/// }
/// # Ok::<(), ep_core::Error>(())
/// ```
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
    lagrangian = 0.5 * ((j1 + j2) * w12 * w12 + (j1 + j3) * w13 * w13 + (j1 + j4) * w14 * w14
        + (j2 + j3) * w23 * w23 + (j2 + j4) * w24 * w24 + (j3 + j4) * w34 * w34),
    conserved(
        casimir = m12 * m12 + m13 * m13 + m14 * m14 + m23 * m23 + m24 * m24 + m34 * m34,
        pfaffian = m12 * m34 - m13 * m24 + m14 * m23,
        manakov_quadratic = (j1 * j1 + j2 * j2) * m12 * m12 + (j1 * j1 + j3 * j3) * m13 * m13
            + (j1 * j1 + j4 * j4) * m14 * m14 + (j2 * j2 + j3 * j3) * m23 * m23
            + (j2 * j2 + j4 * j4) * m24 * m24 + (j3 * j3 + j4 * j4) * m34 * m34,
        manakov_quartic = (j1.powi(4) + j2.powi(4) + j1 * j1 * j2 * j2) * m12 * m12
            + (j1.powi(4) + j3.powi(4) + j1 * j1 * j3 * j3) * m13 * m13
            + (j1.powi(4) + j4.powi(4) + j1 * j1 * j4 * j4) * m14 * m14
            + (j2.powi(4) + j3.powi(4) + j2 * j2 * j3 * j3) * m23 * m23
            + (j2.powi(4) + j4.powi(4) + j2 * j2 * j4 * j4) * m24 * m24
            + (j3.powi(4) + j4.powi(4) + j3 * j3 * j4 * j4) * m34 * m34,
    ),
)]
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ManakovTop {
    /// `J_11`.
    pub j1: f64,
    /// `J_22`.
    pub j2: f64,
    /// `J_33`.
    pub j3: f64,
    /// `J_44`.
    pub j4: f64,
}

impl Default for ManakovTop {
    fn default() -> Self {
        ManakovTop {
            j1: 0.5,
            j2: 0.9,
            j3: 1.4,
            j4: 2.0,
        }
    }
}
