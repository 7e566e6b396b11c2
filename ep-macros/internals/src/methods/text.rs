//! The derived equations as text: LaTeX for `equations_latex()` and readable Unicode for
//! `SystemInfo::equations_unicode`, the CLI and the docs (the same text on both back ends). Momentum equations are printed with the velocity kept as its own symbols
//! (`ṗ1 = p2·w3 − p3·w2 + …`, i.e. the seed's `Π̇ = Π × Ω + …` in components), followed by the
//! Legendre map and its inverse.

use crate::checked::CheckedSystem;
use crate::derive::{Derived, FirstOrderDerived, Inverse};
use crate::symbolic::{print, Expr, Pool};

const GREEK: &[&str] = &[
    "alpha", "beta", "gamma", "delta", "epsilon", "zeta", "eta", "theta", "iota", "kappa",
    "lambda", "mu", "nu", "xi", "pi", "rho", "sigma", "tau", "upsilon", "phi", "chi", "psi",
    "omega", "Gamma", "Delta", "Theta", "Lambda", "Xi", "Pi", "Sigma", "Upsilon", "Phi", "Psi",
    "Omega",
];

/// Split `chi12` into `("chi", "12")` and `m_a` into `("m", "a")`.
fn split_subscript(name: &str) -> (&str, &str) {
    if let Some((base, sub)) = name.split_once('_') {
        if !base.is_empty() && !sub.is_empty() {
            return (base, sub);
        }
    }
    let cut = name.trim_end_matches(|c: char| c.is_ascii_digit()).len();
    if cut == 0 {
        (name, "")
    } else {
        name.split_at(cut)
    }
}

/// LaTeX for a symbol name: Greek letter names become letters, trailing digits subscripts.
pub fn latex_name(name: &str) -> String {
    let name = name.strip_prefix("r#").unwrap_or(name);
    let (base, sub) = split_subscript(name);
    let base = if GREEK.contains(&base) {
        format!("\\{base}")
    } else if base.chars().count() > 1 {
        format!("\\mathrm{{{base}}}")
    } else {
        base.to_string()
    };
    if sub.is_empty() {
        base
    } else {
        format!("{base}_{{{sub}}}")
    }
}

/// LaTeX of an expression.
pub fn latex(pool: &Pool, e: Expr) -> String {
    print::latex(pool, e, &latex_name)
}

/// Unicode of an expression (symbols as written).
pub fn unicode(pool: &Pool, e: Expr) -> String {
    print::unicode(pool, e, &|s: &str| {
        s.strip_prefix("r#").unwrap_or(s).to_string()
    })
}

/// The EP equations in LaTeX (an `aligned` block).
pub fn equations_latex(decl: &CheckedSystem, d: &Derived) -> String {
    let mut lines = Vec::new();
    let mut head = r"\frac{d}{dt}\frac{\partial l}{\partial \xi} &= \operatorname{ad}^{*}_{\xi}\frac{\partial l}{\partial \xi}".to_string();
    if !decl.advected.is_empty() {
        head.push_str(r" + \frac{\partial l}{\partial a} \diamond a");
    }
    if decl.group.is_some() {
        head.push_str(r" + T_e^{*}L_g\,\frac{\partial l}{\partial g}");
    }
    if !decl.advected.is_empty() {
        head.push_str(r", \qquad \dot a = -\xi \cdot a");
    }
    if decl.group.is_some() {
        head.push_str(r", \qquad \dot g = g\,\xi");
    }
    lines.push(head);
    lines.push(format!("l &= {}", latex(&d.pool, d.lagrangian)));
    for (i, v) in decl.velocity.iter().enumerate() {
        lines.push(format!(
            r"{} &= \frac{{\partial l}}{{\partial {}}} = {}",
            latex_name(&decl.momentum[i].to_string()),
            latex_name(&v.to_string()),
            latex(&d.pool, d.legendre.momentum_map[i])
        ));
    }
    match &d.legendre.inverse {
        Inverse::Explicit(xi) => {
            for (i, v) in decl.velocity.iter().enumerate() {
                lines.push(format!(
                    "{} &= {}",
                    latex_name(&v.to_string()),
                    latex(&d.pool, xi[i])
                ));
            }
        }
        Inverse::Solve { .. } => lines.push(
            r"\xi &: \text{solved from } \mu = \partial l / \partial \xi \text{ at run time}"
                .to_string(),
        ),
    }
    for (k, name) in decl.state_names().iter().enumerate() {
        lines.push(format!(
            r"\dot{{{}}} &= {}",
            latex_name(name),
            latex(&d.pool, d.rhs[k])
        ));
    }
    format!(
        "\\begin{{aligned}}\n{}\n\\end{{aligned}}",
        lines.join(" \\\\\n")
    )
}

