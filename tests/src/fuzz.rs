//! A deterministic, seeded fuzzer for the declaration language.
//!
//! Cases come three ways, all from one [`SplitMix64`] stream so a seed names a campaign:
//! - **generated** ([`generate`]): random declarations from a small grammar of the attribute
//!   language (algebras, names, advected quantities, Lagrangians with sums, products, powers,
//!   functions and huge numbers, invariants, forces), mostly well formed, so that the checks,
//!   the derivation and the proofs are reached and not only the parser;
//! - **byte mutations** ([`mutate_bytes`]) and **token mutations** ([`mutate_tokens`]) of a
//!   corpus ([`corpus`]): every example declaration file, every ui case and every declaration
//!   in the workspace's sources.
//!
//! Each case goes through the run-time path ([`ep_declare::declare_with`] and the tape, with a
//! value for every parameter it names) and through the macro's engine
//! ([`ep_macros_internals::expand`], on the same text as tokens, with a struct of those
//! parameters), each under `catch_unwind`. A declaration the run-time path accepts is also
//! compiled to native code and compared with the tape bit for bit at ordinary, overflowing,
//! infinite, NaN and signed-zero states (the differential check of the back ends).
//! [`run_case`] says what happened; [`Verdict::problem`] is what must never happen: a panic in
//! either, an error pointing outside the text, or the run-time path accepting what the macro
//! refuses.

use std::collections::BTreeMap;
use std::panic::{catch_unwind, AssertUnwindSafe};
use std::path::Path;
use std::str::FromStr;
use std::time::Duration;

use ep_core::ensemble::SplitMix64;
use ep_declare::Backend;
use proc_macro2::TokenStream;

use crate::alloc_count::peak_bytes_during;
use crate::twins::{declaration_file, declarations_in};

/// Every declaration text the workspace holds: the example files, the ui cases and the
/// `#[euler_poincare(..)]` attributes of the sources (in a fixed order, so a seed always means
/// the same campaign).
pub fn corpus(root: &Path) -> Vec<String> {
    let mut texts = Vec::new();
    let mut files = Vec::new();
    for dir in [
        "examples/declarations",
        "tests/ui",
        "tests/tests",
        "tests/src",
        "ep-systems/src",
        "ep-core/src",
        "ep-cli/src",
        "bench",
        "examples",
    ] {
        collect_files(&root.join(dir), &mut files);
    }
    files.sort();
    files.dedup();
    for path in files {
        let Ok(content) = std::fs::read_to_string(&path) else {
            continue;
        };
        match path.extension().and_then(|e| e.to_str()) {
            Some("ep") => texts.push(declaration_file(&content).0),
            Some("rs") => texts.extend(declarations_in(&content).into_iter().map(|f| f.text)),
            _ => {}
        }
    }
    texts
}

fn collect_files(dir: &Path, out: &mut Vec<std::path::PathBuf>) {
    let Ok(entries) = std::fs::read_dir(dir) else {
        return;
    };
    for entry in entries.flatten() {
        let path = entry.path();
        if path.is_dir() {
            if path.file_name().is_some_and(|n| n != "target") {
                collect_files(&path, out);
            }
        } else {
            out.push(path);
        }
    }
}

/// A random index below `n` (`n > 0`).
fn below(rng: &mut SplitMix64, n: usize) -> usize {
    (rng.next_u64() % n as u64) as usize
}

fn pick<'a>(rng: &mut SplitMix64, items: &[&'a str]) -> &'a str {
    items[below(rng, items.len())]
}

