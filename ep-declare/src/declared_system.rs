//! [`DeclaredSystem`]: a [`Declaration`] as a system of run-time dimension, an
//! `ep_core::VectorFieldOf<Dyn>`, so every ep-core integrator runs it at any state size (the
//! integrators are generic over the dimension, see `ep_core::dim`), with no list of sizes.

use ep_core::dim::{Dyn, OMatrix, OVector, VectorFieldOf};
use ep_core::nalgebra::{DMatrix, DVector};
use ep_core::{Error, SystemInfo};

use crate::declaration::{flow_refusal, Declaration};

/// A declaration as a system whose state size is known at run time (`Dyn`).
///
/// It evaluates into the integrators' buffers (`VectorFieldOf::derivative_into` writes the
/// tape's outputs in place), so a run allocates nothing per stage. Its inherent methods mirror
/// `ep_core::LiePoisson` and `ep_core::EulerPoincare` on `DVector`s.
///
/// A first-order declaration is one too: its methods are those of its
/// `ep_core::FirstOrderFlow` (`rhs` the derivative, `jacobian` the exact Jacobian, no
/// invariants, no force, the energy `<mu, xi> - l`); `coadjoint_generator` is `None` for it.
///
/// `conserved_names`, `equations_latex` and `system_info` return `'static` data: it is built
/// and leaked once per distinct declaration (ep-core's traits ask for `'static`; see
/// [`Declaration::system_info`]).
///
/// ```
/// use std::collections::BTreeMap;
/// use ep_core::nalgebra::DVector;
/// use ep_core::{Method, SimulationOf};
/// let text = "algebra = so3, velocity = [w1, w2, w3], momentum = [p1, p2, p3],
///             lagrangian = 0.5 * (w1 * w1 + 2 * w2 * w2 + 3 * w3 * w3)";
/// let d = ep_declare::declare(text, &BTreeMap::new())?;
/// let body = ep_declare::DeclaredSystem::new(&d)?;
/// let x0 = DVector::from_vec(vec![1.0, 0.5, -0.2]);
/// let traj = SimulationOf::new(&body, x0.clone()).method(Method::Gauss6).dt(0.01).t_end(1.0).run()?;
/// // The Casimir |Pi|^2 is kept to round-off.
/// assert!((traj.last().norm_squared() - x0.norm_squared()).abs() < 1e-13);
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
#[derive(Clone, Debug)]
pub struct DeclaredSystem {
    decl: Declaration,
}

impl DeclaredSystem {
    /// `d` as a system; an error if `d` is first order without a flow on the run-time path.
    pub fn new(d: &Declaration) -> Result<DeclaredSystem, Error> {
        if let Some(e) = flow_refusal(d) {
            return Err(e);
        }
        Ok(DeclaredSystem { decl: d.clone() })
    }

    /// The declaration.
    pub fn declaration(&self) -> &Declaration {
        &self.decl
    }

    /// The state's size.
    pub fn dimension(&self) -> usize {
        self.decl.dimension()
    }

    /// Write the right-hand side at `x` into `out` (both of the state's size), allocating
    /// nothing: what the integrators call.
    #[inline]
    pub fn rhs_into(&self, x: &[f64], out: &mut [f64]) {
        self.decl.rhs_into(x, out);
    }

    /// Write the exact Jacobian at `x` into `out`, column-major (`n * n` entries).
    #[inline]
    pub fn jacobian_into(&self, x: &[f64], out: &mut [f64]) {
        self.decl.jacobian_column_major(x, out);
    }

    /// The right-hand side `dx/dt`.
    pub fn rhs(&self, x: &DVector<f64>) -> DVector<f64> {
        let mut out = DVector::zeros(x.len());
        self.decl.rhs_into(x.as_slice(), out.as_mut_slice());
        out
    }

    /// The exact Jacobian `d rhs / d x`.
    pub fn jacobian(&self, x: &DVector<f64>) -> DMatrix<f64> {
        let n = x.len();
        let mut j = DMatrix::zeros(n, n);
        self.decl
            .jacobian_column_major(x.as_slice(), j.as_mut_slice());
        j
    }

