//! [`Declaration`]: a checked, derived declaration with its compiled tapes and parameter
//! values, evaluated on plain slices.

use std::sync::Arc;

use ep_core::Error;

use crate::backend::Backend;
use crate::compile::{Compiled, Solve};
use crate::declared_first_order::{DeclaredFirstOrder, FirstOrderParts};
use crate::first_order::FirstOrderCompiled;
use crate::first_order_flow::SliceFlow;
use crate::info::Meta;
use crate::tape::Tape;
use crate::velocity;

/// The parameter registers of a specialized tape: none, the values are constants.
const FIXED: &[f64] = &[];

/// A system declared at run time: what `#[euler_poincare(...)]` derives for the same text,
/// with every method evaluated by a register tape instead of compiled code.
///
/// A first-order (gauge) Lagrangian, linear in the velocity, is a declaration too: its state
/// is the flow's (the configuration, then the group entries `ep_core::FirstOrderFlow`
/// carries), [`Declaration::rhs`] and [`Declaration::jacobian`] are that flow's derivative
/// and exact Jacobian, [`Declaration::energy`] is `<mu(a), xi> - l` at the solved velocity,
/// and it declares no invariants (the checks refuse `conserved(..)` on it). It runs at any
/// shape (ep-core's `FirstOrderFlowOf` at `Dyn`); [`Declaration::first_order_system`] gives it
/// as a sized `ep_core::FirstOrder<A, D>` for Rust's `FirstOrderFlow`.
///
/// Cloning is cheap (the tapes and metadata are shared); parameter values are per clone.
#[derive(Clone, Debug)]
pub struct Declaration {
    pub(crate) body: Body,
    pub(crate) meta: Arc<Meta>,
    pub(crate) params: Vec<f64>,
    /// What evaluates it; [`Backend::Native`] only when its code was made.
    pub(crate) backend: Backend,
}

/// What a declaration evaluates with.
#[derive(Clone, Debug)]
pub(crate) enum Body {
    /// A regular Lagrangian: Lie–Poisson tapes.
    Regular {
        /// The tapes with parameter registers, with their native code when the declaration
        /// has it (evaluated then, with [`Declaration::params`] in the parameter registers:
        /// new parameter values need no new code).
        generic: Arc<Compiled>,
        /// The same specialized to [`Declaration::params`] (what the tape back end evaluates).
        compiled: Arc<Compiled>,
    },
    /// A first-order Lagrangian: constraint, advection and partial-derivative tapes.
    FirstOrder(FirstOrderBody),
}

/// The first-order part of a declaration.
#[derive(Clone, Debug)]
pub(crate) struct FirstOrderBody {
    /// The tapes with parameter registers.
    pub generic: Arc<FirstOrderCompiled>,
    /// The same specialized, with the metadata and gauge (and native code, compiled for these
    /// parameter values, with [`Backend::Native`]).
    pub parts: FirstOrderParts,
    /// What evaluates `parts`.
    pub backend: Backend,
    /// `(A, D, G)`.
    pub shape: (usize, usize, usize),
    /// The flow of `parts` at its run-time sizes, or why there is none (an algebra and group
    /// the flow refuses): the evaluations on slices return it.
    pub flow: Result<Arc<SliceFlow>, Error>,
}

impl FirstOrderBody {
    /// The body of `generic` at the parameter values `params`.
    pub fn new(
        generic: Arc<FirstOrderCompiled>,
        meta: Arc<Meta>,
        gauge: &'static [(usize, f64)],
        flow_group: usize,
        params: &[f64],
        backend: Backend,
    ) -> FirstOrderBody {
        let specialized = generic.specialize(params);
        let (compiled, backend) = match backend {
            Backend::Native => match specialized.with_native() {
                Ok(native) => (native, Backend::Native),
                Err(_) => (specialized, Backend::Tape),
            },
            Backend::Tape => (specialized, Backend::Tape),
        };
        let parts = FirstOrderParts {
            compiled: Arc::new(compiled),
            meta,
            gauge,
        };
        let shape = (generic.config_len, generic.dim, flow_group);
        let flow = SliceFlow::new(parts.clone()).map(Arc::new);
        FirstOrderBody {
            generic,
            parts,
            backend,
            shape,
            flow,
        }
    }

