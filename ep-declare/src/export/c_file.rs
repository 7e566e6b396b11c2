//! The plain C layout of an export: `NAME.h` (sizes, names, prototypes) and `NAME.c` (the
//! functions), C99 with `<math.h>` only, no allocation and no state.

use ep_macros_internals::checked::{display_name, CheckedSystem};
use ep_macros_internals::derive::Derived;
use ep_macros_internals::methods::{self, Method, RegularMethods};
use ep_macros_internals::symbolic::c::POWI_HELPER;

use super::bodies::{self, indented, quoted, Arrays};
use crate::error::DeclareError;

/// What every exported file says first.
pub const PREAMBLE: &str = "\
/* Exported by ep (`ep export`) from an #[euler_poincare] declaration: the generated code's
   operations in the generated code's order, so the values equal ep's bit for bit where the
   C library's sin, cos, exp and log are the ones Rust calls (sqrt always) and the compiler
   does not fuse a multiply and an add (ISO C modes such as -std=c99 do not; elsewhere
   -ffp-contract=off). C99, <math.h> only, no allocation, no state. */
";

/// One exported function: its C signature, the arguments it must mark used, its body.
pub(super) struct Function {
    pub(super) signature: String,
    pub(super) arguments: Vec<&'static str>,
    pub(super) statements: Vec<String>,
}

/// The sizes and names of a declaration, as the files write them.
pub(super) struct Shape {
    pub(super) n: usize,
    pub(super) state: Vec<String>,
    pub(super) params: Vec<String>,
    pub(super) inputs: Vec<String>,
    pub(super) conserved: Vec<String>,
}

impl Shape {
    pub(super) fn of(decl: &CheckedSystem) -> Shape {
        let names = |ids: &[syn::Ident]| ids.iter().map(display_name).collect::<Vec<_>>();
        let state = decl.state_names();
        Shape {
            n: state.len(),
            state,
            params: names(&decl.fields),
            inputs: names(&decl.inputs),
            conserved: decl
                .conserved
                .iter()
                .map(|c| display_name(&c.name))
                .collect(),
        }
    }
}

/// The plain C header and source of `decl` under the prefix `name`.
pub fn write(
    name: &str,
    decl: &CheckedSystem,
    d: &mut Derived,
) -> Result<(String, String), DeclareError> {
    let shape = Shape::of(decl);
    let m = methods::regular(decl, d);
    let (functions, uses_powi) = functions(name, decl, d, &m, &shape)?;
    let upper = name.to_ascii_uppercase();
    let mut h = String::new();
    h += PREAMBLE;
    h += &format!("#ifndef {upper}_H\n#define {upper}_H\n\n");
    h += "#ifdef __cplusplus\nextern \"C\" {\n#endif\n\n";
    h += &format!(
        "/* State size, parameter count, input count, invariant count. */\n\
         #define {name}_N {}\n#define {name}_P {}\n#define {name}_U {}\n#define {name}_C {}\n\n",
        shape.n,
        shape.params.len(),
        shape.inputs.len(),
        shape.conserved.len()
    );
    let arrays = name_arrays(name, &shape);
    for (decl_line, _) in &arrays {
        h += &format!("extern {decl_line};\n");
    }
    h += "\n";
    for f in &functions {
        h += &format!("{};\n", f.signature);
    }
    h += "\n#ifdef __cplusplus\n}\n#endif\n\n";
    h += &format!("#endif /* {upper}_H */\n");

    let mut c = String::new();
    c += PREAMBLE;
    c += &format!("#include <math.h>\n\n#include \"{name}.h\"\n\n");
    for (decl_line, init) in &arrays {
        c += &format!("{decl_line} = {{{init}}};\n");
    }
    c += "\n";
    if uses_powi {
        c += POWI_HELPER;
        c += "\n";
    }
    for f in &functions {
        c += &function_text(f);
    }
    Ok((h, c))
}

/// A function's definition.
pub(super) fn function_text(f: &Function) -> String {
    let voids: Vec<String> = f.arguments.iter().map(|a| format!("(void){a};")).collect();
    format!(
        "{}\n{{\n{}{}}}\n\n",
        f.signature,
        indented(&voids, 4),
        indented(&f.statements, 4)
    )
}

