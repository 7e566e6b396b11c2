//! [`DeclaredFirstOrder`]: a first-order declaration's tapes as an `ep_core::FirstOrder<A, D>`, so
//! `ep_core::FirstOrderFlow` turns it into a `VectorField` with the gauge solve and the exact
//! Jacobian, exactly as for a `#[euler_poincare]` struct.

use std::sync::Arc;

use ep_core::first_order::FirstOrderPartials;
use ep_core::nalgebra::{SMatrix, SVector};
use ep_core::{Error, FirstOrder, SystemInfo};

use ep_macros_internals::methods::PartialTarget;

use crate::first_order::FirstOrderCompiled;
use crate::info::Meta;

/// The parameter registers of a specialized tape: none, the values are constants.
const FIXED: &[f64] = &[];

/// What a first-order declaration evaluates with, shared by its clones: the tapes specialized
/// to the parameter values, the metadata and the gauge.
#[derive(Clone, Debug)]
pub struct FirstOrderParts {
    pub compiled: Arc<FirstOrderCompiled>,
    pub meta: Arc<Meta>,
    /// `(velocity index, value)`, leaked once per distinct gauge (`FirstOrder::gauge` is
    /// `'static`): a few bytes.
    pub gauge: &'static [(usize, f64)],
}

/// A first-order declaration with the configuration length `A` (advected components, then
/// group entries) and algebra dimension `D` at the type level: an `ep_core::FirstOrder<A, D>`.
/// Made by [`Declaration::first_order_system`](crate::Declaration::first_order_system).
///
/// ```
/// use std::collections::BTreeMap;
/// use ep_core::{FirstOrderFlow, VectorField};
/// // A free spinning particle on so3 ⋉ nothing: l = lambda w3 with the gauge w3 = 1 fixes
/// // nothing else, so the velocity is (0, 0, 1) and g rotates about its third axis.
/// let text = "algebra = so3, velocity = [w1, w2, w3], momentum = [p1, p2, p3],
///             lagrangian = lambda * w3, gauge(w3 = 1)";
/// let d = ep_declare::declare(text, &BTreeMap::from([("lambda".to_string(), 1.0)]))?;
/// let system = d.first_order_system::<0, 3>()?;
/// let flow = FirstOrderFlow::<_, 0, 3, 3, 9>::new(&system)?;
/// let identity = ep_core::nalgebra::SVector::<f64, 9>::from_column_slice(&[
///     1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0,
/// ]);
/// let xi = flow.velocity(&identity)?;
/// assert_eq!(xi.as_slice(), &[0.0, 0.0, 1.0]);
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
#[derive(Clone, Debug)]
pub struct DeclaredFirstOrder<const A: usize, const D: usize> {
    parts: FirstOrderParts,
}

impl<const A: usize, const D: usize> DeclaredFirstOrder<A, D> {
    /// `parts` as a system of sizes `(A, D)`; an error naming the declaration's sizes if they
    /// differ.
    pub(crate) fn new(parts: FirstOrderParts) -> Result<Self, Error> {
        let c = &parts.compiled;
        if c.config_len != A {
            return Err(Error::invalid(
                "configuration size A",
                A,
                format!(
                    "the declaration's configuration has {} components ({})",
                    c.config_len,
                    parts.meta.configuration().join(", ")
                ),
            ));
        }
        if c.dim != D {
            return Err(Error::invalid(
                "algebra dimension D",
                D,
                format!("the declaration's algebra has dimension {}", c.dim),
            ));
        }
        Ok(DeclaredFirstOrder { parts })
    }

    /// `l(xi, a) = <mu(a), xi> + l0(a)` at the velocity `xi` and configuration `a`.
    pub fn lagrangian(&self, xi: &SVector<f64, D>, a: &SVector<f64, A>) -> f64 {
        let inputs: Vec<f64> = xi.iter().chain(a.iter()).copied().collect();
        let mut out = [0.0];
        self.parts
            .compiled
            .lagrangian
            .eval(&inputs, FIXED, &mut out);
        out[0]
    }

    /// `ad*_xi mu`.
    pub fn ad_star(&self, xi: &SVector<f64, D>, mu: &SVector<f64, D>) -> SVector<f64, D> {
        let inputs: Vec<f64> = xi.iter().chain(mu.iter()).copied().collect();
        let mut out = SVector::<f64, D>::zeros();
        self.parts
            .compiled
            .ad_star
            .eval(&inputs, FIXED, out.as_mut_slice());
        out
    }

    /// The energy `h = <mu(a), xi> - l(xi, a)` (`= -l0(a)`, conserved by the flow).
    pub fn energy(&self, a: &SVector<f64, A>, xi: &SVector<f64, D>) -> f64 {
        self.momentum(a).dot(xi) - self.lagrangian(xi, a)
    }
}

fn a_and_xi<const A: usize, const D: usize>(a: &SVector<f64, A>, xi: &SVector<f64, D>) -> Vec<f64> {
    a.iter().chain(xi.iter()).copied().collect()
}

impl<const A: usize, const D: usize> FirstOrder<A, D> for DeclaredFirstOrder<A, D> {
    fn constraint(&self, a: &SVector<f64, A>) -> (SMatrix<f64, D, D>, SVector<f64, D>) {
        let mut k = SMatrix::<f64, D, D>::zeros();
        let mut b = SVector::<f64, D>::zeros();
        self.parts
            .compiled
            .constraint
            .eval_each(a.as_slice(), FIXED, |i, v| {
                if i < D * D {
                    k[(i / D, i % D)] = v;
                } else {
                    b[i - D * D] = v;
                }
            });
        (k, b)
    }

    fn momentum(&self, a: &SVector<f64, A>) -> SVector<f64, D> {
        let mut mu = SVector::<f64, D>::zeros();
        self.parts
            .compiled
            .momentum
            .eval(a.as_slice(), FIXED, mu.as_mut_slice());
        mu
    }

    fn advection(&self, a: &SVector<f64, A>, xi: &SVector<f64, D>) -> SVector<f64, A> {
        let mut da = SVector::<f64, A>::zeros();
        self.parts
            .compiled
            .advection
            .eval(&a_and_xi(a, xi), FIXED, da.as_mut_slice());
        da
    }

    fn partial_derivatives(
        &self,
        a: &SVector<f64, A>,
        xi: &SVector<f64, D>,
    ) -> Option<FirstOrderPartials<A, D>> {
        let mut p = FirstOrderPartials::<A, D>::zeros();
        let targets = &self.parts.compiled.partial_targets;
        self.parts
            .compiled
            .partials
            .eval_each(&a_and_xi(a, xi), FIXED, |k, v| {
                let (target, r, c) = targets[k];
                match target {
                    PartialTarget::ConstraintA => p.constraint_a[(r, c)] = v,
                    PartialTarget::AdvectionA => p.advection_a[(r, c)] = v,
                    PartialTarget::AdvectionXi => p.advection_xi[(r, c)] = v,
                }
            });
        Some(p)
    }

    fn gauge(&self) -> &'static [(usize, f64)] {
        self.parts.gauge
    }

    fn info(&self) -> &'static SystemInfo {
        self.parts.meta.leak()
    }

    fn equations_latex(&self) -> &'static str {
        self.parts.meta.latex_static()
    }
}
