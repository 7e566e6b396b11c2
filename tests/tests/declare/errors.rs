//! The run-time path reports the checker's errors with the macro's messages at the same
//! places: every trybuild case in `tests/ui` (in its folders, one per check) whose mistake is in
//! the attribute (not in the struct, which a text declaration does not have) is declared from its
//! text, and the first errors must be the errors of the case's `.stderr` (what rustc printed
//! for the macro), the same number in the same order, each message and position (line and
//! column in the file, from the position in the text). The expected values are the compiler's
//! recorded output, not this path's.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use ep_declare::declare;

/// Cases whose first error is about the struct item (a text has none) or which the macro
/// accepts: the string path cannot and need not reproduce them.
const ITEM_CASES: &[&str] = &[
    "group_name_clash",
    "enum_item",
    "generic_struct",
    "non_f64_field",
    "name_clash_with_field",
    "tuple_struct",
    "unit_struct",
    // A clash with a struct field: a text's parameters are its undeclared names, so a name
    // declared as a define, an external function or an input is never also a field.
    "define_name_clash",
    "external_name_clash",
    "input_name_clash",
];

/// Cases whose mistake is an undeclared name: in a text declaration it is a parameter, so
/// the error is the missing parameter value, naming it (checked below, with its position).
const PARAMETER_CASES: &[(&str, &str)] = &[
    ("force_unknown_name", "damping"),
    ("unknown_symbol", "ww3"),
    ("define_body_error", "w4"),
];

/// The struct's `pub NAME: f64` fields of a case (its parameters, valued 1 here).
fn fields(source: &str) -> Vec<String> {
    source
        .lines()
        .filter_map(|l| {
            l.trim()
                .strip_prefix("pub ")?
                .strip_suffix(": f64,")
                .map(str::to_string)
        })
        .collect()
}

/// The message as a text declaration words it: the struct of a case is `Declared`, and the
/// fallback token printer spaces commas (`[e1 , e2]`) where rustc's does not.
fn normalized(message: &str, struct_name: &str) -> String {
    message
        .replace(&format!("`{struct_name}`"), "`Declared`")
        .replace(" ,", ",")
}

/// The attribute text of a case and the (line, column) in the file where it starts.
fn attribute(source: &str) -> Option<(String, usize, usize)> {
    ep_tests::declarations::attribute_after(source, 0)
}

/// Every error of a `.stderr`, in order: its message and `(line, column)`.
fn errors(stderr: &str) -> Vec<(String, usize, usize)> {
    let mut found = Vec::new();
    let starts: Vec<usize> = stderr
        .match_indices("error: ")
        .map(|(k, _)| k)
        .filter(|&k| k == 0 || stderr[..k].ends_with('\n'))
        .collect();
    for (n, &start) in starts.iter().enumerate() {
        let end = starts.get(n + 1).copied().unwrap_or(stderr.len());
        let block = &stderr[start + "error: ".len()..end];
        let Some(arrow) = block.find("--> ") else {
            continue;
        };
        let message = block[..arrow].trim_end().to_string();
        let Some(location) = block[arrow + 4..].lines().next() else {
            continue;
        };
        let mut parts = location.rsplitn(3, ':');
        let (Some(column), Some(line)) = (parts.next(), parts.next()) else {
            continue;
        };
        if let (Ok(column), Ok(line)) = (column.trim().parse(), line.trim().parse()) {
            found.push((message, line, column));
        }
    }
    found
}

/// The `.rs` cases under `dir`, in its folders (one per check) at any depth; the files at the
/// top (`lib.rs`, `ui.rs`: the ui package's own crates) are not cases.
fn cases(dir: &Path, out: &mut Vec<PathBuf>, in_folder: bool) {
    for entry in std::fs::read_dir(dir).expect("tests/ui") {
        let path = entry.expect("entry").path();
        if path.is_dir() {
            cases(&path, out, true);
        } else if in_folder && path.extension().is_some_and(|e| e == "rs") {
            out.push(path);
        }
    }
}

