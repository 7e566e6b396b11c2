//! Systems on the built-in families `so(N)` and `se(N)` (`algebra = so(4)`), and the matrix
//! arithmetic their tests check them with, written with nalgebra from the definitions
//! (`E_ij = e_i e_j^T - e_j e_i^T`, `i < j`, lexicographic; the coordinates of an antisymmetric
//! matrix are its upper triangle, row by row), with no code of ep.

use ep_core::nalgebra::DMatrix;
use ep_core::prelude::*;

/// The so(4) rigid body with Manakov's inertia `M = J Omega + Omega J` on the built-in
/// `so(4)`: the text of ep-systems' `ManakovTop` (declared there by its twelve brackets) with
/// `algebra = so(4)` in place of the brackets, so the two must agree bit for bit.
#[euler_poincare(
    algebra = so(4),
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
pub struct ManakovSo4 {
    /// `J_11`.
    pub j1: f64,
    /// `J_22`.
    pub j2: f64,
    /// `J_33`.
    pub j3: f64,
    /// `J_44`.
    pub j4: f64,
}

impl Default for ManakovSo4 {
    fn default() -> Self {
        ManakovSo4 {
            j1: 0.5,
            j2: 0.9,
            j3: 1.4,
            j4: 2.0,
        }
    }
}

