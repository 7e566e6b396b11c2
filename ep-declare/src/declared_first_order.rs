//! [`DeclaredFirstOrder`]: a first-order declaration's tapes as an `ep_core::FirstOrder<A, D>`, so
//! `ep_core::FirstOrderFlow` turns it into a `VectorField` with the gauge solve and the exact
//! Jacobian, exactly as for a `#[euler_poincare]` struct.

use std::sync::Arc;

use ep_core::first_order::{FirstOrderPartials, PartialsOf};
use ep_core::nalgebra::{DMatrix, DVector, Dyn, SMatrix, SVector};
use ep_core::{Error, FirstOrder, FirstOrderOf, SystemInfo};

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
        self.parts.lagrangian(xi.as_slice(), a.as_slice())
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
        self.parts.energy(a.as_slice(), xi.as_slice())
    }
}

/// The tapes' evaluations on slices, shared by the sized [`DeclaredFirstOrder`] and the
/// run-time [`RunTimeFirstOrder`], so both give the same values bit for bit.
impl FirstOrderParts {
    fn config_len(&self) -> usize {
        self.compiled.config_len
    }

    fn dim(&self) -> usize {
        self.compiled.dim
    }

    /// `l(xi, a)`.
    fn lagrangian(&self, xi: &[f64], a: &[f64]) -> f64 {
        let inputs: Vec<f64> = xi.iter().chain(a).copied().collect();
        let mut out = [0.0];
        self.compiled.lagrangian.eval(&inputs, FIXED, &mut out);
        out[0]
    }

    /// `<mu(a), xi> - l(xi, a)`, summed in index order.
    fn energy(&self, a: &[f64], xi: &[f64]) -> f64 {
        let mut mu = vec![0.0; self.dim()];
        self.momentum_into(a, &mut mu);
        let pairing = mu.iter().zip(xi).fold(0.0, |s, (m, x)| s + m * x);
        pairing - self.lagrangian(xi, a)
    }

    /// `K(a)` (column-major `D × D`) and `b(a)`.
    fn constraint_into(&self, a: &[f64], k: &mut [f64], b: &mut [f64]) {
        let d = self.dim();
        self.compiled.constraint.eval_each(a, FIXED, |i, v| {
            if i < d * d {
                k[(i % d) * d + i / d] = v;
            } else {
                b[i - d * d] = v;
            }
        });
    }

    fn momentum_into(&self, a: &[f64], mu: &mut [f64]) {
        self.compiled.momentum.eval(a, FIXED, mu);
    }

    fn advection_into(&self, a: &[f64], xi: &[f64], da: &mut [f64]) {
        self.compiled.advection.eval(&a_and_xi(a, xi), FIXED, da);
    }

    /// The partial derivatives into zeroed column-major `∂R/∂a` (`D × A`), `∂(-xi.a)/∂a`
    /// (`A × A`) and `∂(-xi.a)/∂xi` (`A × D`).
    fn partials_into(
        &self,
        a: &[f64],
        xi: &[f64],
        constraint_a: &mut [f64],
        advection_a: &mut [f64],
        advection_xi: &mut [f64],
    ) {
        let (na, d) = (self.config_len(), self.dim());
        let targets = &self.compiled.partial_targets;
        self.compiled
            .partials
            .eval_each(&a_and_xi(a, xi), FIXED, |k, v| {
                let (target, r, c) = targets[k];
                match target {
                    PartialTarget::ConstraintA => constraint_a[c * d + r] = v,
                    PartialTarget::AdvectionA => advection_a[c * na + r] = v,
                    PartialTarget::AdvectionXi => advection_xi[c * na + r] = v,
                }
            });
    }
}

fn a_and_xi(a: &[f64], xi: &[f64]) -> Vec<f64> {
    a.iter().chain(xi).copied().collect()
}

