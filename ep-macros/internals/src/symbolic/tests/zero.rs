//! The zero test: identities are `Zero` (by the right method), non-identities `NonZero`; the
//! heavy top's classical integrals.

use proptest::prelude::*;

use super::systems::{energy, general_top, heavy_top, time_derivative, Inertia};
use super::tree::{rational_tree, NAMES};
use crate::symbolic::{Expr, Func, Pool, Rational, ZeroMethod, ZeroTest, MOD_PRIME, MOD_TRIALS};

fn r(n: i128, d: i128) -> Rational {
    Rational::new(n, d).unwrap()
}

fn ab(p: &mut Pool) -> (Expr, Expr) {
    (p.symbol("a"), p.symbol("b"))
}

const EXACT: ZeroTest = ZeroTest::Zero {
    how: ZeroMethod::ExactNormalForm,
};
const MODULAR: ZeroTest = ZeroTest::Zero {
    how: ZeroMethod::ModularRandomized {
        trials: MOD_TRIALS,
        prime: MOD_PRIME,
    },
};

#[test]
fn polynomial_identities_are_exact() {
    let mut p = Pool::new();
    let (a, b) = ab(&mut p);
    let s = p.add(a, b);
    let s2 = p.powi(s, 2).unwrap();
    let a2 = p.powi(a, 2).unwrap();
    let b2 = p.powi(b, 2).unwrap();
    let ab = p.mul(a, b);
    let ab2 = p.scale(Rational::from(2), ab);
    let rest = p.sum(&[a2, ab2, b2]);
    let e = p.sub(s2, rest);
    assert_eq!(p.zero_test(e), EXACT, "(a+b)² − a² − 2ab − b²");
    // (a − b)(a + b) − (a² − b²), with a Laurent factor: a⁻¹(a² − 1) − a + a⁻¹.
    let d = p.sub(a, b);
    let prod = p.mul(d, s);
    let diff = p.sub(a2, b2);
    let e = p.sub(prod, diff);
    assert_eq!(p.zero_test(e), EXACT);
    let inv = p.powi(a, -1).unwrap();
    let one = p.one();
    let a2m1 = p.sub(a2, one);
    let t = p.mul(inv, a2m1);
    let t = p.sub(t, a);
    let t = p.add(t, inv);
    assert_eq!(p.zero_test(t), EXACT, "Laurent polynomial identity");
}

#[test]
fn polynomial_non_identities_print_their_normal_form() {
    let mut p = Pool::new();
    let (a, b) = ab(&mut p);
    let s = p.add(a, b);
    let s2 = p.powi(s, 2).unwrap();
    let a2 = p.powi(a, 2).unwrap();
    let b2 = p.powi(b, 2).unwrap();
    let rest = p.add(a2, b2);
    let e = p.sub(s2, rest);
    let ab = p.mul(a, b);
    let want = p.scale(Rational::from(2), ab);
    assert_eq!(p.zero_test(e), ZeroTest::NonZero { simplified: want });
}

#[test]
fn rational_identities() {
    let mut p = Pool::new();
    let (a, b) = ab(&mut p);
    let s = p.add(a, b);
    let inv = p.powi(s, -1).unwrap();
    let one = p.one();
    // 1/(a+b) − 1/(a+b): already 0 by construction.
    let e = p.sub(inv, inv);
    assert_eq!(p.zero_test(e), EXACT);
    // a/(a+b) + b/(a+b) − 1
    let t1 = p.div(a, s).unwrap();
    let t2 = p.div(b, s).unwrap();
    let sum = p.add(t1, t2);
    let e = p.sub(sum, one);
    assert_eq!(p.zero_test(e), MODULAR);
    // 1/(a−1) − 1/(a+1) − 2/(a²−1)
    let am1 = p.sub(a, one);
    let ap1 = p.add(a, one);
    let a2 = p.powi(a, 2).unwrap();
    let a2m1 = p.sub(a2, one);
    let two = p.int(2);
    let x1 = p.div(one, am1).unwrap();
    let x2 = p.div(one, ap1).unwrap();
    let x3 = p.div(two, a2m1).unwrap();
    let (n2, n3) = (p.neg(x2), p.neg(x3));
    let e = p.sum(&[x1, n2, n3]);
    assert_eq!(p.zero_test(e), MODULAR);
    // Not identities.
    let e = p.add(e, x2);
    assert!(matches!(p.zero_test(e), ZeroTest::NonZero { .. }));
    let t3 = p.div(a, s).unwrap();
    let e = p.sub(t3, one);
    assert!(matches!(p.zero_test(e), ZeroTest::NonZero { .. }));
}

