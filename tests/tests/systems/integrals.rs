//! The declared integrals of the macro-declared systems along Gauss6 runs over t in [0, 100]:
//! Kovalevskaya's quartic integral, Manakov's integrals of the so(4) body, and the Casimirs of
//! Kirchhoff's body (se(3)*) and the so(4) body, with RK4 at the same step as contrast.
//!
//! Why the steps differ: Gauss–Legendre collocation keeps every quadratic invariant to
//! round-off at any step. The Casimirs, the energies (quadratic plus linear) and, for so(4),
//! Manakov's integrals (`tr(M^2 J^2)` and `2 tr(M^2 J^4) + tr(M J^2 M J^2)` are quadratic in
//! `M`) are all quadratic, so h = 0.1 is used and they stay at round-off, while RK4 at h = 0.1
//! visibly does not. Kovalevskaya's integral is quartic; Gauss6 keeps it only to its O(h^6)
//! accuracy, and h = 0.02 keeps it to < 1e-12 (at h = 0.05 the deviation reaches 1.2e-10).
//!
//! Each integral is also shown to be a non-trivial test: evaluated along a neighbouring system
//! for which it is *not* an integral (a heavy top off Kovalevskaya's case, an so(4) body whose
//! inertia is not of Manakov's form) it changes by orders of magnitude more.

use ep_core::diagnostics::{invariant_report, max_deviation, InvariantReport};
use ep_core::prelude::*;
use ep_systems::{HeavyTop, Kirchhoff, KovalevskayaTop, ManakovTop, RigidBodySo4};

const T_END: f64 = 100.0;

fn report<S: LiePoisson<N>, const N: usize>(
    sys: &S,
    x0: SVector<f64, N>,
    method: Method,
    h: f64,
) -> InvariantReport {
    let traj = Simulation::new(sys, x0)
        .method(method)
        .dt(h)
        .t_end(T_END)
        .run()
        .unwrap();
    invariant_report(sys, &traj)
}

fn deviation(r: &InvariantReport, name: &str) -> f64 {
    r.invariants
        .iter()
        .find(|(n, _)| *n == name)
        .unwrap_or_else(|| panic!("no invariant {name}"))
        .1
        .absolute
}

fn unit_gamma(g: [f64; 3]) -> [f64; 3] {
    let n = (g[0] * g[0] + g[1] * g[1] + g[2] * g[2]).sqrt();
    g.map(|v| v / n)
}

fn kovalevskaya_cases() -> Vec<(KovalevskayaTop, SVector<f64, 6>)> {
    let state = |p: [f64; 3], g: [f64; 3]| {
        let g = unit_gamma(g);
        SVector::<f64, 6>::from([p[0], p[1], p[2], g[0], g[1], g[2]])
    };
    vec![
        (
            KovalevskayaTop {
                m: 1.0,
                g: 1.0,
                l: 1.0,
            },
            state([0.5, 1.0, 1.5], [0.6, 0.0, 0.8]),
        ),
        (
            KovalevskayaTop {
                m: 2.0,
                g: 9.81,
                l: 0.1,
            },
            state([-1.0, 0.3, 2.0], [0.2, -0.5, 0.7]),
        ),
        (
            KovalevskayaTop {
                m: 0.5,
                g: 1.0,
                l: 2.0,
            },
            state([1.2, -0.8, -0.4], [-0.3, 0.9, 0.1]),
        ),
    ]
}

