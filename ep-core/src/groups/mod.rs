//! Matrix Lie groups for reconstructing the group motion `dg/dt = g xi` from a reduced run.
//!
//! - [`so3`]: rotations; hat/vee, Rodrigues' exponential, the Cayley transform, the logarithm.
//! - [`se3`]: rigid motions as 4x4 affine matrices; closed-form exponential.
//! - [`lorentz`] and [`poincare`]: so(3,1) and the Poincaré group (5x5 affine matrices) in
//!   docs/ARCHITECTURE.md's basis.
//! - [`expm()`], [`cayley`], [`solve`], [`norm1`]: the general matrix exponential (scaling and
//!   squaring with Padé approximants), the general Cayley transform, a small stack-only linear
//!   solve and the 1-norm, for any square `SMatrix` (file `groups/matrix.rs`).
//!
//! Elements of an algebra are handled as matrices `sum_i xi^i E_i` in the group's defining
//! representation, so brackets are commutators ([`commutator`]) and no structure constants are
//! needed here.

pub mod lorentz;
pub mod poincare;
pub mod se3;
pub mod so3;

mod matrix;

pub use matrix::{cayley, expm, norm1, solve};

use nalgebra::SMatrix;

/// The commutator `[a, b] = a b - b a`, the bracket of a matrix Lie algebra.
pub fn commutator<const D: usize>(
    a: &SMatrix<f64, D, D>,
    b: &SMatrix<f64, D, D>,
) -> SMatrix<f64, D, D> {
    a * b - b * a
}

/// `sum_i xi^i basis_i`: the matrix of an algebra element given its coordinates in a basis.
pub fn combine<const K: usize, const D: usize>(
    basis: &[SMatrix<f64, D, D>; K],
    xi: &nalgebra::SVector<f64, K>,
) -> SMatrix<f64, D, D> {
    let mut m = SMatrix::<f64, D, D>::zeros();
    for (e, c) in basis.iter().zip(xi.iter()) {
        m += e * *c;
    }
    m
}
