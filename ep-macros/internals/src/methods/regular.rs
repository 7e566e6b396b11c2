//! The methods of a regular Lagrangian: `LiePoisson<N>` (`rhs`, `jacobian`, `energy`, `power`,
//! `conserved`, `velocity`, `coadjoint_generator`), `EulerPoincare<N>` (`lagrangian`,
//! `momentum`, `ad_star`), `ParamJacobian<N, P>`, the `input_jacobian` of a controlled
//! system, and the run-time velocity solve when `mu = dl/dxi` has no closed-form inverse.

use super::method::{Method, Prologue, Slice};
use crate::checked::CheckedSystem;
use crate::derive::{Derived, Inverse};
use crate::symbolic::Expr;

/// How a state method's velocity prologue obtains `xi`.
#[derive(Clone, Debug)]
pub enum VelocityForm {
    /// `xi(mu, a)` in closed form: computed (one program over the state) and bound to the
    /// velocity symbols before the outputs.
    ClosedForm(Vec<Expr>),
    /// Solved at run time from `dl/dxi(xi, a) = mu` ([`legendre_residual`]): two Newton steps
    /// from `xi = 0` when `quadratic` (the Hessian does not depend on xi), otherwise
    /// `ep_core::legendre::invert`. For `d xi / d x` the prologue also computes
    /// `d mu / d a` (`dmu_da`, row-major `n × (N - n)`, over the state and the velocity) and
    /// solves with the Hessian the solve returned: `dxi/dmu = H^-1`, `dxi/da = -H^-1 dmu/da`,
    /// bound to the symbols `dxi_dx` (`n × N`).
    Solved {
        /// Whether the Hessian is independent of xi.
        quadratic: bool,
        /// `d mu_i / d a_l`, row-major.
        dmu_da: Vec<Expr>,
        /// The symbols `d xi^i / d x_l` the Jacobian reads.
        dxi_dx: Vec<Vec<Expr>>,
    },
}

/// The methods of a regular declaration (`State` inputs are the slice `x`: momenta, advected
/// components, group entries).
#[derive(Clone, Debug)]
pub struct RegularMethods {
    /// How the velocity prologue obtains `xi`.
    pub velocity_form: VelocityForm,
    /// `rhs(x)`: `F(x)`, N outputs.
    pub rhs: Method,
    /// `jacobian(x)`: the nonzero entries of `dF/dx`, placed at [`RegularMethods::jacobian_at`].
    pub jacobian: Method,
    /// `(row, column)` of each Jacobian output.
    pub jacobian_at: Vec<(usize, usize)>,
    /// `energy(x)`: `h = <mu, xi> - l`.
    pub energy: Method,
    /// `power(x)`: `<f, xi>`, for a declaration with `force = [..]` (whose `has_force()` is
    /// true); without one the trait's default (0, `false`).
    pub power: Option<Method>,
    /// `conserved(x)`: the declared invariants, in declaration order.
    pub conserved: Method,
    /// Their names.
    pub conserved_names: Vec<String>,
    /// `velocity(x)`: `xi`.
    pub velocity: Method,
    /// `coadjoint_generator(x)`: `dl/da`, returned after `xi` (and zeros up to N).
    pub coadjoint_generator: Method,
    /// `lagrangian(xi, a)`: `l` as declared (`a`: advected components, then group entries).
    pub lagrangian: Method,
    /// `momentum(xi, a)`: the Legendre map `dl/dxi`.
    pub momentum: Method,
    /// `ad_star(xi, mu)`.
    pub ad_star: Method,
    /// `param_jacobian(x)`: the nonzero entries of `dF/dp` (columns: the fields in order),
    /// placed at [`RegularMethods::param_jacobian_at`].
    pub param_jacobian: Method,
    /// `(row, field)` of each parameter-Jacobian output.
    pub param_jacobian_at: Vec<(usize, usize)>,
    /// `input_jacobian(t, x, u)` of a controlled system: the nonzero entries of `dF/du`.
    pub input_jacobian: Method,
    /// `(row, input)` of each input-Jacobian output.
    pub input_jacobian_at: Vec<(usize, usize)>,
}