/// The EP equations in readable Unicode, one per line.
pub fn equations_unicode(decl: &CheckedSystem, d: &Derived) -> String {
    let mut lines = Vec::new();
    lines.push(format!("l = {}", unicode(&d.pool, d.lagrangian)));
    for (i, v) in decl.velocity.iter().enumerate() {
        lines.push(format!(
            "{} = ∂l/∂{} = {}",
            decl.momentum[i],
            v,
            unicode(&d.pool, d.legendre.momentum_map[i])
        ));
    }
    match &d.legendre.inverse {
        Inverse::Explicit(xi) => {
            for (i, v) in decl.velocity.iter().enumerate() {
                lines.push(format!("{} = {}", v, unicode(&d.pool, xi[i])));
            }
        }
        Inverse::Solve { quadratic: true } => {
            lines.push("ξ solved from μ = ∂l/∂ξ at run time (linear solve)".to_string())
        }
        Inverse::Solve { quadratic: false } => {
            lines.push("ξ solved from μ = ∂l/∂ξ at run time (Newton)".to_string())
        }
    }
    for (k, name) in decl.state_names().iter().enumerate() {
        lines.push(format!("d{}/dt = {}", name, unicode(&d.pool, d.rhs[k])));
    }
    lines.join("\n")
}

/// The rows `sum_i K_ji(a) xi^i - b_j(a)` of the first-order constraint.
///
/// With `group = [..]` each coefficient is printed expanded: the rate of the momentum
/// `Dmu_g (g rho(xi))` and the torque share terms that cancel only after expansion.
fn constraint_rows(d: &mut FirstOrderDerived, expanded: bool) -> Vec<Expr> {
    let n = d.syms.velocity.len();
    let shown = |pool: &mut crate::symbolic::Pool, e: Expr| {
        if expanded {
            pool.expand(e)
        } else {
            e
        }
    };
    (0..n)
        .map(|j| {
            let mut terms: Vec<Expr> = (0..n)
                .map(|i| {
                    let k = shown(&mut d.pool, d.forms.constraint[j][i]);
                    d.pool.mul(k, d.syms.velocity[i])
                })
                .collect();
            let b = shown(&mut d.pool, d.forms.offset[j]);
            let minus_b = d.pool.neg(b);
            terms.push(minus_b);
            d.pool.sum(&terms)
        })
        .collect()
}

fn gauge_text(decl: &CheckedSystem, latex: bool) -> String {
    decl.gauge
        .iter()
        .map(|g| {
            let name = g.component.to_string();
            let name = if latex { latex_name(&name) } else { name };
            format!("{name} = {}", g.value)
        })
        .collect::<Vec<_>>()
        .join(", ")
}

/// The configuration's names: advected components, then group entries.
fn advected_names(decl: &CheckedSystem) -> Vec<String> {
    decl.advected
        .iter()
        .flat_map(|q| q.components.iter().map(ToString::to_string))
        .chain(decl.group_names().iter().map(ToString::to_string))
        .collect()
}

