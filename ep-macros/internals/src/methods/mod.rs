//! What each generated method computes, independent of how it is evaluated: the one
//! description the macro's emitter ([`crate::emit`], Rust tokens) and the run-time declaration
//! path (`ep-declare`, register tapes) both read, so the two cannot compute different things.
//!
//! A [`Method`] is the inputs a method reads (besides the struct's fields, the parameters),
//! what it binds first (its [`Prologue`]: the velocity, and for a Jacobian its derivative) and
//! the expressions it returns, in order. [`regular()`] describes the methods of a regular
//! Lagrangian (`LiePoisson`, `EulerPoincare`, `ParamJacobian`, and `ControlSystem` for a
//! controlled one), [`first_order()`] those of a first-order one (`FirstOrder`), [`info`] the
//! `SystemInfo` both return and [`text`] the printed equations.
//!
//! A back end turns each method into code with the engine's one lowering
//! ([`crate::symbolic::lowering`]): the emitter reads a method's inputs from `x`, `xi`, `a`,
//! `mu` and `self`, a tape from its input registers.

pub mod first_order;
pub mod info;
pub mod regular;
pub mod text;

pub use first_order::{first_order, FirstOrderMethods, PartialTarget};
pub use regular::{legendre_residual, regular, RegularMethods, VelocityForm};

use crate::symbolic::Expr;

/// A slice of a method's inputs: the symbols read as `NAME[0]`, `NAME[1]`, ...
#[derive(Clone, Debug)]
pub struct Slice {
    /// The argument's name in the generated signature (`x`, `xi`, `a`, `mu`, `__ep_v`).
    pub name: &'static str,
    /// The symbols it holds, in order.
    pub symbols: Vec<Expr>,
}

/// What a method binds before computing its outputs.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Prologue {
    /// Nothing: the outputs read only the inputs and the fields.
    None,
    /// The velocity `xi(x)` ([`VelocityForm`]: a closed form computed first, or the run-time
    /// solve's result).
    Velocity,
    /// The velocity and, for a run-time solve, `d xi / d x` from the implicit-function theorem
    /// (the state Jacobian).
    VelocityAndDerivative,
    /// The velocity and, for a run-time solve, `d xi / d p` (the parameter Jacobian).
    VelocityAndParameterDerivative,
}

/// One generated method.
#[derive(Clone, Debug)]
pub struct Method {
    /// The inputs, in order (a tape's input registers are their concatenation).
    pub inputs: Vec<Slice>,
    /// What is bound first.
    pub prologue: Prologue,
    /// The values returned, in order.
    pub outputs: Vec<Expr>,
}

impl Method {
    /// Every input symbol, the slices concatenated.
    pub fn input_symbols(&self) -> Vec<Expr> {
        self.inputs
            .iter()
            .flat_map(|s| s.symbols.iter().copied())
            .collect()
    }
}
