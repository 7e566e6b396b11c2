//! The docs of every system in `ep-systems` quote the equations `#[euler_poincare]` derives for
//! it, as a ```` ```text ```` block under a `# Derived equations` heading in the struct's doc
//! comment. These tests compare that block with `info().equations_unicode` character for
//! character, so the docs cannot silently go stale when the derivation or its printing changes
//! (update the block from the test's failure message), and check the physics in it: the
//! Legendre map and its inverse, one equation per momentum and advected component, and the
//! terms the textbook equations have.

use ep_core::EulerPoincare;
use ep_systems::{
    FreeRigidBody, HeavyTop, Kirchhoff, KovalevskayaTop, LagrangeTop, ManakovTop, RigidBodySo4,
};

/// The doc comment of `pub struct NAME` in `source`: the `///` lines directly above its
/// `#[euler_poincare(...)]` attribute, with the comment markers removed.
fn struct_docs(source: &str, name: &str) -> Vec<String> {
    let lines: Vec<&str> = source.lines().collect();
    let item = lines
        .iter()
        .position(|l| l.starts_with(&format!("pub struct {name} ")))
        .unwrap_or_else(|| panic!("no `pub struct {name}`"));
    let attribute = lines[..item]
        .iter()
        .rposition(|l| l.starts_with("#[euler_poincare("))
        .unwrap_or_else(|| panic!("{name}: no #[euler_poincare] attribute"));
    let mut docs: Vec<String> = lines[..attribute]
        .iter()
        .rev()
        .map_while(|l| l.strip_prefix("///"))
        .map(|t| t.strip_prefix(' ').unwrap_or(t).to_string())
        .collect();
    docs.reverse();
    docs
}

/// The ```` ```text ```` block following the `# Derived equations` heading of `name`'s docs.
fn quoted_equations(source: &str, name: &str) -> String {
    let docs = struct_docs(source, name);
    let heading = docs
        .iter()
        .position(|l| l == "# Derived equations")
        .unwrap_or_else(|| panic!("{name}: no `# Derived equations` section in its docs"));
    let start = heading
        + docs[heading..]
            .iter()
            .position(|l| l == "```text")
            .unwrap_or_else(|| panic!("{name}: no ```text block after the heading"))
        + 1;
    let len = docs[start..]
        .iter()
        .position(|l| l == "```")
        .unwrap_or_else(|| panic!("{name}: unterminated block"));
    docs[start..start + len].join("\n")
}

/// The quoted block equals the derived text, and the LaTeX has one row per derived line plus
/// the EP equation it instantiates.
fn check_docs<S: EulerPoincare<N>, const N: usize>(sys: &S, source: &str) {
    let info = sys.info();
    let quoted = quoted_equations(source, info.name);
    let derived = info.equations_unicode.trim_end();
    assert!(
        quoted == derived,
        "the docs of {} quote stale equations; replace the ```text block with:\n{derived}",
        info.name
    );
    let latex = sys.equations_latex();
    let rows = latex.matches("\\\\").count() + 1;
    assert!(latex.starts_with("\\begin{aligned}") && latex.trim_end().ends_with("\\end{aligned}"));
    assert_eq!(
        rows,
        derived.lines().count() + 1,
        "{}: LaTeX rows vs lines",
        info.name
    );
}

/// Every momentum has `mu = ∂l/∂xi` and an equation `dmu/dt`, every velocity its inverse
/// Legendre line, every advected component `da/dt`, and `l` comes first.
fn check_shape<S: EulerPoincare<N>, const N: usize>(sys: &S) {
    let info = sys.info();
    let text = info.equations_unicode;
    let lines: Vec<&str> = text.lines().collect();
    assert!(lines[0].starts_with("l = "), "{}: {}", info.name, lines[0]);
    for (mu, xi) in info.momentum.iter().zip(info.velocity) {
        assert!(
            lines
                .iter()
                .any(|l| l.starts_with(&format!("{mu} = ∂l/∂{xi} = "))),
            "{mu}"
        );
        assert!(
            lines.iter().any(|l| l.starts_with(&format!("{xi} = "))),
            "{xi}"
        );
    }
    for s in info.state {
        assert_eq!(
            lines
                .iter()
                .filter(|l| l.starts_with(&format!("d{s}/dt = ")))
                .count(),
            1,
            "{}: d{s}/dt",
            info.name
        );
    }
    assert_eq!(lines.len(), 1 + 2 * info.velocity.len() + info.state.len());
    let ep = latex_first_row(sys.equations_latex());
    assert_eq!(ep.contains("\\diamond"), !info.advected.is_empty(), "{ep}");
}

fn latex_first_row(latex: &str) -> &str {
    latex.lines().nth(1).unwrap_or("")
}

/// The right-hand side of `dNAME/dt = ...` in the derived text.
fn rhs<'a>(text: &'a str, name: &str) -> &'a str {
    let prefix = format!("d{name}/dt = ");
    text.lines()
        .find_map(|l| l.strip_prefix(prefix.as_str()))
        .unwrap_or_else(|| panic!("no d{name}/dt"))
}

