//! Linear stability of equilibria of the reduced equations (relative equilibria of the full
//! system, such as steady rotations and sleeping tops) from the exact Jacobian.
//!
//! The spectrum of the linearization `J = d rhs / d x` at an equilibrium comes from nalgebra's
//! real Schur decomposition (Francis double-shift QR). An equilibrium is **spectrally stable**
//! when no eigenvalue has a positive real part; for Hamiltonian (Lie–Poisson) systems that is
//! the best linear analysis can say, since eigenvalues come in pairs `±λ` (and `±λ̄`) and
//! Casimir directions add zeros: a stable spectrum lies *on* the imaginary axis.
//!
//! - [`linearization_eigenvalues`] and [`spectrum`]: the eigenvalues at a state, with the
//!   Jacobian's norm the real parts are judged against;
//! - [`loss_of_stability`] (a coordinate of the state swept, e.g. a spin rate) and
//!   [`loss_of_stability_in_parameter`] (a field of the system swept by name, through
//!   [`EulerPoincare::set_parameter`]): the critical value where stability is lost, by
//!   bisection over a bracket.
//!
//! Real parts below [`NEUTRAL_TOLERANCE`]` * |J|_F` count as zero. That threshold sits 60 times
//! above the round-off splitting of a defective double eigenvalue (what a Krein collision and a
//! Casimir zero generically are) and shifts a critical parameter by about `1e-12 (|J| / c)^2`
//! relative; why, and when to pass a larger one to [`loss_of_stability_jacobian`], is in
//! docs/derivations.md, "Stability: the threshold between zero and positive real parts".
//! nalgebra's QR iteration has no exceptional shifts and cycles on some exactly structured
//! Jacobians; the eigenvalues are then recomputed after an orthogonal similarity, and
//! [`Error::NoConvergence`] is returned only if that fails too. How accurately growth rates and
//! critical spins come out: docs/measurements.md, "Stability".

use crate::{Error, EulerPoincare, LiePoisson};
use nalgebra::{Complex, DMatrix, SMatrix, SVector};

/// Real parts at most `NEUTRAL_TOLERANCE * |J|_F` count as zero: 60 times above the splitting
/// `sqrt(eps) |J|` of a defective double eigenvalue, far below any physical growth rate.
pub const NEUTRAL_TOLERANCE: f64 = 1e-6;

/// A state is accepted as an equilibrium when `|f(x)|_inf <= EQUILIBRIUM_TOLERANCE * |J|_F
/// |x|_inf`, i.e. when the residual is negligible against the size the right-hand side has
/// near `x` (an equilibrium computed by a root finder typically has `1e-14`..`1e-12`).
pub const EQUILIBRIUM_TOLERANCE: f64 = 1e-9;

/// Total QR sweeps allowed per Schur attempt, per dimension. Double-shift QR needs two to four
/// per eigenvalue when it converges; nalgebra's default is unbounded, and on some structured
/// matrices it cycles forever (see [`schur_eigenvalues`]).
const SCHUR_SWEEPS_PER_DIMENSION: usize = 100;

/// Householder similarities tried after a failed plain attempt.
const SCHUR_RETRIES: usize = 3;

/// The eigenvalues of a linearization, with the scale its real parts are judged against.
#[derive(Debug, Clone, PartialEq)]
pub struct Spectrum {
    /// Eigenvalues sorted by decreasing real part, then decreasing imaginary part (a
    /// deterministic order for equal input).
    pub eigenvalues: Vec<Complex<f64>>,
    /// The Frobenius norm of the Jacobian.
    pub jacobian_norm: f64,
}

impl Spectrum {
    /// The spectrum of a Jacobian. Errors if an entry is not finite or Schur fails to converge.
    pub fn of_jacobian<const N: usize>(jacobian: &SMatrix<f64, N, N>) -> Result<Spectrum, Error> {
        if !jacobian.iter().all(|v| v.is_finite()) {
            return Err(Error::invalid(
                "jacobian",
                "a non-finite matrix",
                "every entry must be finite",
            ));
        }
        let dynamic = DMatrix::from_column_slice(N, N, jacobian.as_slice());
        let mut eigenvalues = schur_eigenvalues(dynamic).ok_or(Error::NoConvergence {
            what: "Schur decomposition of the Jacobian",
        })?;
        eigenvalues.sort_by(|a, b| b.re.total_cmp(&a.re).then(b.im.total_cmp(&a.im)));
        Ok(Spectrum {
            eigenvalues,
            jacobian_norm: jacobian.norm(),
        })
    }

