//! Every system the `ep` program knows, in the order `ep list` shows them ([`all`], [`find`]),
//! one file per family of systems: each holds the command-line description of its systems (a
//! [`Spec`](crate::generated_system::Spec) for a generated system, a
//! [`relativistic::spec::Spec`] for a relativistic particle), their equilibria and extra
//! pictures, and a function that returns each system as a `Box<dyn CliSystem>`.
//!
//! To add a system: one new file here (say `pendulum.rs` with `pub fn pendulum() -> Box<dyn
//! CliSystem>`), its `pub mod` line below, and its line in [`generated`].

pub mod forced;
pub mod gravity_gradient;
pub mod kirchhoff;
pub mod relativistic;
pub mod rigid_body;
pub mod rotation;
pub mod so4;
pub mod tops;

use crate::errors::{unknown_name, CliError};
use crate::interface::CliSystem;

/// The generated systems (the code `#[euler_poincare]` generated for ep-systems), with their
/// default parameters, in the order `ep list` shows them.
pub fn generated() -> Vec<Box<dyn CliSystem>> {
    vec![
        rigid_body::free_rigid_body(),
        tops::heavy_top(),
        tops::lagrange_top(),
        tops::kovalevskaya_top(),
        kirchhoff::kirchhoff(),
        so4::rigid_body_so4(),
        so4::manakov_top(),
        gravity_gradient::gravity_gradient(),
        forced::damped_spacecraft(),
        forced::friction_top(),
    ]
}

/// Every system: the generated ones, then the relativistic particles
/// ([`relativistic::all`]).
pub fn all() -> Vec<Box<dyn CliSystem>> {
    let mut all = generated();
    all.extend(relativistic::all());
    all
}

/// The names of all systems, in [`all`]'s order.
pub fn names() -> Vec<&'static str> {
    all().iter().map(|s| s.name()).collect()
}

/// The system called `name` (ASCII case-insensitive, `_` for `-`), or a usage error with the
/// closest names.
pub fn find(name: &str) -> Result<Box<dyn CliSystem>, CliError> {
    let wanted = name.trim().to_ascii_lowercase().replace('_', "-");
    all()
        .into_iter()
        .find(|s| s.name() == wanted)
        .ok_or_else(|| unknown_name("system", name, &names()))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::interface::EquilibriumChoice;

    #[test]
    fn names_are_unique_kebab_case_and_found() {
        let names = names();
        for (k, n) in names.iter().enumerate() {
            assert!(
                n.chars()
                    .all(|c| c.is_ascii_lowercase() || c.is_ascii_digit() || c == '-'),
                "{n}"
            );
            assert!(!names[..k].contains(n), "{n} twice");
            assert_eq!(find(n).unwrap().name(), *n);
        }
        assert_eq!(find("Heavy_Top").unwrap().name(), "heavy-top");
        let e = find("heavy-tp").err().unwrap();
        assert!(e.message().contains("did you mean `heavy-top`"), "{e}");
    }

    /// Every default state has the system's size, and every family's default member is an
    /// equilibrium (the stability module checks `|f(x)|` against the Jacobian's scale).
    #[test]
    fn defaults_are_consistent() {
        for sys in all() {
            assert_eq!(
                sys.default_state().len(),
                sys.state_names().len(),
                "{}",
                sys.name()
            );
            // The relativistic particles have no equilibria (they move); every generated
            // system has at least one family.
            let generated = relativistic::all().iter().all(|r| r.name() != sys.name());
            assert_eq!(
                !sys.families().is_empty(),
                generated,
                "{} families",
                sys.name()
            );
            for family in sys.families() {
                let at = EquilibriumChoice {
                    family,
                    args: family.params.iter().map(|p| p.default).collect(),
                };
                let lin = sys
                    .linearize(&at)
                    .unwrap_or_else(|e| panic!("{} {}: {e}", sys.name(), family.name));
                assert_eq!(lin.eigenvalues.len(), sys.state_names().len());
            }
        }
    }
}
