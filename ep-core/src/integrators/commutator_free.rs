//! Lie-group methods by products of exponentials, with no commutators: the fourth-order
//! commutator-free method of Celledoni, Marthinsen and Owren ([`Method::Cfree4`]) and the
//! third-order method of Crouch and Grossman ([`Method::CrouchGrossman3`]), both on the
//! coadjoint orbit (or on `R^m × G` for a system with its group element), moving the state by
//! the actions of [`LieMode`].
//!
//! A stage state is a product of exponentials of combinations of the earlier rates
//! `F_j = h z(t + c_j h, Y_j)`, applied to `x_n` one after the other, first the first:
//! `Y_i = exp(sum_j alpha_{iL j} F_j) ··· exp(sum_j alpha_{i1 j} F_j) · x_n` for the orbit's
//! left action (`g_n exp(..) ··· exp(..)` for a group element, which moves on the right), and
//! the update is another such product. With no `dexp^{-1}` the methods need no bracket at all,
//! only exponentials, and every stage stays on the orbit.
//!
//! - CF4 (Celledoni, Marthinsen, Owren, "Commutator-free Lie group methods", Future Gener.
//!   Comput. Syst. 19 (2003)), built on the classical RK4:
//!   `Y2 = exp(F1/2) x`, `Y3 = exp(F2/2) x`, `Y4 = exp(F3 - F1/2) exp(F1/2) x`,
//!   `x_{n+1} = exp(-F1/12 + F2/6 + F3/6 + F4/4) exp(F1/4 + F2/6 + F3/6 - F4/12) x`:
//!   four evaluations, five exponentials (two of them full ones) per step.
//! - Crouch–Grossman of order 3 (Crouch, Grossman, "Numerical integration of ordinary
//!   differential equations on manifolds", J. Nonlinear Sci. 3 (1993); Owren, Marthinsen,
//!   "Runge–Kutta methods adapted to manifolds and based on rigid frames", BIT 39 (1999)):
//!   every exponential holds one rate, `c = (0, 3/4, 17/24)`, `a21 = 3/4`,
//!   `a31 = 119/216`, `a32 = 17/108`, `b = (13/51, -2/3, 24/17)`; three evaluations, six
//!   exponentials per step.
//!
//! The momenta and advected quantities of a state with its group element move by the sums of
//! the weights, which are the underlying classical Runge–Kutta method (RK4, and a third-order
//! tableau for Crouch–Grossman).
//!
//! [`Method::Cfree4`]: crate::Method::Cfree4
//! [`Method::CrouchGrossman3`]: crate::Method::CrouchGrossman3

use super::FixedStepper;
use super::lie_mode::{Increment, LieMode};
use crate::dim::{DefaultAllocator, Dim, DimAlloc, OVector, VectorFieldOf, dim_of};
use crate::{Error, Stats};

