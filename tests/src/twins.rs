//! Compiled and declared twins: a `#[euler_poincare]` struct against the run-time declaration
//! of the same attribute text (`ep_declare::declare`), which must compute the same values bit
//! for bit in every generated method and carry the same `SystemInfo`, field by field.
//!
//! Every declaration of the workspace has its twin check, called next to the struct (a test
//! crate's declarations are private to their test binary) or, for ep-systems and the example
//! declaration files, in `tests/tests/declare/tape_schedule.rs`, which also finds every
//! declaration in the sources and fails when one has no `*_twin(..)` call: a new declaration
//! cannot be forgotten. [`declarations_in`] and [`twin_calls_in`] are that scan.

use crate::at_size::at_size;
use std::collections::BTreeMap;

use ep_core::nalgebra::SVector;
use ep_core::{EulerPoincare, FirstOrder, LiePoisson, SystemInfo};
use ep_declare::{declare, declare_with, Backend, Declaration};

use crate::declarations::attribute_after;

/// A declaration found in a source file.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Found {
    /// The struct's name (`$name` for a `macro_rules!` template).
    pub name: String,
    /// The attribute's text.
    pub text: String,
    /// The 1-based line of `#[euler_poincare(`.
    pub line: usize,
}

/// Every `#[euler_poincare(...)]` on a struct in `source`: an attribute at the start of a line
/// (so not one quoted in a comment or a string), with the name of the struct after it.
pub fn declarations_in(source: &str) -> Vec<Found> {
    let mut out = Vec::new();
    let mut offset = 0;
    for line in source.split_inclusive('\n') {
        let indent = line.len() - line.trim_start().len();
        if line.trim_start().starts_with("#[euler_poincare(") {
            if let Some((text, line, _)) = attribute_after(source, offset + indent) {
                let after = offset + indent + "#[euler_poincare(".len() + text.len();
                if let Some(name) = struct_after(&source[after..]) {
                    out.push(Found { name, text, line });
                }
            }
        }
        offset += line.len();
    }
    out
}

/// The name after the first `struct` keyword of `rest`.
fn struct_after(rest: &str) -> Option<String> {
    let mut words = rest
        .split(|c: char| c.is_whitespace() || c == '{' || c == '(' || c == ';')
        .filter(|w| !w.is_empty());
    words.find(|&w| w == "struct")?;
    words.next().map(str::to_string)
}

/// The string literals of every `*_twin(..)` call in `source` (not the definitions `fn
/// *_twin`), one list per call.
pub fn twin_calls_in(source: &str) -> Vec<Vec<String>> {
    let mut calls = Vec::new();
    let mut from = 0;
    while let Some(k) = source[from..].find("_twin") {
        let at = from + k;
        from = at + "_twin".len();
        let mut open = from;
        // A turbofish: `first_order_twin::<_, 0, 10>(..)`.
        if source[open..].starts_with("::<") {
            match source[open..].find('>') {
                Some(end) => open += end + 1,
                None => continue,
            }
        }
        if !source[open..].starts_with('(') {
            continue;
        }
        let head = &source[..at];
        let word_start = head
            .rfind(|c: char| !(c.is_alphanumeric() || c == '_'))
            .map_or(0, |p| p + 1);
        if head[..word_start].trim_end().ends_with("fn") {
            continue;
        }
        let mut depth = 0;
        let mut end = source.len();
        for (j, c) in source[open..].char_indices() {
            match c {
                '(' => depth += 1,
                ')' => {
                    depth -= 1;
                    if depth == 0 {
                        end = open + j;
                        break;
                    }
                }
                _ => {}
            }
        }
        let call = &source[open..end];
        calls.push(
            call.split('"')
                .skip(1)
                .step_by(2)
                .map(str::to_string)
                .collect(),
        );
    }
    calls
}

/// The attribute text of the declaration of `name` in `source` (any visibility).
pub fn text_of(source: &str, name: &str) -> String {
    declarations_in(source)
        .into_iter()
        .find(|f| f.name == name)
        .unwrap_or_else(|| panic!("no #[euler_poincare] declaration of `{name}`"))
        .text
}

/// A declaration file (`examples/declarations/*.ep`) read: the attribute text (the `param` and
/// `state` lines blanked, so line numbers stay the file's), the parameter values, the state.
pub fn declaration_file(content: &str) -> (String, BTreeMap<String, f64>, Option<Vec<f64>>) {
    let mut text = String::new();
    let mut params = BTreeMap::new();
    let mut state = None;
    let number = |s: &str| -> f64 {
        s.trim()
            .parse()
            .unwrap_or_else(|_| panic!("`{s}` is not a number"))
    };
    for line in content.lines() {
        let trimmed = line.trim_start();
        if let Some(rest) = trimmed.strip_prefix("param ") {
            let (name, value) = rest.split_once('=').expect("param NAME = VALUE");
            params.insert(name.trim().to_string(), number(value));
            text.push('\n');
        } else if let Some(rest) = trimmed
            .strip_prefix("state")
            .and_then(|r| r.trim_start().strip_prefix('='))
        {
            let inner = rest.trim().trim_start_matches('[').trim_end_matches(']');
            state = Some(inner.split(',').map(number).collect());
            text.push('\n');
        } else {
            text.push_str(line);
            text.push('\n');
        }
    }
    (text, params, state)
}

