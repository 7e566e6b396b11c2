//! The test-support Jacobi elliptic functions and `K(m)` (`ep_tests::elliptic`, AGM method of
//! Abramowitz & Stegun 16.4 / 17.6) against published and high-precision values and identities.
//!
//! Reference values: `K(1/2) = 1.854074677301372` (A&S Table 17.1); the others were computed
//! with mpmath 1.3 at 30 significant digits (`mp.ellipk`, `mp.ellipfun`), independently of this
//! code, at the exact binary values of the arguments (`mp.mpf(0.999999)`, not the decimal:
//! near `m = 1` the difference moves `K` by 1e-11).

use ep_tests::elliptic::{complete_k, inverse_am, jacobi};

#[test]
fn complete_integral_matches_reference_values() {
    let cases = [
        (0.0, std::f64::consts::FRAC_PI_2),
        (0.1, 1.612_441_348_720_219_4),
        (0.5, 1.854_074_677_301_372),
        (0.9, 2.578_092_113_348_173_3),
        (0.99, 3.695_637_362_989_874),
        (0.999_999, 8.294_051_463_601_063),
    ];
    for (m, k) in cases {
        let got = complete_k(m);
        assert!((got - k).abs() < 2e-15 * k, "K({m}) = {got}, expected {k}");
    }
}

#[test]
fn jacobi_functions_match_high_precision_values() {
    // (u, m, [sn, cn, dn]) from mpmath.ellipfun at 30 digits.
    let cases: [(f64, f64, [f64; 3]); 5] = [
        (
            0.5,
            0.3,
            [0.4742156227118206, 0.8804087364264624, 0.9656789647459512],
        ),
        (
            1.7,
            0.8,
            [0.9665187606395084, 0.25659595735683116, 0.5026660802814279],
        ),
        (
            -2.3,
            0.5,
            [-0.9490898864176011, -0.3150053769379582, 0.7413596925581486],
        ),
        (
            10.0,
            0.95,
            [-0.9349786915277662, 0.3547038855003228, 0.41173304952307976],
        ),
        (
            3.0,
            0.999,
            [0.9952931283378844, 0.09691020938677021, 0.1018930669609285],
        ),
    ];
    for (u, m, [s, c, d]) in cases {
        let f = jacobi(u, m);
        // A few ulps times the argument's size: the AGM scale multiplies u by 2^N a_N.
        let tol = 4e-16 * (1.0 + u.abs());
        assert!((f.sn - s).abs() < tol, "sn({u}|{m}) = {} vs {s}", f.sn);
        assert!((f.cn - c).abs() < tol, "cn({u}|{m}) = {} vs {c}", f.cn);
        assert!(
            (f.dn - d).abs() < 4.0 * tol,
            "dn({u}|{m}) = {} vs {d}",
            f.dn
        );
    }
}

#[test]
fn degenerate_parameters_give_circular_and_hyperbolic_functions() {
    for u in [-3.0, -0.4, 0.0, 0.7, 2.0, 9.0] {
        let f = jacobi(u, 0.0);
        assert!(
            (f.sn - f64::sin(u)).abs() < 1e-15 && (f.cn - f64::cos(u)).abs() < 1e-15 && f.dn == 1.0
        );
        let g = jacobi(u, 1.0);
        assert!((g.sn - f64::tanh(u)).abs() < 1e-15 && (g.cn - 1.0 / f64::cosh(u)).abs() < 1e-15);
        // Near m = 1 the AGM path agrees with the hyperbolic limit to O(1 - m).
        let h = jacobi(u, 1.0 - 1e-12);
        assert!(
            (h.sn - f64::tanh(u)).abs() < 1e-10,
            "u = {u}: {}",
            h.sn - f64::tanh(u)
        );
    }
}

#[test]
fn identities_periods_and_the_addition_theorem() {
    for m in [0.05, 0.3, 0.5, 0.8, 0.97] {
        let k = complete_k(m);
        let at_k = jacobi(k, m);
        assert!(
            (at_k.sn - 1.0).abs() < 1e-15 && at_k.cn.abs() < 1e-15,
            "m = {m}"
        );
        assert!((at_k.dn - (1.0 - m).sqrt()).abs() < 1e-15);
        assert!((at_k.am - std::f64::consts::FRAC_PI_2).abs() < 1e-15);
        for u in [-1.3, 0.2, 0.9, 2.4] {
            let f = jacobi(u, m);
            assert!((f.sn * f.sn + f.cn * f.cn - 1.0).abs() < 1e-15);
            assert!((f.dn * f.dn + m * f.sn * f.sn - 1.0).abs() < 1e-15);
            // sn(u + 2K) = -sn u, cn(u + 2K) = -cn u, dn(u + 2K) = dn u; am(u + 2K) = am u + pi.
            let g = jacobi(u + 2.0 * k, m);
            assert!(
                (g.sn + f.sn).abs() < 1e-14
                    && (g.cn + f.cn).abs() < 1e-14
                    && (g.dn - f.dn).abs() < 1e-14
            );
            assert!((g.am - f.am - std::f64::consts::PI).abs() < 1e-14);
            // Addition theorem (A&S 16.17.1) with v = 0.37.
            let v = 0.37;
            let h = jacobi(v, m);
            let sum = jacobi(u + v, m);
            let expect =
                (f.sn * h.cn * h.dn + h.sn * f.cn * f.dn) / (1.0 - m * f.sn * f.sn * h.sn * h.sn);
            assert!((sum.sn - expect).abs() < 1e-15, "m = {m}, u = {u}");
            // d sn / du = cn dn, by a fourth-order central difference.
            let e = 1e-3;
            let d = (-jacobi(u + 2.0 * e, m).sn + 8.0 * jacobi(u + e, m).sn
                - 8.0 * jacobi(u - e, m).sn
                + jacobi(u - 2.0 * e, m).sn)
                / (12.0 * e);
            assert!((d - f.cn * f.dn).abs() < 1e-11);
            // inverse_am inverts am, across branches.
            assert!((inverse_am(f.am, m) - u).abs() < 1e-14);
            assert!((inverse_am(g.am, m) - (u + 2.0 * k)).abs() < 1e-14);
        }
    }
}
