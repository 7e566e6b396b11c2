//! The seed's particle derived by the macro ([`SeedParticleRing`]) in the layout the ring's
//! tracker needs.
//!
//! The derived state is the group element `g = [Lambda z; 0 1]` row by row
//! ([`seed_particle`](crate::relativistic::seed_particle)), so a spatial vector (a column of `Lambda`, or `z`)
//! sits at stride 5. The turning frame ([`super::rotating`]) rotates contiguous 3-vectors;
//! rotating the lab frame acts on `g` from the left, turning the spatial part of each column.
//! [`SeedColumns`] stores `g` column by column instead, `(Lambda e0, Lambda e1, Lambda e2,
//! Lambda e3, z)` with four entries each, so each column's spatial part is contiguous. It is a
//! permutation of the state: the flow and its exact Jacobian are the derived ones, permuted.

use ep_core::nalgebra::{SMatrix, SVector};
use ep_core::{Error, VectorField};

use super::seed_particle::SeedParticleRing;
use crate::relativistic::observe::SpinObservables;
use crate::relativistic::real::Real;
use crate::relativistic::seed_particle::{SeedFlow, group_state_of_spacetime};
use crate::relativistic::tensor::V4;

use super::rotating::SpatialVectors;

/// The row-major index (`5 row + column`) of column-major index `4 column + row`.
fn row_major(column_major: usize) -> usize {
    5 * (column_major % 4) + column_major / 4
}

/// The generated seed particle in the ring with its state stored column by column,
/// `(Lambda e0, Lambda e1, Lambda e2, Lambda e3, z)`, so that each spatial vector is contiguous
/// for the turning frame; the flow and its exact Jacobian are the generated ones, permuted.
pub struct SeedColumns<'a> {
    flow: SeedFlow<'a, SeedParticleRing>,
}

impl<'a> SeedColumns<'a> {
    /// The flow of `particle`.
    pub fn new(particle: &'a SeedParticleRing) -> Result<Self, Error> {
        Ok(SeedColumns {
            flow: SeedFlow::new(particle)?,
        })
    }

    /// The column-major state of the hand model's spacetime state `(z, p, S / lambda)`
    /// ([`group_state_of_spacetime`], whose errors it returns).
    pub fn state_of_spacetime(&self, x: &SVector<f64, 14>) -> Result<SVector<f64, 20>, Error> {
        Ok(to_columns(&group_state_of_spacetime(x)?))
    }
}

/// The row-major group state `x` stored column by column.
pub fn to_columns(x: &SVector<f64, 20>) -> SVector<f64, 20> {
    SVector::from_fn(|j, _| x[row_major(j)])
}

/// The column-major state `y` stored row by row (the inverse of [`to_columns`]).
pub fn to_rows(y: &SVector<f64, 20>) -> SVector<f64, 20> {
    let mut x = SVector::zeros();
    for j in 0..20 {
        x[row_major(j)] = y[j];
    }
    x
}

impl VectorField<20> for SeedColumns<'_> {
    fn derivative(&self, t: f64, y: &SVector<f64, 20>) -> SVector<f64, 20> {
        to_columns(&self.flow.derivative(t, &to_rows(y)))
    }

    fn exact_jacobian(&self, t: f64, y: &SVector<f64, 20>) -> Option<SMatrix<f64, 20, 20>> {
        let j = self.flow.exact_jacobian(t, &to_rows(y))?;
        Some(SMatrix::from_fn(|a, b| j[(row_major(a), row_major(b))]))
    }
}

impl SpinObservables<20> for SeedColumns<'_> {
    /// `z^0`, the time entry of the last column.
    fn lab_time_index(&self) -> usize {
        16
    }

    /// `Lambda e0`.
    fn four_velocity<T: Real>(&self, y: &[T; 20]) -> V4<T> {
        std::array::from_fn(|r| y[r])
    }

    /// `Lambda e3`, the body spin axis.
    fn spin_vector<T: Real>(&self, y: &[T; 20]) -> V4<T> {
        std::array::from_fn(|r| y[12 + r])
    }
}

impl SpatialVectors for SeedColumns<'_> {
    /// `z^1..z^3` first (the tracker reads the sense of revolution from the first two), then
    /// the spatial parts of `Lambda e0 .. Lambda e3`.
    const STARTS: &'static [usize] = &[17, 1, 5, 9, 13];
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_column_layout_is_a_permutation_and_its_inverse() {
        let x = SVector::<f64, 20>::from_fn(|i, _| i as f64);
        let y = to_columns(&x);
        // Column 4 is z: z^0 is row-major entry 4, z^3 entry 19.
        assert_eq!((y[16], y[19]), (4.0, 19.0));
        // Column 1 (Lambda e1): Lambda^0_1 .. Lambda^3_1 at row-major 1, 6, 11, 16.
        assert_eq!([y[4], y[5], y[6], y[7]], [1.0, 6.0, 11.0, 16.0]);
        assert_eq!(to_rows(&y), x);
    }
}
