//! [`AtSize<N>`]: a run-time declaration seen through the fixed-size traits `LiePoisson<N>` and
//! `EulerPoincare<N>`, so the tests can compare it method by method with the compiled system of
//! the same text (whose traits are fixed-size). Only a test view: the command line, Python and
//! ep-declare run declarations at their run-time size (`ep_declare::DeclaredSystem`, `Dyn`).

use ep_core::nalgebra::{DVector, SMatrix, SVector};
use ep_core::{Error, EulerPoincare, LiePoisson, SystemInfo};
use ep_declare::{Declaration, DeclaredSystem};

/// A declaration whose state size is the type-level `N` (tests only).
#[derive(Clone, Debug)]
pub struct AtSize<const N: usize> {
    sys: DeclaredSystem,
}

/// `d` at the size `N`: an error if its state has another size, or if it has no flow.
pub fn at_size<const N: usize>(d: &Declaration) -> Result<AtSize<N>, Error> {
    let sys = DeclaredSystem::new(d)?;
    if sys.dimension() != N {
        return Err(Error::invalid(
            "state dimension",
            N,
            format!("the declaration's state has {} components", sys.dimension()),
        ));
    }
    Ok(AtSize { sys })
}

impl<const N: usize> AtSize<N> {
    /// The run-time system behind it.
    pub fn system(&self) -> &DeclaredSystem {
        &self.sys
    }
}

fn dynamic<const N: usize>(x: &SVector<f64, N>) -> DVector<f64> {
    DVector::from_column_slice(x.as_slice())
}

impl<const N: usize> LiePoisson<N> for AtSize<N> {
    fn rhs(&self, x: &SVector<f64, N>) -> SVector<f64, N> {
        SVector::from_column_slice(self.sys.rhs(&dynamic(x)).as_slice())
    }
    fn jacobian(&self, x: &SVector<f64, N>) -> SMatrix<f64, N, N> {
        SMatrix::from_column_slice(self.sys.jacobian(&dynamic(x)).as_slice())
    }
    fn energy(&self, x: &SVector<f64, N>) -> f64 {
        self.sys.energy(&dynamic(x))
    }
    fn power(&self, x: &SVector<f64, N>) -> f64 {
        self.sys.power(&dynamic(x))
    }
    fn has_force(&self) -> bool {
        self.sys.has_force()
    }
    fn conserved(&self, x: &SVector<f64, N>) -> Vec<f64> {
        self.sys.conserved(&dynamic(x))
    }
    fn conserved_names(&self) -> &'static [&'static str] {
        self.sys.conserved_names()
    }
    fn velocity(&self, x: &SVector<f64, N>) -> Vec<f64> {
        self.sys.velocity(&dynamic(x))
    }
    fn equations_latex(&self) -> &'static str {
        self.sys.equations_latex()
    }
    fn coadjoint_generator(&self, x: &SVector<f64, N>) -> Option<SVector<f64, N>> {
        self.sys
            .coadjoint_generator(x.as_slice())
            .map(|g| SVector::from_column_slice(g.as_slice()))
    }
    fn system_info(&self) -> Option<&'static SystemInfo> {
        Some(self.sys.info())
    }
}

impl<const N: usize> EulerPoincare<N> for AtSize<N> {
    fn info(&self) -> &'static SystemInfo {
        self.sys.info()
    }
    fn lagrangian(&self, xi: &[f64], a: &[f64]) -> f64 {
        self.sys.lagrangian(xi, a)
    }
    fn momentum(&self, xi: &[f64], a: &[f64]) -> Vec<f64> {
        self.sys.momentum(xi, a)
    }
    fn ad_star(&self, xi: &[f64], mu: &[f64]) -> Vec<f64> {
        self.sys.ad_star(xi, mu)
    }
    fn parameters(&self) -> Vec<(&'static str, f64)> {
        self.sys.parameters()
    }
    fn set_parameter(&mut self, name: &str, value: f64) -> Result<(), Error> {
        self.sys.set_parameter(name, value)
    }
}
