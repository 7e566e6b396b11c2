//! The traits `#[euler_poincare]` implements for a system whose forces read inputs or time.

use nalgebra::{SMatrix, SVector};

use crate::SystemInfo;

/// Euler–Poincaré equations with a force that reads the inputs `u` (`input = [..]`, `U` of
/// them, in the declared order) or the time `t`: `dx/dt = F(t, x, u)`. **Pinned:**
/// `input_jacobian`.
///
/// The energy `h(mu, a)` is that of the Lagrangian (which reads neither `t` nor `u`) and
/// changes at the power `<f, xi>`. The declared invariants are proved along the forced flow
/// with `t` and `u` free, so they hold for every input.
pub trait ControlSystem<const N: usize, const U: usize> {
    /// The right-hand side `dx/dt = F(t, x, u)`.
    fn rhs(&self, t: f64, x: &SVector<f64, N>, u: &SVector<f64, U>) -> SVector<f64, N>;
    /// The exact `dF/dx` at `(t, x, u)`.
    fn jacobian(&self, t: f64, x: &SVector<f64, N>, u: &SVector<f64, U>) -> SMatrix<f64, N, N>;
    /// The exact `dF/du` at `(t, x, u)` (the `B` of a linearization), columns in input order.
    fn input_jacobian(
        &self,
        t: f64,
        x: &SVector<f64, N>,
        u: &SVector<f64, U>,
    ) -> SMatrix<f64, N, U>;
    /// The energy `h(mu, a) = <mu, xi> - l(xi, a)`.
    fn energy(&self, x: &SVector<f64, N>) -> f64;
    /// The power of the force, `dh/dt = <f, xi>`, at `(t, x, u)`.
    fn power(&self, t: f64, x: &SVector<f64, N>, u: &SVector<f64, U>) -> f64;
    /// The declared invariants, in declaration order (conserved for every input).
    fn conserved(&self, x: &SVector<f64, N>) -> Vec<f64>;
    /// Names of the declared invariants.
    fn conserved_names(&self) -> &'static [&'static str];
    /// Names of the inputs, in the order of `u`.
    fn input_names(&self) -> &'static [&'static str];
    /// The velocity `xi(mu, a)`.
    fn velocity(&self, x: &SVector<f64, N>) -> Vec<f64>;
    /// The derived equations in LaTeX.
    fn equations_latex(&self) -> &'static str;
    /// The declaration's metadata; `Some` for generated systems.
    fn system_info(&self) -> Option<&'static SystemInfo> {
        None
    }
}

/// `dF/dp` of a [`ControlSystem`] for its `P` parameters (for generated systems the struct's
/// `f64` fields, columns in field order), at `(t, x, u)`.
pub trait ControlParamJacobian<const N: usize, const U: usize, const P: usize> {
    /// The exact `dF/dp` at `(t, x, u)`.
    fn param_jacobian(
        &self,
        t: f64,
        x: &SVector<f64, N>,
        u: &SVector<f64, U>,
    ) -> SMatrix<f64, N, P>;
}
