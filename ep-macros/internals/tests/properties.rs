//! Property tests of the engine behind `#[euler_poincare]`: random
//! declarations (built-in and random declared brackets, polynomial and transcendental
//! Lagrangians, random invariants, random names including raw identifiers, extreme literals and
//! exponents) go through `ep_macros_internals::expand` exactly as the proc macro calls it. The
//! engine must never panic and must finish each declaration within [`BUDGET`]; what it returns
//! (the generated items or compile errors) is not judged here, the unit, UI and system tests do
//! that. The case count keeps the whole file well under a minute in CI.

use std::str::FromStr;
use std::time::{Duration, Instant};

use proc_macro2::TokenStream;
use proptest::prelude::*;

/// Time allowed for one expansion.
const BUDGET: Duration = Duration::from_secs(2);

/// Names the generator draws from: plain, raw (keywords and not), and clashing spellings.
const NAMES: &[&str] = &[
    "w1", "w2", "w3", "r#w1", "p1", "p2", "p3", "a", "b", "c", "r#type", "r#match", "r#a", "g1",
    "g2", "g3", "m", "k", "x", "Mytop", "e1",
];

const LITERALS: &[&str] = &[
    "0",
    "1",
    "2",
    "0.5",
    "3.25",
    "1e-3",
    "6.62607015e-34",
    "9.1093837015e-31",
    "1e40",
    "2e200",
    "1e308",
    "1e-320",
    "0.0",
    "170141183460469231731687303715884105727",
    "1e999",
];

const EXPONENTS: &[&str] = &[
    "2",
    "-1",
    "3",
    "0",
    "-2",
    "7",
    "2147483647",
    "-2147483648",
    "1025",
    "64",
];

fn name() -> impl Strategy<Value = String> {
    prop::sample::select(NAMES).prop_map(str::to_string)
}

/// A random expression over `leaves`, up to `depth` levels of operations.
fn expression(leaves: Vec<String>, depth: u32) -> BoxedStrategy<String> {
    let leaf = prop_oneof![
        3 => prop::sample::select(leaves),
        1 => prop::sample::select(LITERALS).prop_map(str::to_string),
    ];
    leaf.prop_recursive(depth, 24, 2, |inner| {
        prop_oneof![
            (
                inner.clone(),
                prop::sample::select(&["+", "-", "*", "/"][..]),
                inner.clone()
            )
                .prop_map(|(a, op, b)| format!("({a} {op} {b})")),
            inner.clone().prop_map(|a| format!("-{a}")),
            (inner.clone(), prop::sample::select(EXPONENTS))
                .prop_map(|(a, n)| format!("({a}).powi({n})")),
            (
                inner,
                prop::sample::select(&["sqrt", "sin", "cos", "exp", "ln"][..])
            )
                .prop_map(|(a, f)| format!("({a}).{f}()")),
        ]
    })
    .boxed()
}

/// The `algebra = ..` part and the algebra's dimension.
fn algebra() -> impl Strategy<Value = (String, usize)> {
    prop_oneof![
        Just(("so3".to_string(), 3)),
        Just(("se3".to_string(), 6)),
        Just(("so31".to_string(), 6)),
        (
            1usize..=3,
            prop::collection::vec((0usize..3, 0usize..3, 0usize..3, -2i32..=2), 0..4)
        )
            .prop_map(|(n, brackets)| {
                let basis: Vec<String> = (0..n).map(|i| format!("e{}", i + 1)).collect();
                let brackets: Vec<String> = brackets
                    .into_iter()
                    .map(|(i, j, k, c)| {
                        format!(
                            "[{}, {}] = {c} * {}",
                            basis[i % n],
                            basis[j % n],
                            basis[k % n]
                        )
                    })
                    .collect();
                (
                    format!(
                        "algebra(basis = [{}], brackets = [{}])",
                        basis.join(", "),
                        brackets.join(", ")
                    ),
                    n,
                )
            }),
    ]
}