/// A representation an advected quantity may use: its name and number of components.
type Rep = (&'static str, usize);

/// The algebras of the grammar, with their dimension and the representations an advected
/// quantity of it may use.
const ALGEBRAS: [(&str, usize, &[Rep]); 5] = [
    ("so3", 3, &[("vector", 3)]),
    ("se3", 6, &[("vector", 3)]),
    ("so31", 6, &[]),
    ("poincare", 10, &[]),
    ("so3", 3, &[("vector", 3), ("scalar", 1)]),
];

/// A random expression over `atoms`, of depth at most `depth`.
fn expression(rng: &mut SplitMix64, atoms: &[String], depth: usize) -> String {
    if depth == 0 || below(rng, 3) == 0 {
        return match below(rng, 10) {
            0 => pick(rng, &["0.5", "2", "1e3", "3.25", "1e308", "0", "7"]).to_string(),
            1 => pick(rng, &["m", "g", "k", "i1", "c"]).to_string(),
            _ => atoms[below(rng, atoms.len())].clone(),
        };
    }
    let a = expression(rng, atoms, depth - 1);
    match below(rng, 9) {
        0 | 1 => format!("{a} + {}", expression(rng, atoms, depth - 1)),
        2 => format!("{a} - {}", expression(rng, atoms, depth - 1)),
        3 | 4 => format!("{a} * {}", expression(rng, atoms, depth - 1)),
        5 => format!("({a}) / ({})", expression(rng, atoms, depth - 1)),
        6 => format!(
            "({a}).powi({})",
            pick(rng, &["2", "3", "-1", "0", "40", "1000000", "-7"])
        ),
        7 => format!(
            "{}({a})",
            pick(rng, &["sin", "cos", "exp", "sqrt", "ln", "tanh", "abs"])
        ),
        _ => format!("-({a})"),
    }
}

/// A declaration from the grammar: usually well formed (so it reaches the derivation and the
/// proofs), sometimes with a name or a size wrong on purpose.
pub fn generate(rng: &mut SplitMix64) -> String {
    let (algebra, dim, reps) = ALGEBRAS[below(rng, ALGEBRAS.len())];
    // Now and then one name too few or too many.
    let n = match below(rng, 12) {
        0 => dim.saturating_sub(1).max(1),
        1 => dim + 1,
        _ => dim,
    };
    let w: Vec<String> = (1..=n).map(|i| format!("w{i}")).collect();
    let p: Vec<String> = (1..=n).map(|i| format!("p{i}")).collect();
    let mut parts = vec![
        format!("algebra = {algebra}"),
        format!("velocity = [{}]", w.join(", ")),
        format!("momentum = [{}]", p.join(", ")),
    ];
    let mut atoms = w.clone();
    if !reps.is_empty() && below(rng, 2) == 0 {
        let (rep, size) = reps[below(rng, reps.len())];
        let a: Vec<String> = (1..=size).map(|i| format!("a{i}")).collect();
        parts.push(format!("advected(gamma = [{}], rep = {rep})", a.join(", ")));
        atoms.extend(a);
    }
    // A kinetic part that is positive definite, plus random terms.
    let kinetic: Vec<String> = w
        .iter()
        .enumerate()
        .map(|(i, wi)| format!("{}.5 * {wi} * {wi}", i + 1))
        .collect();
    let mut lagrangian = kinetic.join(" + ");
    for _ in 0..below(rng, 3) {
        lagrangian.push_str(&format!(" + {}", expression(rng, &atoms, 3)));
    }
    parts.push(format!("lagrangian = {lagrangian}"));
    if below(rng, 2) == 0 {
        let body: Vec<String> = p.iter().map(|pi| format!("{pi} * {pi}")).collect();
        parts.push(format!(
            "conserved(c1 = {}, c2 = {})",
            body.join(" + "),
            expression(rng, &p, 2)
        ));
    }
    if below(rng, 5) == 0 {
        let forces: Vec<String> = (0..n)
            .map(|_| format!("-0.1 * {}", p[below(rng, n)]))
            .collect();
        parts.push(format!("force = [{}]", forces.join(", ")));
    }
    if below(rng, 4) == 0 {
        let (i, j) = (below(rng, parts.len()), below(rng, parts.len()));
        parts.swap(i, j);
    }
    parts.join(",\n")
}

/// `text` with a few random byte edits (replace, insert, delete, duplicate a span), made valid
/// UTF-8 again (the declaration is text).
pub fn mutate_bytes(rng: &mut SplitMix64, text: &str) -> String {
    let mut bytes = text.as_bytes().to_vec();
    const INTERESTING: &[u8] = b"()[]{},=+-*/.^:;#!'\"\\0123456789e_ \n\t\x00\xff";
    for _ in 0..=below(rng, 4) {
        let len = bytes.len();
        match below(rng, 5) {
            0 if len > 0 => {
                let i = below(rng, len);
                bytes[i] = INTERESTING[below(rng, INTERESTING.len())];
            }
            1 => {
                let i = below(rng, len + 1);
                bytes.insert(i, INTERESTING[below(rng, INTERESTING.len())]);
            }
            2 if len > 0 => {
                let i = below(rng, len);
                let j = (i + 1 + below(rng, 8)).min(len);
                bytes.drain(i..j);
            }
            3 if len > 0 => {
                let i = below(rng, len);
                let j = (i + 1 + below(rng, 64)).min(len);
                let span = bytes[i..j].to_vec();
                let at = below(rng, len + 1);
                bytes.splice(at..at, span);
            }
            _ if len > 0 => {
                let i = below(rng, len);
                bytes.truncate(i);
            }
            _ => bytes.push(b'('),
        }
    }
    String::from_utf8_lossy(&bytes).into_owned()
}

/// Split into rough tokens: identifiers and numbers, and single punctuation characters.
fn rough_tokens(text: &str) -> Vec<String> {
    let mut out = Vec::new();
    let mut word = String::new();
    for c in text.chars() {
        if c.is_alphanumeric() || c == '_' || c == '.' {
            word.push(c);
        } else {
            if !word.is_empty() {
                out.push(std::mem::take(&mut word));
            }
            if !c.is_whitespace() {
                out.push(c.to_string());
            }
        }
    }
    if !word.is_empty() {
        out.push(word);
    }
    out
}

/// Replacement tokens: the language's keywords, numbers at the edges of what a double or an
/// exponent holds, and punctuation.
const TOKENS: &[&str] = &[
    "algebra",
    "velocity",
    "momentum",
    "advected",
    "lagrangian",
    "conserved",
    "force",
    "group",
    "input",
    "external",
    "define",
    "gauge",
    "basis",
    "brackets",
    "rep",
    "vector",
    "scalar",
    "so3",
    "se3",
    "so31",
    "poincare",
    "so",
    "se",
    "powi",
    "powf",
    "sin",
    "exp",
    "sqrt",
    "t",
    "1e308",
    "1e-320",
    "0",
    "-0",
    "18446744073709551617",
    "2147483648",
    "1e999",
    "NaN",
    "inf",
    "(",
    ")",
    "[",
    "]",
    ",",
    "=",
    "*",
    "+",
    "-",
    "/",
    ".",
    "::",
    "#",
    "self",
    "fn",
    "'a",
];

/// `text` with a few token-level edits: a token replaced, removed, duplicated or swapped with
/// another, or a whole part of the attribute repeated.
pub fn mutate_tokens(rng: &mut SplitMix64, text: &str) -> String {
    let mut tokens = rough_tokens(text);
    for _ in 0..=below(rng, 3) {
        let len = tokens.len();
        if len == 0 {
            tokens.push(pick(rng, TOKENS).to_string());
            continue;
        }
        let i = below(rng, len);
        match below(rng, 6) {
            0 | 1 => tokens[i] = pick(rng, TOKENS).to_string(),
            2 => {
                tokens.remove(i);
            }
            3 => {
                let t = tokens[i].clone();
                tokens.insert(i, t);
            }
            4 => {
                let j = below(rng, len);
                tokens.swap(i, j);
            }
            _ => {
                // Repeat a stretch many times: long lists, deep nesting.
                let j = (i + 1 + below(rng, 6)).min(len);
                let stretch = tokens[i..j].to_vec();
                for _ in 0..below(rng, 200) {
                    tokens.splice(i..i, stretch.iter().cloned());
                }
            }
        }
    }
    tokens.join(" ")
}

/// A corpus entry, the short ones more often (weight `1 / sqrt(length)`): most of the
/// language's corners are in the short ui cases, and a mutated long declaration that stays
/// valid costs a whole derivation, so picking them uniformly would spend the campaign on a few.
fn corpus_entry<'a>(rng: &mut SplitMix64, corpus: &'a [String]) -> &'a str {
    let weight = |t: &String| 1.0 / (t.len().max(1) as f64).sqrt();
    let total: f64 = corpus.iter().map(weight).sum();
    let mut target = rng.uniform() * total;
    for t in corpus {
        target -= weight(t);
        if target <= 0.0 {
            return t;
        }
    }
    &corpus[corpus.len() - 1]
}