/// The methods of the regular declaration `decl` as derived in `d`.
pub fn regular(decl: &CheckedSystem, d: &Derived) -> RegularMethods {
    let syms = &d.syms;
    let state = || {
        vec![Slice {
            name: "x",
            symbols: syms.state(),
        }]
    };
    let on_state = |prologue: Prologue, outputs: Vec<Expr>| Method {
        inputs: state(),
        prologue,
        outputs,
    };
    let on_slices = |slices: Vec<(&'static str, Vec<Expr>)>, outputs: Vec<Expr>| Method {
        inputs: slices
            .into_iter()
            .map(|(name, symbols)| Slice { name, symbols })
            .collect(),
        prologue: Prologue::None,
        outputs,
    };
    let velocity_form = match &d.legendre.inverse {
        Inverse::Explicit(xi) => VelocityForm::ClosedForm(xi.clone()),
        Inverse::Solve { quadratic } => VelocityForm::Solved {
            quadratic: *quadratic,
            dmu_da: d.legendre.dmu_da.iter().flatten().copied().collect(),
            dxi_dx: syms.dxi_dx.clone(),
        },
    };
    let jacobian_prologue = if d.jacobian.reads_velocity {
        Prologue::VelocityAndDerivative
    } else {
        Prologue::None
    };
    let param_entries: Vec<Expr> = d.param_jacobian.entries.iter().map(|e| e.2).collect();
    let param_prologue = match &d.param_jacobian.implicit {
        Some(_) if !param_entries.is_empty() => Prologue::VelocityAndParameterDerivative,
        _ => Prologue::None,
    };
    let input_entries: Vec<Expr> = d.input_jacobian.entries.iter().map(|e| e.2).collect();
    let input_prologue = if d.input_jacobian.reads_velocity && !input_entries.is_empty() {
        Prologue::Velocity
    } else {
        Prologue::None
    };
    let configuration = syms.configuration();
    RegularMethods {
        velocity_form,
        rhs: on_state(Prologue::Velocity, d.rhs.clone()),
        jacobian: on_state(
            jacobian_prologue,
            d.jacobian.entries.iter().map(|e| e.2).collect(),
        ),
        jacobian_at: d.jacobian.entries.iter().map(|e| (e.0, e.1)).collect(),
        energy: on_state(Prologue::Velocity, vec![d.energy]),
        power: (!decl.force.is_empty()).then(|| on_state(Prologue::Velocity, vec![d.power])),
        conserved: on_state(Prologue::None, d.invariants.clone()),
        conserved_names: decl
            .conserved
            .iter()
            .map(|c| crate::checked::display_name(&c.name))
            .collect(),
        velocity: on_state(Prologue::Velocity, syms.velocity.clone()),
        coadjoint_generator: on_state(Prologue::Velocity, d.advected_gradient.clone()),
        lagrangian: on_slices(
            vec![("xi", syms.velocity.clone()), ("a", configuration.clone())],
            vec![d.lagrangian],
        ),
        momentum: on_slices(
            vec![("xi", syms.velocity.clone()), ("a", configuration)],
            d.legendre.momentum_map.clone(),
        ),
        ad_star: on_slices(
            vec![("xi", syms.velocity.clone()), ("mu", syms.momentum.clone())],
            d.ad_star.clone(),
        ),
        param_jacobian: on_state(param_prologue, param_entries),
        param_jacobian_at: d
            .param_jacobian
            .entries
            .iter()
            .map(|e| (e.0, e.1))
            .collect(),
        input_jacobian: on_state(input_prologue, input_entries),
        input_jacobian_at: d
            .input_jacobian
            .entries
            .iter()
            .map(|e| (e.0, e.1))
            .collect(),
    }
}

/// What the run-time velocity solve evaluates, `None` for a closed-form velocity: over the
/// state `x` and a trial velocity `__ep_v`, the residual `dl/dxi(xi, a) - mu` (n outputs),
/// then the Hessian `d²l/dxi²` row-major (n × n). Builds the residuals in `d`'s pool.
pub fn legendre_residual(d: &mut Derived) -> Option<Method> {
    if let Inverse::Explicit(_) = d.legendre.inverse {
        return None;
    }
    let mut outputs = Vec::new();
    for i in 0..d.syms.velocity.len() {
        let r = d.pool.sub(d.legendre.momentum_map[i], d.syms.momentum[i]);
        outputs.push(r);
    }
    outputs.extend(d.legendre.hessian.iter().flatten().copied());
    Some(Method {
        inputs: vec![
            Slice {
                name: "x",
                symbols: d.syms.state(),
            },
            Slice {
                name: "__ep_v",
                symbols: d.syms.velocity.clone(),
            },
        ],
        prologue: Prologue::None,
        outputs,
    })
}