#[test]
fn function_identities_use_floating_point() {
    let mut p = Pool::new();
    let (a, b) = ab(&mut p);
    let ab_ = p.mul(a, b);
    let s = p.func(Func::Sin, ab_);
    let c = p.func(Func::Cos, ab_);
    let s2 = p.powi(s, 2).unwrap();
    let c2 = p.powi(c, 2).unwrap();
    let one = p.one();
    let sum = p.add(s2, c2);
    let e = p.sub(sum, one);
    assert!(
        matches!(
            p.zero_test(e),
            ZeroTest::Zero {
                how: ZeroMethod::FloatRandomized { .. }
            }
        ),
        "sin² + cos² − 1"
    );
    // exp(a)·exp(b) − exp(a + b).
    let ea = p.func(Func::Exp, a);
    let eb = p.func(Func::Exp, b);
    let apb = p.add(a, b);
    let eab = p.func(Func::Exp, apb);
    let prod = p.mul(ea, eb);
    let e2 = p.sub(prod, eab);
    assert!(p.zero_test(e2).is_zero());
    // Non-identities, including a tiny but real deviation.
    let thousandth = p.num(r(1, 1000));
    let off = p.mul(thousandth, s2);
    let e3 = p.add(e, off);
    assert!(matches!(p.zero_test(e3), ZeroTest::NonZero { .. }));
    let e4 = p.sub(s2, c2);
    assert!(matches!(p.zero_test(e4), ZeroTest::NonZero { .. }));
    // √a² − a is not an identity (a < 0), and is found so.
    let a2 = p.powi(a, 2).unwrap();
    let ra2 = p.func(Func::Sqrt, a2);
    let e5 = p.sub(ra2, a);
    assert!(matches!(p.zero_test(e5), ZeroTest::NonZero { .. }));
    // Exact simplifications of functions are exact: √a·√a − a, sin(ab) − sin(ba).
    let ra = p.func(Func::Sqrt, a);
    let e6 = p.mul(ra, ra);
    let e6 = p.sub(e6, a);
    assert_eq!(p.zero_test(e6), EXACT);
    let ba = p.mul(b, a);
    let sba = p.func(Func::Sin, ba);
    let e7 = p.sub(s, sba);
    assert_eq!(p.zero_test(e7), EXACT);
}

/// The heavy top (general inertia and centre of mass): the Casimirs Γ·Γ and Π·Γ and the energy
/// are conserved, by exact normal form (ω = Π/I makes them Laurent polynomials).
#[test]
fn heavy_top_integrals_are_exactly_conserved() {
    let mut p = Pool::new();
    let top = general_top(&mut p);
    let [p1, p2, p3, g1, g2, g3] = top.x;
    let gg = {
        let t = [p.mul(g1, g1), p.mul(g2, g2), p.mul(g3, g3)];
        p.sum(&t)
    };
    let pg = {
        let t = [p.mul(p1, g1), p.mul(p2, g2), p.mul(p3, g3)];
        p.sum(&t)
    };
    let h = energy(&mut p, &top);
    for (name, f) in [("Γ·Γ", gg), ("Π·Γ", pg), ("energy", h)] {
        let d = time_derivative(&mut p, &top, f);
        assert_eq!(p.zero_test(d), EXACT, "d/dt {name}");
    }
    // Π·Π is not conserved under gravity.
    let pp = {
        let t = [p.mul(p1, p1), p.mul(p2, p2), p.mul(p3, p3)];
        p.sum(&t)
    };
    let d = time_derivative(&mut p, &top, pp);
    assert!(matches!(p.zero_test(d), ZeroTest::NonZero { .. }));
}