    fn state_len(&self) -> usize {
        let (a, _, g) = self.shape;
        a + g * g
    }
}

impl Declaration {
    /// What evaluates this declaration.
    pub fn backend(&self) -> Backend {
        self.backend
    }

    /// The same declaration evaluated by `backend` (compiling its native code if it has none
    /// yet): both give the same values bit for bit. An error when native code cannot be made
    /// on this host.
    pub fn with_backend(&self, backend: Backend) -> Result<Declaration, Error> {
        let refused = |why: String| Error::invalid("backend", "native", why);
        let mut d = self.clone();
        match &mut d.body {
            Body::Regular { generic, .. } => {
                if backend == Backend::Native && !generic.rhs.is_native() {
                    *generic = Arc::new(generic.with_native().map_err(refused)?);
                }
            }
            Body::FirstOrder(f) => {
                if f.backend != backend {
                    *f = FirstOrderBody::new(
                        f.generic.clone(),
                        f.parts.meta.clone(),
                        f.parts.gauge,
                        f.shape.2,
                        &self.params,
                        backend,
                    );
                    if f.backend != backend {
                        return Err(refused(
                            "native code cannot be made on this host".to_string(),
                        ));
                    }
                }
            }
        }
        d.backend = backend;
        Ok(d)
    }

    /// The regular tapes to evaluate and the parameter values they read: the generic ones
    /// with the values (native code), or the specialized ones with none (the tape).
    fn regular(&self) -> Option<(&Compiled, &[f64])> {
        match &self.body {
            Body::Regular { generic, .. } if self.backend == Backend::Native => {
                Some((generic, &self.params))
            }
            Body::Regular { compiled, .. } => Some((compiled, FIXED)),
            Body::FirstOrder(_) => None,
        }
    }

    /// N, the length of the state `x = (mu, a, g)` (first order: `(a, g)`, the flow's).
    pub fn dimension(&self) -> usize {
        match &self.body {
            Body::Regular { compiled, .. } => compiled.state_len,
            Body::FirstOrder(f) => f.state_len(),
        }
    }

    /// The state's component names: momenta, advected components, group entries (the macro's
    /// state layout). First order: advected components and group entries, then the entries
    /// `g<row><column>` of the group matrix the flow carries, if it does.
    pub fn state_names(&self) -> &[String] {
        &self.meta.info.state
    }

    /// Whether the Lagrangian is first order (linear in the velocity, with a gauge).
    pub fn is_first_order(&self) -> bool {
        matches!(self.body, Body::FirstOrder(_))
    }

    /// A first-order declaration's shape `(A, D, G)`: configuration length, algebra
    /// dimension, and the size of the group matrix its flow carries (`None` for a regular one).
    pub fn first_order_shape(&self) -> Option<(usize, usize, usize)> {
        match &self.body {
            Body::Regular { .. } => None,
            Body::FirstOrder(f) => Some(f.shape),
        }
    }

    /// A first-order declaration as an `ep_core::FirstOrder<A, D>` (for
    /// `ep_core::FirstOrderFlow`, any shape), at the current parameter values; an error if the
    /// declaration is regular or its sizes are not `(A, D)`.
    pub fn first_order_system<const A: usize, const D: usize>(
        &self,
    ) -> Result<DeclaredFirstOrder<A, D>, Error> {
        match &self.body {
            Body::FirstOrder(f) => DeclaredFirstOrder::new(f.parts.clone()),
            Body::Regular { .. } => Err(Error::invalid(
                "declaration",
                "regular",
                "the Lagrangian is regular (its velocity follows from the momentum): it is a \
                 LiePoisson system (ep_declare::sized), not a FirstOrder one",
            )),
        }
    }