/// `sys` with the parameters set to `params` (each must be one of its fields).
pub fn with_parameters<S: EulerPoincare<N>, const N: usize>(
    mut sys: S,
    params: &BTreeMap<String, f64>,
) -> S {
    for (name, &value) in params {
        sys.set_parameter(name, value)
            .unwrap_or_else(|e| panic!("`{name}`: {e}"));
    }
    sys
}

/// Pseudo-random vectors in `[-2, 2]^N` (xorshift from `seed`: the same every run).
pub fn samples<const N: usize>(count: usize, seed: u64) -> Vec<SVector<f64, N>> {
    let mut s = seed | 1;
    (0..count)
        .map(|_| {
            SVector::<f64, N>::from_fn(|_, _| {
                s ^= s << 13;
                s ^= s >> 7;
                s ^= s << 17;
                (s >> 11) as f64 / (1u64 << 53) as f64 * 4.0 - 2.0
            })
        })
        .collect()
}

/// `declared` and `compiled` equal bit for bit, entry by entry (two NaNs are equal).
pub fn same_bits(what: &str, declared: &[f64], compiled: &[f64]) {
    assert_eq!(declared.len(), compiled.len(), "{what}: lengths");
    for (k, (a, b)) in declared.iter().zip(compiled).enumerate() {
        assert!(
            a.to_bits() == b.to_bits() || (a.is_nan() && b.is_nan()),
            "{what}: entry {k}: declared {a:e} vs compiled {b:e}"
        );
    }
}

/// The declared `SystemInfo` against the compiled one, field by field: all equal but the name
/// (a declaration has no struct: `declared`), the order of the parameters (a declaration's
/// are in order of first use in its text, a struct's in field order; the names are the same)
/// and, for a first-order declaration, the state, which continues after the compiled one's
/// (the configuration) with the entries `g..` of the group matrix its flow carries.
pub fn same_info(what: &str, declared: &SystemInfo, compiled: &SystemInfo) {
    assert_eq!(declared.name, "declared", "{what}: name");
    macro_rules! field {
        ($($f:ident),*) => {$(
            assert_eq!(declared.$f, compiled.$f, "{what}: SystemInfo::{}", stringify!($f));
        )*};
    }
    field!(
        algebra,
        basis,
        structure_constants,
        velocity,
        momentum,
        advected,
        group,
        conserved,
        legendre,
        equations_unicode,
        lagrangian_unicode,
        matrices,
        group_dim
    );
    // The same parameters; a declaration lists them in order of first use in its text (it has
    // no struct whose fields would give another order).
    let sorted = |names: &[&'static str]| {
        let mut names = names.to_vec();
        names.sort_unstable();
        names
    };
    assert_eq!(
        sorted(declared.parameters),
        sorted(compiled.parameters),
        "{what}: SystemInfo::parameters"
    );
    let extra = &declared.state[compiled.state.len().min(declared.state.len())..];
    assert_eq!(
        &declared.state[..declared.state.len() - extra.len()],
        compiled.state,
        "{what}: SystemInfo::state"
    );
    if compiled.legendre != ep_core::LegendreInversion::FirstOrder {
        assert!(
            extra.is_empty(),
            "{what}: SystemInfo::state has {extra:?} more"
        );
    }
    for name in extra {
        assert!(name.starts_with('g'), "{what}: state entry {name}");
    }
}

/// Both back ends of a declaration: every twin check runs through each.
pub const BACKENDS: [Backend; 2] = [Backend::Native, Backend::Tape];

/// The declaration of `text` with the parameter values of `sys` (compiled from the same text).
pub fn declared_like<S: EulerPoincare<N>, const N: usize>(
    what: &str,
    text: &str,
    sys: &S,
) -> Declaration {
    declared_with::<S, N>(what, text, sys, Backend::from_env())
}

/// [`declared_like`] evaluated by `backend`, which must be the one it gets (native code can
/// be made on every host the tests run on).
pub fn declared_with<S: EulerPoincare<N>, const N: usize>(
    what: &str,
    text: &str,
    sys: &S,
    backend: Backend,
) -> Declaration {
    let params: BTreeMap<String, f64> = sys
        .parameters()
        .into_iter()
        .map(|(n, v)| (n.to_string(), v))
        .collect();
    let d = declare_with(text, &params, backend).unwrap_or_else(|e| panic!("{what}: {e}"));
    assert_eq!(d.backend(), backend, "{what}: the back end");
    d
}