#[test]
fn every_attribute_error_of_the_ui_cases_comes_out_of_the_string_path() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("ui");
    let mut checked = 0;
    let mut several = 0;
    let mut failures = Vec::new();
    let mut entries = Vec::new();
    cases(&dir, &mut entries, false);
    entries.sort();
    let mut item_cases = Vec::new();
    for path in &entries {
        let name = path.file_stem().unwrap().to_string_lossy().to_string();
        if ITEM_CASES.contains(&name.as_str()) {
            item_cases.push(name);
            continue;
        }
        let source = std::fs::read_to_string(path).expect("case");
        let Ok(stderr) = std::fs::read_to_string(path.with_extension("stderr")) else {
            continue;
        };
        let expected = errors(&stderr);
        let (Some((text, line0, col0)), Some((message, line, column))) =
            (attribute(&source), expected.first().cloned())
        else {
            continue;
        };
        checked += 1;
        // A case that does not parse needs no values: its parse error comes first.
        let needed = ep_declare::parameters(&text).unwrap_or_default();
        let params: BTreeMap<String, f64> = fields(&source)
            .into_iter()
            .filter(|f| needed.contains(f))
            .map(|f| (f, 1.0))
            .collect();
        let got = match declare(&text, &params) {
            Ok(_) => {
                failures.push(format!("{name}: declared without error"));
                continue;
            }
            Err(e) => e,
        };
        // A position in the text as a position in the file.
        let in_file = |e: &ep_declare::DeclareError| {
            let column = if e.line == 1 {
                col0 + e.column - 1
            } else {
                e.column
            };
            (line0 + e.line - 1, column)
        };
        let (got_line, got_column) = in_file(&got);
        if let Some((_, symbol)) = PARAMETER_CASES.iter().find(|c| c.0 == name) {
            let expected = format!("`{symbol}` is not a declared velocity");
            if !got.message.starts_with(&expected) {
                failures.push(format!(
                    "{name}: expected the missing parameter `{symbol}`, got {got}"
                ));
            }
            continue;
        }
        let struct_name = source
            .split("pub struct ")
            .nth(1)
            .and_then(|r| r.split([' ', '{', ';', '(', '<']).next())
            .unwrap_or("");
        // An error at the whole attribute (a missing key) is at the macro's `#[` there and at
        // the start of the text here.
        let whole_attribute = (line, column) == (line0, 1) && (got.line, got.column) == (1, 1);
        let at_same_place = (got_line, got_column) == (line, column) || whole_attribute;
        if normalized(&message, struct_name) != normalized(&got.message, struct_name)
            || !at_same_place
        {
            failures.push(format!(
                "{name}:\n  macro:  {line}:{column}: {message}\n  string: {got_line}:{got_column}: {}",
                got.message
            ));
            continue;
        }
        // The further mistakes: as many as the macro reported, each the same.
        if got.more.len() + 1 != expected.len() {
            failures.push(format!(
                "{name}: the macro reported {} errors, the string path {}: {got}",
                expected.len(),
                got.more.len() + 1
            ));
            continue;
        }
        if expected.len() > 1 {
            several += 1;
        }
        for ((message, line, column), e) in expected[1..].iter().zip(&got.more) {
            if normalized(message, struct_name) != normalized(&e.message, struct_name)
                || in_file(e) != (*line, *column)
            {
                let (l, c) = in_file(e);
                failures.push(format!(
                    "{name}, a further error:\n  macro:  {line}:{column}: {message}\n  string: {l}:{c}: {}",
                    e.message
                ));
            }
        }
    }
    assert!(several >= 1, "no case with several errors was compared");
    println!("{checked} cases compared, {several} with several errors");
    assert!(checked >= 50, "only {checked} cases were compared");
    // Every case the walk found is compared or listed as an item case, and every listed item
    // case is still there (a case moved to another folder is still read).
    assert_eq!(
        checked + item_cases.len(),
        entries.len(),
        "cases in tests/ui neither compared nor item cases"
    );
    assert_eq!(
        item_cases.len(),
        ITEM_CASES.len(),
        "item cases not found in tests/ui: found {item_cases:?}"
    );
    assert!(
        failures.is_empty(),
        "{} of {checked} cases differ:\n{}",
        failures.len(),
        failures.join("\n")
    );
}

#[test]
fn a_missing_parameter_is_named_at_its_first_use() {
    let text = "algebra = so3, velocity = [w1, w2, w3], momentum = [p1, p2, p3],\n\
                lagrangian = 0.5 * (a * w1 * w1 + b * w2 * w2 + w3 * w3)";
    let e = declare(text, &BTreeMap::from([("a".to_string(), 1.0)])).unwrap_err();
    assert!(
        e.message.starts_with("`b` is not a declared velocity"),
        "{e}"
    );
    assert_eq!((e.line, e.column), (2, 35), "{e}");
    let e = declare(
        text,
        &BTreeMap::from([
            ("a".to_string(), 1.0),
            ("b".to_string(), 2.0),
            ("bb".to_string(), 2.0),
        ]),
    )
    .unwrap_err();
    assert!(
        e.message
            .contains("`bb`, which the declaration does not use"),
        "{e}"
    );
    assert!(e.message.contains("did you mean `b`?"), "{e}");
    let e = declare(
        text,
        &BTreeMap::from([("a".to_string(), f64::NAN), ("b".to_string(), 2.0)]),
    )
    .unwrap_err();
    assert!(e.message.contains("must be finite"), "{e}");
}