    /// The parameters, in order of first use in the text.
    pub fn parameter_names(&self) -> &[String] {
        &self.meta.info.parameters
    }

    /// The parameter values, in the order of [`Declaration::parameter_names`].
    pub fn parameter_values(&self) -> &[f64] {
        &self.params
    }

    /// Set parameter `name` to `value` (finite), as the macro systems' `set_parameter`.
    pub fn set_parameter(&mut self, name: &str, value: f64) -> Result<(), Error> {
        let Some(k) = self.meta.info.parameters.iter().position(|p| p == name) else {
            return Err(Error::UnknownParameter {
                name: name.to_string(),
            });
        };
        if !value.is_finite() {
            return Err(Error::invalid(
                "parameter",
                value,
                format!("`{name}` must be finite"),
            ));
        }
        let mut params = self.params.clone();
        params[k] = value;
        self.set_values(params);
        Ok(())
    }

    /// Every parameter value at once (`params`: one finite value per parameter, in order):
    /// the specialized tapes anew; a regular declaration's native code reads the values at
    /// run time and is kept, a first-order one's is compiled for the new values.
    pub(crate) fn set_values(&mut self, params: Vec<f64>) {
        if params == self.params {
            return;
        }
        self.body = match &self.body {
            Body::Regular { generic, .. } => Body::Regular {
                compiled: Arc::new(generic.specialize(&params)),
                generic: generic.clone(),
            },
            Body::FirstOrder(f) => Body::FirstOrder(FirstOrderBody::new(
                f.generic.clone(),
                f.parts.meta.clone(),
                f.parts.gauge,
                f.shape.2,
                &params,
                f.backend,
            )),
        };
        self.params = params;
    }

    /// Whether the declaration has a force (`force = [..]`): then its energy changes at the
    /// rate [`Declaration::power`], as the macro's `has_force()` says.
    pub fn has_force(&self) -> bool {
        match &self.body {
            Body::Regular { compiled, .. } => compiled.power.is_some(),
            Body::FirstOrder(_) => false,
        }
    }

    /// The declared invariants' names, in declaration order.
    pub fn conserved_names(&self) -> &[String] {
        &self.meta.info.conserved
    }

    /// `so3`, `se3`, `so31`, `poincare`, `so(N)` and `se(N)` as `so(4)`, .., or `declared`.
    pub fn algebra_name(&self) -> &str {
        self.meta.info.algebra
    }

    /// The algebra's dimension n (the number of momenta).
    pub fn algebra_dimension(&self) -> usize {
        self.meta.info.velocity.len()
    }

    /// The derived EP equations in LaTeX: the same text as the macro's `equations_latex()`.
    pub fn equations_latex(&self) -> String {
        self.meta.equations_latex.clone()
    }

    /// The derived equations in readable Unicode, one per line (the macro's
    /// `SystemInfo::equations_unicode`).
    pub fn equations_text(&self) -> String {
        self.meta.info.equations_unicode.clone()
    }

