//! [`Method`]: one generated method's description (its inputs, its prologue, its outputs),
//! the type every description in this folder is made of. A leaf.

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
    /// The velocity `xi(x)` ([`super::VelocityForm`]: a closed form computed first, or the run-time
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