    /// The largest real part (`-inf` for an empty spectrum).
    pub fn largest_real_part(&self) -> f64 {
        self.eigenvalues
            .iter()
            .map(|z| z.re)
            .fold(f64::NEG_INFINITY, f64::max)
    }

    /// Whether every real part is at most `tolerance * |J|_F`.
    pub fn is_stable_within(&self, tolerance: f64) -> bool {
        self.largest_real_part() <= tolerance * self.jacobian_norm
    }

    /// Spectral stability with the default [`NEUTRAL_TOLERANCE`].
    pub fn is_spectrally_stable(&self) -> bool {
        self.is_stable_within(NEUTRAL_TOLERANCE)
    }
}

/// The eigenvalues of `m` by nalgebra's real Schur decomposition.
///
/// nalgebra's Francis double-shift QR has no exceptional shifts, and it cycles without
/// deflating on some exactly structured matrices met here: the sleeping top's Jacobian at
/// `omega = 0.01` (zero rows, entries `±1` and `±omega/2` in a symmetric pattern) is one, and a
/// sweep over 10^4 rigid-body and sleeping-top Jacobians hit about 1%. An orthogonal similarity
/// `H m H` (`H` a Householder reflection with a fixed generic vector) leaves the eigenvalues
/// unchanged, costs only round-off of order `eps |m|`, and destroys that structure; no failure
/// remained in the same sweep. So: plain Schur first (exact structure kept where it works), then
/// up to [`SCHUR_RETRIES`] different reflections, each attempt capped.
fn schur_eigenvalues(m: DMatrix<f64>) -> Option<Vec<Complex<f64>>> {
    let n = m.nrows();
    let cap = SCHUR_SWEEPS_PER_DIMENSION * n.max(1);
    let attempt = |a: DMatrix<f64>| {
        nalgebra::Schur::try_new(a, f64::EPSILON, cap)
            .map(|s| s.complex_eigenvalues().iter().copied().collect())
    };
    if let Some(e) = attempt(m.clone()) {
        return Some(e);
    }
    for k in 1..=SCHUR_RETRIES {
        let v = DMatrix::from_fn(n, 1, |i, _| {
            1.0 + (0.7 * (k * (i + 1)) as f64 + k as f64).sin()
        });
        let v = &v / v.norm();
        let h = DMatrix::identity(n, n) - &v * v.transpose() * 2.0;
        if let Some(e) = attempt(&h * &m * &h) {
            return Some(e);
        }
    }
    None
}

/// Check that `x_eq` is an equilibrium of `sys` (see [`EQUILIBRIUM_TOLERANCE`]) and return the
/// Jacobian there.
pub fn equilibrium_jacobian<S, const N: usize>(
    sys: &S,
    x_eq: &SVector<f64, N>,
) -> Result<SMatrix<f64, N, N>, Error>
where
    S: LiePoisson<N> + ?Sized,
{
    if !x_eq.iter().all(|v| v.is_finite()) {
        return Err(Error::invalid(
            "x_eq",
            "a non-finite state",
            "the equilibrium must be finite",
        ));
    }
    let f = sys.rhs(x_eq);
    let j = sys.jacobian(x_eq);
    let residual = f.amax();
    let tolerance = EQUILIBRIUM_TOLERANCE * j.norm() * x_eq.amax();
    // (`amax` skips NaN, hence the explicit finiteness check.)
    if !f.iter().all(|v| v.is_finite()) || residual > tolerance {
        return Err(Error::NotAnEquilibrium {
            residual,
            tolerance,
        });
    }
    Ok(j)
}

/// The spectrum of the linearization of `sys` at the equilibrium `x_eq`.
pub fn spectrum<S, const N: usize>(sys: &S, x_eq: &SVector<f64, N>) -> Result<Spectrum, Error>
where
    S: LiePoisson<N> + ?Sized,
{
    Spectrum::of_jacobian(&equilibrium_jacobian(sys, x_eq)?)
}

