//! The tapes of a first-order declaration ([`FirstOrderDerived`]), one per method the engine
//! describes ([`ep_macros_internals::methods::first_order`], which the macro's emitter reads
//! too): the constraint `K(a)` row-major then `b(a)` over the configuration `a` (advected
//! components, then group entries); the momentum `mu(a)`; the advection and the nonzero
//! partial derivatives over `a ++ xi`, each with its target matrix and `(row, column)`.

use ep_macros_internals::derive::FirstOrderDerived;
use ep_macros_internals::methods::{self, Method, PartialTarget};

use std::sync::Arc;

use crate::native::{self, Request};
use crate::tape::Tape;
use crate::tape_builder::TapeBuilder;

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

impl FirstOrderCompiled {
    /// The same tapes, each also compiled to native code (into one module); an error when
    /// native code cannot be made here.
    pub fn with_native(&self) -> Result<FirstOrderCompiled, String> {
        let mut c = self.clone();
        let tapes: Vec<&mut Tape> = vec![
            &mut c.constraint,
            &mut c.momentum,
            &mut c.advection,
            &mut c.partials,
            &mut c.lagrangian,
            &mut c.ad_star,
        ];
        let requests: Vec<Request> = tapes
            .iter()
            .map(|t| Request {
                tape: t.source(),
                layout: None,
            })
            .collect();
        let programs = native::compile(&requests)?;
        for (tape, program) in tapes.into_iter().zip(programs) {
            tape.native = program.map(Arc::new);
        }
        Ok(c)
    }
}

/// Compile the constraint, momentum, advection, partial derivatives, Lagrangian and `ad*` of
/// `d`, as the engine describes them ([`methods::first_order`]).
pub fn compile_first_order(d: &mut FirstOrderDerived) -> Result<FirstOrderCompiled, String> {
    let m = methods::first_order(d);
    Ok(FirstOrderCompiled {
        config_len: d.syms.configuration().len(),
        dim: d.syms.velocity.len(),
        constraint: tape(d, &m.constraint)?,
        momentum: tape(d, &m.momentum)?,
        advection: tape(d, &m.advection)?,
        partials: tape(d, &m.partials)?,
        partial_targets: m.partials_at,
        lagrangian: tape(d, &m.lagrangian)?,
        ad_star: tape(d, &m.ad_star)?,
    })
}

/// The tape of `method` (no prologue: a first-order method reads its inputs only), the
/// parameters in their registers.
fn tape(d: &mut FirstOrderDerived, method: &Method) -> Result<Tape, String> {
    let params = d.syms.fields.clone();
    let inputs = method.input_symbols();
    let mut b = TapeBuilder::new(&mut d.pool, &inputs, &params);
    let outs = b.compute(&method.outputs)?;
    Ok(b.finish(&outs))
}