    /// The metadata ep-core's traits ask for, leaked once per distinct declaration (see
    /// `Meta::leak`).
    pub fn system_info(&self) -> &'static ep_core::SystemInfo {
        self.meta.leak()
    }

    /// How many tape operations one right-hand side and one Jacobian evaluation run (first
    /// order: constraint and advection, and constraint and partial derivatives; the gauge
    /// solve's elimination is not a tape).
    pub fn op_counts(&self) -> (usize, usize) {
        self.per_evaluation(Tape::op_count)
    }

    /// How many runs of one kind (interpreter dispatches) those operations make.
    pub fn run_counts(&self) -> (usize, usize) {
        self.per_evaluation(Tape::run_count)
    }

    /// `count` summed over the tapes one right-hand side and one Jacobian evaluation run.
    fn per_evaluation(&self, count: impl Fn(&Tape) -> usize) -> (usize, usize) {
        match &self.body {
            Body::Regular { compiled, .. } => (count(&compiled.rhs), count(&compiled.jacobian)),
            Body::FirstOrder(f) => {
                let c = &f.parts.compiled;
                let k = count(&c.constraint);
                (k + count(&c.advection), k + count(&c.partials))
            }
        }
    }

    /// The state's length, and for a first-order declaration that its flow runs here.
    fn check_len(&self, x: &[f64]) -> Result<(), Error> {
        if let Body::FirstOrder(f) = &self.body {
            f.flow.as_ref().map_err(Clone::clone)?;
        }
        let n = self.dimension();
        if x.len() == n {
            return Ok(());
        }
        Err(Error::invalid(
            "state",
            format!("{} components", x.len()),
            format!(
                "this declaration's state has {n} components ({})",
                self.meta.info.state.join(", ")
            ),
        ))
    }

    /// `dx/dt` at `x`.
    pub fn rhs(&self, x: &[f64]) -> Result<Vec<f64>, Error> {
        self.check_len(x)?;
        let mut out = vec![0.0; x.len()];
        self.rhs_into(x, &mut out);
        Ok(out)
    }

    /// `d rhs / d x` at `x`, row-major `N × N`.
    pub fn jacobian(&self, x: &[f64]) -> Result<Vec<f64>, Error> {
        self.check_len(x)?;
        let n = x.len();
        let mut out = vec![0.0; n * n];
        self.jacobian_each(x, |r, c, v| out[r * n + c] = v);
        Ok(out)
    }

    /// The energy `h = <mu, xi> - l` at `x` (first order: at the solved velocity, where it is
    /// `-l(0, a)`, conserved by the flow).
    pub fn energy(&self, x: &[f64]) -> Result<f64, Error> {
        self.check_len(x)?;
        Ok(self.energy_of(x))
    }

    /// `dh/dt = <f, xi>`, the power of the declared force (0 without `force`).
    pub fn power(&self, x: &[f64]) -> Result<f64, Error> {
        self.check_len(x)?;
        Ok(self.power_of(x))
    }

    /// The declared invariants at `x`, in declaration order.
    pub fn conserved(&self, x: &[f64]) -> Result<Vec<f64>, Error> {
        self.check_len(x)?;
        Ok(self.conserved_of(x))
    }

    /// The velocity `xi(x)` (closed form, solved from `mu = dl/dxi`, or first order the gauge
    /// solve of `K(a) xi = b(a)`; NaN where there is none).
    pub fn velocity(&self, x: &[f64]) -> Result<Vec<f64>, Error> {
        self.check_len(x)?;
        Ok(self.velocity_of(x))
    }

    // The unchecked evaluations, for `DeclaredSystem` (whose state has the right length by type).

    pub(crate) fn rhs_into(&self, x: &[f64], out: &mut [f64]) {
        let (c, p) = match (&self.body, self.regular()) {
            (_, Some(regular)) => regular,
            (Body::FirstOrder(f), None) => {
                return flow_or_nan(f, out, |flow, out| flow.rhs(x, out))
            }
            (Body::Regular { .. }, None) => return out.fill(f64::NAN),
        };
        match &c.solve {
            None => c.rhs.eval(x, p, out),
            Some(s) => {
                let (inputs, _) = with_velocity(c, s, p, x, false);
                c.rhs.eval(&inputs, p, out)
            }
        }
    }

    /// The Jacobian into `out`, column-major `N × N`, which holds zeros where the Jacobian
    /// is structurally zero.
    pub(crate) fn jacobian_column_major(&self, x: &[f64], out: &mut [f64]) {
        let (c, p) = match (&self.body, self.regular()) {
            (_, Some(regular)) => regular,
            (Body::FirstOrder(f), None) => {
                return flow_or_nan(f, out, |flow, out| flow.jacobian_column_major(x, out))
            }
            (Body::Regular { .. }, None) => return out.fill(f64::NAN),
        };
        let slots = &c.jacobian_column_major;
        match (&c.solve, c.jacobian_reads_velocity) {
            (Some(s), true) => {
                let (inputs, _) = with_velocity(c, s, p, x, true);
                c.jacobian.eval_scatter(&inputs, p, out, slots)
            }
            _ => c.jacobian.eval_scatter(x, p, out, slots),
        }
    }

    pub(crate) fn jacobian_each(&self, x: &[f64], mut sink: impl FnMut(usize, usize, f64)) {
        let (c, p) = match (&self.body, self.regular()) {
            (_, Some(regular)) => regular,
            (Body::FirstOrder(f), None) => {
                let n = x.len();
                let mut column_major = vec![0.0; n * n];
                flow_or_nan(f, &mut column_major, |flow, out| {
                    flow.jacobian_column_major(x, out)
                });
                for (k, v) in column_major.into_iter().enumerate() {
                    sink(k % n, k / n, v);
                }
                return;
            }
            (Body::Regular { .. }, None) => return,
        };
        let entries = &c.jacobian_entries;
        let mut put = |k: usize, v: f64| {
            let (r, col) = entries[k];
            sink(r, col, v);
        };
        match (&c.solve, c.jacobian_reads_velocity) {
            (Some(s), true) => {
                let (inputs, _) = with_velocity(c, s, p, x, true);
                c.jacobian.eval_each(&inputs, p, &mut put)
            }
            _ => c.jacobian.eval_each(x, p, &mut put),
        }
    }

    pub(crate) fn energy_of(&self, x: &[f64]) -> f64 {
        match (&self.body, self.regular()) {
            (_, Some((c, p))) => scalar(c, p, &c.energy, x),
            (Body::FirstOrder(f), None) => f.flow.as_ref().map_or(f64::NAN, |flow| flow.energy(x)),
            (Body::Regular { .. }, None) => f64::NAN,
        }
    }

    pub(crate) fn power_of(&self, x: &[f64]) -> f64 {
        match self.regular() {
            Some((c, p)) => match &c.power {
                Some(power) => scalar(c, p, power, x),
                None => 0.0,
            },
            None => 0.0,
        }
    }

    pub(crate) fn conserved_of(&self, x: &[f64]) -> Vec<f64> {
        match self.regular() {
            Some((c, p)) => c.conserved.eval_vec(x, p),
            None => Vec::new(),
        }
    }

    pub(crate) fn velocity_of(&self, x: &[f64]) -> Vec<f64> {
        match (&self.body, self.regular()) {
            (_, Some((c, p))) => state_vec(c, p, &c.velocity, x),
            (Body::FirstOrder(f), None) => match &f.flow {
                Ok(flow) => flow.velocity(x),
                Err(_) => vec![f64::NAN; self.algebra_dimension()],
            },
            (Body::Regular { .. }, None) => vec![f64::NAN; self.algebra_dimension()],
        }
    }

    /// `dl/da` at the state (regular only: a first-order flow is not on a coadjoint orbit of
    /// the Lie–Poisson kind).
    pub(crate) fn advected_gradient_of(&self, x: &[f64]) -> Option<Vec<f64>> {
        let (c, p) = self.regular()?;
        Some(state_vec(c, p, &c.advected_gradient, x))
    }

    /// `l(xi, a)` (`a`: the state after the momenta; first order: the configuration, the
    /// state without the entries of the group matrix the flow carries). NaN for lengths
    /// that do not fit.
    pub fn lagrangian(&self, xi: &[f64], a: &[f64]) -> f64 {
        let inputs: Vec<f64> = xi.iter().chain(a).copied().collect();
        match (&self.body, self.regular()) {
            (_, Some((c, p))) => slice_tape(&c.lagrangian, p, &inputs)[0],
            (Body::FirstOrder(f), None) => {
                slice_tape(&f.parts.compiled.lagrangian, FIXED, &inputs)[0]
            }
            (Body::Regular { .. }, None) => f64::NAN,
        }
    }

    /// `dl/dxi(xi, a)` (first order: `mu(a)`, whatever `xi`; `a` the configuration).
    pub fn momentum(&self, xi: &[f64], a: &[f64]) -> Vec<f64> {
        match (&self.body, self.regular()) {
            (_, Some((c, p))) => {
                let inputs: Vec<f64> = xi.iter().chain(a).copied().collect();
                slice_tape(&c.momentum, p, &inputs)
            }
            (Body::FirstOrder(f), None) => {
                let mu = &f.parts.compiled.momentum;
                if xi.len() != self.algebra_dimension() {
                    return vec![f64::NAN; mu.output_len()];
                }
                slice_tape(mu, FIXED, a)
            }
            (Body::Regular { .. }, None) => vec![f64::NAN; self.algebra_dimension()],
        }
    }

    /// `ad*_xi mu`.
    pub fn ad_star(&self, xi: &[f64], mu: &[f64]) -> Vec<f64> {
        let inputs: Vec<f64> = xi.iter().chain(mu).copied().collect();
        match (&self.body, self.regular()) {
            (_, Some((c, p))) => slice_tape(&c.ad_star, p, &inputs),
            (Body::FirstOrder(f), None) => slice_tape(&f.parts.compiled.ad_star, FIXED, &inputs),
            (Body::Regular { .. }, None) => vec![f64::NAN; self.algebra_dimension()],
        }
    }
}

