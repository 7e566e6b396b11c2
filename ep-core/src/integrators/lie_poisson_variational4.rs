//! The fourth-order variational Lie–Poisson method ([`Method::LiePoissonVariational4`]): the
//! symmetric triple jump of the order-2 step of
//! [`lie_poisson_variational`](super::lie_poisson_variational),
//!
//! ```text
//! Phi_h = S_{g1 h} ∘ S_{g2 h} ∘ S_{g1 h},   g1 = 1 / (2 - 2^{1/3}),   g2 = 1 - 2 g1
//! ```
//!
//! (Creutz, Gocksch, Phys. Rev. Lett. 63 (1989); Suzuki, Phys. Lett. A 146 (1990); Yoshida,
//! Phys. Lett. A 150 (1990); Hairer, Lubich, Wanner, "Geometric Numerical Integration", II.4).
//! A composition of Poisson maps on the coadjoint orbit is one, and a symmetric composition of a
//! symmetric method of order 2 with these weights is of order 4: the Casimirs stay at round-off
//! and the energy error bounded, at three implicit steps per step (the middle one backwards,
//! `g2 = -1.70..`).
//!
//! [`Method::LiePoissonVariational4`]: crate::Method::LiePoissonVariational4

use super::FixedStepper;
use super::lie_poisson_variational::LiePoissonVariational;
use super::newton::NewtonSettings;
use crate::dim::{DefaultAllocator, Dim, DimAlloc, OVector, VectorFieldOf};
use crate::{Error, Stats};

/// `2^{1/3}`, to 17 digits.
const CUBE_ROOT_OF_TWO: f64 = 1.259_921_049_894_873_2;
/// The outer weights of the triple jump.
const G1: f64 = 1.0 / (2.0 - CUBE_ROOT_OF_TWO);
/// The middle weight, `1 - 2 g1`.
const G2: f64 = 1.0 - 2.0 * G1;

/// The triple jump of the order-2 stepper.
pub(crate) struct LiePoissonVariational4<D: Dim>
where
    DefaultAllocator: DimAlloc<D>,
{
    inner: LiePoissonVariational<D>,
}

impl<D: Dim> LiePoissonVariational4<D>
where
    DefaultAllocator: DimAlloc<D>,
{
    /// The stepper for `field` (the refusals of the order-2 method, naming this one).
    pub(crate) fn for_field<F: VectorFieldOf<D> + ?Sized>(
        field: &F,
        t0: f64,
        x0: &OVector<f64, D>,
        newton: NewtonSettings,
    ) -> Result<Self, Error> {
        Ok(LiePoissonVariational4 {
            inner: LiePoissonVariational::for_field(
                "lie-poisson-variational4",
                field,
                t0,
                x0,
                newton,
            )?,
        })
    }
}

impl<D: Dim> FixedStepper<D> for LiePoissonVariational4<D>
where
    DefaultAllocator: DimAlloc<D>,
{
    fn step<F: VectorFieldOf<D> + ?Sized>(
        &mut self,
        field: &F,
        t: f64,
        h: f64,
        x: &OVector<f64, D>,
        step: usize,
        stats: &mut Stats,
        increment: &mut OVector<f64, D>,
    ) -> Result<(), Error> {
        let mut y = x.clone();
        let mut s = t;
        for g in [G1, G2, G1] {
            y = self.inner.advance(field, s, g * h, &y, step, stats)?;
            s += g * h;
        }
        *increment = y - x;
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The weights sum to one and cancel the third-order term: `2 g1^3 + g2^3 = 0`.
    #[test]
    fn triple_jump_weights() {
        assert!((CUBE_ROOT_OF_TWO.powi(3) - 2.0).abs() < 1e-15);
        assert!((2.0 * G1 + G2 - 1.0).abs() < 1e-15);
        assert!((2.0 * G1.powi(3) + G2.powi(3)).abs() < 1e-14);
    }
}
