//! The integration methods a [`Simulation`](crate::Simulation) can use.
//!
//! `Method` is a plain `Copy` enum rather than a trait object so that the simulation can dispatch
//! on it once, outside the step loop, and every loop is monomorphized for its method and system.

use std::fmt;
use std::str::FromStr;

use crate::Error;

/// An integration method. **Pinned.**
///
/// | method | order | kind | preserves quadratic invariants |
/// |---|---|---|---|
/// | [`Rk4`](Method::Rk4) | 4 | explicit, fixed step | no (drifts) |
/// | [`Dopri5`](Method::Dopri5) | 5(4) | explicit, adaptive | no (drifts, but to tolerance) |
/// | [`Dop853`](Method::Dop853) | 8(5,3) | explicit, adaptive | no (drifts, but to tolerance) |
/// | [`ImplicitMidpoint`](Method::ImplicitMidpoint) | 2 | implicit, fixed step | yes |
/// | [`Gauss4`](Method::Gauss4) | 4 | implicit, fixed step | yes |
/// | [`Gauss6`](Method::Gauss6) | 6 | implicit, fixed step | yes |
/// | [`Rkmk4`](Method::Rkmk4) | 4 | explicit, fixed step, on the coadjoint orbit | Casimirs only |
/// | [`LiePoissonVariational`](Method::LiePoissonVariational) | 2 | implicit, fixed step, on the coadjoint orbit, Poisson | Casimirs only (energy bounded) |
///
/// The implicit methods are Gauss–Legendre collocation with 1, 2 and 3 stages. They are
/// symplectic and keep every quadratic invariant (the Casimir `|Pi|^2` of a rigid body, the
/// energy of a free rigid body) to round-off, which is why they are the methods of choice for
/// Lie–Poisson systems.
///
/// Of the adaptive methods, `Dop853` needs far fewer evaluations than `Dopri5` at tight
/// tolerances (its error falls like `h^8`); `Dopri5` can be cheaper at loose ones.
///
/// `Rkmk4` steps by the coadjoint action of the declared algebra, so it keeps *every* Casimir to
/// round-off (the quartic `tr M^4` of so(5), the cubic one of sl(3), `Pi·Gamma` of the heavy
/// top), which no Runge–Kutta method does beyond quadratic ones; it needs a system declared with
/// `#[euler_poincare]` ([`Method::steps_on_coadjoint_orbit`]). A system that carries its group
/// element (`group = [..]`) and whose Lagrangian may depend on it is stepped on `R^m × G`
/// instead: RK4 in the momenta and advected quantities, and g by right multiplication with an
/// exact exponential, so g stays on the group to round-off (see docs/ARCHITECTURE.md, "Group
/// dependence").
///
/// ```
/// use ep_core::prelude::*;
/// // The heavy top on so(3) ⋉ R^3: Gamma is advected, |Gamma|^2 and Pi·Gamma are Casimirs.
/// #[euler_poincare(
///     algebra = so3,
///     velocity = [w1, w2, w3],
///     momentum = [p1, p2, p3],
///     advected(gamma = [g1, g2, g3], rep = vector),
///     lagrangian = 0.5 * (w1 * w1 + 1.5 * w2 * w2 + 2.5 * w3 * w3) - mg * (0.1 * g1 + 0.9 * g3),
/// )]
/// struct Top { mg: f64 }
/// let x0 = SVector::<f64, 6>::from([0.4, -0.3, 2.0, 0.1, 0.2, 0.97]);
/// let casimirs = |x: &SVector<f64, 6>| {
///     (x.fixed_rows::<3>(3).norm_squared(), x.fixed_rows::<3>(0).dot(&x.fixed_rows::<3>(3)))
/// };
/// let traj = Simulation::new(&Top { mg: 1.0 }, x0).method(Method::Rkmk4).dt(0.1).t_end(50.0).run()?;
/// let ((n0, s0), (n1, s1)) = (casimirs(&x0), casimirs(traj.last()));
/// assert!((n1 - n0).abs() < 1e-13 && (s1 - s0).abs() < 1e-13);
/// // A field that does not describe its algebra is refused, before any step.
/// let osc = ep_core::FnField::new(|_t, x: &SVector<f64, 2>| SVector::<f64, 2>::new(x[1], -x[0]));
/// let err = Simulation::new(&osc, SVector::<f64, 2>::new(1.0, 0.0))
///     .method(Method::Rkmk4).dt(0.1).t_end(1.0).run().unwrap_err();
/// assert!(err.to_string().contains("#[euler_poincare]"));
/// # Ok::<(), ep_core::Error>(())
/// ```
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Method {
    /// Classical fourth-order Runge–Kutta, fixed step. Explicit: it keeps no quadratic first
    /// integral exactly, so a group element in the state (`group = [..]`) drifts off the group
    /// (`g g^T != 1`) with the truncation error; the Gauss methods keep it there to round-off.
    Rk4,
    /// Dormand–Prince 5(4), adaptive step with a PI controller (Hairer's DOPRI5). Explicit, like
    /// `Rk4`: a group element in the state drifts off the group within the tolerance.
    Dopri5,
    /// Dormand–Prince 8(5,3), adaptive step with Hairer's DOP853 controller and its combined
    /// 5th/3rd-order error estimate; 12 evaluations per accepted step.
    Dop853,
    /// Implicit midpoint rule (1-stage Gauss–Legendre), order 2.
    ImplicitMidpoint,
    /// 2-stage Gauss–Legendre collocation, order 4.
    Gauss4,
    /// 3-stage Gauss–Legendre collocation, order 6.
    Gauss6,
    /// Runge–Kutta–Munthe-Kaas of order 4 on the coadjoint orbit, fixed step: explicit, four
    /// evaluations of the generating algebra element and four exponentials of the coadjoint
    /// action per step. **Pinned** (command-line name `rkmk4`).
    Rkmk4,
    /// The discrete Euler–Poincaré (Lie–Poisson variational) integrator with the exponential
    /// retraction, order 2, implicit (simplified Newton on the generated Jacobian), symmetric:
    /// a Poisson map on the coadjoint orbit, so every Casimir is kept to round-off and the
    /// energy error stays bounded over long runs. For systems on `g*` without advected
    /// quantities (command-line name `lie-poisson-variational`).
    LiePoissonVariational,
}

