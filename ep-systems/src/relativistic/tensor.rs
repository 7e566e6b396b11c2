//! Minkowski-space algebra on plain arrays, generic over [`Real`]: the metric
//! `eta = diag(-1, 1, 1, 1)`, index lowering, products, the 4x4 solve, antisymmetric tensors in
//! the so(3,1) component order, and the maps between the spin tensor and the spin 4-vector.
//!
//! Index conventions: a vector `v[mu] = v^mu`; a matrix `m[mu][nu] = m^mu_nu` for a mixed
//! tensor (the field `F`) and `m^{mu nu}` for a contravariant one (the spin tensor `S`). The
//! Levi-Civita symbol has `eps^{0123} = +1`.

// Index loops here transcribe index formulas (`eps^{ab mu nu} W_mu u_nu`); iterator chains
// would hide the correspondence.
#![allow(clippy::needless_range_loop)]

use ep_core::nalgebra::{Matrix4, Vector3, Vector4};

use super::real::Real;

/// A 4-vector `v^mu`.
pub type V4<T> = [T; 4];
/// A 4x4 array, row index first.
pub type M4<T> = [[T; 4]; 4];

/// The dual of the mixed field tensor `F` (of `(E, B)`) in the convention the electric dipole
/// moment couples to: the mixed tensor of `(E', B') = (-B, E)`, so that it acts on a spin at
/// rest as `F` does with `B` replaced by `E` (`(G W)^i = (s x E)_i`).
pub fn dual_tensor<T: Real>(f: &M4<T>) -> M4<T> {
    let e = [f[1][0], f[2][0], f[3][0]];
    let b = [f[2][3], f[3][1], f[1][2]];
    let z = T::cst(0.0);
    let n = |x: T| x.scale(-1.0);
    [
        [z, n(b[0]), n(b[1]), n(b[2])],
        [n(b[0]), z, e[2], n(e[1])],
        [n(b[1]), n(e[2]), z, e[0]],
        [n(b[2]), e[1], n(e[0]), z],
    ]
}

/// The diagonal of the metric, `eta_{mu mu}` (equal to `eta^{mu mu}`).
pub const ETA: [f64; 4] = [-1.0, 1.0, 1.0, 1.0];

/// The zero vector.
#[inline(always)]
pub fn zero4<T: Real>() -> V4<T> {
    [T::cst(0.0); 4]
}

/// The zero matrix.
#[inline(always)]
pub fn zero44<T: Real>() -> M4<T> {
    [[T::cst(0.0); 4]; 4]
}

/// `v_mu = eta_{mu nu} v^nu`.
#[inline(always)]
pub fn lower<T: Real>(v: &V4<T>) -> V4<T> {
    [-v[0], v[1], v[2], v[3]]
}

/// The Minkowski product `a . b = eta_{mu nu} a^mu b^nu`.
#[inline(always)]
pub fn mdot<T: Real>(a: &V4<T>, b: &V4<T>) -> T {
    -(a[0] * b[0]) + a[1] * b[1] + a[2] * b[2] + a[3] * b[3]
}

/// `a + b`.
#[inline(always)]
pub fn add4<T: Real>(a: &V4<T>, b: &V4<T>) -> V4<T> {
    std::array::from_fn(|i| a[i] + b[i])
}

/// `k a` for a scalar `k`.
#[inline(always)]
pub fn scale4<T: Real>(k: T, a: &V4<T>) -> V4<T> {
    std::array::from_fn(|i| k * a[i])
}

/// The matrix-vector product `(m v)^mu = m[mu][nu] v^nu` (no metric).
#[inline(always)]
pub fn mat_vec<T: Real>(m: &M4<T>, v: &V4<T>) -> V4<T> {
    std::array::from_fn(|r| m[r][0] * v[0] + m[r][1] * v[1] + m[r][2] * v[2] + m[r][3] * v[3])
}

/// The matrix product `(a b)[mu][nu] = a[mu][rho] b[rho][nu]` (no metric).
#[inline(always)]
pub fn mat_mul<T: Real>(a: &M4<T>, b: &M4<T>) -> M4<T> {
    std::array::from_fn(|r| {
        std::array::from_fn(|c| {
            a[r][0] * b[0][c] + a[r][1] * b[1][c] + a[r][2] * b[2][c] + a[r][3] * b[3][c]
        })
    })
}

/// The transpose.
#[inline(always)]
pub fn transpose<T: Real>(m: &M4<T>) -> M4<T> {
    std::array::from_fn(|r| std::array::from_fn(|c| m[c][r]))
}

/// `m` with its first index lowered: `(eta m)[mu][nu] = eta_{mu mu} m[mu][nu]`. For the mixed
/// field tensor this is `F_{mu nu}`.
#[inline(always)]
pub fn lower_first<T: Real>(m: &M4<T>) -> M4<T> {
    let mut out = *m;
    for x in out[0].iter_mut() {
        *x = -*x;
    }
    out
}