/// A product-of-exponentials method with `S` stages: the nodes, each stage's exponentials (the
/// weights of `F_1..F_S` in each, applied first to last) and the update's.
#[derive(Debug)]
pub(crate) struct Scheme<const S: usize> {
    name: &'static str,
    c: [f64; S],
    stages: [&'static [[f64; S]]; S],
    update: &'static [[f64; S]],
}

/// CF4 of Celledoni, Marthinsen and Owren.
pub(crate) static CFREE4: Scheme<4> = Scheme {
    name: "cfree4",
    c: [0.0, 0.5, 0.5, 1.0],
    stages: [
        &[],
        &[[0.5, 0.0, 0.0, 0.0]],
        &[[0.0, 0.5, 0.0, 0.0]],
        &[[0.5, 0.0, 0.0, 0.0], [-0.5, 0.0, 1.0, 0.0]],
    ],
    update: &[
        [0.25, 1.0 / 6.0, 1.0 / 6.0, -1.0 / 12.0],
        [-1.0 / 12.0, 1.0 / 6.0, 1.0 / 6.0, 0.25],
    ],
};

/// Crouch and Grossman's method of order 3.
pub(crate) static CROUCH_GROSSMAN3: Scheme<3> = Scheme {
    name: "crouch-grossman3",
    c: [0.0, 0.75, 17.0 / 24.0],
    stages: [
        &[],
        &[[0.75, 0.0, 0.0]],
        &[[119.0 / 216.0, 0.0, 0.0], [0.0, 17.0 / 108.0, 0.0]],
    ],
    update: &[
        [13.0 / 51.0, 0.0, 0.0],
        [0.0, -2.0 / 3.0, 0.0],
        [0.0, 0.0, 24.0 / 17.0],
    ],
};

/// The stepper of a [`Scheme`] with its run's algebra.
pub(crate) struct ProductOfExponentials<D: Dim, const S: usize>
where
    DefaultAllocator: DimAlloc<D>,
{
    scheme: &'static Scheme<S>,
    mode: LieMode<D>,
}

impl<D: Dim, const S: usize> ProductOfExponentials<D, S>
where
    DefaultAllocator: DimAlloc<D>,
{
    /// The stepper for `field`, or [`Error::InvalidSetting`] (`method`) when the field does not
    /// describe its algebra (see [`LieMode::for_field`]).
    pub(crate) fn for_field<F: VectorFieldOf<D> + ?Sized>(
        scheme: &'static Scheme<S>,
        field: &F,
        t0: f64,
        x0: &OVector<f64, D>,
    ) -> Result<Self, Error> {
        Ok(ProductOfExponentials {
            scheme,
            mode: LieMode::for_field(scheme.name, field, t0, x0)?,
        })
    }
}

impl<D: Dim, const S: usize> FixedStepper<D> for ProductOfExponentials<D, S>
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
        let non_finite = || Error::NonFiniteState { t, step };
        let mode = &self.mode;
        let d = dim_of(x);
        let mut rates: [Increment<D>; S] = std::array::from_fn(|_| Increment::zero(d));
        for i in 0..S {
            let mut at = x.clone();
            for weights in self.scheme.stages[i] {
                at = mode
                    .flow(&Increment::combination(d, weights, &rates[..i]), &at)
                    .ok_or_else(non_finite)?;
            }
            rates[i] = mode.rate(field, t + self.scheme.c[i] * h, h, &at, stats)?;
        }
        let mut x1 = x.clone();
        for weights in self.scheme.update {
            x1 = mode
                .update(&Increment::combination(d, weights, &rates), &x1)
                .ok_or_else(non_finite)?;
        }
        *increment = x1 - x;
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The summed weights are the underlying classical tableau: rows sum to the nodes, the
    /// update to the weights (RK4's for CF4; order 3's conditions for Crouch–Grossman).
    #[test]
    fn summed_weights_are_classical_tableaus() {
        fn sums<const S: usize>(exps: &[[f64; S]]) -> [f64; S] {
            let mut out = [0.0; S];
            for e in exps {
                for j in 0..S {
                    out[j] += e[j];
                }
            }
            out
        }
        for (i, stage) in CFREE4.stages.iter().enumerate() {
            assert!((sums(stage).iter().sum::<f64>() - CFREE4.c[i]).abs() < 1e-15);
        }
        let b = sums(CFREE4.update);
        let rk4 = [1.0 / 6.0, 1.0 / 3.0, 1.0 / 3.0, 1.0 / 6.0];
        assert!(b.iter().zip(&rk4).all(|(x, y)| (x - y).abs() < 1e-15));
        let b = sums(CROUCH_GROSSMAN3.update);
        let c = CROUCH_GROSSMAN3.c;
        let a = [
            sums(CROUCH_GROSSMAN3.stages[1]),
            sums(CROUCH_GROSSMAN3.stages[2]),
        ];
        // sum b = 1, sum b c = 1/2, sum b c^2 = 1/3, sum b_i a_ij c_j = 1/6.
        let bc: f64 = (0..3).map(|i| b[i] * c[i]).sum();
        let bcc: f64 = (0..3).map(|i| b[i] * c[i] * c[i]).sum();
        let bac = b[2] * a[1][1] * c[1];
        for (got, want) in [
            (b.iter().sum(), 1.0),
            (bc, 0.5),
            (bcc, 1.0 / 3.0),
            (bac, 1.0 / 6.0),
        ] {
            assert!((got - want).abs() < 1e-14, "{got} {want}");
        }
    }
}
