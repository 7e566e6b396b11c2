//! The scalars the relativistic right-hand sides are written over: `f64` for values, and
//! [`Dual<K>`] (forward-mode automatic differentiation with `K` partial derivatives) for exact
//! Jacobians and exact time derivatives of observables.
//!
//! The closure of the charged particle's velocity is a 4x4 linear solve inside the right-hand
//! side, so a Jacobian by hand would be long and fragile; writing the right-hand side once,
//! generically, and evaluating it on dual numbers gives the exact Jacobian (to round-off) from
//! the same code that gives the values.

use std::ops::{Add, Div, Mul, Neg, Sub};

use ep_core::nalgebra::{SMatrix, SVector};

/// A real scalar: `f64`, or a dual number carrying derivatives.
pub trait Real:
    Copy
    + Add<Output = Self>
    + Sub<Output = Self>
    + Mul<Output = Self>
    + Div<Output = Self>
    + Neg<Output = Self>
{
    /// Whether the type carries derivatives (so that field Hessians are worth evaluating).
    const IS_DUAL: bool;
    /// A constant (zero derivative).
    fn cst(x: f64) -> Self;
    /// The value part.
    fn re(self) -> f64;
    /// Square root.
    fn sqrt(self) -> Self;
    /// `atan2(self, x)`, the angle of the point `(x, self)`.
    fn atan2(self, x: Self) -> Self;
    /// Multiplication by a plain number.
    fn scale(self, k: f64) -> Self;
    /// The derivative part alone, `self - re(self)`: the increment a field value picks up to
    /// first order when evaluated at a dual position.
    fn infinitesimal(self) -> Self {
        self - Self::cst(self.re())
    }
}

impl Real for f64 {
    const IS_DUAL: bool = false;
    #[inline(always)]
    fn cst(x: f64) -> Self {
        x
    }
    #[inline(always)]
    fn re(self) -> f64 {
        self
    }
    #[inline(always)]
    fn sqrt(self) -> Self {
        f64::sqrt(self)
    }
    #[inline(always)]
    fn atan2(self, x: Self) -> Self {
        f64::atan2(self, x)
    }
    #[inline(always)]
    fn scale(self, k: f64) -> Self {
        self * k
    }
    #[inline(always)]
    fn infinitesimal(self) -> Self {
        0.0
    }
}

/// A dual number `re + sum_k du_k eps_k` with `eps_j eps_k = 0`: arithmetic on it propagates
/// exact first derivatives with respect to `K` seeded directions.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Dual<const K: usize> {
    /// The value.
    pub re: f64,
    /// The derivatives.
    pub du: [f64; K],
}

impl<const K: usize> Dual<K> {
    /// The `k`-th seeded variable with value `re` (derivative 1 in direction `k`).
    pub fn variable(re: f64, k: usize) -> Self {
        let mut du = [0.0; K];
        du[k] = 1.0;
        Dual { re, du }
    }

    /// A value with the given derivatives.
    pub fn new(re: f64, du: [f64; K]) -> Self {
        Dual { re, du }
    }

    #[inline(always)]
    fn map_du(self, k: f64) -> [f64; K] {
        let mut du = self.du;
        for d in du.iter_mut() {
            *d *= k;
        }
        du
    }
}

impl<const K: usize> Add for Dual<K> {
    type Output = Self;
    #[inline(always)]
    fn add(self, o: Self) -> Self {
        let mut du = self.du;
        for (d, e) in du.iter_mut().zip(o.du) {
            *d += e;
        }
        Dual {
            re: self.re + o.re,
            du,
        }
    }
}

impl<const K: usize> Sub for Dual<K> {
    type Output = Self;
    #[inline(always)]
    fn sub(self, o: Self) -> Self {
        let mut du = self.du;
        for (d, e) in du.iter_mut().zip(o.du) {
            *d -= e;
        }
        Dual {
            re: self.re - o.re,
            du,
        }
    }
}

impl<const K: usize> Mul for Dual<K> {
    type Output = Self;
    #[inline(always)]
    fn mul(self, o: Self) -> Self {
        let mut du = [0.0; K];
        for (k, d) in du.iter_mut().enumerate() {
            *d = self.du[k] * o.re + self.re * o.du[k];
        }
        Dual {
            re: self.re * o.re,
            du,
        }
    }
}

