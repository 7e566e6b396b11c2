//! A system's metadata, as `#[euler_poincare]` (or a run-time declaration) records it: the
//! algebra, its structure constants, the representations and every name, so that tools (the
//! CLI, reconstruction, stability analysis, the generated self-tests) can work with any system
//! without knowing its type. Plain data with no dependency in the crate: the traits that hand
//! it out ([`EulerPoincare::info`](crate::EulerPoincare::info),
//! [`LiePoisson::system_info`](crate::LiePoisson::system_info)) sit above it in `system.rs`.

/// One advected quantity of a system.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AdvectedInfo {
    /// Its name in the declaration, e.g. `"gamma"`.
    pub name: &'static str,
    /// Its components, e.g. `["g1", "g2", "g3"]`.
    pub components: &'static [&'static str],
    /// The representation's name: `"vector"`, `"adjoint"` or `"explicit"`.
    pub rep_name: &'static str,
    /// The nonzero entries `(i, r, s, value)` of the representation matrices:
    /// `rho(e_i)[r][s] = value`.
    pub rep: &'static [(usize, usize, usize, f64)],
}

/// How the macro inverted the Legendre map `mu = dl/dxi`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum LegendreInversion {
    /// The Hessian in xi is diagonal and independent of xi: `xi` is a closed-form expression.
    Explicit,
    /// The Hessian is independent of xi but not diagonal: a generated LU solve at run time.
    LinearSolve,
    /// The Lagrangian is not quadratic in xi: Newton's method at run time on the generated
    /// Hessian (the Jacobian stays exact through the implicit-function theorem).
    Newton,
    /// The Lagrangian is linear in xi (first order): no inverse; the EP equation is the
    /// constraint `K(a) xi = b(a)` solved with the declared gauge (see [`crate::first_order`]).
    FirstOrder,
}

/// Static description of a system: what the attribute (or the run-time declaration) said and
/// what the derivation found, so tools need not know the system's type.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SystemInfo {
    /// The struct's name.
    pub name: &'static str,
    /// `"so3"`, `"se3"`, `"so31"`, `"poincare"`, `"so(4)"`, `"se(3)"`, .. or `"declared"`.
    pub algebra: &'static str,
    /// Basis names in order.
    pub basis: &'static [&'static str],
    /// The nonzero structure constants `(i, j, k, c_ij^k)`, `[e_i, e_j] = sum_k c_ij^k e_k`
    /// (exact rationals, stored as the nearest f64).
    pub structure_constants: &'static [(usize, usize, usize, f64)],
    /// Velocity component names (xi), basis order.
    pub velocity: &'static [&'static str],
    /// Momentum component names (mu), basis order.
    pub momentum: &'static [&'static str],
    /// The advected quantities in declaration order.
    pub advected: &'static [AdvectedInfo],
    /// The group element's entries when the Lagrangian depends on g (`group = [..]`), row by
    /// row in the defining representation ([`SystemInfo::matrices`]; an affine matrix's
    /// constant last row left out); empty for an invariant Lagrangian.
    pub group: &'static [&'static str],
    /// The struct's `f64` fields (the parameters), declaration order.
    pub parameters: &'static [&'static str],
    /// State component names: momenta, then advected components, then group entries (on the
    /// first-order path no momenta: its state is the configuration, advected components then
    /// group entries).
    pub state: &'static [&'static str],
    /// Declared invariant names.
    pub conserved: &'static [&'static str],
    /// How the Legendre map is inverted.
    pub legendre: LegendreInversion,
    /// The derived equations in readable Unicode.
    pub equations_unicode: &'static str,
    /// The reduced Lagrangian as declared, in readable Unicode.
    pub lagrangian_unicode: &'static str,
    /// The defining matrices of a built-in algebra (one per basis element, row-major, each
    /// `group_dim × group_dim`), from which its structure constants were computed: what the
    /// group reconstruction `dg/dt = g xi` multiplies. For a declared algebra, the faithful
    /// representation given in `group(names = [..], rep(..))`, or empty without one.
    pub matrices: &'static [&'static [f64]],
    /// The size of the defining matrices (3 for so3, 4 for se3 and so31, 5 for poincare; for a
    /// declared algebra that of its group representation, or 0 without one).
    pub group_dim: usize,
    /// The declaration's text, the inside of `#[euler_poincare(...)]` (as the macro's tokens,
    /// or the run-time declaration's text): what exporting a system derives its equations from
    /// again (`ep export`, `ep_declare::export`). Empty for a system written by hand.
    pub declaration: &'static str,
}

/// `[xi, eta]` from a table of structure constants.
pub fn bracket(
    structure_constants: &[(usize, usize, usize, f64)],
    xi: &[f64],
    eta: &[f64],
) -> Vec<f64> {
    let mut out = vec![0.0; xi.len()];
    for &(i, j, k, c) in structure_constants {
        out[k] += c * xi[i] * eta[j];
    }
    out
}