/// `eval(flow, out)`, or NaN in `out` without a flow (unreachable through the checked methods
/// and [`crate::sized`], which refuse such a declaration).
fn flow_or_nan(f: &FirstOrderBody, out: &mut [f64], eval: impl FnOnce(&SliceFlow, &mut [f64])) {
    match &f.flow {
        Ok(flow) => eval(flow.as_ref(), out),
        Err(_) => out.fill(f64::NAN),
    }
}

/// The first-order flow's refusal, if `d` is first order without one.
pub(crate) fn flow_refusal(d: &Declaration) -> Option<Error> {
    match &d.body {
        Body::FirstOrder(f) => f.flow.as_ref().err().cloned(),
        Body::Regular { .. } => None,
    }
}

/// `tape` (an output of `c`) at `x`, with the parameter values `p`.
fn scalar(c: &Compiled, p: &[f64], tape: &Tape, x: &[f64]) -> f64 {
    let mut out = [0.0];
    match &c.solve {
        None => tape.eval(x, p, &mut out),
        Some(s) => {
            let (inputs, _) = with_velocity(c, s, p, x, false);
            tape.eval(&inputs, p, &mut out)
        }
    }
    out[0]
}

fn state_vec(c: &Compiled, p: &[f64], tape: &Tape, x: &[f64]) -> Vec<f64> {
    match &c.solve {
        None => tape.eval_vec(x, p),
        Some(s) => {
            let (inputs, _) = with_velocity(c, s, p, x, false);
            tape.eval_vec(&inputs, p)
        }
    }
}

/// `x ++ xi` (and `++ d xi / d x` with `derivative`) for a run-time solve, and `xi`.
fn with_velocity(
    c: &Compiled,
    s: &Solve,
    p: &[f64],
    x: &[f64],
    derivative: bool,
) -> (Vec<f64>, Vec<f64>) {
    let n = c.dim;
    let (xi, h) = velocity::solve(s, n, p, x);
    let mut inputs = Vec::with_capacity(x.len() * (n + 1) + n);
    inputs.extend_from_slice(x);
    inputs.extend_from_slice(&xi);
    if derivative {
        inputs.extend(velocity::derivative(s, n, p, x, &xi, h));
    }
    (inputs, xi)
}

/// NaN outputs for inputs of the wrong length (the `EulerPoincare` methods return no
/// `Result`).
fn slice_tape(tape: &Tape, p: &[f64], inputs: &[f64]) -> Vec<f64> {
    if inputs.len() != tape.inputs {
        return vec![f64::NAN; tape.output_len()];
    }
    tape.eval_vec(inputs, p)
}
