//! The CasADi layout of an export: the functions behind CasADi's external-function C
//! interface, so that `casadi.external("NAME_rhs", "NAME.so")` is a CasADi `Function` of
//! `(x, p)` (`(x, u, p)` with inputs) whose Jacobian is ep's exact one:
//!
//! - each function `F` is `int F(const casadi_real **arg, casadi_real **res, casadi_int *iw,
//!   casadi_real *w, int mem)` with `F_n_in`, `F_n_out`, `F_name_in`, `F_name_out`,
//!   `F_sparsity_in`, `F_sparsity_out` (compressed column storage: rows, columns, column
//!   offsets, row indices) and `F_work`; a null `arg[i]` reads as zeros, a null `res[i]` is
//!   not computed;
//! - `NAME_rhs` → `dx`; `jac_NAME_rhs`, the function CasADi looks up for `jacobian()`: inputs
//!   `x, [u,] p` and the nominal output `out_dx`, outputs `jac_dx_x`, `[jac_dx_u,]`
//!   `jac_dx_p`, each with the sparsity of its nonzero entries; `NAME_energy`,
//!   `NAME_conserved` (when there are invariants).

use ep_macros_internals::checked::CheckedSystem;
use ep_macros_internals::derive::Derived;
use ep_macros_internals::methods::{self, Method, RegularMethods};
use ep_macros_internals::symbolic::c::POWI_HELPER;

use super::bodies::{self, indented, Arrays};
use super::c_file::{Shape, PREAMBLE};
use crate::error::DeclareError;

/// CasADi's types, unless the includer fixes them (CasADi's own defaults).
const TYPES: &str = "\
#ifndef casadi_real
#define casadi_real double
#endif
#ifndef casadi_int
#define casadi_int long long int
#endif
";

/// A sparsity pattern in CasADi's compressed column storage.
fn sparsity(rows: usize, cols: usize, entries: &[(usize, usize)]) -> Vec<usize> {
    let mut sorted: Vec<(usize, usize)> = entries.iter().map(|&(r, c)| (c, r)).collect();
    sorted.sort_unstable();
    let mut out = vec![rows, cols];
    let mut k = 0;
    for c in 0..=cols {
        while k < sorted.len() && sorted[k].0 < c {
            k += 1;
        }
        out.push(k);
    }
    out.extend(sorted.iter().map(|&(_, r)| r));
    out
}

fn dense(rows: usize, cols: usize) -> Vec<usize> {
    let all: Vec<(usize, usize)> = (0..cols)
        .flat_map(|c| (0..rows).map(move |r| (r, c)))
        .collect();
    sparsity(rows, cols, &all)
}

/// Where each of `entries` goes among the nonzeros in column-major order.
fn positions(entries: &[(usize, usize)]) -> Vec<usize> {
    let mut order: Vec<usize> = (0..entries.len()).collect();
    order.sort_unstable_by_key(|&k| (entries[k].1, entries[k].0));
    let mut pos = vec![0; entries.len()];
    for (p, &k) in order.iter().enumerate() {
        pos[k] = p;
    }
    pos
}

/// One output block of a CasADi function: a method, its sparsity, where each output goes.
struct Block<'a> {
    name: String,
    sparsity: Vec<usize>,
    method: &'a Method,
    /// Output k of the method is nonzero number `place[k]`.
    place: Vec<usize>,
}

struct Function<'a> {
    name: String,
    inputs: Vec<(&'static str, Vec<usize>)>,
    outputs: Vec<Block<'a>>,
}

