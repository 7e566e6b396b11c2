//! [`Declaration`]: a checked, derived declaration with its compiled tapes and parameter
//! values, evaluated on plain slices.

use std::sync::Arc;

use ep_core::Error;

use crate::compile::{Compiled, Solve};
use crate::info::Meta;
use crate::tape::Tape;
use crate::velocity;

/// The parameter registers of a specialized tape: none, the values are constants.
const FIXED: &[f64] = &[];

/// A system declared at run time: what `#[euler_poincare(...)]` derives for the same text,
/// with every method evaluated by a register tape instead of compiled code.
///
/// Cloning is cheap (the tapes and metadata are shared); parameter values are per clone.
#[derive(Clone, Debug)]
pub struct Declaration {
    /// The tapes with parameter registers.
    pub(crate) generic: Arc<Compiled>,
    /// The same specialized to [`Declaration::params`] (what is evaluated).
    pub(crate) compiled: Arc<Compiled>,
    pub(crate) meta: Arc<Meta>,
    pub(crate) params: Vec<f64>,
}

impl Declaration {
    /// N, the length of the state `x = (mu, a, g)`.
    pub fn dimension(&self) -> usize {
        self.compiled.state_len
    }

    /// The state's component names: momenta, advected components, group entries (the macro's
    /// state layout).
    pub fn state_names(&self) -> &[String] {
        &self.meta.state
    }

    /// The parameters, in order of first use in the text.
    pub fn parameter_names(&self) -> &[String] {
        &self.meta.parameters
    }

    /// The parameter values, in the order of [`Declaration::parameter_names`].
    pub fn parameter_values(&self) -> &[f64] {
        &self.params
    }

    /// Set parameter `name` to `value` (finite), as the macro systems' `set_parameter`.
    pub fn set_parameter(&mut self, name: &str, value: f64) -> Result<(), Error> {
        let Some(k) = self.meta.parameters.iter().position(|p| p == name) else {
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
        self.params[k] = value;
        self.compiled = Arc::new(self.generic.specialize(&self.params));
        Ok(())
    }

    /// The declared invariants' names, in declaration order.
    pub fn conserved_names(&self) -> &[String] {
        &self.meta.conserved
    }

    /// `so3`, `se3`, `so31`, `poincare`, or `declared`.
    pub fn algebra_name(&self) -> &str {
        self.meta.algebra
    }

    /// The algebra's dimension n (the number of momenta).
    pub fn algebra_dimension(&self) -> usize {
        self.compiled.dim
    }

    /// The derived EP equations in LaTeX: the same text as the macro's `equations_latex()`.
    pub fn equations_latex(&self) -> String {
        self.meta.equations_latex.clone()
    }

    /// The derived equations in readable Unicode, one per line (the macro's
    /// `SystemInfo::equations_unicode`).
    pub fn equations_text(&self) -> String {
        self.meta.equations_unicode.clone()
    }

    /// The metadata ep-core's traits ask for, leaked once per declaration (see
    /// `Meta::leak`).
    pub fn system_info(&self) -> &'static ep_core::SystemInfo {
        self.meta.leak()
    }

    /// How many tape operations one right-hand side and one Jacobian evaluation run.
    pub fn op_counts(&self) -> (usize, usize) {
        (
            self.compiled.rhs.op_count(),
            self.compiled.jacobian.op_count(),
        )
    }

    /// How many runs of one kind (interpreter dispatches) those operations make.
    pub fn run_counts(&self) -> (usize, usize) {
        (
            self.compiled.rhs.run_count(),
            self.compiled.jacobian.run_count(),
        )
    }

