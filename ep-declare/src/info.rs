//! The metadata of a declaration ([`Meta`]), and the `&'static ep_core::SystemInfo` the
//! ep-core traits ask for, built from it and leaked once per distinct declaration (see
//! [`Meta::leak`]).

use std::sync::OnceLock;

use crate::interned::interned;

use ep_core::{AdvectedInfo, LegendreInversion, SystemInfo};
use ep_macros_internals::checked::{display_name, CheckedSystem};
use ep_macros_internals::derive::{Derived, FirstOrderDerived, Inverse};
use ep_macros_internals::emit::text;

/// One advected quantity: name, components, representation name and nonzero entries
/// `(i, r, s, rho(e_i)_rs)`.
#[derive(Debug, Clone)]
pub struct AdvectedMeta {
    pub name: String,
    pub components: Vec<String>,
    pub rep_name: &'static str,
    pub rep: Vec<(usize, usize, usize, f64)>,
}

/// What a declaration knows besides its tapes (names, algebra, printed equations).
#[derive(Debug)]
pub struct Meta {
    pub algebra: &'static str,
    pub basis: Vec<String>,
    pub structure: Vec<(usize, usize, usize, f64)>,
    pub velocity: Vec<String>,
    pub momentum: Vec<String>,
    pub advected: Vec<AdvectedMeta>,
    pub group: Vec<String>,
    pub parameters: Vec<String>,
    pub state: Vec<String>,
    pub conserved: Vec<String>,
    pub legendre: LegendreInversion,
    pub equations_latex: String,
    pub equations_unicode: String,
    pub lagrangian_unicode: String,
    pub matrices: Vec<Vec<f64>>,
    pub group_dim: usize,
    leaked: OnceLock<&'static SystemInfo>,
    leaked_latex: OnceLock<&'static str>,
}

fn names(ids: &[syn::Ident]) -> Vec<String> {
    ids.iter().map(display_name).collect()
}

/// What differs between a regular and a first-order declaration's metadata.
struct Derivation {
    legendre: LegendreInversion,
    state: Vec<String>,
    equations_latex: String,
    equations_unicode: String,
    lagrangian_unicode: String,
}

impl Meta {
    /// The metadata of `decl` as derived in `d` (the same values the macro's `info()` holds).
    pub fn new(decl: &CheckedSystem, d: &Derived) -> Meta {
        let legendre = match d.legendre.inverse {
            Inverse::Explicit(_) => LegendreInversion::Explicit,
            Inverse::Solve { quadratic: true } => LegendreInversion::LinearSolve,
            Inverse::Solve { quadratic: false } => LegendreInversion::Newton,
        };
        Meta::with(
            decl,
            Derivation {
                legendre,
                state: decl.state_names(),
                equations_latex: text::equations_latex(decl, d),
                equations_unicode: text::equations_unicode(decl, d),
                lagrangian_unicode: text::unicode(&d.pool, d.lagrangian),
            },
        )
    }

    /// The metadata of the first-order `decl` as derived in `d`: the macro's `info()` for it
    /// (`LegendreInversion::FirstOrder`, the equations of `K(a) xi = b(a)`), except that the
    /// state is the flow's: the configuration (advected components, then group entries), then,
    /// when the flow carries the group element (`flow_group` = G > 0), its `G × G` entries
    /// row by row, named `g<row><column>` (`ep_core::FirstOrderFlow`'s layout).
    pub fn first_order(decl: &CheckedSystem, d: &mut FirstOrderDerived, flow_group: usize) -> Meta {
        let mut state = decl.state_names().split_off(decl.momentum.len());
        for r in 0..flow_group {
            for c in 0..flow_group {
                state.push(format!("g{r}{c}"));
            }
        }
        Meta::with(
            decl,
            Derivation {
                legendre: LegendreInversion::FirstOrder,
                state,
                equations_latex: text::first_order_latex(decl, d),
                equations_unicode: text::first_order_unicode(decl, d),
                lagrangian_unicode: text::unicode(&d.pool, d.lagrangian),
            },
        )
    }

