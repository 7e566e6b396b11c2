//! Lifting a reduced trajectory to a group: the [`Scheme`]s, the [`Reconstruction`] builder and
//! its generic solvers for SO(3), SE(3), the Poincaré group and any matrix group, and the
//! space-frame quantities of a rigid body. See the [parent module](super) for which scheme to
//! use with which integrator.

use crate::groups::{self, se3, so3};
use crate::{Error, Method, Trajectory, VectorField};
use nalgebra::{Matrix3, Matrix4, Matrix5, SMatrix, SVector, Vector3};

/// How each interval's group increment is computed; see the [module docs](super).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Scheme {
    /// `cay(h xi(midpoint))`: second order; exact space-frame invariants with implicit midpoint.
    CayleyMidpoint,
    /// `exp(h xi(midpoint))`: second order.
    ExponentialMidpoint,
    /// Fourth-order Magnus method on a cubic Hermite interpolant of the reduced states.
    Magnus4,
}

impl Scheme {
    /// The recommended scheme for a reduced run made with `method`: [`Scheme::CayleyMidpoint`]
    /// for [`Method::ImplicitMidpoint`] (exact `R Pi`, `R Gamma`), [`Scheme::Magnus4`] for
    /// every higher-order method.
    pub fn for_method(method: Method) -> Scheme {
        if method == Method::ImplicitMidpoint {
            Scheme::CayleyMidpoint
        } else {
            Scheme::Magnus4
        }
    }
}

/// A reduced trajectory together with the field that produced it, ready to be lifted to a
/// group. The field is needed only by [`Scheme::Magnus4`] (for the Hermite interpolant).
///
/// ```
/// use ep_core::prelude::*;
/// use ep_core::nalgebra::{Matrix3, Vector3};
/// use ep_core::reconstruction::{orthogonality_error, Reconstruction, Scheme};
/// use ep_core::FnField;
/// // A body spinning about its third axis at unit rate: R(t) = exp(t hat(e3)).
/// let spin = FnField::new(|_t, _x: &SVector<f64, 1>| SVector::<f64, 1>::zeros());
/// let times: Vec<f64> = (0..=100).map(|i| 0.01 * i as f64).collect();
/// let states = vec![SVector::<f64, 1>::zeros(); times.len()];
/// let r = Reconstruction::from_samples(&spin, &times, &states, Scheme::Magnus4)
///     .so3(|_x| Vector3::z(), &Matrix3::identity())
///     .unwrap();
/// let exact = ep_core::groups::so3::exp(&Vector3::new(0.0, 0.0, 1.0));
/// assert!((r[100] - exact).norm() < 1e-13);
/// assert!(orthogonality_error(&r[100]) < 1e-14);
/// ```
pub struct Reconstruction<'a, F: ?Sized, const N: usize> {
    /// Read by the metadata lifts (`from_metadata.rs`) too.
    pub(super) field: &'a F,
    times: &'a [f64],
    states: &'a [SVector<f64, N>],
    scheme: Scheme,
}