/// The five-dimensional rigid body with Manakov's inertia on the built-in `so(5)`:
/// `l = 1/2 sum_{a<b} (j_a + j_b) w_ab^2`, so `M = J Omega + Omega J`. Declared (and proved
/// at compile time): the Casimirs `-tr M^2 / 2 = sum m_ab^2` and `tr M^4 = sum_{a,c} S_ac^2`
/// with `S = M^2` (`s_ac = sum_b M_ab M_bc`, written through `define`), and Manakov's
/// `-tr(M^2 J^2) = sum_{a<b} (j_a^2 + j_b^2) m_ab^2`.
#[euler_poincare(
    algebra = so(5),
    velocity = [w12, w13, w14, w15, w23, w24, w25, w34, w35, w45],
    momentum = [m12, m13, m14, m15, m23, m24, m25, m34, m35, m45],
    define(
        s11 = - m12 * m12 - m13 * m13 - m14 * m14 - m15 * m15,
        s12 = - m13 * m23 - m14 * m24 - m15 * m25,
        s13 = m12 * m23 - m14 * m34 - m15 * m35,
        s14 = m12 * m24 + m13 * m34 - m15 * m45,
        s15 = m12 * m25 + m13 * m35 + m14 * m45,
        s22 = - m12 * m12 - m23 * m23 - m24 * m24 - m25 * m25,
        s23 = - m12 * m13 - m24 * m34 - m25 * m35,
        s24 = - m12 * m14 + m23 * m34 - m25 * m45,
        s25 = - m12 * m15 + m23 * m35 + m24 * m45,
        s33 = - m13 * m13 - m23 * m23 - m34 * m34 - m35 * m35,
        s34 = - m13 * m14 - m23 * m24 - m35 * m45,
        s35 = - m13 * m15 - m23 * m25 + m34 * m45,
        s44 = - m14 * m14 - m24 * m24 - m34 * m34 - m45 * m45,
        s45 = - m14 * m15 - m24 * m25 - m34 * m35,
        s55 = - m15 * m15 - m25 * m25 - m35 * m35 - m45 * m45,
    ),
    lagrangian = 0.5 * ((j1 + j2) * w12 * w12 + (j1 + j3) * w13 * w13 + (j1 + j4) * w14 * w14
        + (j1 + j5) * w15 * w15 + (j2 + j3) * w23 * w23 + (j2 + j4) * w24 * w24
        + (j2 + j5) * w25 * w25 + (j3 + j4) * w34 * w34 + (j3 + j5) * w35 * w35
        + (j4 + j5) * w45 * w45),
    conserved(
        casimir2 = m12 * m12 + m13 * m13 + m14 * m14 + m15 * m15 + m23 * m23 + m24 * m24
            + m25 * m25 + m34 * m34 + m35 * m35 + m45 * m45,
        casimir4 = s11 * s11 + s22 * s22 + s33 * s33 + s44 * s44 + s55 * s55
            + 2.0 * s12 * s12 + 2.0 * s13 * s13 + 2.0 * s14 * s14 + 2.0 * s15 * s15
            + 2.0 * s23 * s23 + 2.0 * s24 * s24 + 2.0 * s25 * s25 + 2.0 * s34 * s34
            + 2.0 * s35 * s35 + 2.0 * s45 * s45,
        manakov_quadratic = (j1 * j1 + j2 * j2) * m12 * m12 + (j1 * j1 + j3 * j3) * m13 * m13
            + (j1 * j1 + j4 * j4) * m14 * m14 + (j1 * j1 + j5 * j5) * m15 * m15
            + (j2 * j2 + j3 * j3) * m23 * m23 + (j2 * j2 + j4 * j4) * m24 * m24
            + (j2 * j2 + j5 * j5) * m25 * m25 + (j3 * j3 + j4 * j4) * m34 * m34
            + (j3 * j3 + j5 * j5) * m35 * m35 + (j4 * j4 + j5 * j5) * m45 * m45,
    ),
)]
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ManakovSo5 {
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

impl Default for ManakovSo5 {
    fn default() -> Self {
        ManakovSo5 {
            j1: 0.5,
            j2: 0.9,
            j3: 1.4,
            j4: 2.0,
            j5: 2.7,
        }
    }
}

/// Kirchhoff's body in ideal fluid on the built-in `se(3)`: ep-systems' `Kirchhoff` (on `se3`)
/// in the basis `E12, E13, E23, T1, T2, T3`. With `E12 = -e3`, `E13 = e2`, `E23 = -e1` the
/// angular velocity `(w1, w2, w3)` of se3 is `(-w23, w13, -w12)`, so `i1` goes with `w23` and
/// `i3` with `w12`, and `Pi . P = -pi23 p1 + pi13 p2 - pi12 p3`.
#[euler_poincare(
    algebra = se(3),
    velocity = [w12, w13, w23, v1, v2, v3],
    momentum = [pi12, pi13, pi23, p1, p2, p3],
    lagrangian = 0.5 * (i3 * w12 * w12 + i2 * w13 * w13 + i1 * w23 * w23)
        + 0.5 * (m1 * v1 * v1 + m2 * v2 * v2 + m3 * v3 * v3),
    conserved(
        impulse_norm = p1 * p1 + p2 * p2 + p3 * p3,
        impulse_dot_momentum = -pi23 * p1 + pi13 * p2 - pi12 * p3,
    ),
)]
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct KirchhoffSe3 {
    /// Moment of inertia about axis 1.
    pub i1: f64,
    /// About axis 2.
    pub i2: f64,
    /// About axis 3.
    pub i3: f64,
    /// Mass along axis 1.
    pub m1: f64,
    /// Along axis 2.
    pub m2: f64,
    /// Along axis 3.
    pub m3: f64,
}

impl Default for KirchhoffSe3 {
    fn default() -> Self {
        KirchhoffSe3 {
            i1: 1.0,
            i2: 2.0,
            i3: 3.0,
            m1: 1.0,
            m2: 1.5,
            m3: 2.5,
        }
    }
}

/// The pairs `(i, j)`, `i < j` (zero-based), lexicographic: the basis order of `so(n)`.
pub fn pairs(n: usize) -> Vec<(usize, usize)> {
    (0..n)
        .flat_map(|i| (i + 1..n).map(move |j| (i, j)))
        .collect()
}

/// `E_ij = e_i e_j^T - e_j e_i^T` as a `size × size` matrix.
pub fn e_matrix(size: usize, i: usize, j: usize) -> DMatrix<f64> {
    let mut m = DMatrix::zeros(size, size);
    m[(i, j)] = 1.0;
    m[(j, i)] = -1.0;
    m
}