/// States where the arithmetic meets its edge values: each component in turn NaN, +inf,
/// -inf, -0.0 and a huge value, the others those of `base`.
pub fn edge_states<const N: usize>(base: &SVector<f64, N>) -> Vec<SVector<f64, N>> {
    let mut out = Vec::new();
    for k in 0..N {
        for v in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY, -0.0, 1e300] {
            let mut x = *base;
            x[k] = v;
            out.push(x);
        }
    }
    out
}

/// The declaration of `name` in `source` against the compiled `sys` (see [`regular_text_twin`]).
pub fn regular_twin<S: EulerPoincare<N>, const N: usize>(source: &str, name: &str, sys: &S) {
    regular_text_twin(&text_of(source, name), name, sys);
}

/// The regular declaration `text` (named `name` in messages) against the compiled `sys`: the
/// metadata, then every `LiePoisson` and `EulerPoincare` method at 64 states (and velocities,
/// configurations and momenta), bit for bit. (`ParamJacobian` has no run-time counterpart.)
///
/// It runs through both back ends ([`BACKENDS`]): native code and the tape's interpreter each
/// give the macro's bits. Then at edge values (NaN, infinities, signed zero, huge components:
/// [`edge_states`]) the right-hand side, Jacobian and energy of the two back ends and the
/// macro agree too (NaN with NaN).
pub fn regular_text_twin<S: EulerPoincare<N>, const N: usize>(text: &str, name: &str, sys: &S) {
    for backend in BACKENDS {
        let what = format!("{name} ({})", backend.name());
        regular_backend_twin(text, &what, sys, backend);
    }
}

fn regular_backend_twin<S: EulerPoincare<N>, const N: usize>(
    text: &str,
    name: &str,
    sys: &S,
    backend: Backend,
) {
    let name = name.to_string();
    let name = name.as_str();
    let d = declared_with(name, text, sys, backend);
    let tape = at_size::<N>(&d).unwrap_or_else(|e| panic!("{name}: {e}"));
    same_info(name, tape.info(), sys.info());
    let info = tape.system_info().expect("a declaration has metadata");
    same_info(name, info, sys.system_info().expect("generated metadata"));
    assert_eq!(tape.conserved_names(), sys.conserved_names(), "{name}");
    assert_eq!(tape.equations_latex(), sys.equations_latex(), "{name}");
    assert_eq!(tape.has_force(), sys.has_force(), "{name}: has_force");
    let sorted = |mut values: Vec<(&'static str, f64)>| {
        values.sort_by(|a, b| a.0.cmp(b.0));
        values
    };
    assert_eq!(
        sorted(tape.parameters()),
        sorted(sys.parameters()),
        "{name}: parameters"
    );
    let first_use = ep_declare::parameters(text).unwrap_or_else(|e| panic!("{name}: {e}"));
    assert_eq!(tape.info().parameters, first_use, "{name}: parameter order");
    let n = sys.info().velocity.len();
    let xs = samples::<N>(64, 0x2545_f491_4f6c_dd1d);
    let others = samples::<N>(64, 0x9e37_79b9_7f4a_7c15);
    for (x, y) in xs.iter().zip(&others) {
        let at = |method: &str| format!("{name}: {method} at {:?}", x.as_slice());
        same_bits(&at("rhs"), tape.rhs(x).as_slice(), sys.rhs(x).as_slice());
        same_bits(
            &at("jacobian"),
            tape.jacobian(x).as_slice(),
            sys.jacobian(x).as_slice(),
        );
        same_bits(&at("energy"), &[tape.energy(x)], &[sys.energy(x)]);
        same_bits(&at("power"), &[tape.power(x)], &[sys.power(x)]);
        same_bits(&at("conserved"), &tape.conserved(x), &sys.conserved(x));
        same_bits(&at("velocity"), &tape.velocity(x), &sys.velocity(x));
        let generator = |g: Option<SVector<f64, N>>| g.map(|g| g.as_slice().to_vec());
        same_bits(
            &at("coadjoint_generator"),
            &generator(tape.coadjoint_generator(x)).expect("declared generator"),
            &generator(sys.coadjoint_generator(x)).expect("generated generator"),
        );
        let (xi, a) = (&y.as_slice()[..n], &x.as_slice()[n..]);
        same_bits(
            &at("lagrangian"),
            &[tape.lagrangian(xi, a)],
            &[sys.lagrangian(xi, a)],
        );
        same_bits(&at("momentum"), &tape.momentum(xi, a), &sys.momentum(xi, a));
        let mu = &x.as_slice()[..n];
        same_bits(&at("ad_star"), &tape.ad_star(xi, mu), &sys.ad_star(xi, mu));
    }
    for x in edge_states(&xs[0]) {
        let at = |method: &str| format!("{name}: {method} at the edge {:?}", x.as_slice());
        same_bits(&at("rhs"), tape.rhs(&x).as_slice(), sys.rhs(&x).as_slice());
        same_bits(
            &at("jacobian"),
            tape.jacobian(&x).as_slice(),
            sys.jacobian(&x).as_slice(),
        );
        same_bits(&at("energy"), &[tape.energy(&x)], &[sys.energy(&x)]);
    }
}