#[test]
fn first_order_lagrangians_declare_and_without_a_gauge_give_the_checks_message() {
    let text = "algebra = so3, velocity = [w1, w2, w3], momentum = [p1, p2, p3],\n\
                lagrangian = lambda * w3, gauge(w3 = 1)";
    let params = BTreeMap::from([("lambda".to_string(), 1.0)]);
    let d = declare(text, &params).unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(d.first_order_shape(), Some((0, 3, 3)));
    let e = declare(&text.replace(", gauge(w3 = 1)", ""), &params).unwrap_err();
    assert!(e.message.contains("linear in the velocity"), "{e}");
    assert_eq!((e.line, e.column), (2, 14), "{e}");
}

#[test]
fn unlexable_text_is_an_error_with_a_position() {
    let e = declare("algebra = so3, lagrangian = \"open", &BTreeMap::new()).unwrap_err();
    assert_eq!(e.line, 1, "{e}");
    assert!(e.to_string().starts_with("line 1, column "), "{e}");
}

/// The macro's size limits (`ep_macros_internals::limits`) hold for text too: a huge text, a
/// huge exponent and deep nesting are refused with the limits' own messages, quickly.
#[test]
fn huge_declarations_are_refused_with_the_limits_messages() {
    let head = "algebra = so3, velocity = [w1, w2, w3], momentum = [p1, p2, p3], lagrangian = ";
    let many: Vec<String> = (0..8000).map(|k| format!("{k} * w1 * w1")).collect();
    let e = declare(&format!("{head}{}", many.join(" + ")), &BTreeMap::new()).unwrap_err();
    assert!(e.message.contains("MAX_ATTRIBUTE_TOKENS = 20000"), "{e}");

    let e = declare(
        &format!("{head}w1.powi(100000) + w2 * w2 + w3 * w3"),
        &BTreeMap::new(),
    )
    .unwrap_err();
    assert!(e.message.contains("MAX_EXPONENT"), "{e}");
    assert_eq!(e.line, 1);

    let deep = format!("{}w1{}", "(".repeat(100), ")".repeat(100));
    let e = declare(
        &format!("{head}{deep} * w1 + w2 * w2 + w3 * w3"),
        &BTreeMap::new(),
    )
    .unwrap_err();
    assert!(e.message.contains("MAX_NESTING_DEPTH"), "{e}");

    // Text that is long before it has tokens (here a comment of two megabytes) is refused by
    // its length, before the lexer reads it.
    let padded = format!(
        "{head}w1 * w1 + w2 * w2 + w3 * w3 // {}",
        "x".repeat(2 * ep_declare::MAX_TEXT_BYTES)
    );
    let e = declare(&padded, &BTreeMap::new()).unwrap_err();
    assert!(e.message.contains("MAX_TEXT_BYTES = 1048576"), "{e}");
    assert_eq!((e.line, e.column), (1, 1));
}

/// What the macro accepts but a text cannot run: external functions (their values come from a
/// struct) and forces that read inputs or the time (a control system, closed by a law). Both
/// are refused with a message that says so, at the function's name and at the force.
#[test]
fn external_functions_and_controlled_forces_are_refused_at_their_tokens() {
    let none = BTreeMap::new();
    let external = "algebra = so3, velocity = [w1, w2, w3], momentum = [p1, p2, p3], \
                    advected(g = [g1, g2, g3], rep = vector), external(f(x, y, z)), \
                    lagrangian = 0.5 * (w1 * w1 + w2 * w2 + w3 * w3) - f(g1, g2, g3)";
    let e = declare(external, &none).unwrap_err();
    assert!(
        e.message
            .contains("`external(..)` functions are supplied at run time"),
        "{e}"
    );
    assert_eq!(
        (e.line, e.column),
        (1, external.find("f(x").unwrap() + 1),
        "{e}"
    );
    let controlled = "algebra = so3, velocity = [w1, w2, w3], momentum = [p1, p2, p3], \
                      input = [u], lagrangian = 0.5 * (w1 * w1 + w2 * w2 + w3 * w3), \
                      force = [u, 0, t]";
    let e = declare(controlled, &none).unwrap_err();
    assert!(
        e.message.contains("reads control inputs or the time"),
        "{e}"
    );
    assert_eq!(
        (e.line, e.column),
        (1, controlled.find("[u, 0, t]").unwrap() + 1),
        "{e}"
    );
}
