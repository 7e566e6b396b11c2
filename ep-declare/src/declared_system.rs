//! [`DeclaredSystem`]: a [`Declaration`] as a fixed-size system (`LiePoisson<N>`, hence
//! `VectorField<N>`), so every ep-core integrator takes it; [`dispatch_sized!`] picks `N` from
//! a run-time dimension.

use ep_core::nalgebra::{SMatrix, SVector};
use ep_core::{Error, EulerPoincare, LiePoisson, SystemInfo};

use crate::declaration::{flow_refusal, Declaration};

/// The state sizes [`dispatch_sized!`](crate::dispatch_sized) covers: `1..=MAX_DISPATCH_DIMENSION`.
pub const MAX_DISPATCH_DIMENSION: usize = 32;

/// A declaration whose state size is the type-level `N`.
///
/// A first-order declaration is one too: its `LiePoisson<N>` methods are those of its
/// `ep_core::FirstOrderFlow` (`rhs` the derivative, `jacobian` the exact Jacobian, no
/// invariants, no force, the energy `<mu, xi> - l`), so the integrators and the command line
/// take it unchanged; `coadjoint_generator` is `None` for it.
///
/// `conserved_names`, `equations_latex` and `system_info` return `'static` data: it is built
/// and leaked once per distinct declaration (ep-core's traits ask for `'static`; see
/// [`Declaration::system_info`]).
#[derive(Clone, Debug)]
pub struct DeclaredSystem<const N: usize> {
    decl: Declaration,
}

/// `d` as a system of state size `N`; an error if `d`'s dimension is not `N`, or if `d` is
/// first order of a shape the run-time path does not run
/// ([`FIRST_ORDER_SHAPES`](crate::FIRST_ORDER_SHAPES)).
pub fn sized<const N: usize>(d: &Declaration) -> Result<DeclaredSystem<N>, Error> {
    if let Some(e) = flow_refusal(d) {
        return Err(e);
    }
    if d.dimension() != N {
        return Err(Error::invalid(
            "state dimension",
            N,
            format!(
                "the declaration's state has {} components ({})",
                d.dimension(),
                d.state_names().join(", ")
            ),
        ));
    }
    Ok(DeclaredSystem { decl: d.clone() })
}

impl<const N: usize> DeclaredSystem<N> {
    /// The declaration.
    pub fn declaration(&self) -> &Declaration {
        &self.decl
    }
}

impl<const N: usize> LiePoisson<N> for DeclaredSystem<N> {
    #[inline]
    fn rhs(&self, x: &SVector<f64, N>) -> SVector<f64, N> {
        let mut out = SVector::<f64, N>::zeros();
        self.decl.rhs_into(x.as_slice(), out.as_mut_slice());
        out
    }

    #[inline]
    fn jacobian(&self, x: &SVector<f64, N>) -> SMatrix<f64, N, N> {
        let mut j = SMatrix::<f64, N, N>::zeros();
        self.decl
            .jacobian_column_major(x.as_slice(), j.as_mut_slice());
        j
    }

    fn energy(&self, x: &SVector<f64, N>) -> f64 {
        self.decl.energy_of(x.as_slice())
    }

    fn power(&self, x: &SVector<f64, N>) -> f64 {
        self.decl.power_of(x.as_slice())
    }

    fn has_force(&self) -> bool {
        self.decl.has_force()
    }

    fn conserved(&self, x: &SVector<f64, N>) -> Vec<f64> {
        self.decl.conserved_of(x.as_slice())
    }

    fn conserved_names(&self) -> &'static [&'static str] {
        self.decl.meta.conserved_static()
    }

    fn velocity(&self, x: &SVector<f64, N>) -> Vec<f64> {
        self.decl.velocity_of(x.as_slice())
    }

    fn equations_latex(&self) -> &'static str {
        self.decl.meta.latex_static()
    }

    /// `(xi, dl/da, 0..)`, as the macro's (`None` for a first-order declaration).
    fn coadjoint_generator(&self, x: &SVector<f64, N>) -> Option<SVector<f64, N>> {
        let gradient = self.decl.advected_gradient_of(x.as_slice())?;
        let xi = self.decl.velocity_of(x.as_slice());
        let mut g = SVector::<f64, N>::zeros();
        for (k, v) in xi.into_iter().chain(gradient).enumerate().take(N) {
            g[k] = v;
        }
        Some(g)
    }

    fn system_info(&self) -> Option<&'static SystemInfo> {
        Some(self.decl.system_info())
    }
}