/// Kovalevskaya's integral. Source: S. Kovalevskaya, "Sur le problème de la rotation d'un corps
/// solide autour d'un point fixe", Acta Math. 12 (1889) 177–232 (also in the Wikipedia article
/// "Lagrange, Euler, and Kovalevskaya tops"): for I = (2, 2, 1) and centre of mass on the first
/// axis at distance c,
/// K = (ω₁² − ω₂² − k Γ₁)² + (2 ω₁ ω₂ − k Γ₂)² with k = m g c / I₃ = m g c. (With this
/// file's sign convention: w = ω₁ + iω₂ and G = Γ₁ + iΓ₂ satisfy 2ẇ = −iω₃w + ikΓ₃ and
/// Ġ = −iω₃G + iΓ₃w, so ξ = w² − kG has ξ̇ = −iω₃ξ and |ξ|² = K is conserved.)
fn kovalevskaya(i3: Rational) -> ZeroTest {
    let mut p = Pool::new();
    let two = Rational::from(2);
    let top = heavy_top(
        &mut p,
        [Inertia::Num(two), Inertia::Num(two), Inertia::Num(i3)],
        [None, Some(Rational::ZERO), Some(Rational::ZERO)],
    );
    let k = p.mul(top.mg, top.chi[0]);
    let [w1, w2, _] = top.omega;
    let (g1, g2) = (top.x[3], top.x[4]);
    let w1s = p.mul(w1, w1);
    let w2s = p.mul(w2, w2);
    let kg1 = p.mul(k, g1);
    let (n2, n3) = (p.neg(w2s), p.neg(kg1));
    let a = p.sum(&[w1s, n2, n3]);
    let w12 = p.mul(w1, w2);
    let w12 = p.scale(two, w12);
    let kg2 = p.mul(k, g2);
    let b = p.sub(w12, kg2);
    let a2 = p.mul(a, a);
    let b2 = p.mul(b, b);
    let kk = p.add(a2, b2);
    let d = time_derivative(&mut p, &top, kk);
    p.zero_test(d)
}

#[test]
fn kovalevskaya_integral_is_conserved_for_i_2_2_1() {
    assert_eq!(kovalevskaya(Rational::ONE), EXACT);
}

#[test]
fn kovalevskaya_integral_fails_for_i3_eleven_tenths() {
    assert!(matches!(kovalevskaya(r(11, 10)), ZeroTest::NonZero { .. }));
}

/// The Lagrange top (I₁ = I₂, centre of mass on the symmetry axis): Π₃ is conserved.
#[test]
fn lagrange_top_spin_is_conserved() {
    let mut p = Pool::new();
    let top = heavy_top(
        &mut p,
        [Inertia::Sym("i1"), Inertia::Sym("i1"), Inertia::Sym("i3")],
        [Some(Rational::ZERO), Some(Rational::ZERO), None],
    );
    assert_eq!(p.zero_test(top.rhs[2]), EXACT);
    let general = general_top(&mut p);
    assert!(!p.zero_test(general.rhs[2]).is_zero());
}

