//! Unit tests of the symbolic engine. Reference values are independent of the engine: plain
//! `f64` or exact-rational evaluation of the same formula written as a tree (`tree.rs`),
//! central finite differences for derivatives, closed-form identities, and the classical
//! integrals of the heavy top (`systems.rs`, sources cited there).

mod interp;
mod systems;
mod tree;

mod calculus;
mod canonical;
mod cse_emit;
mod external;
mod printing;
mod zero;

use proptest::test_runner::{Config, RngSeed};

/// Property-test settings: a fixed seed (so a run is reproducible and CI cannot flake), no
/// failure files written into the source tree; `PROPTEST_CASES` / `PROPTEST_RNG_SEED` override
/// for exploratory runs.
pub fn config(cases: u32) -> Config {
    let d = Config::default();
    Config {
        cases: std::env::var("PROPTEST_CASES")
            .ok()
            .and_then(|s| s.parse().ok())
            .unwrap_or(cases),
        failure_persistence: None,
        rng_seed: if std::env::var("PROPTEST_RNG_SEED").is_ok() {
            d.rng_seed
        } else {
            RngSeed::Fixed(0x00e9_5eed)
        },
        ..d
    }
}