#[test]
fn gauss6_keeps_kovalevskayas_integral_to_1e_10_over_t_100() {
    let h = 0.02;
    for (top, x0) in kovalevskaya_cases() {
        let k0 = top.conserved(&x0)[2];
        let g6 = report(&top, x0, Method::Gauss6, h);
        let rk4 = report(&top, x0, Method::Rk4, h);
        let (dg, dr) = (
            deviation(&g6, "kovalevskaya"),
            deviation(&rk4, "kovalevskaya"),
        );
        println!(
            "Kovalevskaya {top:?}, K0 = {k0:.6}: h = {h}, max |K - K0| Gauss6 {dg:.2e}, RK4 {dr:.2e}"
        );
        assert!(dg < 1e-10, "{top:?}: Gauss6 {dg:e}");
        assert!(
            dr > 100.0 * dg && dr > 1e-10,
            "{top:?}: RK4 {dr:e} vs Gauss6 {dg:e}"
        );
        // The quadratic invariants and the energy are at round-off.
        assert!(g6.energy.absolute < 1e-12 * g6.energy.initial.abs().max(1.0));
        for name in ["gravity_norm", "spin_along_gravity"] {
            assert!(
                deviation(&g6, name) < 1e-12,
                "{name}: {:e}",
                deviation(&g6, name)
            );
        }
    }
}

#[test]
fn kovalevskayas_expression_is_not_conserved_off_her_case() {
    // The same top with I2 = 2.2 instead of 2 (HeavyTop with I = (2, 2.2, 1), chi = (l, 0, 0)):
    // K evaluated along it changes at order one.
    let (kov, x0) = kovalevskaya_cases().remove(0);
    let off = HeavyTop {
        i1: 2.0,
        i2: 2.2,
        i3: 1.0,
        m: kov.m,
        g: kov.g,
        chi1: kov.l,
        chi2: 0.0,
        chi3: 0.0,
    };
    let traj = Simulation::new(&off, x0)
        .method(Method::Gauss6)
        .dt(0.02)
        .t_end(T_END)
        .run()
        .unwrap();
    let d = max_deviation(&traj, |x| kov.conserved(x)[2]);
    println!(
        "K along a top with I = (2, 2.2, 1): max |K - K0| = {:.2e}",
        d.absolute
    );
    assert!(d.absolute > 1e-2, "{d:?}");
}

fn manakov_cases() -> Vec<(ManakovTop, SVector<f64, 6>)> {
    vec![
        (
            ManakovTop {
                j1: 0.5,
                j2: 0.9,
                j3: 1.4,
                j4: 2.0,
            },
            SVector::<f64, 6>::from([0.3, -0.5, 0.2, 0.7, 0.1, -0.4]),
        ),
        (
            ManakovTop {
                j1: 0.1,
                j2: 1.0,
                j3: 1.1,
                j4: 3.0,
            },
            SVector::<f64, 6>::from([1.0, 0.2, -0.3, 0.4, -0.9, 0.6]),
        ),
    ]
}

#[test]
fn gauss6_keeps_manakovs_integrals_and_rk4_does_not() {
    let h = 0.1;
    for (top, x0) in manakov_cases() {
        let g6 = report(&top, x0, Method::Gauss6, h);
        let rk4 = report(&top, x0, Method::Rk4, h);
        for name in [
            "casimir",
            "pfaffian",
            "manakov_quadratic",
            "manakov_quartic",
        ] {
            let (dg, dr) = (deviation(&g6, name), deviation(&rk4, name));
            println!("Manakov {top:?}: h = {h}, {name}: Gauss6 {dg:.2e}, RK4 {dr:.2e}");
            assert!(dg < 1e-12, "{name}: Gauss6 {dg:e}");
            assert!(dr > 100.0 * dg, "{name}: RK4 {dr:e} vs Gauss6 {dg:e}");
        }
        assert!(
            deviation(&rk4, "manakov_quartic") > 1e-10,
            "RK4 misses the 1e-10 bound"
        );
        assert!(g6.energy.absolute < 1e-12, "{:e}", g6.energy.absolute);
    }
}

