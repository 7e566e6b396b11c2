//! LU factorization with partial pivoting of small static matrices, real or complex.
//!
//! The implicit methods factor one `N x N` Newton matrix per eigenvalue class per step and then
//! solve with it once per Newton iteration. A hand-written static LU keeps that free of heap
//! allocation, works identically for `f64` and `Complex<f64>` (the complex-conjugate eigenvalue
//! pair of the Gauss matrices), and reports a singular matrix as an error instead of producing
//! infinities.

use std::ops::{Add, Div, Mul, Neg, Sub};

use nalgebra::{Complex, Scalar};

use crate::dim::{DefaultAllocator, Dim, DimAlloc, OMatrix, OVector, U1};

/// The scalars the LU works over: `f64` and `Complex<f64>`.
pub(crate) trait LuScalar:
    Scalar
    + Copy
    + Add<Output = Self>
    + Sub<Output = Self>
    + Mul<Output = Self>
    + Div<Output = Self>
    + Neg<Output = Self>
{
    const ONE: Self;
    /// The size used to choose pivots (`|re| + |im|` for complex numbers; cheap and adequate).
    fn pivot_size(self) -> f64;
}

impl LuScalar for f64 {
    const ONE: Self = 1.0;
    #[inline(always)]
    fn pivot_size(self) -> f64 {
        self.abs()
    }
}

impl LuScalar for Complex<f64> {
    const ONE: Self = Complex::new(1.0, 0.0);
    #[inline(always)]
    fn pivot_size(self) -> f64 {
        self.re.abs() + self.im.abs()
    }
}

/// `P A = L U`, stored compactly: `L` (unit diagonal) below, `U` on and above the diagonal.
/// The diagonal of `U` is stored inverted, so solves multiply instead of divide.
#[derive(Debug, Clone)]
pub(crate) struct Lu<T: LuScalar, D: Dim>
where
    DefaultAllocator: DimAlloc<D>,
{
    lu: OMatrix<T, D, D>,
    perm: OVector<usize, D>,
}

impl<T: LuScalar, D: Dim> Lu<T, D>
where
    DefaultAllocator: DimAlloc<D>,
{
    /// Storage for a factorization, to be filled by [`Lu::refactor`]. Steppers keep one per
    /// Newton matrix and refactor it in place every step, so no matrix is moved around.
    pub(crate) fn empty(d: D) -> Self {
        Lu {
            lu: OMatrix::<T, D, D>::from_element_generic(d, d, T::ONE),
            perm: OVector::<usize, D>::from_fn_generic(d, U1, |i, _| i),
        }
    }

    /// Factor `a`; `None` if a pivot is zero or not finite (singular or non-finite matrix).
    #[cfg(test)]
    pub(crate) fn factor(a: OMatrix<T, D, D>) -> Option<Self> {
        let mut lu = Self::empty(a.shape_generic().0);
        lu.refactor(|i, j| a[(i, j)]).then_some(lu)
    }

    /// Factor the matrix with entries `entry(i, j)` in place; `false` if a pivot is zero or not
    /// finite (singular or non-finite matrix), in which case the storage must not be used.
    #[inline]
    pub(crate) fn refactor(&mut self, entry: impl Fn(usize, usize) -> T) -> bool {
        let n = self.lu.nrows();
        let a = &mut self.lu;
        for j in 0..n {
            for i in 0..n {
                a[(i, j)] = entry(i, j);
            }
        }
        for (i, p) in self.perm.iter_mut().enumerate() {
            *p = i;
        }
        for k in 0..n {
            // Pivot: the largest entry of column k on or below the diagonal.
            let mut p = k;
            let mut best = a[(k, k)].pivot_size();
            for i in k + 1..n {
                let s = a[(i, k)].pivot_size();
                if s > best {
                    best = s;
                    p = i;
                }
            }
            if !(best > 0.0 && best.is_finite()) {
                return false;
            }
            if p != k {
                a.swap_rows(p, k);
                self.perm.swap_rows(p, k);
            }
            let inv = T::ONE / a[(k, k)];
            a[(k, k)] = inv;
            for i in k + 1..n {
                a[(i, k)] = a[(i, k)] * inv;
            }
            // Rank-one update of the trailing block, column by column (column-major storage).
            for j in k + 1..n {
                let u = a[(k, j)];
                for i in k + 1..n {
                    let l = a[(i, k)];
                    a[(i, j)] = a[(i, j)] - l * u;
                }
            }
        }
        true
    }

    /// Solve `A x = b`.
    #[cfg(test)]
    pub(crate) fn solve(&self, b: &OVector<T, D>) -> OVector<T, D> {
        let mut x = b.clone();
        self.solve_into(b, &mut x);
        x
    }

    /// Solve `A x = b` into `x` (a buffer of the same size; no allocation).
    #[inline(always)]
    pub(crate) fn solve_into(&self, b: &OVector<T, D>, x: &mut OVector<T, D>) {
        let n = self.lu.nrows();
        for i in 0..n {
            x[i] = b[self.perm[i]];
        }
        // Forward substitution with the unit lower triangle, column-oriented.
        for j in 0..n {
            let xj = x[j];
            for i in j + 1..n {
                x[i] = x[i] - self.lu[(i, j)] * xj;
            }
        }
        // Back substitution with the upper triangle (inverted diagonal), column-oriented.
        for j in (0..n).rev() {
            let xj = x[j] * self.lu[(j, j)];
            x[j] = xj;
            for i in 0..j {
                x[i] = x[i] - self.lu[(i, j)] * xj;
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::{SMatrix, SVector};

    #[test]
    fn real_solve_matches_inverse() {
        let a = SMatrix::<f64, 4, 4>::new(
            0.0, 2.0, 1.0, -1.0, //
            3.0, 1.0, 0.5, 2.0, //
            1.0, -1.0, 4.0, 0.0, //
            2.0, 0.0, 1.0, 5.0,
        );
        let b = SVector::<f64, 4>::new(1.0, -2.0, 0.5, 3.0);
        let x = Lu::factor(a).unwrap().solve(&b);
        assert!((a * x - b).amax() < 1e-14);
    }

    #[test]
    fn complex_solve() {
        let c = |re, im| Complex::new(re, im);
        let a = SMatrix::<Complex<f64>, 2, 2>::new(
            c(1.0, 2.0),
            c(0.0, -1.0),
            c(3.0, 0.5),
            c(-2.0, 1.0),
        );
        let b = SVector::<Complex<f64>, 2>::new(c(1.0, 0.0), c(0.0, 1.0));
        let x = Lu::factor(a).unwrap().solve(&b);
        let r = a * x - b;
        assert!(r.iter().all(|z| z.norm() < 1e-14));
    }

    #[test]
    fn singular_and_non_finite_are_none() {
        let a = SMatrix::<f64, 2, 2>::new(1.0, 2.0, 2.0, 4.0);
        assert!(Lu::factor(a).is_none());
        let a = SMatrix::<f64, 2, 2>::new(f64::NAN, 0.0, 0.0, 1.0);
        assert!(Lu::factor(a).is_none());
    }
}