impl<const K: usize> Div for Dual<K> {
    type Output = Self;
    #[inline(always)]
    fn div(self, o: Self) -> Self {
        let q = self.re / o.re;
        let mut du = [0.0; K];
        for (k, d) in du.iter_mut().enumerate() {
            *d = (self.du[k] - q * o.du[k]) / o.re;
        }
        Dual { re: q, du }
    }
}

impl<const K: usize> Neg for Dual<K> {
    type Output = Self;
    #[inline(always)]
    fn neg(self) -> Self {
        Dual {
            re: -self.re,
            du: self.map_du(-1.0),
        }
    }
}

impl<const K: usize> Real for Dual<K> {
    const IS_DUAL: bool = true;
    #[inline(always)]
    fn cst(x: f64) -> Self {
        Dual {
            re: x,
            du: [0.0; K],
        }
    }
    #[inline(always)]
    fn re(self) -> f64 {
        self.re
    }
    #[inline(always)]
    fn sqrt(self) -> Self {
        let r = self.re.sqrt();
        Dual {
            re: r,
            du: self.map_du(0.5 / r),
        }
    }
    #[inline(always)]
    fn atan2(self, x: Self) -> Self {
        let (yr, xr) = (self.re, x.re);
        let r2 = xr * xr + yr * yr;
        let mut du = [0.0; K];
        for (k, d) in du.iter_mut().enumerate() {
            *d = (xr * self.du[k] - yr * x.du[k]) / r2;
        }
        Dual {
            re: yr.atan2(xr),
            du,
        }
    }
    #[inline(always)]
    fn scale(self, k: f64) -> Self {
        Dual {
            re: self.re * k,
            du: self.map_du(k),
        }
    }
}

/// The exact Jacobian `df/dx` at `x` of a map written generically over [`Real`].
pub fn jacobian<const N: usize>(
    x: &SVector<f64, N>,
    f: impl Fn(&[Dual<N>; N]) -> [Dual<N>; N],
) -> SMatrix<f64, N, N> {
    let xd: [Dual<N>; N] = std::array::from_fn(|k| Dual::variable(x[k], k));
    let out = f(&xd);
    SMatrix::<f64, N, N>::from_fn(|r, c| out[r].du[c])
}

/// The value of a scalar function `g` at `x` and its directional derivative along `v`.
pub fn directional<const N: usize>(
    x: &SVector<f64, N>,
    v: &SVector<f64, N>,
    g: impl Fn(&[Dual<1>; N]) -> Dual<1>,
) -> (f64, f64) {
    let xd: [Dual<1>; N] = std::array::from_fn(|k| Dual::new(x[k], [v[k]]));
    let out = g(&xd);
    (out.re, out.du[0])
}

/// An `f64` vector as an array of the scalar type (constants).
pub fn constant<T: Real, const N: usize>(x: &SVector<f64, N>) -> [T; N] {
    std::array::from_fn(|k| T::cst(x[k]))
}

/// The value parts of an array as an `SVector`.
pub fn values<T: Real, const N: usize>(x: &[T; N]) -> SVector<f64, N> {
    SVector::<f64, N>::from_fn(|k, _| x[k].re())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn dual_arithmetic_matches_calculus() {
        // f(x, y) = x y / (x - y) + sqrt(x) + atan2(y, x) at (2, 0.5).
        let f = |v: &[Dual<2>; 2]| {
            let (x, y) = (v[0], v[1]);
            [x * y / (x - y) + x.sqrt() + y.atan2(x), -x.scale(3.0)]
        };
        let j = jacobian(&SVector::<f64, 2>::new(2.0, 0.5), f);
        let (x, y) = (2.0f64, 0.5f64);
        let d = x - y;
        let fx = (y * d - x * y) / (d * d) + 0.5 / x.sqrt() - y / (x * x + y * y);
        let fy = (x * d + x * y) / (d * d) + x / (x * x + y * y);
        assert!((j[(0, 0)] - fx).abs() < 1e-14);
        assert!((j[(0, 1)] - fy).abs() < 1e-14);
        assert_eq!(j[(1, 0)], -3.0);
        assert_eq!(j[(1, 1)], 0.0);
    }
}
