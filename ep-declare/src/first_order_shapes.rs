//! The flow of a first-order declaration on plain slices: `ep_core::FirstOrderFlow` over a
//! [`DeclaredFirstOrder`] for the shape `(A, D, G)` chosen once, when the declaration is made,
//! from [`FIRST_ORDER_SHAPES`]; behind a trait object so that [`crate::Declaration`] (and so
//! [`crate::DeclaredSystem`], the command line and Python) evaluates it without knowing the shape.

use std::fmt::Debug;

use ep_core::nalgebra::{SMatrix, SVector};
use ep_core::{Error, FirstOrderFlow, VectorField};

use crate::declared_first_order::{DeclaredFirstOrder, FirstOrderParts};

/// The shapes `(A, D, G)` a first-order declaration runs with on the run-time path: A the
/// configuration length (advected components, then group entries), D the algebra's
/// dimension, G the size of the group matrices the flow carries (0 when the Lagrangian depends
/// on g, which is then in the configuration). The flow's state has `A + G * G` components.
///
/// so3 with its rotation (0, 3, 3) and an advected vector (3, 3, 3); se3 with its group
/// element (0, 6, 4); the Poincaré algebra with its group element: the free spinning particle
/// (0, 10, 5) and the reduced charged particle (10, 10, 5); the seed particle in a uniform
/// field with `group = [..]` (20, 10, 0). Other shapes run through
/// [`crate::Declaration::first_order_system`] and `ep_core::FirstOrderFlow` in Rust.
pub const FIRST_ORDER_SHAPES: [(usize, usize, usize); 6] = [
    (0, 3, 3),
    (3, 3, 3),
    (0, 6, 4),
    (0, 10, 5),
    (10, 10, 5),
    (20, 10, 0),
];

/// A first-order flow evaluated on slices of the flow's state length.
pub trait SliceFlow: Debug + Send + Sync {
    /// `dx/dt` into `out` (NaN where the gauge solve fails).
    fn rhs(&self, x: &[f64], out: &mut [f64]);
    /// The exact Jacobian into `out`, column-major `N × N`.
    fn jacobian_column_major(&self, x: &[f64], out: &mut [f64]);
    /// The velocity `xi(a)` (NaN where the gauge solve fails).
    fn velocity(&self, x: &[f64]) -> Vec<f64>;
    /// `h = <mu(a), xi(a)> - l(xi(a), a)` (NaN where the gauge solve fails).
    fn energy(&self, x: &[f64]) -> f64;
}

#[derive(Debug)]
struct Shaped<const A: usize, const D: usize, const G: usize, const N: usize> {
    system: DeclaredFirstOrder<A, D>,
}

impl<const A: usize, const D: usize, const G: usize, const N: usize> Shaped<A, D, G, N> {
    /// The flow (cheap: a check of the sizes and the algebra's D matrices of `G × G`); it was
    /// built once successfully in [`shaped_flow`], so it cannot fail here.
    fn flow(&self) -> FirstOrderFlow<'_, DeclaredFirstOrder<A, D>, A, D, G, N> {
        FirstOrderFlow::new(&self.system).unwrap_or_else(|e| unreachable!("checked when made: {e}"))
    }

    fn xi(&self, x: &[f64]) -> Option<(SVector<f64, A>, SVector<f64, D>)> {
        let x = SVector::<f64, N>::from_column_slice(x);
        let flow = self.flow();
        let (a, _) = flow.split(&x);
        flow.velocity(&x).ok().map(|xi| (a, xi))
    }
}

impl<const A: usize, const D: usize, const G: usize, const N: usize> SliceFlow
    for Shaped<A, D, G, N>
{
    fn rhs(&self, x: &[f64], out: &mut [f64]) {
        let x = SVector::<f64, N>::from_column_slice(x);
        out.copy_from_slice(self.flow().derivative(0.0, &x).as_slice());
    }

    fn jacobian_column_major(&self, x: &[f64], out: &mut [f64]) {
        let x = SVector::<f64, N>::from_column_slice(x);
        let j = self
            .flow()
            .exact_jacobian(0.0, &x)
            .unwrap_or_else(|| SMatrix::<f64, N, N>::repeat(f64::NAN));
        out.copy_from_slice(j.as_slice());
    }

    fn velocity(&self, x: &[f64]) -> Vec<f64> {
        match self.xi(x) {
            Some((_, xi)) => xi.as_slice().to_vec(),
            None => vec![f64::NAN; D],
        }
    }

    fn energy(&self, x: &[f64]) -> f64 {
        match self.xi(x) {
            Some((a, xi)) => self.system.energy(&a, &xi),
            None => f64::NAN,
        }
    }
}

fn shaped<const A: usize, const D: usize, const G: usize, const N: usize>(
    parts: FirstOrderParts,
) -> Result<Box<dyn SliceFlow>, Error> {
    let system = DeclaredFirstOrder::<A, D>::new(parts)?;
    FirstOrderFlow::<_, A, D, G, N>::new(&system)?;
    Ok(Box::new(Shaped::<A, D, G, N> { system }))
}

/// The flow of `parts` for its shape `(A, D, G)`, or an error naming the covered shapes.
pub fn shaped_flow(
    parts: FirstOrderParts,
    shape: (usize, usize, usize),
) -> Result<Box<dyn SliceFlow>, Error> {
    match shape {
        (0, 3, 3) => shaped::<0, 3, 3, 9>(parts),
        (3, 3, 3) => shaped::<3, 3, 3, 12>(parts),
        (0, 6, 4) => shaped::<0, 6, 4, 16>(parts),
        (0, 10, 5) => shaped::<0, 10, 5, 25>(parts),
        (10, 10, 5) => shaped::<10, 10, 5, 35>(parts),
        (20, 10, 0) => shaped::<20, 10, 0, 20>(parts),
        (a, d, g) => {
            let shapes: Vec<String> = FIRST_ORDER_SHAPES
                .iter()
                .map(|(a, d, g)| format!("({a}, {d}, {g})"))
                .collect();
            Err(Error::invalid(
                "first-order shape (A, D, G)",
                format!("({a}, {d}, {g})"),
                format!(
                    "the run-time path runs first-order declarations of the shapes {} \
                     (configuration length, algebra dimension, group matrix size); in Rust, \
                     Declaration::first_order_system::<A, D>() with ep_core::FirstOrderFlow \
                     takes any shape",
                    shapes.join(", ")
                ),
            ))
        }
    }
}
