//! The heavy tops in the `ep` program (the general heavy top, Lagrange's and Kovalevskaya's),
//! with their upright and hanging equilibria and the nutation picture of the symmetry axis.

use super::rotation::spin;
use crate::figure::Panel;
use crate::generated_system::{Generated, Spec};
use crate::integrate::sensitivity_of;
use crate::interface::{CliSystem, EquilibriumChoice, FamilyInfo, ParamDomain, RunDefaults};
use crate::nutation;
use ep_core::nalgebra::{SVector, Vector3};
use ep_core::{Error, LiePoisson, Method, Trajectory};
use ep_systems::{HeavyTop, KovalevskayaTop, LagrangeTop};

const INERTIA: &str = "a principal moment of inertia";
const MASS: &str = "the mass";

/// A top's upright and hanging equilibria, with the given default spin.
macro_rules! top_families {
    ($spin:expr, $upright:expr) => {
        [
            FamilyInfo { name: "upright", help: $upright, params: &[spin($spin)] },
            FamilyInfo {
                name: "hanging",
                help: "centre of mass straight below the fixed point, spinning about the axis through it",
                params: &[spin($spin)],
            },
        ]
    };
}

/// The heavy top: at rest by default, since spinning is an equilibrium only when the centre of
/// mass lies on a principal axis.
static HEAVY_TOP_FAMILIES: [FamilyInfo; 2] = top_families!(
    0.0,
    "centre of mass straight above the fixed point, spinning about the axis through it (spin != 0 needs chi along a principal axis)"
);

/// The Lagrange top: the sleeping top (stable above spin = 2 sqrt(i1 m g l) / i3).
static LAGRANGE_TOP_FAMILIES: [FamilyInfo; 2] = top_families!(
    5.0,
    "the sleeping top: upright, spinning about the symmetry axis"
);

/// The Kovalevskaya top (centre of mass on body axis 1).
static KOVALEVSKAYA_TOP_FAMILIES: [FamilyInfo; 2] = top_families!(
    5.0,
    "centre of mass straight above the fixed point, spinning about body axis 1"
);

/// `reference.json`'s heavy top.
static HEAVY_TOP: Spec<HeavyTop, 6> = Spec {
    name: "heavy-top",
    description: "rigid body with a fixed point in gravity, general inertia and centre of mass",
    algebra: None,
    state_label: "Π = body angular momentum, Γ = vertical in the body",
    default_state: [0.4, -0.3, 2.0, 0.1, 0.2, 0.974_679_434_480_896_4],
    defaults: RunDefaults::new(Method::Gauss4, 0.01, 50.0),
    families: &HEAVY_TOP_FAMILIES,
    equilibrium: heavy_top_equilibrium,
    panels: Some(heavy_top_panels),
    domains: &[
        ParamDomain::positive("i1", INERTIA),
        ParamDomain::positive("i2", INERTIA),
        ParamDomain::positive("i3", INERTIA),
        ParamDomain::positive("m", MASS),
    ],
    joint_domain: None,
    sensitivity: Some(sensitivity_of::<HeavyTop, 6, 8>),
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
    defaults: RunDefaults::new(Method::Gauss4, 0.005, 20.0),
    families: &LAGRANGE_TOP_FAMILIES,
    equilibrium: lagrange_top_equilibrium,
    panels: Some(lagrange_top_panels),
    domains: &[
        ParamDomain::positive("i1", INERTIA),
        ParamDomain::positive("i3", INERTIA),
        ParamDomain::positive("m", MASS),
    ],
    joint_domain: None,
    sensitivity: Some(sensitivity_of::<LagrangeTop, 6, 5>),
};

static KOVALEVSKAYA_TOP: Spec<KovalevskayaTop, 6> = Spec {
    name: "kovalevskaya-top",
    description: "Kovalevskaya's integrable top, I = (2, 2, 1), centre of mass on body axis 1",
    algebra: None,
    state_label: "Π = body angular momentum, Γ = vertical in the body",
    default_state: [0.5, 1.0, 1.5, 0.6, 0.0, 0.8],
    defaults: RunDefaults::new(Method::Gauss6, 0.01, 50.0),
    families: &KOVALEVSKAYA_TOP_FAMILIES,
    equilibrium: kovalevskaya_top_equilibrium,
    panels: Some(kovalevskaya_top_panels),
    domains: &[ParamDomain::positive("m", MASS)],
    joint_domain: None,
    sensitivity: Some(sensitivity_of::<KovalevskayaTop, 6, 3>),
};