    fn check_len(&self, x: &[f64]) -> Result<(), Error> {
        let n = self.dimension();
        if x.len() == n {
            return Ok(());
        }
        Err(Error::invalid(
            "state",
            format!("{} components", x.len()),
            format!(
                "this declaration's state has {n} components ({})",
                self.meta.state.join(", ")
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

    /// The energy `h = <mu, xi> - l` at `x`.
    pub fn energy(&self, x: &[f64]) -> Result<f64, Error> {
        self.check_len(x)?;
        Ok(self.scalar(&self.compiled.energy, x))
    }

    /// `dh/dt = <f, xi>`, the power of the declared force (0 without `force`).
    pub fn power(&self, x: &[f64]) -> Result<f64, Error> {
        self.check_len(x)?;
        Ok(self.power_of(x))
    }

    /// The declared invariants at `x`, in declaration order.
    pub fn conserved(&self, x: &[f64]) -> Result<Vec<f64>, Error> {
        self.check_len(x)?;
        Ok(self.compiled.conserved.eval_vec(x, FIXED))
    }

    /// The velocity `xi(x)` (closed form, or solved from `mu = dl/dxi`; NaN where there is
    /// none).
    pub fn velocity(&self, x: &[f64]) -> Result<Vec<f64>, Error> {
        self.check_len(x)?;
        Ok(self.velocity_of(x))
    }

    // The unchecked evaluations, for `Sized` (whose state has the right length by type).

    pub(crate) fn rhs_into(&self, x: &[f64], out: &mut [f64]) {
        let tape = &self.compiled.rhs;
        match &self.compiled.solve {
            None => tape.eval(x, FIXED, out),
            Some(s) => {
                let (inputs, _) = self.with_velocity(s, x, false);
                tape.eval(&inputs, FIXED, out)
            }
        }
    }

    /// The Jacobian into `out`, column-major `N × N`, which holds zeros where the Jacobian
    /// is structurally zero.
    pub(crate) fn jacobian_column_major(&self, x: &[f64], out: &mut [f64]) {
        let c = &self.compiled;
        let slots = &c.jacobian_column_major;
        match (&c.solve, c.jacobian_reads_velocity) {
            (Some(s), true) => {
                let (inputs, _) = self.with_velocity(s, x, true);
                c.jacobian.eval_scatter(&inputs, FIXED, out, slots)
            }
            _ => c.jacobian.eval_scatter(x, FIXED, out, slots),
        }
    }

    pub(crate) fn jacobian_each(&self, x: &[f64], mut sink: impl FnMut(usize, usize, f64)) {
        let c = &self.compiled;
        let entries = &c.jacobian_entries;
        let mut put = |k: usize, v: f64| {
            let (r, col) = entries[k];
            sink(r, col, v);
        };
        match (&c.solve, c.jacobian_reads_velocity) {
            (Some(s), true) => {
                let (inputs, _) = self.with_velocity(s, x, true);
                c.jacobian.eval_each(&inputs, FIXED, &mut put)
            }
            _ => c.jacobian.eval_each(x, FIXED, &mut put),
        }
    }

    pub(crate) fn scalar(&self, tape: &Tape, x: &[f64]) -> f64 {
        let mut out = [0.0];
        match &self.compiled.solve {
            None => tape.eval(x, FIXED, &mut out),
            Some(s) => {
                let (inputs, _) = self.with_velocity(s, x, false);
                tape.eval(&inputs, FIXED, &mut out)
            }
        }
        out[0]
    }

    pub(crate) fn power_of(&self, x: &[f64]) -> f64 {
        match &self.compiled.power {
            Some(p) => self.scalar(p, x),
            None => 0.0,
        }
    }

    pub(crate) fn conserved_of(&self, x: &[f64]) -> Vec<f64> {
        self.compiled.conserved.eval_vec(x, FIXED)
    }

    pub(crate) fn velocity_of(&self, x: &[f64]) -> Vec<f64> {
        self.state_vec(&self.compiled.velocity, x)
    }

    pub(crate) fn advected_gradient_of(&self, x: &[f64]) -> Vec<f64> {
        self.state_vec(&self.compiled.advected_gradient, x)
    }

    fn state_vec(&self, tape: &Tape, x: &[f64]) -> Vec<f64> {
        match &self.compiled.solve {
            None => tape.eval_vec(x, FIXED),
            Some(s) => {
                let (inputs, _) = self.with_velocity(s, x, false);
                tape.eval_vec(&inputs, FIXED)
            }
        }
    }

    /// `x ++ xi` (and `++ d xi / d x` with `derivative`) for a run-time solve, and `xi`.
    fn with_velocity(&self, s: &Solve, x: &[f64], derivative: bool) -> (Vec<f64>, Vec<f64>) {
        let n = self.compiled.dim;
        let (xi, h) = velocity::solve(s, n, FIXED, x);
        let mut inputs = Vec::with_capacity(x.len() * (n + 1) + n);
        inputs.extend_from_slice(x);
        inputs.extend_from_slice(&xi);
        if derivative {
            inputs.extend(velocity::derivative(s, n, FIXED, x, &xi, h));
        }
        (inputs, xi)
    }

    /// `l(xi, a)` (`a`: the state after the momenta).
    pub fn lagrangian(&self, xi: &[f64], a: &[f64]) -> f64 {
        let inputs: Vec<f64> = xi.iter().chain(a).copied().collect();
        let mut out = [f64::NAN];
        if inputs.len() == self.compiled.lagrangian.inputs {
            self.compiled.lagrangian.eval(&inputs, FIXED, &mut out);
        }
        out[0]
    }

    /// `dl/dxi(xi, a)`.
    pub fn momentum(&self, xi: &[f64], a: &[f64]) -> Vec<f64> {
        let inputs: Vec<f64> = xi.iter().chain(a).copied().collect();
        self.slice_tape(&self.compiled.momentum, &inputs)
    }

    /// `ad*_xi mu`.
    pub fn ad_star(&self, xi: &[f64], mu: &[f64]) -> Vec<f64> {
        let inputs: Vec<f64> = xi.iter().chain(mu).copied().collect();
        self.slice_tape(&self.compiled.ad_star, &inputs)
    }

    /// NaN outputs for inputs of the wrong length (the `EulerPoincare` methods return no
    /// `Result`).
    fn slice_tape(&self, tape: &Tape, inputs: &[f64]) -> Vec<f64> {
        if inputs.len() != tape.inputs {
            return vec![f64::NAN; tape.output_len()];
        }
        tape.eval_vec(inputs, FIXED)
    }
}