impl<'a, F, const N: usize> Reconstruction<'a, F, N>
where
    F: VectorField<N> + ?Sized,
{
    /// Lift a [`Trajectory`] produced from `field`.
    pub fn new(field: &'a F, trajectory: &'a Trajectory<N>, scheme: Scheme) -> Self {
        Self::from_samples(field, trajectory.times(), trajectory.states(), scheme)
    }

    /// Lift recorded samples `(times[n], states[n])`; the times must increase strictly
    /// (checked when a reconstruction runs).
    pub fn from_samples(
        field: &'a F,
        times: &'a [f64],
        states: &'a [SVector<f64, N>],
        scheme: Scheme,
    ) -> Self {
        Reconstruction {
            field,
            times,
            states,
            scheme,
        }
    }

    /// The attitude `R(t_n)` in SO(3) for `dR/dt = R hat(omega(x))`, one per sample, starting
    /// from `r0`.
    pub fn so3<W>(&self, omega: W, r0: &Matrix3<f64>) -> Result<Vec<Matrix3<f64>>, Error>
    where
        W: Fn(&SVector<f64, N>) -> Vector3<f64>,
    {
        self.run(
            |x| so3::hat(&omega(x)),
            |a| Some(so3::exp(&so3::vee(a))),
            |a| Some(so3::cayley(&so3::vee(a))),
            r0,
        )
    }

    /// The rigid motion `g(t_n) = [[R, x], [0, 1]]` in SE(3) for `dg/dt = g xi(x)` with
    /// `xi = (Omega, v)` in docs/ARCHITECTURE.md's se3 order, starting from `g0`.
    pub fn se3<W>(&self, xi: W, g0: &Matrix4<f64>) -> Result<Vec<Matrix4<f64>>, Error>
    where
        W: Fn(&SVector<f64, N>) -> SVector<f64, 6>,
    {
        let hat6 = |x: &SVector<f64, N>| {
            let (w, v) = split6(&xi(x));
            se3::hat(&w, &v)
        };
        self.run(
            hat6,
            |a| {
                let (w, v) = split6(&se3::vee(a));
                Some(se3::exp(&w, &v))
            },
            |a| {
                let (w, v) = split6(&se3::vee(a));
                Some(se3::cayley(&w, &v))
            },
            g0,
        )
    }

    /// The Poincaré element `g(t_n) = [[Lambda, z], [0, 1]]` for `dg/dt = g xi(x)` with `xi` in
    /// the order `J_1..J_3, K_1..K_3, P_0..P_3`, starting from `g0`.
    pub fn poincare<W>(&self, xi: W, g0: &Matrix5<f64>) -> Result<Vec<Matrix5<f64>>, Error>
    where
        W: Fn(&SVector<f64, N>) -> SVector<f64, 10>,
    {
        self.run(
            |x| groups::poincare::hat(&xi(x)),
            groups::expm,
            groups::cayley,
            g0,
        )
    }

    /// The general case: the algebra given by `K` basis matrices of size `D`, `xi(x)` its
    /// coordinates, the general matrix exponential and Cayley transform.
    pub fn matrix<W, const K: usize, const D: usize>(
        &self,
        basis: &[SMatrix<f64, D, D>; K],
        xi: W,
        g0: &SMatrix<f64, D, D>,
    ) -> Result<Vec<SMatrix<f64, D, D>>, Error>
    where
        W: Fn(&SVector<f64, N>) -> SVector<f64, K>,
    {
        self.run(
            |x| groups::combine(basis, &xi(x)),
            groups::expm,
            groups::cayley,
            g0,
        )
    }

    /// The common loop, with algebra elements as `D x D` matrices.
    fn run<X, E, C, const D: usize>(
        &self,
        xi: X,
        exp: E,
        cay: C,
        g0: &SMatrix<f64, D, D>,
    ) -> Result<Vec<SMatrix<f64, D, D>>, Error>
    where
        X: Fn(&SVector<f64, N>) -> SMatrix<f64, D, D>,
        E: Fn(&SMatrix<f64, D, D>) -> Option<SMatrix<f64, D, D>>,
        C: Fn(&SMatrix<f64, D, D>) -> Option<SMatrix<f64, D, D>>,
    {
        self.validate(g0)?;
        let (times, states) = (self.times, self.states);
        let finite = |m: &SMatrix<f64, D, D>| m.iter().all(|v| v.is_finite());
        let mut out = Vec::with_capacity(times.len());
        out.push(*g0);
        let mut g = *g0;
        // Magnus4 needs f at both ends of each interval; keep the right end for the next one.
        let mut f_left = match self.scheme {
            Scheme::Magnus4 => Some(self.field.derivative(times[0], &states[0])),
            _ => None,
        };
        for n in 0..times.len() - 1 {
            let (t0, t1) = (times[n], times[n + 1]);
            let h = t1 - t0;
            let (x0, x1) = (&states[n], &states[n + 1]);
            let non_finite = Error::NonFiniteState { t: t0, step: n + 1 };
            let q = match self.scheme {
                Scheme::CayleyMidpoint | Scheme::ExponentialMidpoint => {
                    let a = xi(&((x0 + x1) * 0.5)) * h;
                    if !finite(&a) {
                        return Err(non_finite);
                    }
                    if self.scheme == Scheme::CayleyMidpoint {
                        cay(&a).ok_or(Error::Singular {
                            what: "Cayley transform I - h xi / 2",
                            t: t0,
                        })?
                    } else {
                        exp(&a).ok_or(non_finite.clone())?
                    }
                }
                Scheme::Magnus4 => {
                    let f0 = f_left.unwrap_or_else(|| self.field.derivative(t0, x0));
                    let f1 = self.field.derivative(t1, x1);
                    f_left = Some(f1);
                    let [xa, xb] = GAUSS.map(|c| hermite(c, h, x0, &f0, x1, &f1));
                    let (a1, a2) = (xi(&xa), xi(&xb));
                    let omega =
                        (a1 + a2) * (0.5 * h) + groups::commutator(&a1, &a2) * (SQRT3_12 * h * h);
                    if !finite(&omega) {
                        return Err(non_finite);
                    }
                    exp(&omega).ok_or(non_finite.clone())?
                }
            };
            g *= q;
            if !finite(&g) {
                return Err(non_finite);
            }
            out.push(g);
        }
        Ok(out)
    }

    fn validate<const D: usize>(&self, g0: &SMatrix<f64, D, D>) -> Result<(), Error> {
        let (times, states) = (self.times, self.states);
        if times.is_empty() || times.len() != states.len() {
            return Err(Error::invalid(
                "samples",
                format!("{} times, {} states", times.len(), states.len()),
                "need as many states as times, and at least one",
            ));
        }
        if let Some(w) = times
            .windows(2)
            .find(|w| !w[0].is_finite() || !w[1].is_finite() || w[1] <= w[0])
        {
            return Err(Error::invalid(
                "times",
                format!("{} then {}", w[0], w[1]),
                "sample times must be finite and strictly increasing",
            ));
        }
        if !g0.iter().all(|v| v.is_finite()) {
            return Err(Error::invalid(
                "g0",
                "a non-finite matrix",
                "the initial group element must be finite",
            ));
        }
        Ok(())
    }
}