/// The CasADi header and source of `decl` under the prefix `name`.
pub fn write(
    name: &str,
    decl: &CheckedSystem,
    d: &mut Derived,
) -> Result<(String, String), DeclareError> {
    let shape = Shape::of(decl);
    let m: RegularMethods = methods::regular(decl, d);
    let (n, np, nu) = (shape.n, shape.params.len(), shape.inputs.len());
    let controlled = decl.is_controlled();
    let mut state_inputs = vec![("x", dense(n, 1))];
    if controlled {
        state_inputs.push(("u", dense(nu, 1)));
    }
    state_inputs.push(("p", dense(np, 1)));
    let mut jac_inputs = state_inputs.clone();
    jac_inputs.push(("out_dx", dense(n, 1)));
    let rhs_rows: Vec<(usize, usize)> = (0..n).map(|r| (r, 0)).collect();
    let mut jac_blocks = vec![Block {
        name: "jac_dx_x".into(),
        sparsity: sparsity(n, n, &m.jacobian_at),
        method: &m.jacobian,
        place: positions(&m.jacobian_at),
    }];
    if controlled {
        jac_blocks.push(Block {
            name: "jac_dx_u".into(),
            sparsity: sparsity(n, nu, &m.input_jacobian_at),
            method: &m.input_jacobian,
            place: positions(&m.input_jacobian_at),
        });
    }
    jac_blocks.push(Block {
        name: "jac_dx_p".into(),
        sparsity: sparsity(n, np, &m.param_jacobian_at),
        method: &m.param_jacobian,
        place: positions(&m.param_jacobian_at),
    });
    let plain_inputs = vec![("x", dense(n, 1)), ("p", dense(np, 1))];
    let mut functions = vec![
        Function {
            name: format!("{name}_rhs"),
            inputs: state_inputs,
            outputs: vec![Block {
                name: "dx".into(),
                sparsity: dense(n, 1),
                method: &m.rhs,
                place: positions(&rhs_rows),
            }],
        },
        Function {
            name: format!("jac_{name}_rhs"),
            inputs: jac_inputs,
            outputs: jac_blocks,
        },
        Function {
            name: format!("{name}_energy"),
            inputs: plain_inputs.clone(),
            outputs: vec![Block {
                name: "energy".into(),
                sparsity: dense(1, 1),
                method: &m.energy,
                place: vec![0],
            }],
        },
    ];
    if !shape.conserved.is_empty() {
        let c = shape.conserved.len();
        functions.push(Function {
            name: format!("{name}_conserved"),
            inputs: plain_inputs,
            outputs: vec![Block {
                name: "conserved".into(),
                sparsity: dense(c, 1),
                method: &m.conserved,
                place: (0..c).collect(),
            }],
        });
    }

    let upper = name.to_ascii_uppercase();
    let mut h = String::new();
    h += PREAMBLE;
    h += &format!("#ifndef {upper}_CASADI_H\n#define {upper}_CASADI_H\n\n");
    h += "#ifdef __cplusplus\nextern \"C\" {\n#endif\n\n";
    h += TYPES;
    h += &format!(
        "\n/* State size, parameter count, input count, invariant count. */\n\
         #define {name}_N {n}\n#define {name}_P {np}\n#define {name}_U {nu}\n#define {name}_C {}\n\n",
        shape.conserved.len()
    );
    for f in &functions {
        h += &prototypes(&f.name);
    }
    h += "#ifdef __cplusplus\n}\n#endif\n\n";
    h += &format!("#endif /* {upper}_CASADI_H */\n");

    let mut c = String::new();
    c += PREAMBLE;
    c += &format!("#include <math.h>\n\n#include \"{name}.h\"\n\n");
    let widest = [n, np, nu, 1].into_iter().max().unwrap_or(1);
    c += &format!(
        "/* What a null input reads. */\nstatic const casadi_real ep_zeros[{widest}] = {{0.0}};\n\n"
    );
    let mut bodies_text = String::new();
    let mut uses_powi = false;
    for f in &functions {
        let (text, powi) = function(decl, d, &m, f)?;
        uses_powi |= powi;
        bodies_text += &text;
    }
    if uses_powi {
        c += POWI_HELPER;
        c += "\n";
    }
    c += &bodies_text;
    Ok((h, c))
}

fn prototypes(f: &str) -> String {
    format!(
        "int {f}(const casadi_real **arg, casadi_real **res, casadi_int *iw, casadi_real *w, int mem);\n\
         casadi_int {f}_n_in(void);\n\
         casadi_int {f}_n_out(void);\n\
         const char *{f}_name_in(casadi_int i);\n\
         const char *{f}_name_out(casadi_int i);\n\
         const casadi_int *{f}_sparsity_in(casadi_int i);\n\
         const casadi_int *{f}_sparsity_out(casadi_int i);\n\
         int {f}_work(casadi_int *sz_arg, casadi_int *sz_res, casadi_int *sz_iw, casadi_int *sz_w);\n\n"
    )
}