impl Method {
    /// Every method, in a stable order (the order of [`Method::name`] in error messages).
    pub const ALL: [Method; 8] = [
        Method::Rk4,
        Method::Dopri5,
        Method::Dop853,
        Method::ImplicitMidpoint,
        Method::Gauss4,
        Method::Gauss6,
        Method::Rkmk4,
        Method::LiePoissonVariational,
    ];

    /// The method's name as the command line spells it: `"rk4"`, `"dopri5"`, `"dop853"`,
    /// `"implicit-midpoint"`, `"gauss4"`, `"gauss6"`, `"rkmk4"`, `"lie-poisson-variational"`.
    pub const fn name(self) -> &'static str {
        match self {
            Method::Rk4 => "rk4",
            Method::Dopri5 => "dopri5",
            Method::Dop853 => "dop853",
            Method::ImplicitMidpoint => "implicit-midpoint",
            Method::Gauss4 => "gauss4",
            Method::Gauss6 => "gauss6",
            Method::Rkmk4 => "rkmk4",
            Method::LiePoissonVariational => "lie-poisson-variational",
        }
    }

    /// The classical order of accuracy (for the adaptive methods the order of the propagated
    /// solution: 5 for `Dopri5`, 8 for `Dop853`).
    pub const fn order(self) -> u32 {
        match self {
            Method::Rk4 => 4,
            Method::Dopri5 => 5,
            Method::Dop853 => 8,
            Method::ImplicitMidpoint => 2,
            Method::Gauss4 => 4,
            Method::Gauss6 => 6,
            Method::Rkmk4 => 4,
            Method::LiePoissonVariational => 2,
        }
    }

    /// Whether each step solves the implicit stage equations by Newton's method.
    pub const fn is_implicit(self) -> bool {
        matches!(
            self,
            Method::ImplicitMidpoint
                | Method::Gauss4
                | Method::Gauss6
                | Method::LiePoissonVariational
        )
    }

    /// Whether the step size is chosen automatically from `rtol`/`atol`.
    pub const fn is_adaptive(self) -> bool {
        matches!(self, Method::Dopri5 | Method::Dop853)
    }

    /// Whether the method keeps every quadratic invariant exactly (up to round-off): the
    /// Gauss–Legendre methods. The coadjoint-orbit methods keep the Casimirs, quadratic or not,
    /// but not a quadratic energy.
    pub const fn preserves_quadratic_invariants(self) -> bool {
        matches!(
            self,
            Method::ImplicitMidpoint | Method::Gauss4 | Method::Gauss6
        )
    }

    /// Whether the method steps by the coadjoint action of the system's algebra (keeping every
    /// Casimir to round-off). Such a method needs a system declared with `#[euler_poincare]`
    /// with a regular Lagrangian; on any other field it is an [`Error::InvalidSetting`].
    pub const fn steps_on_coadjoint_orbit(self) -> bool {
        matches!(self, Method::Rkmk4 | Method::LiePoissonVariational)
    }

    /// Whether the method integrates systems with advected quantities (the heavy top): all but
    /// [`LiePoissonVariational`](Method::LiePoissonVariational), whose discrete variational
    /// principle needs a Lagrangian of the velocity alone.
    pub const fn handles_advected_quantities(self) -> bool {
        !matches!(self, Method::LiePoissonVariational)
    }

    /// The valid names, comma separated, for error messages.
    fn valid_names() -> String {
        Method::ALL
            .iter()
            .map(|m| m.name())
            .collect::<Vec<_>>()
            .join(", ")
    }
}