/// A first-order system's equations in LaTeX: the Lagrangian, the momentum, the EP constraint
/// rows `K(a) xi = b(a)`, the gauge and the advection.
pub fn first_order_latex(decl: &CheckedSystem, d: &mut FirstOrderDerived) -> String {
    let rows = constraint_rows(d, decl.group.is_some());
    let head = if decl.group.is_some() {
        r"\frac{d}{dt}\frac{\partial l}{\partial \xi} &= \operatorname{ad}^{*}_{\xi}\frac{\partial l}{\partial \xi} + \frac{\partial l}{\partial a} \diamond a + T_e^{*}L_g\,\frac{\partial l}{\partial g} \;\Longleftrightarrow\; K(a, g)\,\xi = b(a, g), \qquad \dot g = g\,\xi"
    } else {
        r"\frac{d}{dt}\frac{\partial l}{\partial \xi} &= \operatorname{ad}^{*}_{\xi}\frac{\partial l}{\partial \xi} + \frac{\partial l}{\partial a} \diamond a \;\Longleftrightarrow\; K(a)\,\xi = b(a)"
    };
    let mut lines = vec![
        head.to_string(),
        format!("l &= {}", latex(&d.pool, d.lagrangian)),
    ];
    for (i, v) in decl.velocity.iter().enumerate() {
        let mu = d.forms.momentum[i];
        if !d.pool.is_zero_node(mu) {
            lines.push(format!(
                r"\frac{{\partial l}}{{\partial {}}} &= {}",
                latex_name(&v.to_string()),
                latex(&d.pool, mu)
            ));
        }
    }
    for r in &rows {
        if !d.pool.is_zero_node(*r) {
            lines.push(format!("0 &= {}", latex(&d.pool, *r)));
        }
    }
    lines.push(format!(r"\text{{gauge: }} & {}", gauge_text(decl, true)));
    for (k, name) in advected_names(decl).iter().enumerate() {
        lines.push(format!(
            r"\dot{{{}}} &= {}",
            latex_name(name),
            latex(&d.pool, d.forms.advection[k])
        ));
    }
    format!(
        "\\begin{{aligned}}\n{}\n\\end{{aligned}}",
        lines.join(" \\\\\n")
    )
}

/// A first-order system's equations in Unicode.
pub fn first_order_unicode(decl: &CheckedSystem, d: &mut FirstOrderDerived) -> String {
    let rows = constraint_rows(d, decl.group.is_some());
    let mut lines = vec![format!("l = {}", unicode(&d.pool, d.lagrangian))];
    for (i, v) in decl.velocity.iter().enumerate() {
        let mu = d.forms.momentum[i];
        if !d.pool.is_zero_node(mu) {
            lines.push(format!("∂l/∂{} = {}", v, unicode(&d.pool, mu)));
        }
    }
    let (args, torque) = if decl.group.is_some() {
        ("a, g", " with the torque T_e*L_g(∂l/∂g)")
    } else {
        ("a", "")
    };
    // The rank test is skipped (usize::MAX) where K is not rational, e.g. with sin/cos.
    let kernel = match d.forms.generic_kernel {
        usize::MAX => "generic kernel dimension not computed: K is not rational".to_string(),
        k => format!("generic kernel dimension {k}"),
    };
    lines.push(format!(
        "EP equation{torque} as the constraint K({args}) ξ = b({args}) ({kernel}):"
    ));
    for r in &rows {
        if !d.pool.is_zero_node(*r) {
            lines.push(format!("0 = {}", unicode(&d.pool, *r)));
        }
    }
    lines.push(format!("gauge: {}", gauge_text(decl, false)));
    for (k, name) in advected_names(decl).iter().enumerate() {
        lines.push(format!(
            "d{}/dt = {}",
            name,
            unicode(&d.pool, d.forms.advection[k])
        ));
    }
    lines.join("\n")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn latex_names() {
        assert_eq!(latex_name("p1"), "p_{1}");
        assert_eq!(latex_name("chi3"), "\\chi_{3}");
        assert_eq!(latex_name("Gamma"), "\\Gamma");
        assert_eq!(latex_name("m_a"), "m_{a}");
        assert_eq!(latex_name("mass"), "\\mathrm{mass}");
        assert_eq!(latex_name("g"), "g");
    }
}