/// The wedge `(a ^ b)^{mu nu} = a^mu b^nu - b^mu a^nu`.
#[inline(always)]
pub fn wedge<T: Real>(a: &V4<T>, b: &V4<T>) -> M4<T> {
    std::array::from_fn(|r| std::array::from_fn(|c| a[r] * b[c] - b[r] * a[c]))
}

/// The full contraction `S^{mu nu} F_{mu nu}` of a contravariant `s` with the mixed `f`
/// (lowered here).
#[inline(always)]
pub fn contract<T: Real>(s: &M4<T>, f: &M4<T>) -> T {
    let mut acc = T::cst(0.0);
    for (mu, (srow, frow)) in s.iter().zip(f.iter()).enumerate() {
        let mut row = T::cst(0.0);
        for nu in 0..4 {
            row = row + srow[nu] * frow[nu];
        }
        acc = acc + row.scale(ETA[mu]);
    }
    acc
}

/// Solve `a x = b` by Gaussian elimination with partial pivoting on the value parts; `None`
/// when a pivot is zero or not finite.
pub fn solve4<T: Real>(a: &M4<T>, b: &V4<T>) -> Option<V4<T>> {
    let mut m = *a;
    let mut r = *b;
    for col in 0..4 {
        let mut piv = col;
        let mut best = m[col][col].re().abs();
        for (row, mrow) in m.iter().enumerate().skip(col + 1) {
            let v = mrow[col].re().abs();
            if v > best {
                best = v;
                piv = row;
            }
        }
        if !(best > 0.0 && best.is_finite()) {
            return None;
        }
        m.swap(col, piv);
        r.swap(col, piv);
        let inv = T::cst(1.0) / m[col][col];
        for row in col + 1..4 {
            let factor = m[row][col] * inv;
            for k in col..4 {
                m[row][k] = m[row][k] - factor * m[col][k];
            }
            r[row] = r[row] - factor * r[col];
        }
    }
    let mut x = zero4::<T>();
    for row in (0..4).rev() {
        let mut acc = r[row];
        for k in row + 1..4 {
            acc = acc - m[row][k] * x[k];
        }
        x[row] = acc / m[row][row];
    }
    Some(x)
}

/// The antisymmetric tensor with components `j = (A^{23}, A^{31}, A^{12})` (rotations, so31's
/// `J1..J3` order) and `k = (A^{01}, A^{02}, A^{03})` (boosts, `K1..K3`).
#[inline(always)]
pub fn antisym<T: Real>(j: &[T; 3], k: &[T; 3]) -> M4<T> {
    let z = T::cst(0.0);
    [
        [z, k[0], k[1], k[2]],
        [-k[0], z, j[2], -j[1]],
        [-k[1], -j[2], z, j[0]],
        [-k[2], j[1], -j[0], z],
    ]
}

/// The components `(j, k)` of an antisymmetric tensor, inverse of [`antisym`] (reads the upper
/// triangle).
#[inline(always)]
pub fn antisym_parts<T: Real>(a: &M4<T>) -> ([T; 3], [T; 3]) {
    ([a[2][3], a[3][1], a[1][2]], [a[0][1], a[0][2], a[0][3]])
}

/// `eps^{0123} = +1`, antisymmetric in all indices.
pub fn levi_civita(i: usize, j: usize, k: usize, l: usize) -> f64 {
    let p = [i, j, k, l];
    for a in 0..4 {
        for b in a + 1..4 {
            if p[a] == p[b] {
                return 0.0;
            }
        }
    }
    let mut sign = 1.0;
    let mut q = p;
    for a in 0..4 {
        while q[a] != a {
            let t = q[a];
            q.swap(a, t);
            sign = -sign;
        }
    }
    sign
}

/// The spin 4-vector `W^mu = 1/2 eps^{mu nu a b} u_nu S_{ab}` of a spin tensor `S^{ab}` with
/// respect to the unit timelike `u`: in the rest frame of `u` with `S^{ij} = eps_ijk s_k` it is
/// `(0, s)`. (The seed's Pauli–Lubanski vector `1/(2m) eps S p` is `M/m` times this for
/// `p = M u`.)
pub fn spin_vector<T: Real>(u: &V4<T>, s: &M4<T>) -> V4<T> {
    let ul = lower(u);
    let mut sl = *s;
    for (a, row) in sl.iter_mut().enumerate() {
        for (b, x) in row.iter_mut().enumerate() {
            *x = x.scale(ETA[a] * ETA[b]);
        }
    }
    let mut w = zero4::<T>();
    for (mu, wm) in w.iter_mut().enumerate() {
        let mut acc = T::cst(0.0);
        for (nu, &un) in ul.iter().enumerate() {
            for a in 0..4 {
                for b in a + 1..4 {
                    let e = levi_civita(mu, nu, a, b);
                    if e != 0.0 {
                        // The a < b and b < a terms are equal: the 1/2 cancels.
                        acc = acc + (un * sl[a][b]).scale(e);
                    }
                }
            }
        }
        *wm = acc;
    }
    w
}