impl<const A: usize, const D: usize> FirstOrder<A, D> for DeclaredFirstOrder<A, D> {
    fn constraint(&self, a: &SVector<f64, A>) -> (SMatrix<f64, D, D>, SVector<f64, D>) {
        let mut k = SMatrix::<f64, D, D>::zeros();
        let mut b = SVector::<f64, D>::zeros();
        self.parts
            .constraint_into(a.as_slice(), k.as_mut_slice(), b.as_mut_slice());
        (k, b)
    }

    fn momentum(&self, a: &SVector<f64, A>) -> SVector<f64, D> {
        let mut mu = SVector::<f64, D>::zeros();
        self.parts.momentum_into(a.as_slice(), mu.as_mut_slice());
        mu
    }

    fn advection(&self, a: &SVector<f64, A>, xi: &SVector<f64, D>) -> SVector<f64, A> {
        let mut da = SVector::<f64, A>::zeros();
        self.parts
            .advection_into(a.as_slice(), xi.as_slice(), da.as_mut_slice());
        da
    }

    fn partial_derivatives(
        &self,
        a: &SVector<f64, A>,
        xi: &SVector<f64, D>,
    ) -> Option<FirstOrderPartials<A, D>> {
        let mut p = FirstOrderPartials::<A, D>::zeros();
        self.parts.partials_into(
            a.as_slice(),
            xi.as_slice(),
            p.constraint_a.as_mut_slice(),
            p.advection_a.as_mut_slice(),
            p.advection_xi.as_mut_slice(),
        );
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

/// A first-order declaration at its run-time sizes: an `ep_core::FirstOrderOf<Dyn, Dyn>`, so
/// `ep_core::FirstOrderFlowOf` at `Dyn` runs it with the same gauge solve and flow as the
/// compiled systems, for any configuration length and algebra.
#[derive(Clone, Debug)]
pub(crate) struct RunTimeFirstOrder {
    parts: FirstOrderParts,
}

impl RunTimeFirstOrder {
    pub(crate) fn new(parts: FirstOrderParts) -> RunTimeFirstOrder {
        RunTimeFirstOrder { parts }
    }

    /// `<mu(a), xi> - l(xi, a)`.
    pub(crate) fn energy(&self, a: &[f64], xi: &[f64]) -> f64 {
        self.parts.energy(a, xi)
    }
}

impl FirstOrderOf<Dyn, Dyn> for RunTimeFirstOrder {
    fn dimensions(&self) -> (Dyn, Dyn) {
        (Dyn(self.parts.config_len()), Dyn(self.parts.dim()))
    }

    fn constraint_of(&self, a: &DVector<f64>) -> (DMatrix<f64>, DVector<f64>) {
        let d = self.parts.dim();
        let (mut k, mut b) = (DMatrix::zeros(d, d), DVector::zeros(d));
        self.parts
            .constraint_into(a.as_slice(), k.as_mut_slice(), b.as_mut_slice());
        (k, b)
    }

    fn advection_of(&self, a: &DVector<f64>, xi: &DVector<f64>) -> DVector<f64> {
        let mut da = DVector::zeros(self.parts.config_len());
        self.parts
            .advection_into(a.as_slice(), xi.as_slice(), da.as_mut_slice());
        da
    }

    fn partials_of(&self, a: &DVector<f64>, xi: &DVector<f64>) -> Option<PartialsOf<Dyn, Dyn>> {
        let (na, d) = (self.parts.config_len(), self.parts.dim());
        let mut p = (
            DMatrix::zeros(d, na),
            DMatrix::zeros(na, na),
            DMatrix::zeros(na, d),
        );
        self.parts.partials_into(
            a.as_slice(),
            xi.as_slice(),
            p.0.as_mut_slice(),
            p.1.as_mut_slice(),
            p.2.as_mut_slice(),
        );
        Some(p)
    }

    fn gauge_of(&self) -> &[(usize, f64)] {
        self.parts.gauge
    }

    fn info_of(&self) -> &'static SystemInfo {
        self.parts.meta.leak()
    }
}
