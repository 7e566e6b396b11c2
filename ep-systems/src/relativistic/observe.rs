//! Measuring spin precession: what a model must expose ([`SpinObservables`]), the angle of the
//! rest-frame spin relative to the momentum, exact instantaneous rates (by dual numbers along
//! the flow), and the least-squares measurement of the rates over a run.
//!
//! The relative angle about a unit axis `n` is
//! `theta = atan2(n . (v x s), v . s)` with `v` and `s` the parts orthogonal to `n` of the
//! momentum direction and of the rest-frame spin (the spin 4-vector boosted, without rotation,
//! to the rest frame of `u`). In a uniform `B` along `n` with the spin in the orbit plane this is
//! the angle the g-2 experiments measure, and BMT gives `d theta / dt = -(e/m) a |B|`.

use ep_core::nalgebra::{SVector, Vector3};
use ep_core::{Error, Method, Simulation, VectorField};

use super::real::{self, Real};
use super::tensor::{rest_frame_spin, V4};

/// What the precession measurement needs from a model, generic over the scalar so that exact
/// time derivatives come from dual numbers.
pub trait SpinObservables<const N: usize> {
    /// The lab time `z^0` of a state.
    fn lab_time<T: Real>(&self, x: &[T; N]) -> T;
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
    let (_, dt) = real::directional(x, &v, |xd| sys.lab_time(xd));
    let (_, dtheta) = real::directional(x, &v, |xd| relative_angle(sys, xd, axis));
    let (_, dphi) = real::directional(x, &v, |xd| momentum_angle(sys, xd, axis));
    Rates {
        precession: dtheta / dt,
        cyclotron: dphi / dt,
        lab_time_rate: dt,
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

/// Relative Newton tolerance of the implicit methods in [`measure_precession`]. At large
/// `gamma` the lab components of `u` and `W` are of order `gamma` and the BMT Jacobian has
/// entries of order `(g - 2) e gamma^2 / m`, so the stage equations can only be solved to
/// about `1e-13` of the state; the default `4 eps` would report that round-off floor as a
/// failure to converge.
pub const NEWTON_TOLERANCE: f64 = 1e-13;

/// How to run a precession measurement.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RunPlan {
    /// The precession axis (normalized here), e.g. the direction of `B`.
    pub axis: Vector3<f64>,
    /// The length of the run in the model's parameter `tau`.
    pub tau_end: f64,
    /// The step in `tau`.
    pub dt: f64,
    /// Keep every `k`-th step for the fit (consecutive samples must differ by less than `pi`
    /// in both angles).
    pub record_every: usize,
    /// The integrator (Gauss6 is the default choice).
    pub method: Method,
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

/// Integrate `sys` from `x0` and fit both angles linearly in lab time.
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
    let traj = Simulation::new(sys, x0)
        .method(plan.method)
        .dt(plan.dt)
        .tolerance(1e-13, 1e-15)
        .newton_tolerance(NEWTON_TOLERANCE)
        .t_end(plan.tau_end)
        .record_every(plan.record_every)
        .run()?;
    let (mut t, mut theta, mut phi) = (Vec::new(), Vec::new(), Vec::new());
    for x in traj.states() {
        let a: [f64; N] = std::array::from_fn(|i| x[i]);
        t.push(sys.lab_time(&a));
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