/// Case `index` of the campaign with `seed`: generated, or a mutation of a corpus entry.
pub fn case(seed: u64, index: u64, corpus: &[String]) -> String {
    let mut rng = SplitMix64::for_particle(seed, index);
    match below(&mut rng, 10) {
        0..=2 => generate(&mut rng),
        3..=6 => {
            let base = corpus_entry(&mut rng, corpus);
            mutate_bytes(&mut rng, base)
        }
        _ => {
            let base = corpus_entry(&mut rng, corpus);
            mutate_tokens(&mut rng, base)
        }
    }
}

/// What one case did.
#[derive(Debug)]
pub struct Verdict {
    /// The run-time path declared it.
    pub accepted: bool,
    /// The macro's engine refused it (its output holds a `compile_error!`); `None` when the
    /// text is not tokens at all (rustc would refuse it before the macro runs).
    pub macro_refused: Option<bool>,
    /// A panic in either path, with its message.
    pub panic: Option<String>,
    /// An error whose position is not inside the text.
    pub bad_position: Option<String>,
    /// A value where the native code and the tape's interpreter give different bits.
    pub differs: Option<String>,
    /// CPU time of the slower of the two paths (each is what a user waits for).
    pub time: Duration,
    /// Peak heap of both paths (bytes above the start).
    pub peak_bytes: usize,
}