/// The terms of a printed sum, with their signs (`a − b + c` -> `+a`, `-b`, `+c`).
fn terms(sum: &str) -> Vec<String> {
    let mut out = Vec::new();
    let mut sign = '+';
    for tok in sum.split(' ') {
        match tok {
            "+" => sign = '+',
            "−" => sign = '-',
            t => {
                let (s, body) = match t.strip_prefix('−') {
                    Some(b) => (if sign == '+' { '-' } else { '+' }, b),
                    None => (sign, t),
                };
                out.push(format!("{s}{body}"));
            }
        }
    }
    out.sort();
    out
}

fn assert_terms(text: &str, name: &str, expected: &[&str]) {
    let mut want: Vec<String> = expected.iter().map(|s| s.to_string()).collect();
    want.sort();
    assert_eq!(terms(rhs(text, name)), want, "d{name}/dt");
}

const RIGID_BODY: &str = include_str!("../../../ep-systems/src/rigid_body.rs");
const HEAVY: &str = include_str!("../../../ep-systems/src/tops/heavy.rs");
const LAGRANGE: &str = include_str!("../../../ep-systems/src/tops/lagrange.rs");
const KOVALEVSKAYA: &str = include_str!("../../../ep-systems/src/tops/kovalevskaya.rs");
const KIRCHHOFF: &str = include_str!("../../../ep-systems/src/kirchhoff.rs");
const SO4: &str = include_str!("../../../ep-systems/src/so4.rs");

#[test]
fn docs_quote_the_derived_equations_of_every_system() {
    check_docs(&FreeRigidBody::default(), RIGID_BODY);
    check_docs(&HeavyTop::default(), HEAVY);
    check_docs(&LagrangeTop::default(), LAGRANGE);
    check_docs(&KovalevskayaTop::default(), KOVALEVSKAYA);
    check_docs(&Kirchhoff::default(), KIRCHHOFF);
    check_docs(&RigidBodySo4::default(), SO4);
    check_docs(&ManakovTop::default(), SO4);
}

#[test]
fn derived_equations_have_one_line_per_momentum_velocity_and_state_component() {
    check_shape(&FreeRigidBody::default());
    check_shape(&HeavyTop::default());
    check_shape(&LagrangeTop::default());
    check_shape(&KovalevskayaTop::default());
    check_shape(&Kirchhoff::default());
    check_shape(&RigidBodySo4::default());
    check_shape(&ManakovTop::default());
}

#[test]
fn rigid_bodies_have_eulers_equations_and_the_gravity_torque() {
    // dPi/dt = Pi × Omega (+ m g Gamma × chi), dGamma/dt = Gamma × Omega: docs/ARCHITECTURE.md's check.
    let free = FreeRigidBody::default().info().equations_unicode;
    assert_terms(free, "p1", &["+p2·w3", "-p3·w2"]);
    assert_terms(free, "p2", &["+p3·w1", "-p1·w3"]);
    assert_terms(free, "p3", &["+p1·w2", "-p2·w1"]);
    assert!(free.contains("w1 = i1⁻¹·p1"), "{free}");

    let heavy = HeavyTop::default().info().equations_unicode;
    assert_terms(
        heavy,
        "p1",
        &["+p2·w3", "-p3·w2", "+chi3·g·g2·m", "-chi2·g·g3·m"],
    );
    assert_terms(heavy, "g1", &["+g2·w3", "-g3·w2"]);
    assert_terms(heavy, "g3", &["+g1·w2", "-g2·w1"]);

    // Centre of mass on axis 3 (Lagrange) and on axis 1 (Kovalevskaya): one torque term
    // disappears from each equation.
    let lagrange = LagrangeTop::default().info().equations_unicode;
    assert_terms(lagrange, "p1", &["+p2·w3", "-p3·w2", "+g·g2·l·m"]);
    assert_terms(lagrange, "p3", &["+p1·w2", "-p2·w1"]);
    assert!(lagrange.contains("w2 = i1⁻¹·p2"), "I2 = I1: {lagrange}");
    let kov = KovalevskayaTop::default().info().equations_unicode;
    assert_terms(kov, "p1", &["+p2·w3", "-p3·w2"]);
    assert_terms(kov, "p2", &["+p3·w1", "-p1·w3", "+g·g3·l·m"]);
    assert!(
        kov.contains("w1 = (1/2)·p1") && kov.contains("w3 = p3"),
        "I = (2, 2, 1): {kov}"
    );
}

#[test]
fn kirchhoff_and_so4_have_their_textbook_brackets() {
    // Kirchhoff: dPi/dt = Pi × Omega + P × v, dP/dt = P × Omega.
    let k = Kirchhoff::default().info().equations_unicode;
    assert_terms(k, "pi1", &["+pi2·w3", "-pi3·w2", "+p2·v3", "-p3·v2"]);
    assert_terms(k, "p1", &["+p2·w3", "-p3·w2"]);
    // so(4): dM/dt = [M, Omega], (M Omega - Omega M)_12 = -m13 w23 - m14 w24 + m23 w13 + m24 w14
    // for antisymmetric M, Omega (row 1 of M times column 2 of Omega, minus the reverse).
    for text in [
        RigidBodySo4::default().info().equations_unicode,
        ManakovTop::default().info().equations_unicode,
    ] {
        assert_terms(
            text,
            "m12",
            &["-m13·w23", "-m14·w24", "+m23·w13", "+m24·w14"],
        );
        assert_terms(
            text,
            "m34",
            &["-m13·w14", "+m14·w13", "-m23·w24", "+m24·w23"],
        );
    }
}