/// A whole declaration: the attribute's and the item's source.
fn declaration() -> impl Strategy<Value = (String, String)> {
    (
        algebra(),
        prop::collection::vec(name(), 6),
        prop::collection::vec(name(), 2),
        prop::bool::ANY,
    )
        .prop_flat_map(|((alg, n), vel_pool, fields, with_advected)| {
            let velocity: Vec<String> = (0..n)
                .map(|i| vel_pool.get(i).cloned().unwrap_or_else(|| format!("v{i}")))
                .collect();
            let momentum: Vec<String> = (0..n).map(|i| format!("q{i}")).collect();
            let advected = if with_advected && n == 3 {
                "advected(gamma = [g1, g2, g3], rep = vector),".to_string()
            } else {
                String::new()
            };
            let mut lag_leaves = velocity.clone();
            lag_leaves.extend(fields.iter().cloned());
            if !advected.is_empty() {
                lag_leaves.extend(["g1", "g2", "g3"].map(String::from));
            }
            let mut inv_leaves = momentum.clone();
            inv_leaves.extend(fields.iter().cloned());
            let quadratic: Vec<String> = velocity.iter().map(|v| format!("{v} * {v}")).collect();
            (
                expression(lag_leaves, 4),
                expression(inv_leaves, 3),
                prop::bool::ANY,
                Just((
                    alg,
                    velocity,
                    momentum,
                    advected,
                    fields,
                    quadratic.join(" + "),
                )),
            )
        })
        .prop_map(
            |(extra, invariant, regular, (alg, velocity, momentum, advected, fields, kinetic))| {
                let lagrangian = if regular {
                    format!("0.5 * ({kinetic}) + {extra}")
                } else {
                    extra
                };
                let attr = format!(
                    "algebra = {alg}, velocity = [{}], momentum = [{}], {advected} \
                     lagrangian = {lagrangian}, conserved(c = {invariant}),",
                    velocity.join(", "),
                    momentum.join(", ")
                );
                let attr = attr.replace("algebra = algebra(", "algebra(");
                let fields: Vec<String> = fields.iter().map(|f| format!("pub {f}: f64")).collect();
                let item = format!("pub struct Generated {{ {} }}", fields.join(", "));
                (attr, item)
            },
        )
}

/// Expand and time one declaration; an `Err` says why the property failed.
fn expands_in_budget(attr: &str, item: &str) -> Result<(), String> {
    let (Ok(attr_tokens), Ok(item_tokens)) =
        (TokenStream::from_str(attr), TokenStream::from_str(item))
    else {
        // Not valid Rust tokens at all (the compiler would reject them before the macro).
        return Ok(());
    };
    let start = Instant::now();
    let out = std::panic::catch_unwind(|| {
        ep_macros_internals::expand(attr_tokens, item_tokens).to_string()
    });
    let took = start.elapsed();
    match out {
        Err(_) => Err(format!("the engine panicked on\n{attr}\n{item}")),
        Ok(_) if took > BUDGET => Err(format!(
            "the expansion took {took:?}, over the budget {BUDGET:?}, for\n{attr}\n{item}"
        )),
        Ok(_) => Ok(()),
    }
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 96, ..ProptestConfig::default() })]

    #[test]
    fn random_declarations_expand_without_panic_within_budget((attr, item) in declaration()) {
        if let Err(why) = expands_in_budget(&attr, &item) {
            return Err(TestCaseError::fail(why));
        }
    }
}

/// Extreme declarations by name: each must come back (with items or errors) in budget.
#[test]
fn named_extreme_declarations_expand_within_budget() {
    let kinetic = "0.5 * (w1 * w1 + w2 * w2 + w3 * w3)";
    let sum: Vec<String> = (0..4000).map(|i| format!("{}.0 * w1", i % 7)).collect();
    let nested = format!("{}w1{}", "(".repeat(750), ")".repeat(750));
    let cases = [
        format!("{kinetic} + 1.powi(2147483647)"),
        format!("{kinetic} + 2.powi(2147483647)"),
        format!("{kinetic} + {}", sum.join(" + ")),
        format!("{kinetic} + {nested}"),
        format!("{kinetic} + {}w1", "-".repeat(3000)),
        format!("{kinetic} + 6.62607015e-34 * w1 + 1e40 * w2 + 2e200 * w3"),
        format!("{kinetic} + (w1 + w2 + w3).powi(64)"),
        format!("{kinetic} + (0 * w1).ln()"),
        format!("({kinetic}).powi(1024).powi(1024)"),
        "(w1.powi(4) + w2.powi(4) + w3.powi(4)) / 4".to_string(),
    ];
    for lagrangian in cases {
        let attr = format!(
            "algebra = so3, velocity = [w1, w2, w3], momentum = [p1, p2, p3], lagrangian = {lagrangian}"
        );
        if let Err(why) = expands_in_budget(&attr, "pub struct S {}") {
            panic!("{}", &why[..why.len().min(2000)]);
        }
    }
}
