//! The heavy top's Euler–Poisson equations written out by hand (docs/ARCHITECTURE.md's convention:
//! dΠ/dt = Π × Ω + m g Γ × χ, dΓ/dt = Γ × Ω, Ω = I⁻¹Π), as test input for the zero test and CSE.

use crate::symbolic::{Expr, Pool, Rational};

/// Inertia: a symbol per axis, or a number.
#[derive(Clone, Copy)]
pub enum Inertia {
    Sym(&'static str),
    Num(Rational),
}

pub struct Top {
    /// State (p1, p2, p3, g1, g2, g3).
    pub x: [Expr; 6],
    /// Right-hand side per state component.
    pub rhs: [Expr; 6],
    pub omega: [Expr; 3],
    /// m·g (a product of two symbols).
    pub mg: Expr,
    pub chi: [Expr; 3],
}

fn cross(pool: &mut Pool, a: [Expr; 3], b: [Expr; 3]) -> [Expr; 3] {
    std::array::from_fn(|i| {
        let (j, k) = ((i + 1) % 3, (i + 2) % 3);
        let l = pool.mul(a[j], b[k]);
        let r = pool.mul(a[k], b[j]);
        pool.sub(l, r)
    })
}

/// The heavy top with inertia `inertia` and centre of mass `chi` (None: a symbol `chi1`.. per
/// axis, Some(0) entries: zero).
pub fn heavy_top(pool: &mut Pool, inertia: [Inertia; 3], chi: [Option<Rational>; 3]) -> Top {
    let p = [pool.symbol("p1"), pool.symbol("p2"), pool.symbol("p3")];
    let g = [pool.symbol("g1"), pool.symbol("g2"), pool.symbol("g3")];
    let m = pool.symbol("m");
    let grav = pool.symbol("g");
    let mg = pool.mul(m, grav);
    let names = ["chi1", "chi2", "chi3"];
    let chi: [Expr; 3] = std::array::from_fn(|i| match chi[i] {
        Some(r) => pool.num(r),
        None => pool.symbol(names[i]),
    });
    let omega: [Expr; 3] = std::array::from_fn(|i| {
        let inv = match inertia[i] {
            Inertia::Sym(s) => {
                let s = pool.symbol(s);
                pool.powi(s, -1).expect("a symbol is nonzero")
            }
            Inertia::Num(r) => pool.num(r.checked_recip().expect("nonzero inertia")),
        };
        pool.mul(p[i], inv)
    });
    let pxw = cross(pool, p, omega);
    let gxc = cross(pool, g, chi);
    let gxw = cross(pool, g, omega);
    let mut rhs = [p[0]; 6];
    for i in 0..3 {
        let t = pool.mul(mg, gxc[i]);
        rhs[i] = pool.add(pxw[i], t);
        rhs[3 + i] = gxw[i];
    }
    Top {
        x: [p[0], p[1], p[2], g[0], g[1], g[2]],
        rhs,
        omega,
        mg,
        chi,
    }
}

/// d/dt f along the top's flow: Σ ∂f/∂xᵢ · ẋᵢ.
pub fn time_derivative(pool: &mut Pool, top: &Top, f: Expr) -> Expr {
    let terms: Vec<Expr> = (0..6)
        .map(|i| {
            let d = pool.diff(f, top.x[i]);
            pool.mul(d, top.rhs[i])
        })
        .collect();
    pool.sum(&terms)
}

/// General heavy top: symbolic inertia i1, i2, i3 and centre of mass chi1..chi3.
pub fn general_top(pool: &mut Pool) -> Top {
    heavy_top(
        pool,
        [Inertia::Sym("i1"), Inertia::Sym("i2"), Inertia::Sym("i3")],
        [None; 3],
    )
}

/// Energy ½ Σ pᵢ ωᵢ + m g χ·Γ.
pub fn energy(pool: &mut Pool, top: &Top) -> Expr {
    let half = Rational::new(1, 2).expect("1/2");
    let mut terms = Vec::new();
    for i in 0..3 {
        let k = pool.mul(top.x[i], top.omega[i]);
        terms.push(pool.scale(half, k));
        let c = pool.mul(top.chi[i], top.x[3 + i]);
        terms.push(pool.mul(top.mg, c));
    }
    pool.sum(&terms)
}
