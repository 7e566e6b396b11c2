//! The metadata of a declaration ([`Meta`]): the engine's description of what `info()`
//! returns ([`ep_macros_internals::methods::info`], the same the macro writes as a `static`)
//! and the LaTeX, with the `&'static ep_core::SystemInfo` the ep-core traits ask for built from
//! it and leaked once per distinct declaration (see [`Meta::leak`]).

use std::sync::OnceLock;

use crate::interned::{interned, interned_str, interned_strs};

use ep_core::{AdvectedInfo, LegendreInversion, SystemInfo};
use ep_macros_internals::checked::CheckedSystem;
use ep_macros_internals::derive::{Derived, FirstOrderDerived};
use ep_macros_internals::methods::info::{self, Info, Inversion};
use ep_macros_internals::methods::text;

/// The name in a declaration's `SystemInfo` (it has no struct).
const NAME: &str = "declared";

/// What a declaration knows besides its tapes (names, algebra, printed equations).
#[derive(Debug)]
pub struct Meta {
    /// `SystemInfo`'s fields, as the macro's `info()` has them, except the name ("declared")
    /// and, on the first-order path, the state (see [`Meta::first_order`]).
    pub info: Info,
    /// The derived equations in LaTeX (`equations_latex()`).
    pub equations_latex: String,
    leaked: OnceLock<&'static SystemInfo>,
    leaked_latex: OnceLock<&'static str>,
    leaked_conserved: OnceLock<&'static [&'static str]>,
}

impl Meta {
    /// The metadata of `decl` as derived in `d` (the same values the macro's `info()` holds).
    pub fn new(decl: &CheckedSystem, d: &Derived) -> Meta {
        let equations_latex = text::equations_latex(decl, d);
        Meta::with(info::regular(decl, d), equations_latex)
    }

    /// The metadata of the first-order `decl` as derived in `d`: the macro's `info()` for it
    /// (`LegendreInversion::FirstOrder`, the equations of `K(a) xi = b(a)`), except that the
    /// state is the flow's: the configuration (advected components, then group entries), then,
    /// when the flow carries the group element (`flow_group` = G > 0), its `G × G` entries
    /// row by row, named `g<row><column>` (`ep_core::FirstOrderFlow`'s layout).
    pub fn first_order(decl: &CheckedSystem, d: &mut FirstOrderDerived, flow_group: usize) -> Meta {
        let equations_latex = text::first_order_latex(decl, d);
        let mut info = info::first_order(decl, d);
        for r in 0..flow_group {
            for c in 0..flow_group {
                info.state.push(format!("g{r}{c}"));
            }
        }
        Meta::with(info, equations_latex)
    }

    fn with(mut info: Info, equations_latex: String) -> Meta {
        info.name = NAME.to_string();
        Meta {
            info,
            equations_latex,
            leaked: OnceLock::new(),
            leaked_latex: OnceLock::new(),
            leaked_conserved: OnceLock::new(),
        }
    }

    /// The configuration's names: the advected components, then the group entries.
    pub fn configuration(&self) -> Vec<String> {
        self.info
            .advected
            .iter()
            .flat_map(|a| a.components.iter().cloned())
            .chain(self.info.group.iter().cloned())
            .collect()
    }

    /// Every field but the cached `'static` copies: equal keys, equal metadata.
    fn key(&self) -> String {
        format!("{:?}{:?}", self.info, self.equations_latex)
    }

    /// The `SystemInfo` of this declaration, built on first use: ep-core's traits return
    /// `&'static` metadata, which a value made at run time can only give by living for the rest
    /// of the program. It is interned (`interned.rs`), so it is leaked once per distinct
    /// declaration, a few kilobytes, however often that declaration is made.
    pub fn leak(&self) -> &'static SystemInfo {
        self.leaked
            .get_or_init(|| interned(self.key(), || system_info(&self.info)))
    }

    /// `equations_latex` with the `'static` lifetime `LiePoisson` asks for (interned with
    /// [`Meta::leak`]'s reasoning: once per distinct text).
    pub fn latex_static(&self) -> &'static str {
        self.leaked_latex
            .get_or_init(|| interned_str(&self.equations_latex))
    }

    /// The invariants' names with the `'static` lifetime `LiePoisson::conserved_names` asks
    /// for: interned as a list of names, which does not depend on the rest of the text (an
    /// integrator asks for them on every run; the whole `SystemInfo` is not leaked for that).
    pub fn conserved_static(&self) -> &'static [&'static str] {
        self.leaked_conserved
            .get_or_init(|| interned_strs(&self.info.conserved))
    }
}

/// ep-core's `SystemInfo` of the engine's description, field by field, leaked.
fn system_info(info: &Info) -> SystemInfo {
    SystemInfo {
        name: interned_str(&info.name),
        algebra: info.algebra,
        basis: leak_strs(&info.basis),
        structure_constants: Vec::leak(info.structure_constants.clone()),
        velocity: leak_strs(&info.velocity),
        momentum: leak_strs(&info.momentum),
        advected: Vec::leak(
            info.advected
                .iter()
                .map(|a| AdvectedInfo {
                    name: interned_str(&a.name),
                    components: leak_strs(&a.components),
                    rep_name: a.rep_name,
                    rep: Vec::leak(a.rep.clone()),
                })
                .collect(),
        ),
        group: leak_strs(&info.group),
        parameters: leak_strs(&info.parameters),
        state: leak_strs(&info.state),
        conserved: leak_strs(&info.conserved),
        legendre: match info.legendre {
            Inversion::Explicit => LegendreInversion::Explicit,
            Inversion::LinearSolve => LegendreInversion::LinearSolve,
            Inversion::Newton => LegendreInversion::Newton,
            Inversion::FirstOrder => LegendreInversion::FirstOrder,
        },
        equations_unicode: interned_str(&info.equations_unicode),
        lagrangian_unicode: interned_str(&info.lagrangian_unicode),
        matrices: Vec::leak(
            info.matrices
                .iter()
                .map(|m| &*Vec::leak(m.clone()))
                .collect(),
        ),
        group_dim: info.group_dim,
        declaration: String::leak(info.declaration.clone()),
    }
}

fn leak_strs(v: &[String]) -> &'static [&'static str] {
    interned_strs(v)
}
