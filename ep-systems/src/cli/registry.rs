//! Every system the `ep` program knows, with its command-line name, default state and run,
//! families of equilibria and extra pictures.
//!
//! To add a system: a [`Spec`] here and a line in [`all`]. A system that is not declared with
//! `#[euler_poincare]` (e.g. a relativistic particle with its own state and diagnostics)
//! implements [`CliSystem`] itself and is added to [`all`] the same way.

use super::declared::{Declared, Spec};
use super::errors::{unknown_name, CliError};
use super::families;
use super::nutation;
use super::plot::Panel;
use super::relativistic;
use super::system::{CliSystem, RunDefaults};
use crate::{
    FreeRigidBody, HeavyTop, Kirchhoff, KovalevskayaTop, LagrangeTop, ManakovTop, RigidBodySo4,
};
use ep_core::nalgebra::Vector3;
use ep_core::{Error, Method, Trajectory};

const fn defaults(method: Method, dt: f64, t_end: f64) -> RunDefaults {
    RunDefaults { method, dt, t_end }
}

/// The Hairer–Lubich–Wanner benchmark: `Pi0 = (cos 1.1, 0, sin 1.1)`.
static FREE_RIGID_BODY: Spec<FreeRigidBody, 3> = Spec {
    name: "free-rigid-body",
    description: "Euler's equations of a free rigid body (Hairer-Lubich-Wanner body by default)",
    algebra: None,
    state_label: "Π = body angular momentum",
    default_state: [0.453_596_121_425_577_3, 0.0, 0.891_207_360_061_435_4],
    defaults: defaults(Method::Gauss4, 0.01, 50.0),
    families: &families::FREE_RIGID_BODY,
    equilibrium: families::free_rigid_body,
    panels: None,
};

/// `reference.json`'s heavy top.
static HEAVY_TOP: Spec<HeavyTop, 6> = Spec {
    name: "heavy-top",
    description: "rigid body with a fixed point in gravity, general inertia and centre of mass",
    algebra: None,
    state_label: "Π = body angular momentum, Γ = vertical in the body",
    default_state: [0.4, -0.3, 2.0, 0.1, 0.2, 0.974_679_434_480_896_4],
    defaults: defaults(Method::Gauss4, 0.01, 50.0),
    families: &families::HEAVY_TOP,
    equilibrium: families::heavy_top,
    panels: Some(heavy_top_panels),
};

/// A fast top released with its axis at rest, tilted by 0.5 rad: cusped nutation.
static LAGRANGE_TOP: Spec<LagrangeTop, 6> = Spec {
    name: "lagrange-top",
    description: "symmetric heavy top with the centre of mass on the symmetry axis",
    algebra: None,
    state_label: "Π = body angular momentum, Γ = vertical in the body",
    default_state: [
        0.0,
        0.0,
        3.0,
        0.479_425_538_604_203,
        0.0,
        0.877_582_561_890_372_8,
    ],
    defaults: defaults(Method::Gauss4, 0.005, 20.0),
    families: &families::LAGRANGE_TOP,
    equilibrium: families::lagrange_top,
    panels: Some(lagrange_top_panels),
};

static KOVALEVSKAYA_TOP: Spec<KovalevskayaTop, 6> = Spec {
    name: "kovalevskaya-top",
    description: "Kovalevskaya's integrable top, I = (2, 2, 1), centre of mass on body axis 1",
    algebra: None,
    state_label: "Π = body angular momentum, Γ = vertical in the body",
    default_state: [0.5, 1.0, 1.5, 0.6, 0.0, 0.8],
    defaults: defaults(Method::Gauss6, 0.01, 50.0),
    families: &families::KOVALEVSKAYA_TOP,
    equilibrium: families::kovalevskaya_top,
    panels: Some(kovalevskaya_top_panels),
};

static KIRCHHOFF: Spec<Kirchhoff, 6> = Spec {
    name: "kirchhoff",
    description: "rigid body in an ideal fluid at rest (Kirchhoff's equations)",
    algebra: None,
    state_label: "Π = angular impulse, P = linear impulse (body frame)",
    default_state: [0.3, 0.1, -0.2, 1.0, 0.2, 0.1],
    defaults: defaults(Method::Gauss4, 0.01, 50.0),
    families: &families::KIRCHHOFF,
    equilibrium: families::kirchhoff,
    panels: None,
};

static RIGID_BODY_SO4: Spec<RigidBodySo4, 6> = Spec {
    name: "rigid-body-so4",
    description: "free rigid body in four dimensions, diagonal inertia in the basis e_ij",
    algebra: Some("so(4)"),
    state_label: "M = body angular momentum in so(4)*",
    default_state: [0.3, -0.5, 0.2, 0.7, 0.1, -0.4],
    defaults: defaults(Method::Gauss6, 0.01, 20.0),
    families: &families::SO4,
    equilibrium: families::rigid_body_so4,
    panels: None,
};

static MANAKOV_TOP: Spec<ManakovTop, 6> = Spec {
    name: "manakov-top",
    description: "so(4) rigid body with Manakov's integrable inertia M = J Ω + Ω J",
    algebra: Some("so(4)"),
    state_label: "M = body angular momentum in so(4)*",
    default_state: [0.3, -0.5, 0.2, 0.7, 0.1, -0.4],
    defaults: defaults(Method::Gauss6, 0.01, 20.0),
    families: &families::SO4,
    equilibrium: families::manakov_top,
    panels: None,
};

fn heavy_top_panels(s: &HeavyTop, traj: &Trajectory<6>) -> Result<Vec<Panel>, Error> {
    let chi = Vector3::new(s.chi1, s.chi2, s.chi3);
    if chi.norm() == 0.0 {
        return Ok(Vec::new());
    }
    Ok(vec![nutation::panel(s, traj, chi, "d = χ/|χ|")?])
}

fn lagrange_top_panels(s: &LagrangeTop, traj: &Trajectory<6>) -> Result<Vec<Panel>, Error> {
    Ok(vec![nutation::panel(
        s,
        traj,
        Vector3::z(),
        "the symmetry axis e3",
    )?])
}

fn kovalevskaya_top_panels(s: &KovalevskayaTop, traj: &Trajectory<6>) -> Result<Vec<Panel>, Error> {
    Ok(vec![nutation::panel(
        s,
        traj,
        Vector3::x(),
        "e1 (towards the centre of mass)",
    )?])
}

/// Every system, with its default parameters: the declared ones, then the relativistic
/// particles ([`relativistic::all`]).
pub fn all() -> Vec<Box<dyn CliSystem>> {
    let mut all: Vec<Box<dyn CliSystem>> = vec![
        Box::new(Declared::new(FreeRigidBody::default(), &FREE_RIGID_BODY)),
        Box::new(Declared::new(HeavyTop::default(), &HEAVY_TOP)),
        Box::new(Declared::new(LagrangeTop::default(), &LAGRANGE_TOP)),
        Box::new(Declared::new(KovalevskayaTop::default(), &KOVALEVSKAYA_TOP)),
        Box::new(Declared::new(Kirchhoff::default(), &KIRCHHOFF)),
        Box::new(Declared::new(RigidBodySo4::default(), &RIGID_BODY_SO4)),
        Box::new(Declared::new(ManakovTop::default(), &MANAKOV_TOP)),
    ];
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
    use crate::cli::system::EquilibriumChoice;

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
            // The relativistic particles have no equilibria (they move); every declared
            // system has at least one family.
            let declared = relativistic::all().iter().all(|r| r.name() != sys.name());
            assert_eq!(
                !sys.families().is_empty(),
                declared,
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