    fn with(decl: &CheckedSystem, derived: Derivation) -> Meta {
        let n = decl.algebra.dim();
        let mut structure = Vec::new();
        for i in 0..n {
            for j in 0..n {
                for (k, c) in decl.algebra.structure[i][j].iter().enumerate() {
                    if !c.is_zero() {
                        structure.push((i, j, k, c.to_f64()));
                    }
                }
            }
        }
        let advected = decl
            .advected
            .iter()
            .map(|q| {
                let mut rep = Vec::new();
                for (i, m) in q.rep.iter().enumerate() {
                    for (r, row) in m.iter().enumerate() {
                        for (s, v) in row.iter().enumerate() {
                            if !v.is_zero() {
                                rep.push((i, r, s, v.to_f64()));
                            }
                        }
                    }
                }
                AdvectedMeta {
                    name: display_name(&q.name),
                    components: names(&q.components),
                    rep_name: q.representation.name(),
                    rep,
                }
            })
            .collect();
        let (matrices, group_dim) = match &decl.algebra.matrices {
            None => (Vec::new(), 0),
            Some(ms) => (
                ms.iter()
                    .map(|m| m.iter().flatten().map(|v| v.to_f64()).collect())
                    .collect(),
                ms.first().map_or(0, Vec::len),
            ),
        };
        Meta {
            algebra: decl.algebra.kind.name(),
            basis: names(&decl.algebra.basis),
            structure,
            velocity: names(&decl.velocity),
            momentum: names(&decl.momentum),
            advected,
            group: names(decl.group_names()),
            parameters: names(&decl.fields),
            state: derived.state,
            conserved: decl
                .conserved
                .iter()
                .map(|c| display_name(&c.name))
                .collect(),
            legendre: derived.legendre,
            equations_latex: derived.equations_latex,
            equations_unicode: derived.equations_unicode,
            lagrangian_unicode: derived.lagrangian_unicode,
            matrices,
            group_dim,
            leaked: OnceLock::new(),
            leaked_latex: OnceLock::new(),
        }
    }

    /// The configuration's names: the advected components, then the group entries.
    pub fn configuration(&self) -> Vec<String> {
        self.advected
            .iter()
            .flat_map(|a| a.components.iter().cloned())
            .chain(self.group.iter().cloned())
            .collect()
    }

    /// Every field but the cached `'static` copies: equal keys, equal metadata.
    fn key(&self) -> String {
        let names = (
            &self.basis,
            &self.velocity,
            &self.momentum,
            &self.group,
            &self.parameters,
            &self.state,
            &self.conserved,
        );
        let rest = (
            self.algebra,
            &self.structure,
            &self.advected,
            self.legendre,
            &self.equations_latex,
            &self.equations_unicode,
            &self.lagrangian_unicode,
            &self.matrices,
            self.group_dim,
        );
        format!("{names:?}{rest:?}")
    }

    /// The `SystemInfo` of this declaration, built on first use: ep-core's traits return
    /// `&'static` metadata, which a value made at run time can only give by living for the rest
    /// of the program. It is interned (`interned.rs`), so it is leaked once per distinct
    /// declaration, a few kilobytes, however often that declaration is made.
    pub fn leak(&self) -> &'static SystemInfo {
        self.leaked
            .get_or_init(|| interned(self.key(), || self.system_info()))
    }

    fn system_info(&self) -> SystemInfo {
        SystemInfo {
            name: "declared",
            algebra: self.algebra,
            basis: leak_strs(&self.basis),
            structure_constants: Vec::leak(self.structure.clone()),
            velocity: leak_strs(&self.velocity),
            momentum: leak_strs(&self.momentum),
            advected: Vec::leak(
                self.advected
                    .iter()
                    .map(|a| AdvectedInfo {
                        name: String::leak(a.name.clone()),
                        components: leak_strs(&a.components),
                        rep_name: a.rep_name,
                        rep: Vec::leak(a.rep.clone()),
                    })
                    .collect(),
            ),
            group: leak_strs(&self.group),
            parameters: leak_strs(&self.parameters),
            state: leak_strs(&self.state),
            conserved: leak_strs(&self.conserved),
            legendre: self.legendre,
            equations_unicode: String::leak(self.equations_unicode.clone()),
            lagrangian_unicode: String::leak(self.lagrangian_unicode.clone()),
            matrices: Vec::leak(
                self.matrices
                    .iter()
                    .map(|m| &*Vec::leak(m.clone()))
                    .collect(),
            ),
            group_dim: self.group_dim,
        }
    }

    /// `equations_latex` with the `'static` lifetime `LiePoisson` asks for (interned with
    /// [`Meta::leak`]'s reasoning: once per distinct text).
    pub fn latex_static(&self) -> &'static str {
        self.leaked_latex.get_or_init(|| {
            interned(self.equations_latex.clone(), || {
                self.equations_latex.clone()
            })
            .as_str()
        })
    }
}

fn leak_strs(v: &[String]) -> &'static [&'static str] {
    Vec::leak(v.iter().map(|s| &*String::leak(s.clone())).collect())
}