/// The eigenvalues of the linearization at `x_eq`, sorted as in [`Spectrum::eigenvalues`].
/// Errors if `x_eq` is not an equilibrium or not finite.
///
/// ```
/// use ep_core::prelude::*;
/// use ep_core::stability::linearization_eigenvalues;
/// # struct Body;
/// # impl LiePoisson<3> for Body {
/// #     fn rhs(&self, x: &SVector<f64, 3>) -> SVector<f64, 3> { x.cross(&self.w(x)) }
/// #     fn jacobian(&self, x: &SVector<f64, 3>) -> SMatrix<f64, 3, 3> {
/// #         let h = |a: &SVector<f64, 3>| SMatrix::<f64, 3, 3>::new(0.0, -a[2], a[1], a[2], 0.0, -a[0], -a[1], a[0], 0.0);
/// #         -h(&self.w(x)) + h(x) * SMatrix::<f64, 3, 3>::from_diagonal(&SVector::<f64, 3>::new(1.0, 0.5, 1.0 / 3.0))
/// #     }
/// #     fn energy(&self, x: &SVector<f64, 3>) -> f64 { 0.5 * x.dot(&self.w(x)) }
/// #     fn conserved(&self, x: &SVector<f64, 3>) -> Vec<f64> { vec![x.norm_squared()] }
/// #     fn conserved_names(&self) -> &'static [&'static str] { &["casimir"] }
/// #     fn velocity(&self, x: &SVector<f64, 3>) -> Vec<f64> { self.w(x).iter().copied().collect() }
/// #     fn equations_latex(&self) -> &'static str { "" }
/// # }
/// # impl Body { fn w(&self, x: &SVector<f64, 3>) -> SVector<f64, 3> { SVector::<f64, 3>::new(x[0], x[1] / 2.0, x[2] / 3.0) } }
/// // Free rigid body with I = (1, 2, 3) spinning about the middle axis at Omega2 = 1:
/// // the unstable eigenvalue is sqrt((I2 - I1)(I3 - I2) / (I1 I3)) = sqrt(1/3).
/// let eig = linearization_eigenvalues(&Body, &SVector::<f64, 3>::new(0.0, 2.0, 0.0)).unwrap();
/// assert!((eig[0].re - (1.0f64 / 3.0).sqrt()).abs() < 1e-14);
/// ```
pub fn linearization_eigenvalues<S, const N: usize>(
    sys: &S,
    x_eq: &SVector<f64, N>,
) -> Result<Vec<Complex<f64>>, Error>
where
    S: LiePoisson<N> + ?Sized,
{
    Ok(spectrum(sys, x_eq)?.eigenvalues)
}

/// The largest real part of the linearization's spectrum at `x_eq`.
pub fn largest_real_part<S, const N: usize>(sys: &S, x_eq: &SVector<f64, N>) -> Result<f64, Error>
where
    S: LiePoisson<N> + ?Sized,
{
    Ok(spectrum(sys, x_eq)?.largest_real_part())
}

/// Where a one-parameter family changes stability, as found by [`loss_of_stability`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Transition {
    /// The critical parameter: the midpoint of the final bracket.
    pub critical: f64,
    /// The end of the final bracket at which the family is spectrally stable.
    pub stable_side: f64,
    /// The end at which it is unstable.
    pub unstable_side: f64,
    /// Bisection steps taken.
    pub iterations: usize,
}

/// Find the parameter at which a family of equilibria loses (or gains) spectral stability, by
/// bisection on "largest real part above [`NEUTRAL_TOLERANCE`]` * |J|`" over `[from, to]`.
///
/// `family(p)` returns the system and its equilibrium at parameter `p`; every equilibrium is
/// checked. Exactly one end must be unstable (else [`Error::NoStabilityChange`]); the result's
/// bracket has relative width at most `rtol` (or is as narrow as doubles allow). Bisection only
/// needs the sign change, so it converges even though the growth rate rises like
/// `sqrt(p - p_c)` past a Krein collision. If stability changes more than once in the
/// interval, one of the changes is returned.
pub fn loss_of_stability<S, F, const N: usize>(
    mut family: F,
    from: f64,
    to: f64,
    rtol: f64,
) -> Result<Transition, Error>
where
    S: LiePoisson<N>,
    F: FnMut(f64) -> (S, SVector<f64, N>),
{
    loss_of_stability_jacobian(
        |p| {
            let (sys, x) = family(p);
            equilibrium_jacobian(&sys, &x)
        },
        from,
        to,
        rtol,
        NEUTRAL_TOLERANCE,
    )
}

