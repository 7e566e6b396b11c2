//! `ep g2`, run as the built binary: the muon at the magic momentum in the
//! Fermilab ring's 1.4513 T field precesses at f_a = a_mu e B / (2 pi m_mu) = 229.078 kHz and the
//! electron at 32.46 MHz per tesla (values from `shared/references/reference.json`: Fermilab
//! Muon g-2 2025, Fan et al. PRL 130, 071801 (2023)), within 1e-5, for every model.

use crate::support::{ep, json, stderr};

const MUON_F_A_HZ: f64 = 229078.22979765676;
const ELECTRON_F_A_PER_TESLA_HZ: f64 = 32461600.0;

#[test]
fn muon_at_the_magic_momentum_for_every_model() {
    for model in ["bmt", "seed", "reduced"] {
        let v = json(&[
            "g2",
            "--particle",
            "muon",
            "--field",
            "1.4513",
            "--magic",
            "--model",
            model,
            "--json",
        ]);
        let f = v["f_a_hz"].as_f64().unwrap();
        let theory = v["f_a_theory_hz"].as_f64().unwrap();
        assert_eq!(v["model"].as_str(), Some(model));
        assert!((v["gamma"].as_f64().unwrap() - 29.303434291213833).abs() < 1e-9);
        assert!(
            ((f - MUON_F_A_HZ) / MUON_F_A_HZ).abs() < 1e-5,
            "{model}: {f}"
        );
        assert!(
            ((theory - MUON_F_A_HZ) / MUON_F_A_HZ).abs() < 1e-9,
            "{model}: theory {theory}"
        );
    }
}

#[test]
fn electron_per_tesla() {
    let v = json(&[
        "g2",
        "--particle",
        "electron",
        "--field",
        "1",
        "--gamma",
        "1.5",
        "--json",
    ]);
    let f = v["f_a_hz"].as_f64().unwrap();
    assert!(
        ((f - ELECTRON_F_A_PER_TESLA_HZ) / ELECTRON_F_A_PER_TESLA_HZ).abs() < 1e-5,
        "{f}"
    );
}

#[test]
fn bad_g2_input_is_one_line_and_status_2() {
    for args in [
        &["g2", "--particle", "tauon", "--field", "1", "--magic"][..],
        &["g2", "--field", "1"][..],
        &["g2", "--field", "0", "--magic"][..],
        &["g2", "--field", "1", "--magic", "--model", "dirac"][..],
    ] {
        let o = ep(args);
        let err = stderr(&o);
        assert_eq!(o.status.code(), Some(2), "ep {args:?}: {err}");
        assert_eq!(err.trim_end().lines().count(), 1, "ep {args:?}: {err}");
    }
}

/// `ep equations` for the relativistic systems: the derived first-order constraint
/// for the free and the fully reduced particle, the corrected seed equations and BMT.
#[test]
fn equations_of_the_relativistic_systems() {
    let free = crate::support::ok(&["equations", "free-spinning-particle"]);
    assert!(
        free.contains("kernel dimension 2") && free.contains("gauge: v0 = 1, wj3 = 0"),
        "{free}"
    );
    let reduced = crate::support::ok(&["equations", "reduced-charged-particle"]);
    assert!(
        reduced.contains("K(a) ξ = b(a)") && reduced.contains("dfj1/dt"),
        "{reduced}"
    );
    // Derived by the macro: the EP equation with the torque, as the constraint on xi.
    let seed = crate::support::ok(&["equations", "charged-spinning-particle", "--latex"]);
    assert!(
        seed.contains(r"T_e^{*}L_g") && seed.contains(r"K(a, g)\,\xi = b(a, g)"),
        "{seed}"
    );
    let seed = crate::support::ok(&["equations", "charged-spinning-particle"]);
    assert!(
        seed.contains("torque T_e*L_g(∂l/∂g)") && seed.contains("gauge: v0 = 1, wj3 = 0"),
        "{seed}"
    );
    let bmt = crate::support::ok(&["equations", "bmt", "--latex"]);
    assert!(bmt.contains(r"\dot W^\mu"), "{bmt}");
}
