//! The finiteness check run after every step of every method (a leaf: it depends on nothing
//! else in the crate).

use nalgebra::{Dim, Matrix, RawStorage};

/// Whether every component is finite. Branch-free: `v * 0` is ±0 for a finite `v` and NaN for
/// an infinite or NaN one, so the sum is 0 exactly when all are finite. This runs after every
/// step of every method, so it is written to vectorize rather than exit early.
#[inline]
pub(crate) fn all_finite<R: Dim, C: Dim, S: RawStorage<f64, R, C>>(
    x: &Matrix<f64, R, C, S>,
) -> bool {
    let mut acc = 0.0;
    for v in x.iter() {
        acc += v * 0.0;
    }
    acc == 0.0
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::SVector;

    #[test]
    fn finiteness() {
        assert!(all_finite(&SVector::<f64, 3>::new(1.0, -1e308, 0.0)));
        for bad in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
            assert!(!all_finite(&SVector::<f64, 3>::new(1.0, bad, 0.0)));
        }
    }
}
