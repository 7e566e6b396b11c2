//! Names: every velocity, momentum, advected quantity and component, invariant, field and
//! declared basis element must be distinct; the velocity and momentum lists must have one name
//! per basis element. Builds the [`SymbolTable`] expressions are resolved in.

use std::collections::HashMap;

use crate::checked::{Algebra, Symbol};
use crate::ctxt::{list, Ctxt};
use crate::syntax::NameList;

/// What a name was declared as.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum Kind {
    /// A field of the struct.
    Field,
    /// A basis element of a declared algebra.
    Basis,
    /// A velocity component.
    Velocity,
    /// A momentum component.
    Momentum,
    /// The name of an advected quantity.
    Quantity,
    /// A component of the named advected quantity.
    Component(String),
    /// The name of a declared invariant.
    Invariant,
    /// An entry of the group element (`group = [..]`).
    GroupEntry,
    /// A function of `external(..)`.
    External,
    /// A name given by `define(..)`.
    Define,
    /// A control input (`input = [..]`).
    Input,
}

/// The declared names, with what each one is.
pub struct Names {
    struct_name: String,
    taken: HashMap<String, Kind>,
    /// The names expressions can use.
    pub symbols: SymbolTable,
}

impl Names {
    /// No names yet, for the struct called `struct_name`.
    pub fn new(struct_name: String) -> Self {
        Names {
            struct_name,
            taken: HashMap::new(),
            symbols: SymbolTable::default(),
        }
    }

    /// Declare `ident` as `kind` (and as `sym` in expressions); reports and returns `false` if
    /// the name is already taken.
    pub fn declare(
        &mut self,
        cx: &Ctxt,
        ident: &syn::Ident,
        kind: Kind,
        sym: Option<Symbol>,
    ) -> bool {
        let name = ident.to_string();
        if let Some(prev) = self.taken.get(&name) {
            cx.error_at(
                ident.span(),
                format!(
                    "the name `{name}` is used twice: it is already {}; velocities, momenta, advected \
                     quantities and their components, group entries, inputs, external functions, defined names, \
                     invariants and the struct's fields all need distinct names",
                    self.describe(prev)
                ),
            );
            return false;
        }
        self.taken.insert(name.clone(), kind);
        if let Some(sym) = sym {
            self.symbols.insert(name, sym);
        }
        true
    }

    /// What `name` was declared as.
    pub fn kind(&self, name: &str) -> Option<&Kind> {
        self.taken.get(name)
    }

    /// The struct's name.
    pub fn struct_name(&self) -> &str {
        &self.struct_name
    }

    /// "a field of `HeavyTop`", "a velocity component", ...
    pub fn describe(&self, kind: &Kind) -> String {
        match kind {
            Kind::Field => format!("a field of `{}`", self.struct_name),
            Kind::Basis => "a basis element of the declared algebra".to_string(),
            Kind::Velocity => "a velocity component".to_string(),
            Kind::Momentum => "a momentum component".to_string(),
            Kind::Quantity => "the name of an advected quantity".to_string(),
            Kind::Component(q) => format!("a component of the advected quantity `{q}`"),
            Kind::Invariant => "the name of a conserved quantity".to_string(),
            Kind::GroupEntry => "an entry of the group element".to_string(),
            Kind::External => "a function declared in `external(..)`".to_string(),
            Kind::Define => "a name given by `define(..)`".to_string(),
            Kind::Input => "a control input".to_string(),
        }
    }
}

/// Check that `velocity = [..]` / `momentum = [..]` has one name per basis element.
pub fn check_len(cx: &Ctxt, names: &NameList, key: &str, alg: &Algebra) -> bool {
    let n = alg.dim();
    let found = names.names.len();
    if found == n {
        return true;
    }
    let which = alg.kind.describe();
    let basis: Vec<String> = alg.basis.iter().map(|b| b.to_string()).collect();
    cx.error_at(
        names.span,
        format!(
            "`{key}` lists {found} name{}, but {which} has dimension {n}: expected {n} {key} \
             components, one per basis element ({}) in that order",
            if found == 1 { "" } else { "s" },
            list(&basis)
        ),
    );
    false
}

/// Names of the symbols an expression can use, resolved to [`Symbol`]s.
#[derive(Clone, Debug, Default)]
pub struct SymbolTable {
    map: HashMap<String, Symbol>,
}

impl SymbolTable {
    /// Record `name` as `sym`; returns the previous meaning if the name was taken.
    pub fn insert(&mut self, name: String, sym: Symbol) -> Option<Symbol> {
        match self.map.get(&name) {
            Some(prev) => Some(*prev),
            None => {
                self.map.insert(name, sym);
                None
            }
        }
    }

    /// What `name` stands for.
    pub fn get(&self, name: &str) -> Option<Symbol> {
        self.map.get(name).copied()
    }

    /// All names (unordered).
    pub fn names(&self) -> impl Iterator<Item = &str> {
        self.map.keys().map(String::as_str)
    }
}
