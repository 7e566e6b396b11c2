//! The tapes of a regular declaration, one per generated method, from the engine's
//! description of those methods ([`ep_macros_internals::methods`], which the macro's emitter
//! reads too): each method's tape first binds the velocity (its closed form computed on the
//! tape, or the run-time solve's result read as inputs), then computes its outputs.

use ep_macros_internals::checked::CheckedSystem;
use ep_macros_internals::derive::Derived;
use ep_macros_internals::methods::{self, Method, Prologue, RegularMethods, VelocityForm};

use std::sync::Arc;

use crate::native::{self, Request};
use crate::tape::Tape;
use crate::tape_builder::TapeBuilder;

/// The tapes of a regular declaration.
#[derive(Clone, Debug)]
pub struct Compiled {
    /// The algebra's dimension n.
    pub dim: usize,
    /// The state's length N.
    pub state_len: usize,
    /// `F(x)`, N outputs.
    pub rhs: Tape,
    /// The Jacobian's nonzero entries, in the order of [`Compiled::jacobian_entries`].
    pub jacobian: Tape,
    /// `(row, column)` of each Jacobian output.
    pub jacobian_entries: Vec<(usize, usize)>,
    /// Where each Jacobian output goes in a column-major `N × N` matrix (nalgebra's layout).
    pub jacobian_column_major: Arc<[usize]>,
    /// Whether the Jacobian tape reads the velocity and `d xi / d x` (a run-time solve).
    pub jacobian_reads_velocity: bool,
    /// `h(x)`.
    pub energy: Tape,
    /// `<f, xi>` of a forced system.
    pub power: Option<Tape>,
    /// The declared invariants (inputs: the state only).
    pub conserved: Tape,
    /// `xi(x)`.
    pub velocity: Tape,
    /// `dl/da` at the state (the coadjoint-orbit methods' generator after `xi`).
    pub advected_gradient: Tape,
    /// `l(xi, a)`, inputs `xi ++ a`.
    pub lagrangian: Tape,
    /// `dl/dxi(xi, a)`, inputs `xi ++ a`.
    pub momentum: Tape,
    /// `ad*_xi mu`, inputs `xi ++ mu`.
    pub ad_star: Tape,
    /// The run-time velocity solve, when there is no closed form.
    pub solve: Option<Solve>,
}

/// What a run-time velocity solve evaluates.
#[derive(Clone, Debug)]
pub struct Solve {
    /// Inputs `x ++ xi`; outputs the residual `dl/dxi - mu` (n), then the Hessian row-major.
    pub legendre: Tape,
    /// Inputs `x ++ xi`; outputs `d mu / d a` row-major (n × (N - n)).
    pub dmu_da: Tape,
    /// Whether the Hessian is independent of xi (two Newton steps from 0 are exact).
    pub quadratic: bool,
}

impl Compiled {
    /// Every tape with the parameters fixed at `params` ([`Tape::specialize`]).
    pub fn specialize(&self, params: &[f64]) -> Compiled {
        let sp = |t: &Tape| t.specialize(params);
        Compiled {
            dim: self.dim,
            state_len: self.state_len,
            rhs: sp(&self.rhs),
            jacobian: sp(&self.jacobian),
            jacobian_entries: self.jacobian_entries.clone(),
            jacobian_column_major: self.jacobian_column_major.clone(),
            jacobian_reads_velocity: self.jacobian_reads_velocity,
            energy: sp(&self.energy),
            power: self.power.as_ref().map(sp),
            conserved: sp(&self.conserved),
            velocity: sp(&self.velocity),
            advected_gradient: sp(&self.advected_gradient),
            lagrangian: sp(&self.lagrangian),
            momentum: sp(&self.momentum),
            ad_star: sp(&self.ad_star),
            solve: self.solve.as_ref().map(|s| Solve {
                legendre: sp(&s.legendre),
                dmu_da: sp(&s.dmu_da),
                quadratic: s.quadratic,
            }),
        }
    }
}

