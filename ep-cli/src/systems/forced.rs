//! Forced systems in the `ep` program: the damped spacecraft with an axial torque and the heavy
//! top with pivot friction. Their forces are set through the parameters (`--set k=0.1 --set
//! tau=0.5`); the energy is then not conserved, and `ep simulate` says so
//! ([`CliSystem::energy_conserved`]).

use super::tops::{nutation_about_chi, top};
use crate::figure::Panel;
use crate::generated_system::{Generated, Spec};
use crate::integrate::sensitivity_of;
use crate::interface::{CliSystem, EquilibriumChoice, FamilyInfo, ParamDomain, RunDefaults};
use ep_core::nalgebra::SVector;
use ep_core::{Error, Method, Trajectory};
use ep_systems::{DampedSpacecraft, FrictionTop};

const INERTIA: &str = "a principal moment of inertia";
const DAMPING: &str = "a damping coefficient (torque -k Omega)";

/// The damped spacecraft's steady spin-up state.
static SPACECRAFT_FAMILIES: [FamilyInfo; 1] = [FamilyInfo {
    name: "spun-up",
    help: "the steady spin about the symmetry axis, w3 = tau / k, where the damping balances the torque",
    params: &[],
}];

/// Tumbling at first, then spun up about the symmetry axis with the transverse rate damped.
static SPACECRAFT: Spec<DampedSpacecraft, 3> = Spec {
    name: "damped-spacecraft",
    description: "symmetric spacecraft with linear damping k and a constant axial torque tau (a forced system)",
    algebra: None,
    state_label: "Π = body angular momentum",
    default_state: [0.6, -0.4, 0.2],
    defaults: RunDefaults::new(Method::Gauss6, 0.05, 100.0),
    families: &SPACECRAFT_FAMILIES,
    equilibrium: spun_up,
    panels: None,
    domains: &[
        ParamDomain::positive("a", INERTIA),
        ParamDomain::positive("c", INERTIA),
        ParamDomain::non_negative("k", DAMPING),
    ],
    joint_domain: None,
    sensitivity: Some(sensitivity_of::<DampedSpacecraft, 3, 4>),
};

/// `Pi = (0, 0, c tau / k)`.
fn spun_up(s: &DampedSpacecraft, _at: &EquilibriumChoice) -> Result<SVector<f64, 3>, String> {
    if s.k == 0.0 && s.tau != 0.0 {
        return Err(
            "without damping (k = 0) the axial torque spins the body up without end: no steady state"
                .into(),
        );
    }
    let w3 = if s.tau == 0.0 { 0.0 } else { s.tau / s.k };
    Ok(SVector::<f64, 3>::new(0.0, 0.0, s.c * w3))
}

/// The friction top at rest.
static TOP_FAMILIES: [FamilyInfo; 2] = [
    FamilyInfo {
        name: "hanging",
        help: "at rest with the centre of mass straight below the fixed point",
        params: &[],
    },
    FamilyInfo {
        name: "upright",
        help: "at rest with the centre of mass straight above the fixed point",
        params: &[],
    },
];

/// The heavy top of `heavy-top`, with friction at the pivot.
static FRICTION_TOP: Spec<FrictionTop, 6> = Spec {
    name: "friction-top",
    description: "heavy top with viscous friction -k Omega at the pivot (a forced system)",
    algebra: None,
    state_label: "Π = body angular momentum, Γ = vertical in the body",
    default_state: [0.4, -0.3, 2.0, 0.1, 0.2, 0.974_679_434_480_896_4],
    defaults: RunDefaults::new(Method::Gauss4, 0.01, 50.0),
    families: &TOP_FAMILIES,
    equilibrium: at_rest,
    panels: Some(friction_top_panels),
    domains: &[
        ParamDomain::positive("i1", INERTIA),
        ParamDomain::positive("i2", INERTIA),
        ParamDomain::positive("i3", INERTIA),
        ParamDomain::positive("m", "the mass"),
        ParamDomain::non_negative("k", DAMPING),
    ],
    joint_domain: None,
    sensitivity: Some(sensitivity_of::<FrictionTop, 6, 9>),
};

/// At rest, hanging or upright.
fn at_rest(s: &FrictionTop, at: &EquilibriumChoice) -> Result<SVector<f64, 6>, String> {
    let sign = if at.family.name == "upright" {
        1.0
    } else {
        -1.0
    };
    top([s.i1, s.i2, s.i3], [s.chi1, s.chi2, s.chi3], sign, 0.0)
}

/// The nutation picture of the axis through the centre of mass, as for `heavy-top`.
fn friction_top_panels(s: &FrictionTop, traj: &Trajectory<6>) -> Result<Vec<Panel>, Error> {
    nutation_about_chi(s, [s.chi1, s.chi2, s.chi3], traj)
}

/// The damped spacecraft with its default parameters.
pub fn damped_spacecraft() -> Box<dyn CliSystem> {
    Box::new(Generated::new(DampedSpacecraft::default(), &SPACECRAFT))
}

/// The friction top with its default parameters.
pub fn friction_top() -> Box<dyn CliSystem> {
    Box::new(Generated::new(FrictionTop::default(), &FRICTION_TOP))
}
