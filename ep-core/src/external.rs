//! Functions known only at run time (a measured field map), declared in the attribute as
//! `external(bx(x, y, z), ..)` and called in the Lagrangian, the forces and the invariants as
//! `bx(z1, z2, z3)` with any expressions as arguments. The derivation treats them as opaque
//! functions with the chain rule, so the generated code asks the struct for values and partial
//! derivatives through [`ExternalFunctions`].
//!
//! Which orders are asked for: the right-hand side of a Lagrangian term needs first partials
//! (the group or advected gradient dL/dg, dL/da), its exact Jacobian second partials, the energy
//! and the invariants the values; a force term needs the values in the right-hand side and first
//! partials in the Jacobian. An implementation should therefore supply derivatives up to order 2
//! (total), and be C² where the Jacobian of a Lagrangian term is used.
//!
//! The derivation cannot see how the functions depend on the struct's `f64` fields, so the
//! generated `ParamJacobian` holds only the explicit dependence on them (the generated
//! self-tests do not compare it with differences of the rhs when there are external functions).

/// Values and partial derivatives of the functions declared in `external(..)`, implemented by
/// the struct of a declaration that has some.
///
/// # Example
///
/// ```
/// use ep_core::ExternalFunctions;
///
/// /// `f(x, y) = x² y`, the only declared function.
/// struct Quadratic;
///
/// impl ExternalFunctions for Quadratic {
///     fn external(&self, _function: usize, orders: &[u8], args: &[f64]) -> f64 {
///         let (x, y) = (args[0], args[1]);
///         match (orders[0], orders[1]) {
///             (0, 0) => x * x * y,
///             (1, 0) => 2.0 * x * y,
///             (0, 1) => x * x,
///             (2, 0) => 2.0 * y,
///             (1, 1) => 2.0 * x,
///             (2, 1) => 2.0,
///             _ => 0.0,
///         }
///     }
/// }
///
/// assert_eq!(Quadratic.external(0, &[1, 1], &[3.0, 5.0]), 6.0);
/// ```
pub trait ExternalFunctions {
    /// The partial derivative of function `function` (its index in `external(..)`, in
    /// declaration order) differentiated `orders[j]` times in argument `j` (all zero: the value),
    /// at the arguments `args` (one per declared argument; `orders` has the same length).
    fn external(&self, function: usize, orders: &[u8], args: &[f64]) -> f64;
}
