//! Casimir proofs on the built-in `so(N)` at run time: the n-dimensional rigid body with
//! Manakov's inertia, its invariants `sum p_ab^2` (`-tr M^2 / 2`), `tr M^4` and Manakov's
//! `-tr(M^2 J^2)` written in the momenta (`ep_tests::orthogonal::manakov_text`), are proved
//! conserved by the declaration for N up to 8, and one that is not conserved is refused.

use std::collections::BTreeMap;
use std::time::Instant;

use ep_tests::orthogonal::{antisymmetric, manakov_text};

fn inertia(n: usize) -> BTreeMap<String, f64> {
    (1..=n)
        .map(|a| (format!("j{a}"), 0.4 + 0.3 * a as f64))
        .collect()
}

#[test]
fn the_casimirs_and_manakovs_integral_are_proved_on_so_n_up_to_8() {
    for n in [3, 4, 6, 8] {
        let started = Instant::now();
        let d = ep_declare::declare(&manakov_text(n, false), &inertia(n))
            .unwrap_or_else(|e| panic!("so({n}): {e}"));
        println!(
            "so({n}): declared with 3 proofs in {:.2?}",
            started.elapsed()
        );
        assert_eq!(d.conserved_names(), ["casimir2", "casimir4", "manakov"]);
        // The declared invariants are the traces of the matrix (evaluated independently).
        let dim = n * (n - 1) / 2;
        let x: Vec<f64> = (0..dim)
            .map(|k| ((k * 7 + 3) % 11) as f64 / 5.0 - 1.0)
            .collect();
        let m = antisymmetric(n, &x);
        let m2 = &m * &m;
        let c = d.conserved(&x).unwrap();
        let j2 = ep_core::nalgebra::DMatrix::from_fn(n, n, |a, b| {
            if a == b {
                (0.4 + 0.3 * (a + 1) as f64).powi(2)
            } else {
                0.0
            }
        });
        let want = [-m2.trace() / 2.0, (&m2 * &m2).trace(), -(&m2 * j2).trace()];
        for (k, (got, want)) in c.iter().zip(want).enumerate() {
            assert!(
                (got - want).abs() < 1e-12 * want.abs().max(1.0),
                "so({n}) {k}"
            );
        }
    }
}

#[test]
fn an_invariant_that_is_not_conserved_on_so_8_is_refused() {
    let e = ep_declare::declare(&manakov_text(8, true), &inertia(8))
        .expect_err("sum_a j_a (M^2)_aa is not conserved");
    assert!(
        e.message
            .contains("the declared invariant `not_conserved` is not conserved"),
        "{e}"
    );
}

#[test]
fn so_n_past_the_bound_and_below_two_are_refused_at_the_size() {
    let text = |n: &str| {
        format!("algebra = so({n}), velocity = [w], momentum = [p], lagrangian = 0.5 * w * w")
    };
    let e = ep_declare::declare(&text("21"), &BTreeMap::new()).unwrap_err();
    assert!(e.message.contains("MAX_BUILTIN_N = 20"), "{e}");
    assert_eq!((e.line, e.column), (1, 14), "{e}");
    let e = ep_declare::declare(&text("1"), &BTreeMap::new()).unwrap_err();
    assert!(e.message.contains("N ≥ 2"), "{e}");
    let e = ep_declare::declare(&text("2"), &BTreeMap::new()).unwrap();
    assert_eq!(e.algebra_name(), "so(2)");
}