impl fmt::Display for Method {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

impl FromStr for Method {
    type Err = Error;

    /// Parse a name as printed by [`Method::name`] (ASCII case-insensitive; `_` is accepted for
    /// `-`, and `midpoint` for `implicit-midpoint`).
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        let wanted = s.trim().to_ascii_lowercase().replace('_', "-");
        if wanted == "midpoint" {
            return Ok(Method::ImplicitMidpoint);
        }
        Method::ALL
            .iter()
            .copied()
            .find(|m| m.name() == wanted)
            .ok_or_else(|| {
                Error::invalid(
                    "method",
                    format!("{s:?}"),
                    format!("unknown method; valid: {}", Method::valid_names()),
                )
            })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_round_trip() {
        for m in Method::ALL {
            assert_eq!(m.name().parse::<Method>(), Ok(m));
            assert_eq!(m.to_string(), m.name());
        }
        assert_eq!(
            "Implicit_Midpoint".parse::<Method>(),
            Ok(Method::ImplicitMidpoint)
        );
        assert_eq!(" DOP853 ".parse::<Method>(), Ok(Method::Dop853));
    }

    #[test]
    fn unknown_name_lists_the_valid_ones() {
        let err = "euler".parse::<Method>().unwrap_err();
        let msg = err.to_string();
        for m in Method::ALL {
            assert!(msg.contains(m.name()), "{msg}");
        }
        assert!(matches!(err, Error::InvalidSetting { name: "method", .. }));
    }

    #[test]
    fn classification() {
        assert_eq!(Method::ALL.map(Method::order), [4, 5, 8, 2, 4, 6, 4, 2]);
        assert!(Method::LiePoissonVariational.is_implicit());
        assert!(!Method::LiePoissonVariational.preserves_quadratic_invariants());
        assert!(!Method::LiePoissonVariational.handles_advected_quantities());
        assert!(Method::Rkmk4.handles_advected_quantities());
        assert!(Method::Rkmk4.steps_on_coadjoint_orbit());
        assert!(!Method::Rkmk4.is_implicit() && !Method::Rkmk4.is_adaptive());
        assert_eq!("rkmk4".parse::<Method>(), Ok(Method::Rkmk4));
        assert!(Method::Gauss6.is_implicit() && !Method::Gauss6.is_adaptive());
        assert!(Method::Dopri5.is_adaptive() && !Method::Dopri5.is_implicit());
        assert!(Method::Dop853.is_adaptive() && !Method::Dop853.is_implicit());
        assert!(!Method::Dop853.preserves_quadratic_invariants());
        assert!(!Method::Rk4.is_implicit() && !Method::Rk4.is_adaptive());
    }
}