impl Compiled {
    /// The same tapes, each also compiled to native code (into one module); an error when
    /// native code cannot be made here. The Jacobian's code writes straight into the
    /// column-major matrix.
    pub fn with_native(&self) -> Result<Compiled, String> {
        let mut c = self.clone();
        let mut tapes: Vec<&mut Tape> = vec![
            &mut c.rhs,
            &mut c.energy,
            &mut c.conserved,
            &mut c.velocity,
            &mut c.advected_gradient,
            &mut c.lagrangian,
            &mut c.momentum,
            &mut c.ad_star,
        ];
        tapes.extend(c.power.as_mut());
        if let Some(s) = c.solve.as_mut() {
            tapes.push(&mut s.legendre);
            tapes.push(&mut s.dmu_da);
        }
        let mut requests: Vec<Request> = tapes
            .iter()
            .map(|t| Request {
                tape: t.source(),
                layout: None,
            })
            .collect();
        requests.push(Request {
            tape: self.jacobian.source(),
            layout: Some(self.jacobian_column_major.clone()),
        });
        let mut programs = native::compile(&requests)?;
        let jacobian = programs.pop().flatten();
        for (tape, program) in tapes.into_iter().zip(programs) {
            tape.native = program.map(Arc::new);
        }
        c.jacobian.native = jacobian.map(Arc::new);
        Ok(c)
    }
}

/// Compile every method of `d` (the regular declaration `decl` as derived), as the engine
/// describes them ([`methods::regular`]).
pub fn compile(decl: &CheckedSystem, d: &mut Derived) -> Result<Compiled, String> {
    let m = methods::regular(decl, d);
    let state_len = d.syms.state().len();
    let rhs = tape(d, &m, &m.rhs)?;
    let jacobian = tape(d, &m, &m.jacobian)?;
    let energy = tape(d, &m, &m.energy)?;
    let power = match &m.power {
        Some(power) => Some(tape(d, &m, power)?),
        None => None,
    };
    let conserved = tape(d, &m, &m.conserved)?;
    let velocity = tape(d, &m, &m.velocity)?;
    let advected_gradient = tape(d, &m, &m.coadjoint_generator)?;
    let lagrangian = tape(d, &m, &m.lagrangian)?;
    let momentum = tape(d, &m, &m.momentum)?;
    let ad_star = tape(d, &m, &m.ad_star)?;
    let solve = match &m.velocity_form {
        VelocityForm::ClosedForm(_) => None,
        VelocityForm::Solved {
            quadratic, dmu_da, ..
        } => {
            let residual = methods::legendre_residual(d)
                .ok_or("internal error: a solved velocity without a Legendre residual")?;
            let legendre = tape(d, &m, &residual)?;
            let derivative = Method {
                outputs: dmu_da.clone(),
                ..residual
            };
            Some(Solve {
                legendre,
                dmu_da: tape(d, &m, &derivative)?,
                quadratic: *quadratic,
            })
        }
    };
    Ok(Compiled {
        dim: d.syms.velocity.len(),
        state_len,
        rhs,
        jacobian,
        jacobian_column_major: m
            .jacobian_at
            .iter()
            .map(|&(r, c)| c * state_len + r)
            .collect::<Vec<_>>()
            .into(),
        jacobian_entries: m.jacobian_at,
        jacobian_reads_velocity: m.jacobian.prologue == Prologue::VelocityAndDerivative,
        energy,
        power,
        conserved,
        velocity,
        advected_gradient,
        lagrangian,
        momentum,
        ad_star,
        solve,
    })
}

/// The tape of `method`: its inputs, then for a prologue with a run-time velocity solve the
/// velocity and, for the Jacobian, `d xi / d x` row-major (computed outside the tape, see
/// `velocity.rs`); with a closed-form velocity the prologue computes it on the tape. The
/// parameters follow in their registers.
fn tape(d: &mut Derived, m: &RegularMethods, method: &Method) -> Result<Tape, String> {
    let mut inputs = method.input_symbols();
    let mut closed_form = None;
    match (method.prologue, &m.velocity_form) {
        (Prologue::None, _) => {}
        (_, VelocityForm::ClosedForm(xi)) => closed_form = Some(xi),
        (Prologue::Velocity, VelocityForm::Solved { .. }) => inputs.extend(&d.syms.velocity),
        (Prologue::VelocityAndDerivative, VelocityForm::Solved { dxi_dx, .. }) => {
            inputs.extend(&d.syms.velocity);
            inputs.extend(dxi_dx.iter().flatten());
        }
        (Prologue::VelocityAndParameterDerivative, VelocityForm::Solved { .. }) => {
            return Err("internal error: the run-time path has no parameter Jacobian".into())
        }
    }
    let params = d.syms.fields.clone();
    let velocity = d.syms.velocity.clone();
    let mut b = TapeBuilder::new(&mut d.pool, &inputs, &params);
    if let Some(xi) = closed_form {
        let regs = b.compute(xi)?;
        for (&v, r) in velocity.iter().zip(regs) {
            b.define(v, r);
        }
    }
    let outs = b.compute(&method.outputs)?;
    Ok(b.finish(&outs))
}