/// The rotation and translation parts `(w, v)` of an se(3) coordinate vector.
fn split6(xi: &SVector<f64, 6>) -> (Vector3<f64>, Vector3<f64>) {
    (
        Vector3::new(xi[0], xi[1], xi[2]),
        Vector3::new(xi[3], xi[4], xi[5]),
    )
}

/// `sqrt(3) / 12`, the Magnus commutator coefficient.
const SQRT3_12: f64 = 0.144_337_567_297_406_43;

/// Gauss–Legendre nodes on [0, 1]: `1/2 ∓ sqrt(3)/6`.
const GAUSS: [f64; 2] = [0.211_324_865_405_187_13, 0.788_675_134_594_812_9];

/// The cubic Hermite interpolant at `t_n + c h` of `(x0, f0)` at `c = 0` and `(x1, f1)` at
/// `c = 1` (the standard basis `h00 = 2c^3 - 3c^2 + 1`, `h10 = c^3 - 2c^2 + c`,
/// `h01 = -2c^3 + 3c^2`, `h11 = c^3 - c^2`).
fn hermite<const N: usize>(
    c: f64,
    h: f64,
    x0: &SVector<f64, N>,
    f0: &SVector<f64, N>,
    x1: &SVector<f64, N>,
    f1: &SVector<f64, N>,
) -> SVector<f64, N> {
    let (c2, c3) = (c * c, c * c * c);
    x0 * (2.0 * c3 - 3.0 * c2 + 1.0)
        + f0 * ((c3 - 2.0 * c2 + c) * h)
        + x1 * (3.0 * c2 - 2.0 * c3)
        + f1 * ((c3 - c2) * h)
}

/// The spatial angular momentum `R Pi` (constant for the free rigid body).
pub fn spatial_angular_momentum(r: &Matrix3<f64>, pi: &Vector3<f64>) -> Vector3<f64> {
    r * pi
}

/// The vertical component `e3 . R Pi` of the spatial angular momentum (constant for the heavy
/// top, whose gravity torque is horizontal). Equal to `Pi . Gamma` when `R^T e3 = Gamma`.
pub fn vertical_angular_momentum(r: &Matrix3<f64>, pi: &Vector3<f64>) -> f64 {
    (r * pi)[2]
}

/// The spatial vertical `e3` seen in the body, `R^T e3`; for a consistent heavy-top
/// reconstruction this is the advected `Gamma`.
pub fn body_vertical(r: &Matrix3<f64>) -> Vector3<f64> {
    r.transpose() * Vector3::z()
}

/// `|R^T R - I|` (Frobenius norm), zero exactly on the orthogonal group.
pub fn orthogonality_error(r: &Matrix3<f64>) -> f64 {
    (r.transpose() * r - Matrix3::identity()).norm()
}
