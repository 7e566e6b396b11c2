//! A [`ControlSystem`] with its loop closed by a [`ControlLaw`]: a [`VectorField`].

use nalgebra::{SMatrix, SVector};

use super::law::ControlLaw;
use super::system::ControlSystem;
use crate::VectorField;

/// `dx/dt = F(t, x, k(t, x))`: the system driven by the law, integrated like any other field.
///
/// Its [`exact_jacobian`](VectorField::exact_jacobian) is `dF/dx + dF/du · dk/dx` when the law
/// supplies `dk/dx` ([`LinearFeedback`](super::LinearFeedback), [`NoInput`](super::NoInput));
/// for a law without one (a plain closure) it is `None`, and the implicit integrators and the
/// sensitivities fall back to ep-core's forward-difference Jacobian of the whole field.
/// The closed loop has no coadjoint generator: the orbit methods refuse it (a forced flow
/// leaves the coadjoint orbit anyway).
pub struct ClosedLoop<'s, S: ?Sized, L, const U: usize> {
    system: &'s S,
    law: L,
}

impl<'s, S: ?Sized, L, const U: usize> ClosedLoop<'s, S, L, U> {
    /// Drive `system` by `law`.
    pub fn new(system: &'s S, law: L) -> Self {
        ClosedLoop { system, law }
    }

    /// The system.
    pub fn system(&self) -> &'s S {
        self.system
    }

    /// The law.
    pub fn law(&self) -> &L {
        &self.law
    }

    /// The input the law gives at `(t, x)`.
    pub fn input<const N: usize>(&self, t: f64, x: &SVector<f64, N>) -> SVector<f64, U>
    where
        L: ControlLaw<N, U>,
    {
        self.law.input(t, x)
    }

    /// The power `<f, xi>` along the closed loop at `(t, x)`: how fast the energy changes.
    pub fn power<const N: usize>(&self, t: f64, x: &SVector<f64, N>) -> f64
    where
        S: ControlSystem<N, U>,
        L: ControlLaw<N, U>,
    {
        self.system.power(t, x, &self.law.input(t, x))
    }
}

impl<S, L, const N: usize, const U: usize> VectorField<N> for ClosedLoop<'_, S, L, U>
where
    S: ControlSystem<N, U> + ?Sized,
    L: ControlLaw<N, U>,
{
    #[inline]
    fn derivative(&self, t: f64, x: &SVector<f64, N>) -> SVector<f64, N> {
        self.system.rhs(t, x, &self.law.input(t, x))
    }

    fn exact_jacobian(&self, t: f64, x: &SVector<f64, N>) -> Option<SMatrix<f64, N, N>> {
        let dk_dx = self.law.state_jacobian(t, x)?;
        let u = self.law.input(t, x);
        Some(self.system.jacobian(t, x, &u) + self.system.input_jacobian(t, x, &u) * dk_dx)
    }
}
