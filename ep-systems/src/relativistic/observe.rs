//! Measuring spin precession: what a model must expose ([`SpinObservables`]), the angle of the
//! rest-frame spin relative to the momentum, exact instantaneous rates (by dual numbers along
//! the flow), and the least-squares measurement of the rates over a run.
//!
//! The relative angle about a unit axis `n` is
//! `theta = atan2(n . (v x s), v . s)` with `v` and `s` the parts orthogonal to `n` of the
//! momentum direction and of the rest-frame spin (the spin 4-vector boosted, without rotation,
//! to the rest frame of `u`). In a uniform `B` along `n` with the spin in the orbit plane this is
//! the angle the g-2 experiments measure, and BMT gives `d theta / dt = -(e/m) a |B|`.

use ep_core::nalgebra::{SMatrix, SVector, Vector3};
use ep_core::{Error, Method, Simulation, VectorField};

use super::real::{self, Real};
use super::tensor::{V4, rest_frame_spin};

/// What the precession measurement needs from a model, generic over the scalar so that exact
/// time derivatives come from dual numbers.
pub trait SpinObservables<const N: usize> {
    /// The index of the lab time `z^0` in the state (default 0).
    fn lab_time_index(&self) -> usize {
        0
    }
    /// The unit 4-velocity defining the momentum direction and the rest frame.
    fn four_velocity<T: Real>(&self, x: &[T; N]) -> V4<T>;
    /// The spin 4-vector, orthogonal to [`four_velocity`](Self::four_velocity).
    fn spin_vector<T: Real>(&self, x: &[T; N]) -> V4<T>;
}

/// `a - (a.n) n` for plain-number `n`.
fn project<T: Real>(a: &[T; 3], n: &Vector3<f64>) -> [T; 3] {
    let an = a[0].scale(n[0]) + a[1].scale(n[1]) + a[2].scale(n[2]);
    std::array::from_fn(|i| a[i] - an.scale(n[i]))
}

/// The angle from `a` to `b` about the unit axis `n` (both projected orthogonally to `n`).
fn angle_about<T: Real>(a: &[T; 3], b: &[T; 3], n: &Vector3<f64>) -> T {
    let (a, b) = (project(a, n), project(b, n));
    let cross = [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ];
    let sin = cross[0].scale(n[0]) + cross[1].scale(n[1]) + cross[2].scale(n[2]);
    let cos = a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
    sin.atan2(cos)
}

/// A unit vector orthogonal to `n`, the zero of the momentum angle.
fn reference_direction(n: &Vector3<f64>) -> Vector3<f64> {
    let trial = if n[0].abs() < 0.9 {
        Vector3::x()
    } else {
        Vector3::y()
    };
    (trial - n * n.dot(&trial)).normalize()
}

/// The angle of the rest-frame spin relative to the momentum direction, about `axis` (unit).
pub fn relative_angle<T: Real, S: SpinObservables<N> + ?Sized, const N: usize>(
    sys: &S,
    x: &[T; N],
    axis: &Vector3<f64>,
) -> T {
    let u = sys.four_velocity(x);
    let s = rest_frame_spin(&u, &sys.spin_vector(x));
    angle_about(&[u[1], u[2], u[3]], &s, axis)
}

/// The angle of the momentum direction about `axis`, from a fixed reference direction.
pub fn momentum_angle<T: Real, S: SpinObservables<N> + ?Sized, const N: usize>(
    sys: &S,
    x: &[T; N],
    axis: &Vector3<f64>,
) -> T {
    let u = sys.four_velocity(x);
    let r = reference_direction(axis);
    let r: [T; 3] = std::array::from_fn(|i| T::cst(r[i]));
    angle_about(&r, &[u[1], u[2], u[3]], axis)
}

/// Exact instantaneous rates with respect to lab time at a state.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Rates {
    /// `d theta / dt`, the precession of the rest-frame spin relative to the momentum about the
    /// axis (positive: counterclockwise seen from `+axis`).
    pub precession: f64,
    /// `d phi / dt`, the turning of the momentum direction about the axis.
    pub cyclotron: f64,
    /// `d z^0 / d tau`.
    pub lab_time_rate: f64,
}

/// The instantaneous rates at `x`: the model's derivative `f(x)` pushed through the angle
/// functions by forward-mode differentiation (exact to round-off).
pub fn instantaneous_rates<S, const N: usize>(
    sys: &S,
    x: &SVector<f64, N>,
    axis: &Vector3<f64>,
) -> Rates
where
    S: SpinObservables<N> + VectorField<N> + ?Sized,
{
    let v = sys.derivative(0.0, x);
    let dt = v[sys.lab_time_index()];
    let (_, dtheta) = real::directional(x, &v, |xd| relative_angle(sys, xd, axis));
    let (_, dphi) = real::directional(x, &v, |xd| momentum_angle(sys, xd, axis));
    Rates {
        precession: dtheta / dt,
        cyclotron: dphi / dt,
        lab_time_rate: dt,
    }
}