impl Verdict {
    /// What must never happen, if it did: a panic, an error outside the text, native code that
    /// differs from the tape, or a declaration the run-time path accepts and the macro refuses.
    pub fn problem(&self) -> Option<String> {
        if let Some(p) = &self.panic {
            return Some(format!("panic: {p}"));
        }
        if let Some(p) = &self.bad_position {
            return Some(p.clone());
        }
        if let Some(d) = &self.differs {
            return Some(format!("back ends differ: {d}"));
        }
        if self.accepted && self.macro_refused == Some(true) {
            return Some("the run-time path accepted what the macro refused".into());
        }
        None
    }
}

/// This thread's CPU time: what a case costs, whatever else the machine is doing (wall time
/// on a shared machine measures the neighbours).
fn thread_cpu_time() -> Duration {
    #[repr(C)]
    struct Timespec {
        tv_sec: i64,
        tv_nsec: i64,
    }
    extern "C" {
        fn clock_gettime(clock: i32, ts: *mut Timespec) -> i32;
    }
    /// Linux's `CLOCK_THREAD_CPUTIME_ID`.
    const CLOCK_THREAD_CPUTIME_ID: i32 = 3;
    let mut ts = Timespec {
        tv_sec: 0,
        tv_nsec: 0,
    };
    // SAFETY: `ts` is a valid, writable timespec; the C library's clock_gettime (which std
    // links already) writes it and touches nothing else.
    let rc = unsafe { clock_gettime(CLOCK_THREAD_CPUTIME_ID, &mut ts) };
    assert_eq!(rc, 0, "clock_gettime(CLOCK_THREAD_CPUTIME_ID) failed");
    Duration::new(ts.tv_sec as u64, ts.tv_nsec as u32)
}

/// The states a declaration's back ends are compared at: ordinary values, and values that
/// overflow (1e300 squared), are infinite, NaN or a signed zero, where every back end must
/// agree on what comes out.
fn probe_states(n: usize) -> Vec<Vec<f64>> {
    let mut rng = SplitMix64::new(0x5eed);
    let mut states: Vec<Vec<f64>> = (0..3)
        .map(|_| (0..n).map(|_| 4.0 * rng.uniform() - 2.0).collect())
        .collect();
    for special in [1e300, f64::INFINITY, f64::NAN, -0.0] {
        let mut x: Vec<f64> = (0..n).map(|_| 0.5 + rng.uniform()).collect();
        x[below(&mut rng, n)] = special;
        states.push(x);
    }
    states
}

/// Same bits, or NaN on both sides (a NaN's payload is not part of any contract).
fn same(a: f64, b: f64) -> bool {
    a.to_bits() == b.to_bits() || (a.is_nan() && b.is_nan())
}

/// A method of a declaration with a vector value, as the differential check calls it.
type VectorMethod = fn(&ep_declare::Declaration, &[f64]) -> Result<Vec<f64>, ep_core::Error>;
/// A method with a scalar value.
type ScalarMethod = fn(&ep_declare::Declaration, &[f64]) -> Result<f64, ep_core::Error>;

/// Where `tape`'s native code (compiled from its tapes) gives other bits than the tape's
/// interpreter, if anywhere: the right-hand side, the Jacobian, the energy, the power and the
/// invariants at [`probe_states`]. Both failing at a state (a first-order declaration has no
/// regular right-hand side) counts as agreeing.
fn native_differs(tape: &ep_declare::Declaration) -> Option<String> {
    let native = match tape.with_backend(Backend::Native) {
        Ok(d) => d,
        Err(e) => return Some(format!("no native code: {e}")),
    };
    let vectors: [(&str, VectorMethod); 3] = [
        ("rhs", |d, x| d.rhs(x)),
        ("jacobian", |d, x| d.jacobian(x)),
        ("conserved", |d, x| d.conserved(x)),
    ];
    let scalars: [(&str, ScalarMethod); 2] =
        [("energy", |d, x| d.energy(x)), ("power", |d, x| d.power(x))];
    for x in probe_states(tape.dimension()) {
        for (what, f) in vectors {
            match (f(tape, &x), f(&native, &x)) {
                (Ok(a), Ok(b))
                    if a.len() == b.len() && a.iter().zip(&b).all(|(p, q)| same(*p, *q)) => {}
                (Err(_), Err(_)) => {}
                (a, b) => return Some(format!("{what} at {x:?}: tape {a:?}, native {b:?}")),
            }
        }
        for (what, f) in scalars {
            match (f(tape, &x), f(&native, &x)) {
                (Ok(a), Ok(b)) if same(a, b) => {}
                (Err(_), Err(_)) => {}
                (a, b) => return Some(format!("{what} at {x:?}: tape {a:?}, native {b:?}")),
            }
        }
    }
    None
}