#[test]
fn manakovs_integrals_are_not_conserved_for_a_generic_so4_inertia() {
    // Manakov's inertia for j = (0.5, 0.9, 1.4, 2.0) is i_ab = j_a + j_b = (1.4, 1.9, 2.5,
    // 2.3, 2.9, 3.4); perturb one entry, i12 = 1.5.
    let (top, x0) = manakov_cases().remove(0);
    let manakov = RigidBodySo4 {
        i12: 1.4,
        i13: 1.9,
        i14: 2.5,
        i23: 2.3,
        i24: 2.9,
        i34: 3.4,
    };
    for x in [
        x0,
        SVector::<f64, 6>::from([1.0, -2.0, 0.5, 0.3, 0.9, -1.1]),
    ] {
        assert_eq!(
            manakov.rhs(&x),
            top.rhs(&x),
            "the same body, declared twice"
        );
    }
    let generic = RigidBodySo4 {
        i12: 1.5,
        ..manakov
    };
    let traj = Simulation::new(&generic, x0)
        .method(Method::Gauss6)
        .dt(0.1)
        .t_end(T_END)
        .run()
        .unwrap();
    for k in [2, 3] {
        let d = max_deviation(&traj, |x| top.conserved(x)[k]);
        println!(
            "Manakov integral {k} along a generic so(4) body: {:.2e}",
            d.absolute
        );
        assert!(d.absolute > 1e-3, "{k}: {d:?}");
    }
    // ... while that body's own Casimirs are kept.
    let r = invariant_report(&generic, &traj);
    assert!(r.worst_absolute() < 1e-12, "{r}");
}

#[test]
fn gauss6_keeps_the_casimirs_of_kirchhoff_and_the_so4_body() {
    let h = 0.1;
    let fluid = [
        (
            Kirchhoff::default(),
            SVector::<f64, 6>::from([0.3, 0.1, -0.2, 1.0, 0.2, 0.1]),
        ),
        (
            Kirchhoff {
                i1: 0.4,
                i2: 1.1,
                i3: 3.0,
                m1: 2.0,
                m2: 0.7,
                m3: 1.3,
            },
            SVector::<f64, 6>::from([-0.5, 0.8, 0.2, 0.3, -1.2, 0.6]),
        ),
    ];
    for (body, x0) in fluid {
        let g6 = report(&body, x0, Method::Gauss6, h);
        let rk4 = report(&body, x0, Method::Rk4, h);
        for name in ["impulse_norm", "impulse_dot_momentum"] {
            let (dg, dr) = (deviation(&g6, name), deviation(&rk4, name));
            println!("Kirchhoff {body:?}: {name}: Gauss6 {dg:.2e}, RK4 {dr:.2e}");
            assert!(dg < 1e-12, "{name}: {dg:e}");
            assert!(dr > 100.0 * dg, "{name}: RK4 {dr:e}");
        }
        println!("  energy: Gauss6 {:.2e}", g6.energy.absolute);
        assert!(g6.energy.absolute < 1e-12);
    }
    let so4 = [
        (
            RigidBodySo4::default(),
            SVector::<f64, 6>::from([0.3, -0.5, 0.2, 0.7, 0.1, -0.4]),
        ),
        (
            RigidBodySo4 {
                i12: 0.3,
                i13: 2.0,
                i14: 1.1,
                i23: 5.0,
                i24: 0.8,
                i34: 1.6,
            },
            SVector::<f64, 6>::from([1.0, 0.2, -0.3, 0.4, -0.9, 0.6]),
        ),
    ];
    for (body, x0) in so4 {
        let g6 = report(&body, x0, Method::Gauss6, h);
        let rk4 = report(&body, x0, Method::Rk4, h);
        for name in ["casimir", "pfaffian"] {
            let (dg, dr) = (deviation(&g6, name), deviation(&rk4, name));
            println!("so(4) body {body:?}: {name}: Gauss6 {dg:.2e}, RK4 {dr:.2e}");
            assert!(dg < 1e-12, "{name}: {dg:e}");
            assert!(dr > 100.0 * dg, "{name}: RK4 {dr:e}");
        }
        assert!(g6.energy.absolute < 1e-12);
    }
}