/// The 4-velocity, the spin 4-vector and their exact derivatives with respect to the proper
/// time `sqrt(-zdot^2) dtau` of the worldline, at a state.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ProperRates {
    /// The unit 4-velocity of the momentum, [`SpinObservables::four_velocity`].
    pub u: [f64; 4],
    /// The spin 4-vector.
    pub w: [f64; 4],
    /// `du / d(proper time)`.
    pub du: [f64; 4],
    /// `dW / d(proper time)`.
    pub dw: [f64; 4],
}

/// The [`ProperRates`] of a model at `x`; the worldline is the model's first four state
/// components after the lab time index (`z^0..z^3` from [`SpinObservables::lab_time_index`]).
pub fn proper_rates<S, const N: usize>(sys: &S, x: &SVector<f64, N>) -> ProperRates
where
    S: SpinObservables<N> + VectorField<N> + ?Sized,
{
    let f = sys.derivative(0.0, x);
    let k = sys.lab_time_index();
    let zdot: [f64; 4] = std::array::from_fn(|i| f[k + i]);
    let n = (zdot[0] * zdot[0] - zdot[1] * zdot[1] - zdot[2] * zdot[2] - zdot[3] * zdot[3]).sqrt();
    let a: [f64; N] = std::array::from_fn(|i| x[i]);
    ProperRates {
        u: sys.four_velocity(&a),
        w: sys.spin_vector(&a),
        du: std::array::from_fn(|i| real::directional(x, &f, |xd| sys.four_velocity(xd)[i]).1 / n),
        dw: std::array::from_fn(|i| real::directional(x, &f, |xd| sys.spin_vector(xd)[i]).1 / n),
    }
}

/// Add multiples of `2 pi` so that consecutive samples differ by less than `pi`.
pub fn unwrap(angles: &[f64]) -> Vec<f64> {
    let mut out = Vec::with_capacity(angles.len());
    let mut offset = 0.0;
    let mut prev: Option<f64> = None;
    for &a in angles {
        if let Some(p) = prev {
            let d = a + offset - p;
            offset -= (d / std::f64::consts::TAU).round() * std::f64::consts::TAU;
        }
        let v = a + offset;
        out.push(v);
        prev = Some(v);
    }
    out
}

/// The least-squares line `y = c + k t`: returns `(k, c, rms residual)`. Centered sums, so it
/// is accurate for large `t`.
pub fn fit_line(t: &[f64], y: &[f64]) -> (f64, f64, f64) {
    let n = t.len().min(y.len()) as f64;
    let tm = t.iter().sum::<f64>() / n;
    let ym = y.iter().sum::<f64>() / n;
    let (mut stt, mut sty) = (0.0, 0.0);
    for (ti, yi) in t.iter().zip(y) {
        stt += (ti - tm) * (ti - tm);
        sty += (ti - tm) * (yi - ym);
    }
    let k = sty / stt;
    let c = ym - k * tm;
    let rms = (t
        .iter()
        .zip(y)
        .map(|(ti, yi)| (yi - c - k * ti).powi(2))
        .sum::<f64>()
        / n)
        .sqrt();
    (k, c, rms)
}

/// The relative Newton tolerance [`RunPlan::new`] sets. At large `gamma` the lab components
/// of `u`, `W` and `S` are of order `gamma` and the Jacobians have entries of order
/// `e gamma^2 / m` (for BMT the term `(g - 2) u (u . F W)`), so the stage equations can only
/// be solved to about `1e-13` of the state; the default `4 eps` would report that round-off
/// floor as a failure to converge at `gamma = 100`. The measured rates do not change.
pub const PRECESSION_NEWTON_TOLERANCE: f64 = 1e-13;

/// How to run a precession measurement. Times are lab times `z^0`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RunPlan {
    /// The precession axis (normalized here), e.g. the direction of `B`.
    pub axis: Vector3<f64>,
    /// The lab time to cover.
    pub lab_duration: f64,
    /// The step in lab time.
    pub dt: f64,
    /// Keep every `k`-th step for the fit (consecutive samples must differ by less than `pi`
    /// in both angles).
    pub record_every: usize,
    /// The integrator.
    pub method: Method,
    /// Relative Newton tolerance of the implicit methods (see
    /// [`Simulation::newton_tolerance`]).
    pub newton_tolerance: f64,
}

impl RunPlan {
    /// Gauss6 with [`PRECESSION_NEWTON_TOLERANCE`].
    pub fn new(axis: Vector3<f64>, lab_duration: f64, dt: f64, record_every: usize) -> Self {
        RunPlan {
            axis,
            lab_duration,
            dt,
            record_every,
            method: Method::Gauss6,
            newton_tolerance: PRECESSION_NEWTON_TOLERANCE,
        }
    }
}