    /// The energy `h(mu, a) = <mu, xi> - l(xi, a)`.
    pub fn energy(&self, x: &DVector<f64>) -> f64 {
        self.decl.energy_of(x.as_slice())
    }

    /// The power of the declared force (zero without one).
    pub fn power(&self, x: &DVector<f64>) -> f64 {
        self.decl.power_of(x.as_slice())
    }

    /// Whether the declaration has a force.
    pub fn has_force(&self) -> bool {
        self.decl.has_force()
    }

    /// The declared invariants, in declaration order.
    pub fn conserved(&self, x: &DVector<f64>) -> Vec<f64> {
        self.decl.conserved_of(x.as_slice())
    }

    /// Names of the declared invariants.
    pub fn conserved_names(&self) -> &'static [&'static str] {
        self.decl.meta.conserved_static()
    }

    /// The velocity `xi(mu, a)`.
    pub fn velocity(&self, x: &DVector<f64>) -> Vec<f64> {
        self.decl.velocity_of(x.as_slice())
    }

    /// The derived equations in LaTeX.
    pub fn equations_latex(&self) -> &'static str {
        self.decl.meta.latex_static()
    }

    /// `(xi, dl/da, 0..)`, as the macro's `LiePoisson::coadjoint_generator` (`None` for a
    /// first-order declaration).
    pub fn coadjoint_generator(&self, x: &[f64]) -> Option<DVector<f64>> {
        let gradient = self.decl.advected_gradient_of(x)?;
        let xi = self.decl.velocity_of(x);
        let n = x.len();
        let mut g = DVector::zeros(n);
        for (k, v) in xi.into_iter().chain(gradient).enumerate().take(n) {
            g[k] = v;
        }
        Some(g)
    }

    /// The declaration's metadata.
    pub fn info(&self) -> &'static SystemInfo {
        self.decl.system_info()
    }

    /// The declared Lagrangian `l(xi, a)`.
    pub fn lagrangian(&self, xi: &[f64], a: &[f64]) -> f64 {
        self.decl.lagrangian(xi, a)
    }

    /// The Legendre map `mu = dl/dxi (xi, a)`.
    pub fn momentum(&self, xi: &[f64], a: &[f64]) -> Vec<f64> {
        self.decl.momentum(xi, a)
    }

    /// `ad*_xi mu`.
    pub fn ad_star(&self, xi: &[f64], mu: &[f64]) -> Vec<f64> {
        self.decl.ad_star(xi, mu)
    }

    /// The parameters with their current values.
    pub fn parameters(&self) -> Vec<(&'static str, f64)> {
        // The names interned by themselves: the whole `SystemInfo` is not leaked for them.
        let names = crate::interned::interned_strs(&self.decl.meta.info.parameters);
        names
            .iter()
            .copied()
            .zip(self.decl.parameter_values().iter().copied())
            .collect()
    }

    /// Set a parameter by name.
    pub fn set_parameter(&mut self, name: &str, value: f64) -> Result<(), Error> {
        self.decl.set_parameter(name, value)
    }
}

impl VectorFieldOf<Dyn> for DeclaredSystem {
    #[inline]
    fn derivative_into(&self, _t: f64, x: &OVector<f64, Dyn>, out: &mut OVector<f64, Dyn>) {
        self.decl.rhs_into(x.as_slice(), out.as_mut_slice());
    }

    #[inline]
    fn exact_jacobian_into(
        &self,
        _t: f64,
        x: &OVector<f64, Dyn>,
        out: &mut OMatrix<f64, Dyn, Dyn>,
    ) -> bool {
        self.decl
            .jacobian_column_major(x.as_slice(), out.as_mut_slice());
        true
    }

    fn field_algebra_info(&self) -> Option<&'static SystemInfo> {
        Some(self.decl.system_info())
    }

    fn field_algebra_generator(&self, _t: f64, x: &OVector<f64, Dyn>) -> Option<OVector<f64, Dyn>> {
        self.coadjoint_generator(x.as_slice())
    }
}
