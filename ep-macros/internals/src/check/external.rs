//! `external(NAME(ARG, ..), ..)`: functions known only at run time (a measured field map).
//! Their names join the declaration's other names (so they cannot clash with a field or a
//! component); their argument names only document the call (`bx(z1, z2, z3)` passes any
//! expressions) and must be distinct within one function.

use std::collections::HashSet;

use super::names::{Kind, Names};
use crate::checked::ExternalFn;
use crate::ctxt::Ctxt;
use crate::syntax::RawExternal;

/// The declared functions, in order; clashes are reported into `cx`.
pub fn build(cx: &Ctxt, names: &mut Names, raw: Vec<RawExternal>) -> Vec<ExternalFn> {
    let mut out = Vec::with_capacity(raw.len());
    for f in raw {
        names.declare(cx, &f.name, Kind::External, None);
        let mut seen = HashSet::new();
        for a in &f.args {
            if !seen.insert(a.to_string()) {
                cx.error_at(
                    a.span(),
                    format!(
                        "`{a}` is already an argument of `{}`; name each argument once",
                        f.name
                    ),
                );
            }
        }
        out.push(ExternalFn {
            name: f.name,
            args: f.args,
        });
    }
    out
}