/// The definitions of one CasADi function and its companions; whether it calls `ep_powi`.
fn function(
    decl: &CheckedSystem,
    d: &mut Derived,
    m: &RegularMethods,
    f: &Function,
) -> Result<(String, bool), DeclareError> {
    let name = &f.name;
    let mut out = String::new();
    let patterns = f
        .inputs
        .iter()
        .map(|(_, s)| s)
        .chain(f.outputs.iter().map(|b| &b.sparsity));
    for (k, s) in patterns.enumerate() {
        let list: Vec<String> = s.iter().map(usize::to_string).collect();
        out += &format!(
            "static const casadi_int {name}_s{k}[{}] = {{{}}};\n",
            s.len(),
            list.join(", ")
        );
    }
    out += "\n";
    let (n_in, n_out) = (f.inputs.len(), f.outputs.len());
    let cases = |names: Vec<String>| -> String {
        names
            .iter()
            .enumerate()
            .map(|(k, v)| format!("    case {k}: return {v};\n"))
            .collect()
    };
    out += &format!("casadi_int {name}_n_in(void)\n{{\n    return {n_in};\n}}\n\n");
    out += &format!("casadi_int {name}_n_out(void)\n{{\n    return {n_out};\n}}\n\n");
    let in_names = f.inputs.iter().map(|(s, _)| format!("\"{s}\"")).collect();
    let out_names = f
        .outputs
        .iter()
        .map(|b| format!("\"{}\"", b.name))
        .collect();
    out += &format!(
        "const char *{name}_name_in(casadi_int i)\n{{\n    switch (i) {{\n{}    default: return 0;\n    }}\n}}\n\n",
        cases(in_names)
    );
    out += &format!(
        "const char *{name}_name_out(casadi_int i)\n{{\n    switch (i) {{\n{}    default: return 0;\n    }}\n}}\n\n",
        cases(out_names)
    );
    let in_patterns = (0..n_in).map(|k| format!("{name}_s{k}")).collect();
    let out_patterns = (0..n_out)
        .map(|k| format!("{name}_s{}", n_in + k))
        .collect();
    out += &format!(
        "const casadi_int *{name}_sparsity_in(casadi_int i)\n{{\n    switch (i) {{\n{}    default: return 0;\n    }}\n}}\n\n",
        cases(in_patterns)
    );
    out += &format!(
        "const casadi_int *{name}_sparsity_out(casadi_int i)\n{{\n    switch (i) {{\n{}    default: return 0;\n    }}\n}}\n\n",
        cases(out_patterns)
    );
    out += &format!(
        "int {name}_work(casadi_int *sz_arg, casadi_int *sz_res, casadi_int *sz_iw, casadi_int *sz_w)\n{{\n\
         \x20   if (sz_arg) {{\n        *sz_arg = {n_in};\n    }}\n\
         \x20   if (sz_res) {{\n        *sz_res = {n_out};\n    }}\n\
         \x20   if (sz_iw) {{\n        *sz_iw = 0;\n    }}\n\
         \x20   if (sz_w) {{\n        *sz_w = 0;\n    }}\n\
         \x20   return 0;\n}}\n\n"
    );
    let mut body = vec![
        "(void)iw;".to_string(),
        "(void)w;".to_string(),
        "(void)mem;".to_string(),
    ];
    let mut has_u = false;
    for (k, (input, _)) in f.inputs.iter().enumerate() {
        if *input == "out_dx" {
            continue;
        }
        has_u |= *input == "u";
        body.push(format!(
            "const casadi_real *{input} = arg[{k}] ? arg[{k}] : ep_zeros;"
        ));
        body.push(format!("(void){input};"));
    }
    let arrays = Arrays {
        x: "x",
        u: has_u.then_some("u"),
        p: "p",
    };
    let mut uses_powi = false;
    for (j, block) in f.outputs.iter().enumerate() {
        let place = block.place.clone();
        let written = bodies::write(decl, d, &m.velocity_form, block.method, &arrays, &|k, v| {
            format!("r[{}] = {v};", place[k])
        })?;
        uses_powi |= written.uses_powi;
        // Every nonzero of the pattern is one output of the method: nothing to zero.
        let mut inner = vec![format!("casadi_real *r = res[{j}];")];
        if block.method.outputs.is_empty() {
            inner.push("(void)r;".to_string());
        }
        inner.extend(written.statements);
        body.push(format!("if (res[{j}]) {{\n{}    }}", indented(&inner, 8)));
    }
    body.push("return 0;".to_string());
    out += &format!(
        "int {name}(const casadi_real **arg, casadi_real **res, casadi_int *iw, casadi_real *w, int mem)\n{{\n{}}}\n\n",
        indented(&body, 4)
    );
    Ok((out, uses_powi))
}