proptest! {
    #![proptest_config(super::config(200))]

    /// eval_mod agrees with exact rational evaluation reduced mod p, and eval_f64 with the
    /// rational value, at small integer points.
    #[test]
    fn eval_mod_is_consistent(t in rational_tree(), v in [-5i64..=5, -5i64..=5, 1i64..=5]) {
        let mut p = Pool::new();
        let e = t.build(&mut p);
        let rv = [Rational::from(v[0]), Rational::from(v[1]), Rational::from(v[2])];
        // SymPow allows negative powers of x and y: skip points where they vanish.
        let exact = t.eval_exact(&rv);
        prop_assume!(exact.is_some());
        let exact = exact.unwrap();
        let m = p.eval_mod(e, &|s| {
            let i = NAMES.iter().position(|n| Some(*n) == p.symbol_name(s)).unwrap();
            (v[i].rem_euclid(MOD_PRIME as i64)) as u64
        });
        // Reduced independently of `modp` (big-integer remainder).
        let p_big = num_bigint::BigInt::from(MOD_PRIME);
        let reduce = |x: num_bigint::BigInt| -> u64 {
            let r = ((x % &p_big) + &p_big) % &p_big;
            u64::try_from(r).unwrap()
        };
        let num = reduce(exact.numer());
        let den = reduce(exact.denom());
        // m·den ≡ num (mod p)
        let m = m.expect("no division by zero mod p at a regular point");
        prop_assert_eq!(((m as u128 * den as u128) % MOD_PRIME as u128) as u64, num);
        let f = p.eval_f64(e, &|s| {
            let i = NAMES.iter().position(|n| Some(*n) == p.symbol_name(s)).unwrap();
            v[i] as f64
        });
        prop_assert!((f - exact.to_f64()).abs() <= 1e-9 * (1.0 + f.abs()), "{} vs {}", f, exact);
    }

    /// A random rational function minus a re-association of itself is zero; plus x it is not.
    #[test]
    fn random_identities(t in rational_tree()) {
        let mut p = Pool::new();
        let e = t.build(&mut p);
        let x = p.symbol("x");
        // e·(x² + 1)/(x² + 1) − e, built so that nothing cancels by construction alone.
        let one = p.one();
        let x2 = p.mul(x, x);
        let q = p.add(x2, one);
        let eq = p.mul(e, q);
        let back = p.div(eq, q).unwrap();
        let z = p.sub(back, e);
        prop_assert!(p.zero_test(z).is_zero());
        let ex = p.expand(e);
        let z2 = p.sub(ex, e);
        prop_assert!(p.zero_test(z2).is_zero());
        let nz = p.add(z2, x);
        prop_assert!(!p.zero_test(nz).is_zero());
    }
}

/// High powers of sums are not multiplied out (no blow-up); the randomized test decides.
#[test]
fn expansion_limit_falls_back_to_the_modular_test() {
    let mut p = Pool::new();
    let (a, b) = ab(&mut p);
    let s = p.add(a, b);
    let s70 = p.powi(s, 70).unwrap();
    let s69 = p.powi(s, 69).unwrap();
    let t1 = p.mul(a, s69);
    let t2 = p.mul(b, s69);
    let rest = p.add(t1, t2);
    let e = p.sub(s70, rest);
    assert_eq!(p.zero_test(e), MODULAR);
    let e2 = p.sub(s70, t1);
    assert!(matches!(p.zero_test(e2), ZeroTest::NonZero { .. }));
    assert_eq!(p.numerator_degree_bound(e), Some(70));
}

#[test]
fn numerator_degree_bounds() {
    let mut p = Pool::new();
    let (a, b) = ab(&mut p);
    let s = p.add(a, b);
    let t1 = p.div(a, s).unwrap();
    let t2 = p.div(b, s).unwrap();
    let e = p.add(t1, t2);
    assert_eq!(p.numerator_degree_bound(e), Some(2));
    let one = p.one();
    let a2 = p.mul(a, a);
    let d = p.add(a2, one);
    let a3 = p.powi(a, 3).unwrap();
    let q = p.div(a3, d).unwrap();
    assert_eq!(p.numerator_degree_bound(q), Some(3));
    let sin = p.func(Func::Sin, a);
    assert_eq!(p.numerator_degree_bound(sin), None);
}