/// The first-order declaration of `name` in `source`, with the parameter values `params`,
/// against the compiled `sys` made with the same values (see [`first_order_text_twin`]).
pub fn first_order_twin<S: FirstOrder<A, D>, const A: usize, const D: usize>(
    source: &str,
    name: &str,
    params: &[(&str, f64)],
    sys: &S,
) {
    let params = params.iter().map(|&(n, v)| (n.to_string(), v)).collect();
    first_order_text_twin(&text_of(source, name), name, &params, sys);
}

/// The first-order declaration `text` against the compiled `sys`: the metadata, the gauge and
/// the LaTeX, then every `FirstOrder` method at 64 configurations and velocities, bit for bit,
/// through both back ends ([`BACKENDS`]).
pub fn first_order_text_twin<S: FirstOrder<A, D>, const A: usize, const D: usize>(
    text: &str,
    name: &str,
    params: &BTreeMap<String, f64>,
    sys: &S,
) {
    for backend in BACKENDS {
        let what = format!("{name} ({})", backend.name());
        first_order_backend_twin(text, &what, params, sys, backend);
    }
}

fn first_order_backend_twin<S: FirstOrder<A, D>, const A: usize, const D: usize>(
    text: &str,
    name: &str,
    params: &BTreeMap<String, f64>,
    sys: &S,
    backend: Backend,
) {
    let d = declare_with(text, params, backend).unwrap_or_else(|e| panic!("{name}: {e}"));
    assert_eq!(d.backend(), backend, "{name}: the back end");
    let tape = d
        .first_order_system::<A, D>()
        .unwrap_or_else(|e| panic!("{name}: {e}"));
    same_info(name, tape.info(), sys.info());
    let first_use = ep_declare::parameters(text).unwrap_or_else(|e| panic!("{name}: {e}"));
    assert_eq!(tape.info().parameters, first_use, "{name}: parameter order");
    assert_eq!(tape.gauge(), sys.gauge(), "{name}: gauge");
    assert_eq!(tape.equations_latex(), sys.equations_latex(), "{name}");
    let configurations = samples::<A>(64, 0x2545_f491_4f6c_dd1d);
    let velocities = samples::<D>(64, 0x9e37_79b9_7f4a_7c15);
    for (a, xi) in configurations.iter().zip(&velocities) {
        let at = |method: &str| format!("{name}: {method} at {:?}", a.as_slice());
        let ((k1, b1), (k2, b2)) = (tape.constraint(a), sys.constraint(a));
        same_bits(&at("constraint K"), k1.as_slice(), k2.as_slice());
        same_bits(&at("constraint b"), b1.as_slice(), b2.as_slice());
        same_bits(
            &at("momentum"),
            tape.momentum(a).as_slice(),
            sys.momentum(a).as_slice(),
        );
        same_bits(
            &at("advection"),
            tape.advection(a, xi).as_slice(),
            sys.advection(a, xi).as_slice(),
        );
        let (p1, p2) = (
            tape.partial_derivatives(a, xi).expect("declared partials"),
            sys.partial_derivatives(a, xi).expect("generated partials"),
        );
        same_bits(
            &at("constraint_a"),
            p1.constraint_a.as_slice(),
            p2.constraint_a.as_slice(),
        );
        same_bits(
            &at("advection_a"),
            p1.advection_a.as_slice(),
            p2.advection_a.as_slice(),
        );
        same_bits(
            &at("advection_xi"),
            p1.advection_xi.as_slice(),
            p2.advection_xi.as_slice(),
        );
    }
}

/// The declaration of `name` in `source`, which the run-time path refuses (a controlled force,
/// `external(..)` functions: what only a struct can supply), is refused with a message
/// containing `why`, every parameter given a value.
pub fn refused_twin(source: &str, name: &str, why: &str) {
    let text = text_of(source, name);
    let params = ep_declare::parameters(&text)
        .unwrap_or_else(|e| panic!("{name}: {e}"))
        .into_iter()
        .map(|p| (p, 1.0))
        .collect();
    match declare(&text, &params) {
        Ok(_) => panic!("{name}: declared at run time, but it needs a struct"),
        Err(e) => assert!(e.message.contains(why), "{name}: {e}"),
    }
}