/// The antisymmetric `n × n` matrix with upper triangle `x` (row by row).
pub fn antisymmetric(n: usize, x: &[f64]) -> DMatrix<f64> {
    let mut m = DMatrix::zeros(n, n);
    for (k, (i, j)) in pairs(n).into_iter().enumerate() {
        m[(i, j)] = x[k];
        m[(j, i)] = -x[k];
    }
    m
}

/// The upper triangle of `m`, row by row.
pub fn upper_triangle(m: &DMatrix<f64>) -> Vec<f64> {
    pairs(m.nrows())
        .into_iter()
        .map(|(i, j)| m[(i, j)])
        .collect()
}

/// The declaration text of the n-dimensional rigid body with Manakov's inertia on `so(n)`
/// (parameters `j1..jn`; momenta `p..`, velocities `w..`, written `p12` for n ≤ 9 and `p1_2`
/// above), with the invariants `casimir2 = sum p_ab^2`, `casimir4 = tr M^4` (through
/// `define`s `s_ac = (M^2)_ac`), `manakov = -tr(M^2 J^2)`, and, if `wrong`, one more that is
/// not conserved: `sum_a j_a (M^2)_aa`.
pub fn manakov_text(n: usize, wrong: bool) -> String {
    let sep = if n >= 10 { "_" } else { "" };
    let name = |s: &str, a: usize, b: usize| format!("{s}{}{sep}{}", a + 1, b + 1);
    let ps = pairs(n);
    let entry = |a: usize, b: usize| -> Option<(String, i32)> {
        match a.cmp(&b) {
            std::cmp::Ordering::Less => Some((name("p", a, b), 1)),
            std::cmp::Ordering::Greater => Some((name("p", b, a), -1)),
            std::cmp::Ordering::Equal => None,
        }
    };
    let list = |s: &str| {
        ps.iter()
            .map(|&(a, b)| name(s, a, b))
            .collect::<Vec<_>>()
            .join(", ")
    };
    let mut defines = Vec::new();
    for a in 0..n {
        for c in a..n {
            let mut body = String::new();
            for b in 0..n {
                if let (Some((x, sx)), Some((y, sy))) = (entry(a, b), entry(b, c)) {
                    let op = if sx * sy < 0 { " - " } else { " + " };
                    body.push_str(&format!("{op}{x} * {y}"));
                }
            }
            defines.push(format!("s{}_{} = 0{body}", a + 1, c + 1));
        }
    }
    let s = |a: usize, c: usize| format!("s{}_{}", a + 1, c + 1);
    let lagrangian = ps
        .iter()
        .map(|&(a, b)| {
            let w = name("w", a, b);
            format!("(j{} + j{}) * {w} * {w}", a + 1, b + 1)
        })
        .collect::<Vec<_>>()
        .join(" + ");
    let casimir2 = ps
        .iter()
        .map(|&(a, b)| format!("{0} * {0}", name("p", a, b)))
        .collect::<Vec<_>>()
        .join(" + ");
    let mut quartic: Vec<String> = (0..n).map(|a| format!("{0} * {0}", s(a, a))).collect();
    quartic.extend(ps.iter().map(|&(a, c)| format!("2 * {0} * {0}", s(a, c))));
    let manakov = (0..n)
        .map(|a| format!("-{} * j{} * j{}", s(a, a), a + 1, a + 1))
        .collect::<Vec<_>>()
        .join(" ");
    let mut conserved = vec![
        format!("casimir2 = {casimir2}"),
        format!("casimir4 = {}", quartic.join(" + ")),
        format!("manakov = 0 {manakov}"),
    ];
    if wrong {
        let terms: Vec<String> = (0..n)
            .map(|a| format!("j{} * {}", a + 1, s(a, a)))
            .collect();
        conserved.push(format!("not_conserved = {}", terms.join(" + ")));
    }
    format!(
        "algebra = so({n}),\nvelocity = [{}],\nmomentum = [{}],\ndefine({}),\n\
         lagrangian = 0.5 * ({lagrangian}),\nconserved({})",
        list("w"),
        list("p"),
        defines.join(", "),
        conserved.join(", ")
    )
}
