//! The declaration's symbols as expressions of the derivation's pool, and the map from the
//! checked IR's [`Symbol`]s to them.

use crate::checked::{CheckedSystem, Symbol};
use crate::symbolic::{Expr, Pool};

/// The symbols of a declaration, in state order.
pub struct Symbols {
    /// `xi^i`, basis order.
    pub velocity: Vec<Expr>,
    /// `mu_i`, basis order.
    pub momentum: Vec<Expr>,
    /// The advected components, all quantities flattened in declaration order.
    pub advected: Vec<Expr>,
    /// The group element's entries as listed (empty without `group = [..]`).
    pub group: Vec<Expr>,
    /// Where each advected quantity's components start in [`Symbols::advected`].
    pub quantity_offsets: Vec<usize>,
    /// The struct's `f64` fields.
    pub fields: Vec<Expr>,
    /// The control inputs (`input = [..]`, empty without).
    pub input: Vec<Expr>,
    /// The time `t` (read only by forces of a declaration that uses it).
    pub time: Expr,
    /// `d xi^i / d x_l`, one symbol per entry (values bound in the generated Jacobian).
    pub dxi_dx: Vec<Vec<Expr>>,
    /// The names of the `external(..)` functions, by index (what their call nodes print).
    pub externals: Vec<String>,
}

impl Symbols {
    /// One pool symbol per declared name (named as the user wrote it, which is what the
    /// generated code binds and the printers show), and the `d xi / d x` symbols.
    pub fn new(pool: &mut Pool, decl: &CheckedSystem) -> Self {
        let mut intern = |ids: &mut dyn Iterator<Item = &syn::Ident>| -> Vec<Expr> {
            ids.map(|id| pool.symbol(&id.to_string())).collect()
        };
        let velocity = intern(&mut decl.velocity.iter());
        let momentum = intern(&mut decl.momentum.iter());
        let advected = intern(&mut decl.advected.iter().flat_map(|q| q.components.iter()));
        let group = intern(&mut decl.group_names().iter());
        let fields = intern(&mut decl.fields.iter());
        let input = intern(&mut decl.inputs.iter());
        let time = pool.symbol("t");
        let quantity_offsets = decl
            .advected
            .iter()
            .scan(0, |start, q| {
                let here = *start;
                *start += q.components.len();
                Some(here)
            })
            .collect();
        let state_len = momentum.len() + advected.len() + group.len();
        let dxi_dx = (0..velocity.len())
            .map(|i| {
                (0..state_len)
                    .map(|l| pool.symbol(&format!("__ep_dxi_{i}_{l}")))
                    .collect()
            })
            .collect();
        Symbols {
            velocity,
            momentum,
            advected,
            group,
            quantity_offsets,
            fields,
            input,
            time,
            dxi_dx,
            externals: decl.externals.iter().map(|f| f.name.to_string()).collect(),
        }
    }

    /// The state symbols: momenta, advected components, group entries.
    pub fn state(&self) -> Vec<Expr> {
        self.momentum
            .iter()
            .chain(&self.configuration())
            .copied()
            .collect()
    }

    /// The state after the momenta (advected components, then group entries): what the
    /// Lagrangian depends on besides the velocity, the `a` of `EulerPoincare::lagrangian`.
    pub fn configuration(&self) -> Vec<Expr> {
        self.advected.iter().chain(&self.group).copied().collect()
    }

    /// The expression of a resolved symbol.
    pub fn of(&self, sym: Symbol) -> Expr {
        match sym {
            Symbol::Velocity(i) => self.velocity[i],
            Symbol::Momentum(i) => self.momentum[i],
            Symbol::Advected {
                quantity,
                component,
            } => self.advected[self.quantity_offsets[quantity] + component],
            Symbol::Field(f) => self.fields[f],
            Symbol::Group(k) => self.group[k],
            Symbol::Input(k) => self.input[k],
            Symbol::Time => self.time,
        }
    }
}