/// A top with inertia `diag(inertia)` and centre of mass `chi` spinning at `spin` about
/// `d = chi / |chi|`, with `Gamma = sign d` (`+1` upright, `-1` hanging).
///
/// `Gamma` is the upward vertical seen in the body, so `Gamma = d` puts the centre of mass above
/// the fixed point. The gravity torque `m g Gamma x chi` then vanishes, and `Pi x Omega = 0`
/// with `Omega = spin d` needs `I d` parallel to `d`: `d` on a principal axis, unless the top
/// is at rest.
pub fn top(
    inertia: [f64; 3],
    chi: [f64; 3],
    sign: f64,
    spin: f64,
) -> Result<SVector<f64, 6>, String> {
    let chi = Vector3::from(chi);
    let c = chi.norm();
    if !(c > 0.0 && c.is_finite()) {
        return Err(
            "the centre of mass is at the fixed point (chi = 0), so no attitude is singled out"
                .into(),
        );
    }
    let d = chi / c;
    let pi = Vector3::new(inertia[0] * d[0], inertia[1] * d[1], inertia[2] * d[2]) * spin;
    if spin != 0.0 && pi.cross(&d).norm() > 1e-12 * pi.norm() {
        return Err(format!(
            "spinning about chi = ({}, {}, {}) is not an equilibrium because chi is not on a principal axis; use spin=0 or put chi on an axis (e.g. --set chi1=0 --set chi2=0)",
            chi[0], chi[1], chi[2]
        ));
    }
    let g = d * sign;
    Ok(SVector::<f64, 6>::from([
        pi[0], pi[1], pi[2], g[0], g[1], g[2],
    ]))
}

/// `+1` for `upright`, `-1` for `hanging`.
fn top_sign(at: &EquilibriumChoice) -> f64 {
    if at.family.name == "hanging" {
        -1.0
    } else {
        1.0
    }
}

/// The heavy top's upright and hanging equilibria.
fn heavy_top_equilibrium(s: &HeavyTop, at: &EquilibriumChoice) -> Result<SVector<f64, 6>, String> {
    top(
        [s.i1, s.i2, s.i3],
        [s.chi1, s.chi2, s.chi3],
        top_sign(at),
        at.get("spin"),
    )
}

/// The Lagrange top's sleeping (and hanging) equilibria.
fn lagrange_top_equilibrium(
    s: &LagrangeTop,
    at: &EquilibriumChoice,
) -> Result<SVector<f64, 6>, String> {
    top(
        [s.i1, s.i1, s.i3],
        [0.0, 0.0, s.l],
        top_sign(at),
        at.get("spin"),
    )
}

/// The Kovalevskaya top's upright and hanging equilibria (`I = (2, 2, 1)`).
fn kovalevskaya_top_equilibrium(
    s: &KovalevskayaTop,
    at: &EquilibriumChoice,
) -> Result<SVector<f64, 6>, String> {
    top(
        [2.0, 2.0, 1.0],
        [s.l, 0.0, 0.0],
        top_sign(at),
        at.get("spin"),
    )
}

fn heavy_top_panels(s: &HeavyTop, traj: &Trajectory<6>) -> Result<Vec<Panel>, Error> {
    nutation_about_chi(s, [s.chi1, s.chi2, s.chi3], traj)
}

/// The nutation picture of the axis `d = chi / |chi|` of a top (none when `chi = 0`).
pub fn nutation_about_chi<S: LiePoisson<6>>(
    s: &S,
    chi: [f64; 3],
    traj: &Trajectory<6>,
) -> Result<Vec<Panel>, Error> {
    let chi = Vector3::from(chi);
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

/// The heavy top of `reference.json`.
pub fn heavy_top() -> Box<dyn CliSystem> {
    Box::new(Generated::new(HeavyTop::default(), &HEAVY_TOP))
}

/// The Lagrange top, fast and tilted: cusped nutation.
pub fn lagrange_top() -> Box<dyn CliSystem> {
    Box::new(Generated::new(LagrangeTop::default(), &LAGRANGE_TOP))
}

/// Kovalevskaya's top.
pub fn kovalevskaya_top() -> Box<dyn CliSystem> {
    Box::new(Generated::new(
        KovalevskayaTop::default(),
        &KOVALEVSKAYA_TOP,
    ))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn tops_upright_and_hanging() {
        let x = top([1.0, 1.0, 0.5], [0.0, 0.0, 2.0], 1.0, 4.0).unwrap();
        assert_eq!(x.as_slice(), &[0.0, 0.0, 2.0, 0.0, 0.0, 1.0]);
        let x = top([1.0, 1.0, 0.5], [0.0, 0.0, 2.0], -1.0, 4.0).unwrap();
        assert_eq!(x[5], -1.0);
        assert!(top([1.0, 1.5, 2.5], [0.1, 0.2, 0.9], 1.0, 1.0)
            .unwrap_err()
            .contains("principal axis"));
        assert!(top([1.0, 1.5, 2.5], [0.1, 0.2, 0.9], 1.0, 0.0).is_ok());
        assert!(top([1.0, 1.0, 1.0], [0.0, 0.0, 0.0], 1.0, 0.0)
            .unwrap_err()
            .contains("chi = 0"));
    }
}
