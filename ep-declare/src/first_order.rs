//! From the engine's first-order derivation ([`FirstOrderDerived`]) to tapes, mirroring the
//! macro's emitter (`ep-macros/internals/src/emit/first_order.rs`): the constraint `K(a)`
//! row-major then `b(a)` over the configuration `a`; the momentum `mu(a)`; the advection over
//! `a ++ xi`; the nonzero partial derivatives over `a ++ xi`, each output with its target matrix
//! and `(row, column)` (the emitter's order: constraint, advection in `a`, advection in `xi`,
//! each row-major). Here `a` is the configuration: advected components, then group entries.

use ep_macros_internals::derive::FirstOrderDerived;
use ep_macros_internals::symbolic::Expr;

use crate::tape::Tape;
use crate::tape_builder::TapeBuilder;

/// Which matrix of [`ep_core::first_order::FirstOrderPartials`] a partial derivative goes to.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum PartialTarget {
    /// `∂R/∂a`, `D × A`.
    ConstraintA,
    /// `∂(-xi.a)/∂a`, `A × A`.
    AdvectionA,
    /// `∂(-xi.a)/∂xi`, `A × D`.
    AdvectionXi,
}

/// The tapes of a first-order declaration.
#[derive(Clone, Debug)]
pub struct FirstOrderCompiled {
    /// The configuration's length A (advected components, then group entries).
    pub config_len: usize,
    /// The algebra's dimension D.
    pub dim: usize,
    /// Inputs `a`; outputs `K(a)` row-major (`D * D`), then `b(a)` (`D`).
    pub constraint: Tape,
    /// Inputs `a`; outputs `mu(a)`.
    pub momentum: Tape,
    /// Inputs `a ++ xi`; outputs `-xi.a` (and `g rho(xi)` with `group = [..]`).
    pub advection: Tape,
    /// Inputs `a ++ xi`; outputs the nonzero partial derivatives, placed by
    /// [`FirstOrderCompiled::partial_targets`].
    pub partials: Tape,
    /// Where each output of [`FirstOrderCompiled::partials`] goes.
    pub partial_targets: Vec<(PartialTarget, usize, usize)>,
    /// `l(xi, a)`, inputs `xi ++ a`.
    pub lagrangian: Tape,
    /// `ad*_xi mu`, inputs `xi ++ mu`.
    pub ad_star: Tape,
}

impl FirstOrderCompiled {
    /// Every tape with the parameters fixed at `params` ([`Tape::specialize`]).
    pub fn specialize(&self, params: &[f64]) -> FirstOrderCompiled {
        let sp = |t: &Tape| t.specialize(params);
        FirstOrderCompiled {
            config_len: self.config_len,
            dim: self.dim,
            constraint: sp(&self.constraint),
            momentum: sp(&self.momentum),
            advection: sp(&self.advection),
            partials: sp(&self.partials),
            partial_targets: self.partial_targets.clone(),
            lagrangian: sp(&self.lagrangian),
            ad_star: sp(&self.ad_star),
        }
    }
}

/// Compile the constraint, momentum, advection, partial derivatives, Lagrangian and `ad*` of
/// `d`.
pub fn compile_first_order(d: &mut FirstOrderDerived) -> Result<FirstOrderCompiled, String> {
    let configuration = d.syms.configuration();
    let velocity = d.syms.velocity.clone();
    let a_and_xi: Vec<Expr> = configuration.iter().chain(&velocity).copied().collect();

    let mut k_and_b: Vec<Expr> = d.forms.constraint.iter().flatten().copied().collect();
    k_and_b.extend(d.forms.offset.iter().copied());
    let constraint = tape(d, &configuration, &k_and_b)?;
    let momentum_exprs = d.forms.momentum.clone();
    let momentum = tape(d, &configuration, &momentum_exprs)?;
    let advection_exprs = d.forms.advection.clone();
    let advection = tape(d, &a_and_xi, &advection_exprs)?;

    let mut partial_targets = Vec::new();
    let mut partial_exprs = Vec::new();
    let blocks = [
        (PartialTarget::ConstraintA, &d.forms.residual_da),
        (PartialTarget::AdvectionA, &d.forms.advection_da),
        (PartialTarget::AdvectionXi, &d.forms.advection_dxi),
    ];
    for (target, matrix) in blocks {
        for (r, row) in matrix.iter().enumerate() {
            for (c, &e) in row.iter().enumerate() {
                if !d.pool.is_zero_node(e) {
                    partial_targets.push((target, r, c));
                    partial_exprs.push(e);
                }
            }
        }
    }
    let partials = tape(d, &a_and_xi, &partial_exprs)?;

    let xi_and_a: Vec<Expr> = velocity.iter().chain(&configuration).copied().collect();
    let lagrangian = tape(d, &xi_and_a, &[d.lagrangian])?;
    let xi_and_mu: Vec<Expr> = velocity.iter().chain(&d.syms.momentum).copied().collect();
    let ad_star_exprs = d.ad_star.clone();
    let ad_star = tape(d, &xi_and_mu, &ad_star_exprs)?;
    Ok(FirstOrderCompiled {
        config_len: configuration.len(),
        dim: velocity.len(),
        constraint,
        momentum,
        advection,
        partials,
        partial_targets,
        lagrangian,
        ad_star,
    })
}

/// A tape over `inputs` and the parameters.
fn tape(d: &mut FirstOrderDerived, inputs: &[Expr], outputs: &[Expr]) -> Result<Tape, String> {
    let params = d.syms.fields.clone();
    let mut b = TapeBuilder::new(&mut d.pool, inputs, &params);
    let outs = b.compute(outputs)?;
    Ok(b.finish(&outs))
}