/// The spin tensor `S^{ab} = eps^{ab mu nu} W_mu u_nu` of a spin 4-vector `W` orthogonal to the
/// unit timelike `u`; inverse of [`spin_vector`].
pub fn spin_tensor<T: Real>(u: &V4<T>, w: &V4<T>) -> M4<T> {
    let (ul, wl) = (lower(u), lower(w));
    let mut s = zero44::<T>();
    for a in 0..4 {
        for b in 0..4 {
            let mut acc = T::cst(0.0);
            for mu in 0..4 {
                for nu in 0..4 {
                    let e = levi_civita(a, b, mu, nu);
                    if e != 0.0 {
                        acc = acc + (wl[mu] * ul[nu]).scale(e);
                    }
                }
            }
            s[a][b] = acc;
        }
    }
    s
}

/// The rest-frame spin: `W` boosted (without rotation) to the rest frame of `u`,
/// `s = W_vec - W^0 u_vec / (1 + u^0)`.
pub fn rest_frame_spin<T: Real>(u: &V4<T>, w: &V4<T>) -> [T; 3] {
    let k = w[0] / (T::cst(1.0) + u[0]);
    [w[1] - k * u[1], w[2] - k * u[2], w[3] - k * u[3]]
}

/// `u^0 = sqrt(1 + |u_vec|^2)` and the 4-velocity of spatial part `u_vec = gamma beta`.
pub fn four_velocity(proper_velocity: &Vector3<f64>) -> Vector4<f64> {
    let g = (1.0 + proper_velocity.norm_squared()).sqrt();
    Vector4::new(
        g,
        proper_velocity[0],
        proper_velocity[1],
        proper_velocity[2],
    )
}

/// The pure boost taking `e_0` to the unit timelike `u` (as a mixed tensor `Lambda^mu_nu`):
/// `[[g, u^T], [u, I + u u^T / (1 + g)]]`.
pub fn boost_to(u: &Vector4<f64>) -> Matrix4<f64> {
    let g = u[0];
    let mut b = Matrix4::identity();
    b[(0, 0)] = g;
    for i in 0..3 {
        b[(0, i + 1)] = u[i + 1];
        b[(i + 1, 0)] = u[i + 1];
        for j in 0..3 {
            b[(i + 1, j + 1)] += u[i + 1] * u[j + 1] / (1.0 + g);
        }
    }
    b
}

/// A nalgebra matrix as an array of constants.
pub fn from_matrix<T: Real>(m: &Matrix4<f64>) -> M4<T> {
    std::array::from_fn(|r| std::array::from_fn(|c| T::cst(m[(r, c)])))
}

/// The value parts of an array as a nalgebra matrix.
pub fn to_matrix<T: Real>(m: &M4<T>) -> Matrix4<f64> {
    Matrix4::from_fn(|r, c| m[r][c].re())
}

/// A nalgebra vector as an array of constants.
pub fn from_vector<T: Real>(v: &Vector4<f64>) -> V4<T> {
    std::array::from_fn(|i| T::cst(v[i]))
}

/// The value parts of an array as a nalgebra vector.
pub fn to_vector<T: Real>(v: &V4<T>) -> Vector4<f64> {
    Vector4::new(v[0].re(), v[1].re(), v[2].re(), v[3].re())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn levi_civita_signs() {
        assert_eq!(levi_civita(0, 1, 2, 3), 1.0);
        assert_eq!(levi_civita(1, 0, 2, 3), -1.0);
        assert_eq!(levi_civita(1, 2, 3, 0), -1.0);
        assert_eq!(levi_civita(3, 2, 1, 0), 1.0);
        assert_eq!(levi_civita(0, 0, 2, 3), 0.0);
    }

    #[test]
    fn spin_vector_and_tensor_are_inverse_and_rest_frame_is_s() {
        // Rest frame: S^{ij} = eps_ijk s_k  <->  W = (0, s).
        let s = [0.3, -0.5, 0.8];
        let rest = antisym::<f64>(&s, &[0.0; 3]);
        let e0 = [1.0, 0.0, 0.0, 0.0];
        let w = spin_vector(&e0, &rest);
        assert_eq!(w, [0.0, 0.3, -0.5, 0.8]);
        assert_eq!(rest[1][2], 0.8, "S^12 = s_3");
        // Boosted: the maps stay inverse and the rest-frame spin is recovered.
        let u = four_velocity(&Vector3::new(0.7, -1.2, 0.4));
        let b = boost_to(&u);
        let sb = b * to_matrix(&rest) * b.transpose();
        let ua = from_vector::<f64>(&u);
        let wb = spin_vector(&ua, &from_matrix(&sb));
        let back = spin_tensor(&ua, &wb);
        assert!((to_matrix(&back) - sb).norm() < 1e-13);
        let sr = rest_frame_spin(&ua, &wb);
        for i in 0..3 {
            assert!((sr[i] - s[i]).abs() < 1e-13);
        }
        assert!(mdot(&wb, &ua).abs() < 1e-13);
    }
}