fn panic_text(e: Box<dyn std::any::Any + Send>) -> String {
    e.downcast_ref::<&str>()
        .map(|s| s.to_string())
        .or_else(|| e.downcast_ref::<String>().cloned())
        .unwrap_or_else(|| "a panic without a message".into())
}

/// Whether `(line, column)` (1-based, column in characters) is inside `text` or just after
/// its end.
fn inside(text: &str, line: usize, column: usize) -> bool {
    let lines: Vec<&str> = text.split('\n').collect();
    line >= 1 && line <= lines.len() && column >= 1 && column <= lines[line - 1].chars().count() + 1
}

/// Run `text` through the run-time path and the macro's engine (see the module docs).
pub fn run_case(text: &str) -> Verdict {
    let started = thread_cpu_time();
    let mut runtime_path = Duration::ZERO;
    let (verdict, peak_bytes) = peak_bytes_during(|| {
        let mut panic = None;
        let mut bad_position = None;
        let mut differs = None;
        let names = catch_unwind(AssertUnwindSafe(|| ep_declare::parameters(text)));
        let names = match names {
            Ok(Ok(names)) => names,
            Ok(Err(_)) => Vec::new(),
            Err(e) => {
                panic = Some(format!("ep_declare::parameters: {}", panic_text(e)));
                Vec::new()
            }
        };
        let params: BTreeMap<String, f64> = names
            .iter()
            .enumerate()
            .map(|(k, n)| (n.clone(), 1.0 + 0.25 * k as f64))
            .collect();
        let declared = catch_unwind(AssertUnwindSafe(|| {
            ep_declare::declare_with(text, &params, Backend::Tape)
        }));
        let accepted = match declared {
            Ok(Ok(tape)) => {
                match catch_unwind(AssertUnwindSafe(|| native_differs(&tape))) {
                    Ok(Some(d)) => differs = Some(d),
                    Ok(None) => {}
                    Err(e) => panic = Some(format!("native code: {}", panic_text(e))),
                }
                true
            }
            Ok(Err(e)) => {
                for err in std::iter::once(&e).chain(e.more.iter()) {
                    if !inside(text, err.line, err.column) && bad_position.is_none() {
                        bad_position = Some(format!(
                            "error at line {}, column {} is outside the text: {}",
                            err.line, err.column, err.message
                        ));
                    }
                }
                false
            }
            Err(e) => {
                panic = panic.or(Some(format!("ep_declare::declare: {}", panic_text(e))));
                false
            }
        };
        runtime_path = thread_cpu_time() - started;
        let macro_refused = match TokenStream::from_str(text) {
            Err(_) => None,
            Ok(attr) => {
                // A parameter may be a keyword written raw in the text (`r#type`): the
                // struct's field is then the raw identifier too (those that cannot be raw,
                // `self` and the like, stay as they are and make the item unparsable).
                let fields: Vec<String> = names
                    .iter()
                    .map(|n| match n.as_str() {
                        "self" | "Self" | "super" | "crate" | "_" => format!("{n}: f64"),
                        _ => format!("r#{n}: f64"),
                    })
                    .collect();
                let item =
                    TokenStream::from_str(&format!("struct Fuzzed {{ {} }}", fields.join(", ")))
                        .unwrap_or_else(|_| TokenStream::from_str("struct Fuzzed;").unwrap());
                match catch_unwind(AssertUnwindSafe(|| ep_macros_internals::expand(attr, item))) {
                    Ok(out) => Some(out.to_string().contains("compile_error")),
                    Err(e) => {
                        panic = panic.or(Some(format!("the macro's engine: {}", panic_text(e))));
                        None
                    }
                }
            }
        };
        Verdict {
            accepted,
            macro_refused,
            panic,
            bad_position,
            differs,
            time: Duration::ZERO,
            peak_bytes: 0,
        }
    });
    let macro_path = thread_cpu_time() - started - runtime_path;
    Verdict {
        time: runtime_path.max(macro_path),
        peak_bytes,
        ..verdict
    }
}