/// `const char *const NAME_state_names[NAME_N]` and its initializer, for each list that is
/// not empty (ISO C has no arrays of length zero).
fn name_arrays(name: &str, shape: &Shape) -> Vec<(String, String)> {
    [
        ("state_names", "N", &shape.state),
        ("param_names", "P", &shape.params),
        ("input_names", "U", &shape.inputs),
        ("conserved_names", "C", &shape.conserved),
    ]
    .into_iter()
    .filter(|(_, _, names)| !names.is_empty())
    .map(|(what, size, names)| {
        (
            format!("const char *const {name}_{what}[{name}_{size}]"),
            quoted(names),
        )
    })
    .collect()
}

/// The exported functions of `m`: rhs, Jacobian, parameter Jacobian (and input Jacobian),
/// energy, invariants; and whether one calls `ep_powi`.
fn functions(
    name: &str,
    decl: &CheckedSystem,
    d: &mut Derived,
    m: &RegularMethods,
    shape: &Shape,
) -> Result<(Vec<Function>, bool), DeclareError> {
    let controlled = decl.is_controlled();
    let (n, np, nu) = (shape.n, shape.params.len(), shape.inputs.len());
    let (state_args, state_names): (&str, Vec<&'static str>) = if controlled {
        (
            "const double *x, const double *u, const double *p",
            vec!["x", "u", "p"],
        )
    } else {
        ("const double *x, const double *p", vec!["x", "p"])
    };
    let arrays = Arrays {
        x: "x",
        u: controlled.then_some("u"),
        p: "p",
    };
    let mut uses_powi = false;
    let mut out = Vec::new();
    let mut add = |signature: String,
                   arguments: Vec<&'static str>,
                   zero: Option<(&str, usize)>,
                   method: &Method,
                   store: &dyn Fn(usize, &str) -> String,
                   d: &mut Derived|
     -> Result<(), DeclareError> {
        let written = bodies::write(decl, d, &m.velocity_form, method, &arrays, store)?;
        uses_powi |= written.uses_powi;
        let mut statements = Vec::new();
        if let Some((array, len)) = zero {
            if len > 0 {
                statements.push(format!(
                    "for (int i = 0; i < {len}; ++i) {{\n        {array}[i] = 0.0;\n    }}"
                ));
            }
        }
        statements.extend(written.statements);
        out.push(Function {
            signature,
            arguments,
            statements,
        });
        Ok(())
    };
    let with = |last: &'static str| {
        let mut v = state_names.clone();
        v.push(last);
        v
    };
    add(
        format!("void {name}_rhs({state_args}, double *dx)"),
        with("dx"),
        None,
        &m.rhs,
        &|k, v| format!("dx[{k}] = {v};"),
        d,
    )?;
    let at = m.jacobian_at.clone();
    add(
        format!("void {name}_jacobian({state_args}, double *J)"),
        with("J"),
        Some(("J", n * n)),
        &m.jacobian,
        &|k, v| format!("J[{}] = {v};", at[k].0 * n + at[k].1),
        d,
    )?;
    let at = m.param_jacobian_at.clone();
    add(
        format!("void {name}_param_jacobian({state_args}, double *Jp)"),
        with("Jp"),
        Some(("Jp", n * np)),
        &m.param_jacobian,
        &|k, v| format!("Jp[{}] = {v};", at[k].0 * np + at[k].1),
        d,
    )?;
    if controlled {
        let at = m.input_jacobian_at.clone();
        add(
            format!("void {name}_input_jacobian({state_args}, double *B)"),
            with("B"),
            Some(("B", n * nu)),
            &m.input_jacobian,
            &|k, v| format!("B[{}] = {v};", at[k].0 * nu + at[k].1),
            d,
        )?;
    }
    add(
        format!("double {name}_energy(const double *x, const double *p)"),
        vec!["x", "p"],
        None,
        &m.energy,
        &|_, v| format!("return {v};"),
        d,
    )?;
    add(
        format!("void {name}_conserved(const double *x, const double *p, double *out)"),
        vec!["x", "p", "out"],
        None,
        &m.conserved,
        &|k, v| format!("out[{k}] = {v};"),
        d,
    )?;
    Ok((out, uses_powi))
}