/// [`loss_of_stability`] for a system with metadata, with one of its parameters (a field of the
/// struct, as named in [`EulerPoincare::parameters`]) varied over `[from, to]`: at each value
/// `p`, a copy of `base` with `name = p` (through [`EulerPoincare::set_parameter`]) and its
/// equilibrium `equilibrium(&system)` are analysed. The other fields keep `base`'s values.
///
/// This is the family a command line or a parameter study has, where the swept quantity is a
/// physical constant rather than a state coordinate. An unknown `name` is
/// [`Error::UnknownParameter`]; a state that is not an equilibrium is
/// [`Error::NotAnEquilibrium`].
///
/// ```
/// use ep_core::prelude::*;
/// use ep_core::stability::loss_of_stability_in_parameter;
/// #[euler_poincare(
///     algebra = so3,
///     velocity = [w1, w2, w3],
///     momentum = [p1, p2, p3],
///     lagrangian = 0.5 * (i1 * w1 * w1 + i2 * w2 * w2 + i3 * w3 * w3),
/// )]
/// #[derive(Clone)]
/// struct Body { i1: f64, i2: f64, i3: f64 }
/// // Spin about axis 2 is stable while I2 < I1 = 1 (least inertia) and unstable for
/// // 1 < I2 < 3 (middle axis): the family loses stability at I2 = I1.
/// let base = Body { i1: 1.0, i2: 0.5, i3: 3.0 };
/// let t = loss_of_stability_in_parameter(
///     &base, "i2", |b: &Body| SVector::<f64, 3>::new(0.0, b.i2 * 2.0, 0.0), 0.4, 2.0, 1e-12,
/// )?;
/// assert!((t.critical - 1.0).abs() < 1e-9);
/// # Ok::<(), ep_core::Error>(())
/// ```
pub fn loss_of_stability_in_parameter<S, E, const N: usize>(
    base: &S,
    name: &str,
    mut equilibrium: E,
    from: f64,
    to: f64,
    rtol: f64,
) -> Result<Transition, Error>
where
    S: EulerPoincare<N> + Clone,
    E: FnMut(&S) -> SVector<f64, N>,
{
    loss_of_stability_jacobian(
        |p| {
            let mut sys = base.clone();
            sys.set_parameter(name, p)?;
            let x = equilibrium(&sys);
            equilibrium_jacobian(&sys, &x)
        },
        from,
        to,
        rtol,
        NEUTRAL_TOLERANCE,
    )
}

/// [`loss_of_stability`] for a family given directly by its Jacobian at the equilibrium, with
/// an explicit neutral tolerance (relative to `|J|_F`).
pub fn loss_of_stability_jacobian<F, const N: usize>(
    mut jacobian: F,
    from: f64,
    to: f64,
    rtol: f64,
    neutral_tolerance: f64,
) -> Result<Transition, Error>
where
    F: FnMut(f64) -> Result<SMatrix<f64, N, N>, Error>,
{
    if !from.is_finite() || !to.is_finite() || from == to {
        return Err(Error::invalid(
            "interval",
            format!("[{from}, {to}]"),
            "ends must be finite and distinct",
        ));
    }
    if !(rtol.is_finite() && rtol > 0.0) {
        return Err(Error::invalid("rtol", rtol, "must be finite and > 0"));
    }
    if !(neutral_tolerance.is_finite() && neutral_tolerance >= 0.0) {
        return Err(Error::invalid(
            "neutral_tolerance",
            neutral_tolerance,
            "must be finite and >= 0",
        ));
    }
    let mut unstable_at = |p: f64| -> Result<(bool, f64), Error> {
        let s = Spectrum::of_jacobian(&jacobian(p)?)?;
        Ok((
            !s.is_stable_within(neutral_tolerance),
            s.largest_real_part(),
        ))
    };
    let (u_from, re_from) = unstable_at(from)?;
    let (u_to, re_to) = unstable_at(to)?;
    if u_from == u_to {
        return Err(Error::NoStabilityChange {
            from,
            to,
            unstable: u_from,
            re_from,
            re_to,
            samples: 2,
        });
    }
    // Invariant: `stable` is spectrally stable, `unstable` is not.
    let (mut stable, mut unstable) = if u_from { (to, from) } else { (from, to) };
    let mut iterations = 0;
    loop {
        let width = (stable - unstable).abs();
        let mid = 0.5 * (stable + unstable);
        if width <= rtol * stable.abs().max(unstable.abs()) || mid == stable || mid == unstable {
            break;
        }
        iterations += 1;
        if unstable_at(mid)?.0 {
            unstable = mid;
        } else {
            stable = mid;
        }
    }
    Ok(Transition {
        critical: 0.5 * (stable + unstable),
        stable_side: stable,
        unstable_side: unstable,
        iterations,
    })
}