impl<const N: usize> EulerPoincare<N> for DeclaredSystem<N> {
    fn info(&self) -> &'static SystemInfo {
        self.decl.system_info()
    }

    fn lagrangian(&self, xi: &[f64], a: &[f64]) -> f64 {
        self.decl.lagrangian(xi, a)
    }

    fn momentum(&self, xi: &[f64], a: &[f64]) -> Vec<f64> {
        self.decl.momentum(xi, a)
    }

    fn ad_star(&self, xi: &[f64], mu: &[f64]) -> Vec<f64> {
        self.decl.ad_star(xi, mu)
    }

    fn parameters(&self) -> Vec<(&'static str, f64)> {
        // The names interned by themselves: the whole `SystemInfo` is not leaked for them.
        let names = crate::interned::interned_strs(&self.decl.meta.info.parameters);
        names
            .iter()
            .copied()
            .zip(self.decl.parameter_values().iter().copied())
            .collect()
    }

    fn set_parameter(&mut self, name: &str, value: f64) -> Result<(), Error> {
        self.decl.set_parameter(name, value)
    }
}

/// Run `$body` with `$sys` bound to the declaration `$decl` as a [`DeclaredSystem<N>`] for its
/// dimension `N` (`1..=32`, [`MAX_DISPATCH_DIMENSION`]); evaluates to
/// `Result<T, ep_core::Error>`, an error for a dimension outside the range.
///
/// Each `N` instantiates `$body` once: keep it small (box the system behind a trait object)
/// to keep the compile time down, or list the sizes to cover after a `;`
/// (`dispatch_sized!(&d, sys => f(sys); 3 6 12)`); a dimension not listed is the same error.
///
/// ```
/// use std::collections::BTreeMap;
/// use ep_core::LiePoisson;
/// let text = "algebra = so3, velocity = [w1, w2, w3], momentum = [p1, p2, p3],
///             lagrangian = 0.5 * (w1 * w1 + 2 * w2 * w2 + 3 * w3 * w3)";
/// let d = ep_declare::declare(text, &BTreeMap::new())?;
/// let n = ep_declare::dispatch_sized!(&d, sys => sys.conserved_names().len())?;
/// assert_eq!(n, 0);
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
#[macro_export]
macro_rules! dispatch_sized {
    ($decl:expr, $sys:ident => $body:expr; $($n:literal)+) => {
        $crate::__dispatch_sized!($decl, $sys => $body; $($n)+)
    };
    ($decl:expr, $sys:ident => $body:expr) => {
        $crate::__dispatch_sized!($decl, $sys => $body;
            1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32)
    };
}

#[doc(hidden)]
#[macro_export]
macro_rules! __dispatch_sized {
    ($decl:expr, $sys:ident => $body:expr; $($n:literal)*) => {{
        let decl: &$crate::Declaration = $decl;
        match decl.dimension() {
            $($n => match $crate::sized::<$n>(decl) {
                ::core::result::Result::Ok($sys) => ::core::result::Result::Ok($body),
                ::core::result::Result::Err(e) => ::core::result::Result::Err(e),
            },)*
            other => ::core::result::Result::Err($crate::unsupported_dimension(other, &[$($n),*])),
        }
    }};
}

/// The error of [`dispatch_sized!`] for a dimension it does not cover (`covered`).
#[doc(hidden)]
pub fn unsupported_dimension(n: usize, covered: &[usize]) -> Error {
    let sizes: Vec<String> = covered.iter().map(ToString::to_string).collect();
    Error::invalid(
        "state dimension",
        n,
        format!(
            "run-time declarations run here with state sizes {}",
            sizes.join(", ")
        ),
    )
}