/// What a run measured, in the model's units (lab time `z^0`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PrecessionMeasurement {
    /// The fitted `d theta / dt`.
    pub omega_a: f64,
    /// The fitted `d phi / dt` of the momentum direction.
    pub omega_c: f64,
    /// RMS residual of the `theta` fit (rad).
    pub rms_a: f64,
    /// RMS residual of the `phi` fit (rad).
    pub rms_c: f64,
    /// Number of samples fitted.
    pub samples: usize,
    /// Integration steps taken.
    pub steps: usize,
    /// The lab time covered.
    pub lab_duration: f64,
}

/// A model reparametrized by its lab time: the state `y` is `x` with the lab time replaced by
/// `z^0 - t`, which stays zero, and `dy/dt = f(x) / (dz^0/dtau)`.
///
/// Why: the lab time grows without bound, and Newton's convergence test and the error norms
/// scale with the largest state component, so in the original parametrization a long run
/// would gradually stop resolving the momentum and spin. The exact Jacobian follows from the
/// model's by the quotient rule.
pub struct LabTimeField<'a, S: ?Sized> {
    sys: &'a S,
    k: usize,
}

impl<'a, S: ?Sized> LabTimeField<'a, S> {
    /// The lab-time form of `sys`, whose lab time is state component `k`.
    pub fn new(sys: &'a S, k: usize) -> Self {
        LabTimeField { sys, k }
    }
}

impl<S: VectorField<N> + ?Sized, const N: usize> VectorField<N> for LabTimeField<'_, S> {
    fn derivative(&self, t: f64, y: &SVector<f64, N>) -> SVector<f64, N> {
        let mut x = *y;
        x[self.k] += t;
        let f = self.sys.derivative(t, &x);
        let mut g = f / f[self.k];
        g[self.k] = 0.0;
        g
    }

    fn exact_jacobian(&self, t: f64, y: &SVector<f64, N>) -> Option<SMatrix<f64, N, N>> {
        let mut x = *y;
        x[self.k] += t;
        let f = self.sys.derivative(t, &x);
        let j = self.sys.exact_jacobian(t, &x)?;
        let r = f[self.k];
        // d(f_i / r)/dx_j = J_ij / r - f_i J_kj / r^2; row k vanishes.
        let mut out = j / r - (f / (r * r)) * j.row(self.k);
        out.row_mut(self.k).fill(0.0);
        Some(out)
    }
}

/// Integrate `sys` from `x0` in lab time and fit both angles linearly.
pub fn measure_precession<S, const N: usize>(
    sys: &S,
    x0: SVector<f64, N>,
    plan: &RunPlan,
) -> Result<PrecessionMeasurement, Error>
where
    S: SpinObservables<N> + VectorField<N> + ?Sized,
{
    let axis = plan
        .axis
        .try_normalize(1e-300)
        .ok_or_else(|| Error::invalid("axis", format!("{:?}", plan.axis), "must be nonzero"))?;
    let k = sys.lab_time_index();
    if k >= N {
        return Err(Error::invalid(
            "lab_time_index",
            k,
            format!("must be < {N}"),
        ));
    }
    let t0 = x0[k];
    let mut y0 = x0;
    y0[k] = 0.0;
    let field = LabTimeField::new(sys, k);
    let traj = Simulation::new(&field, y0)
        .method(plan.method)
        .dt(plan.dt)
        .tolerance(1e-13, 1e-15)
        .newton_tolerance(plan.newton_tolerance)
        .t0(t0)
        .t_end(t0 + plan.lab_duration)
        .record_every(plan.record_every)
        .run()?;
    let (mut t, mut theta, mut phi) = (Vec::new(), Vec::new(), Vec::new());
    for (&ti, y) in traj.times().iter().zip(traj.states()) {
        let mut a: [f64; N] = std::array::from_fn(|i| y[i]);
        a[k] += ti;
        t.push(a[k]);
        theta.push(relative_angle(sys, &a, &axis));
        phi.push(momentum_angle(sys, &a, &axis));
    }
    if t.len() < 3 {
        return Err(Error::invalid(
            "record_every",
            plan.record_every,
            "the run must record at least 3 states",
        ));
    }
    let (omega_a, _, rms_a) = fit_line(&t, &unwrap(&theta));
    let (omega_c, _, rms_c) = fit_line(&t, &unwrap(&phi));
    Ok(PrecessionMeasurement {
        omega_a,
        omega_c,
        rms_a,
        rms_c,
        samples: t.len(),
        steps: traj.stats().steps,
        lab_duration: t[t.len() - 1] - t[0],
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn unwrap_and_fit_recover_a_fast_line() {
        let t: Vec<f64> = (0..200).map(|i| i as f64 * 0.1).collect();
        let wrapped: Vec<f64> = t
            .iter()
            .map(|ti| {
                let a = 0.3 - 2.5 * ti;
                a.sin().atan2(a.cos())
            })
            .collect();
        let (k, c, rms) = fit_line(&t, &unwrap(&wrapped));
        assert!((k + 2.5).abs() < 1e-12, "{k}");
        assert!((c - 0.3).abs() < 1e-10, "{c}");
        assert!(rms < 1e-10);
    }
}
