//! From the engine's derivation to the tapes of a declaration, one per generated method,
//! mirroring the macro's emitter (`ep-macros/internals/src/emit/regular.rs`): each method's
//! tape first binds the velocity (its closed form computed on the tape, or the run-time solve's
//! result read as inputs), then computes its outputs after CSE.

use ep_macros_internals::derive::{Derived, Inverse};
use ep_macros_internals::symbolic::Expr;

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
    pub jacobian_column_major: Vec<usize>,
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

/// Which prologue a state method needs.
#[derive(Clone, Copy, PartialEq, Eq)]
enum Prologue {
    /// Only the state.
    None,
    /// The velocity.
    Velocity,
    /// The velocity and `d xi / d x` (the Jacobian).
    VelocityAndDerivative,
}

/// Compile every method of `d`.
pub fn compile(d: &mut Derived) -> Result<Compiled, String> {
    let state = d.syms.state();
    let n = d.syms.velocity.len();
    let outputs = d.rhs.clone();
    let rhs = state_tape(d, Prologue::Velocity, &outputs)?;
    let entries: Vec<Expr> = d.jacobian.entries.iter().map(|e| e.2).collect();
    let jacobian_prologue = if d.jacobian.reads_velocity {
        Prologue::VelocityAndDerivative
    } else {
        Prologue::None
    };
    let jacobian = state_tape(d, jacobian_prologue, &entries)?;
    let energy = state_tape(d, Prologue::Velocity, &[d.energy])?;
    let power = if d.pool.is_zero_node(d.power) {
        None
    } else {
        Some(state_tape(d, Prologue::Velocity, &[d.power])?)
    };
    let invariants = d.invariants.clone();
    let conserved = state_tape(d, Prologue::None, &invariants)?;
    let velocity_syms = d.syms.velocity.clone();
    let velocity = state_tape(d, Prologue::Velocity, &velocity_syms)?;
    let gradient = d.advected_gradient.clone();
    let advected_gradient = state_tape(d, Prologue::Velocity, &gradient)?;

    let xi_and_a: Vec<Expr> = d
        .syms
        .velocity
        .iter()
        .chain(&d.syms.configuration())
        .copied()
        .collect();
    let lagrangian = plain_tape(d, &xi_and_a, &[d.lagrangian])?;
    let momentum_map = d.legendre.momentum_map.clone();
    let momentum = plain_tape(d, &xi_and_a, &momentum_map)?;
    let xi_and_mu: Vec<Expr> = d
        .syms
        .velocity
        .iter()
        .chain(&d.syms.momentum)
        .copied()
        .collect();
    let ad_star_exprs = d.ad_star.clone();
    let ad_star = plain_tape(d, &xi_and_mu, &ad_star_exprs)?;

    let solve = match d.legendre.inverse {
        Inverse::Explicit(_) => None,
        Inverse::Solve { quadratic } => {
            let x_and_xi: Vec<Expr> = state.iter().chain(&d.syms.velocity).copied().collect();
            let mut residual_and_hessian = Vec::new();
            for i in 0..n {
                let r = d.pool.sub(d.legendre.momentum_map[i], d.syms.momentum[i]);
                residual_and_hessian.push(r);
            }
            residual_and_hessian.extend(d.legendre.hessian.iter().flatten().copied());
            let legendre = plain_tape(d, &x_and_xi, &residual_and_hessian)?;
            let flat: Vec<Expr> = d.legendre.dmu_da.iter().flatten().copied().collect();
            let dmu_da = plain_tape(d, &x_and_xi, &flat)?;
            Some(Solve {
                legendre,
                dmu_da,
                quadratic,
            })
        }
    };
    Ok(Compiled {
        dim: n,
        state_len: state.len(),
        rhs,
        jacobian,
        jacobian_entries: d.jacobian.entries.iter().map(|e| (e.0, e.1)).collect(),
        jacobian_column_major: d
            .jacobian
            .entries
            .iter()
            .map(|e| e.1 * state.len() + e.0)
            .collect(),
        jacobian_reads_velocity: d.jacobian.reads_velocity,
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

/// A tape over the state (plus, for a run-time solve, the velocity and perhaps `d xi / d x`
/// as further inputs, in that order, `d xi / d x` row-major).
fn state_tape(d: &mut Derived, prologue: Prologue, outputs: &[Expr]) -> Result<Tape, String> {
    let mut inputs = d.syms.state();
    let solved = matches!(d.legendre.inverse, Inverse::Solve { .. });
    if solved && prologue != Prologue::None {
        inputs.extend(&d.syms.velocity);
    }
    if solved && prologue == Prologue::VelocityAndDerivative {
        inputs.extend(d.syms.dxi_dx.iter().flatten());
    }
    let params = d.syms.fields.clone();
    let xi = match &d.legendre.inverse {
        Inverse::Explicit(xi) if prologue != Prologue::None => Some(xi.clone()),
        _ => None,
    };
    let velocity = d.syms.velocity.clone();
    let mut b = TapeBuilder::new(&mut d.pool, &inputs, &params);
    if let Some(xi) = xi {
        let regs = b.compute(&xi)?;
        for (&v, r) in velocity.iter().zip(regs) {
            b.define(v, r);
        }
    }
    let outs = b.compute(outputs)?;
    Ok(b.finish(&outs))
}

/// A tape over `inputs` and the parameters alone.
fn plain_tape(d: &mut Derived, inputs: &[Expr], outputs: &[Expr]) -> Result<Tape, String> {
    let params = d.syms.fields.clone();
    let mut b = TapeBuilder::new(&mut d.pool, inputs, &params);
    let outs = b.compute(outputs)?;
    Ok(b.finish(&outs))
}
