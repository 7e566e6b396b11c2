//! The relativistic systems in the `ep` program: the free spinning particle and the fully
//! reduced charged particle (both first order on the Poincaré group, derived by the macro), the
//! seed's charged particle in spacetime variables (hand-derived, with the sign correction), and
//! the Thomas–BMT reference ([`all`]). None of them is a `LiePoisson` system: each model file
//! ([`free`], [`reduced`], [`charged`], [`bmt`]) is one table, a [`Spec`](spec::Spec), that the
//! one generic adapter [`Relativistic`] makes a
//! [`CliSystem`]. What they share sits below them, each in its own
//! module: [`params`] (the parameter table and the field's default run), [`spec`] (the table
//! and the adapter), [`frame`] (Lorentz checks and frames), [`phase`] (the spin-precession
//! phase), [`run`] (the lab-time integration and the result).
//!
//! # Time
//!
//! Every run is integrated in **lab time** `t = z⁰ − z⁰(0)` (natural units, `c = 1`), through
//! [`LabTimeField`](ep_systems::relativistic::observe::LabTimeField): the models' own parameters
//! differ (proper time for BMT and the free particle, the gauges `u·ż = −1` and `v0 = 1` for the
//! others), and lab time is what makes them comparable and what the textbook rates are quoted
//! in: the cyclotron frequency `ω_c = e|B|/(γ m)` and the BMT precession of the spin relative to
//! the momentum, `Ω_a = −a e|B|/m` with `a = g/2 − 1` (Jackson, *Classical Electrodynamics*,
//! 3rd ed., section 11.11, for motion ⟂ B). The state still carries `z⁰` (it equals
//! `z⁰(0) + t`), so `--state` takes the model's full state, and the CSV's `t` is `z0 − z0(0)`.
//!
//! # Energy and invariants
//!
//! `energy` (and so `max_energy_deviation`) is the lab energy `p⁰ − e E·x` (kinetic plus
//! electrostatic, in the static gauge `φ = −E·x` of the uniform field), conserved by every model
//! in a static uniform field; for the free particle it is `p⁰`. It is not a Hamiltonian: these
//! first-order systems have none beyond the mass-shell constraint, which is an invariant here.
//! Invariants are each model's physical conserved quantities. Those whose exact value is a
//! nonzero number (the mass shell `p·p`, `|S|²`, ...) are judged relative to their initial
//! value; constraints that vanish identically (`S·p`, `W·u`) are stored already normalized (e.g.
//! `|S^{μν} p_ν| / (|S| |p|)`) and judged absolutely, so that a round-off initial value does not
//! blow up the relative deviation.
//!
//! # Spin-precession phase
//!
//! With `--plot` the figure adds the angle `θ` of the rest-frame spin from the momentum
//! direction, measured about an axis `n` (`observe::relative_angle`): `n = B/|B|` in a
//! magnetic field, else the normal of the plane of momentum and spin at `t = 0`. When the
//! textbook rate applies (no electric field, momentum ⟂ B at `t = 0`) the line
//! `θ(0) + Ω_a t` is drawn beside it as circles; for the free particle `θ` is constant (no
//! torque) and the constant is drawn. The fitted rates (and the closed forms, where they apply)
//! are also reported on stderr after every run (`--quiet` silences them).

pub mod bmt;
pub mod charged;
pub mod frame;
pub mod free;
pub mod params;
pub mod phase;
pub mod reduced;
pub mod run;
pub mod spec;

use crate::interface::CliSystem;
use spec::Relativistic;

/// The relativistic particles with their default parameters, in the order `ep list` shows
/// them.
pub fn all() -> Vec<Box<dyn CliSystem>> {
    vec![
        Relativistic::boxed(&free::SPEC),
        Relativistic::boxed(&reduced::SPEC),
        Relativistic::boxed(&charged::SPEC),
        Relativistic::boxed(&bmt::SPEC),
    ]
}

#[cfg(test)]
mod tests {
    use super::params::FIELD_NAMES;
    use super::*;

    /// Every table names each parameter once with one default; the charged particles' tables
    /// end with the uniform field's components, which `Params::field` reads.
    #[test]
    fn tables_are_consistent() {
        let tables: [(&str, &[&str], usize); 4] = [
            (
                free::SPEC.name,
                free::SPEC.parameters,
                free::SPEC.defaults.len(),
            ),
            (
                reduced::SPEC.name,
                reduced::SPEC.parameters,
                reduced::SPEC.defaults.len(),
            ),
            (
                charged::SPEC.name,
                charged::SPEC.parameters,
                charged::SPEC.defaults.len(),
            ),
            (
                bmt::SPEC.name,
                bmt::SPEC.parameters,
                bmt::SPEC.defaults.len(),
            ),
        ];
        for (name, parameters, defaults) in tables {
            assert_eq!(parameters.len(), defaults, "{name}");
            for (k, p) in parameters.iter().enumerate() {
                assert!(!parameters[..k].contains(p), "{name}: {p} twice");
            }
            if name != free::SPEC.name {
                assert_eq!(&parameters[parameters.len() - 6..], &FIELD_NAMES, "{name}");
            }
        }
        let names: Vec<&str> = all().iter().map(|s| s.name()).collect();
        assert_eq!(
            names,
            [
                "free-spinning-particle",
                "reduced-charged-particle",
                "charged-spinning-particle",
                "bmt"
            ]
        );
        for sys in all() {
            assert_eq!(
                sys.default_state().len(),
                sys.state_names().len(),
                "{}",
                sys.name()
            );
        }
    }
}
