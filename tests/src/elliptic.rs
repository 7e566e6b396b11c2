//! Jacobi elliptic functions, the complete elliptic integral of the first kind, and the
//! closed-form solution of Euler's equations for the free rigid body, written independently of
//! ep to serve as an oracle.
//!
//! - `K(m)` by the arithmetic–geometric mean, Abramowitz & Stegun 17.6.1–17.6.4:
//!   `K(m) = pi / (2 AGM(1, sqrt(1 - m)))`.
//! - `sn, cn, dn` (and the amplitude `am`) by the AGM / descending Landen scale of A&S 16.4:
//!   `a_0 = 1, b_0 = sqrt(1 - m), c_0 = sqrt(m)`, `a_n = (a + b)/2, b_n = sqrt(a b),
//!   c_n = (a - b)/2` until `c_N` is negligible; `phi_N = 2^N a_N u`;
//!   `sin(2 phi_{n-1} - phi_n) = (c_n / a_n) sin(phi_n)`; then `am u = phi_0`,
//!   `sn = sin phi_0`, `cn = cos phi_0`, `dn = sqrt(1 - m sn^2)` (the last is A&S 16.9.2; the
//!   form `cos phi_0 / cos(phi_1 - phi_0)` of 16.4 is 0/0 at `u = K`).
//!
//! The parameter is `m = k^2` throughout (A&S convention), `0 <= m <= 1`.

use std::f64::consts::PI;

/// The complete elliptic integral of the first kind `K(m)`, `0 <= m < 1`.
pub fn complete_k(m: f64) -> f64 {
    assert!((0.0..1.0).contains(&m), "K(m) needs 0 <= m < 1, got {m}");
    let (mut a, mut b) = (1.0f64, (1.0 - m).sqrt());
    for _ in 0..64 {
        if (a - b).abs() <= f64::EPSILON * a {
            break;
        }
        let an = 0.5 * (a + b);
        b = (a * b).sqrt();
        a = an;
    }
    PI / (2.0 * a)
}

/// The Jacobi functions at one argument.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Jacobi {
    /// `sn(u | m)`.
    pub sn: f64,
    /// `cn(u | m)`.
    pub cn: f64,
    /// `dn(u | m)`.
    pub dn: f64,
    /// The amplitude `am(u | m)` (continuous in `u`, `am(u + 2K) = am(u) + pi`).
    pub am: f64,
}

/// `sn, cn, dn, am` of `u` for the parameter `m` in `[0, 1]` (A&S 16.4).
pub fn jacobi(u: f64, m: f64) -> Jacobi {
    assert!(
        (0.0..=1.0).contains(&m),
        "the parameter must be in [0, 1], got {m}"
    );
    if m == 1.0 {
        // A&S 16.6: sn = tanh, cn = dn = sech, am = gd u.
        let s = 1.0 / u.cosh();
        return Jacobi {
            sn: u.tanh(),
            cn: s,
            dn: s,
            am: u.sinh().atan(),
        };
    }
    const MAX: usize = 40;
    let mut a = [0.0f64; MAX];
    let mut c = [0.0f64; MAX];
    a[0] = 1.0;
    let mut b = (1.0 - m).sqrt();
    c[0] = m.sqrt();
    let mut n = 0;
    while c[n].abs() > f64::EPSILON * a[n] && n + 1 < MAX {
        a[n + 1] = 0.5 * (a[n] + b);
        c[n + 1] = 0.5 * (a[n] - b);
        b = (a[n] * b).sqrt();
        n += 1;
    }
    let mut phi = 2f64.powi(n as i32) * a[n] * u;
    for j in (1..=n).rev() {
        phi = 0.5 * (phi + (c[j] / a[j] * phi.sin()).asin());
    }
    let sn = phi.sin();
    Jacobi {
        sn,
        cn: phi.cos(),
        dn: (1.0 - m * sn * sn).sqrt(),
        am: phi,
    }
}

/// `sn(u | m)`.
pub fn sn(u: f64, m: f64) -> f64 {
    jacobi(u, m).sn
}

/// `cn(u | m)`.
pub fn cn(u: f64, m: f64) -> f64 {
    jacobi(u, m).cn
}

/// `dn(u | m)`.
pub fn dn(u: f64, m: f64) -> f64 {
    jacobi(u, m).dn
}

/// The `u` with `am(u | m) = phi`, i.e. the incomplete integral `F(phi | m)`, by reducing `phi`
/// to `[-pi/2, pi/2]` (`F(phi + j pi) = F(phi) + 2 j K`), bisection on the increasing function
/// `am` over `[-K, K]`, and two Newton steps (`d am / du = dn`) to polish. `0 <= m < 1`.
pub fn inverse_am(phi: f64, m: f64) -> f64 {
    let k = complete_k(m);
    let j = (phi / PI).round();
    let target = phi - j * PI;
    let (mut lo, mut hi) = (-k, k);
    for _ in 0..80 {
        let mid = 0.5 * (lo + hi);
        if jacobi(mid, m).am < target {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    let mut u = 0.5 * (lo + hi);
    for _ in 0..2 {
        let f = jacobi(u, m);
        u -= (f.am - target) / f.dn;
    }
    u + 2.0 * j * k
}

/// The closed-form motion of the free rigid body, `dPi/dt = Pi x Omega`, `Omega_i = Pi_i / I_i`,
/// for principal moments `I1 < I2 < I3` (Landau & Lifshitz, *Mechanics*, §37, eqs. 37.8–37.10).
///
/// With `M^2 = |Pi|^2` and `2E = sum Pi_i^2 / I_i`:
///
/// - **`M^2 > 2 E I2`** (rotation about the 3-axis dominates, `Omega_3` never vanishes):
///   `Omega_1 = A1 cn u`, `Omega_2 = s A2 sn u`, `Omega_3 = s A3 dn u`, with
///   `A1^2 = (2E I3 - M^2) / (I1 (I3 - I1))`, `A2^2 = (2E I3 - M^2) / (I2 (I3 - I2))`,
///   `A3^2 = (M^2 - 2E I1) / (I3 (I3 - I1))`, `u = u0 + lambda t`,
///   `lambda^2 = (I3 - I2)(M^2 - 2E I1) / (I1 I2 I3)`,
///   `m = k^2 = (I2 - I1)(2E I3 - M^2) / ((I3 - I2)(M^2 - 2E I1))`.
/// - **`M^2 < 2 E I2`** (L&L: "interchange the suffixes 1 and 3"): `Omega_1 = s A1 dn u`,
///   `Omega_2 = s A2 sn u`, `Omega_3 = A3 cn u` with `A1^2 = (2E I3 - M^2) / (I1 (I3 - I1))`,
///   `A2^2 = (M^2 - 2E I1) / (I2 (I2 - I1))`, `A3^2 = (M^2 - 2E I1) / (I3 (I3 - I1))`,
///   `lambda^2 = (I2 - I1)(2E I3 - M^2) / (I1 I2 I3)`,
///   `m = (I3 - I2)(M^2 - 2E I1) / ((I2 - I1)(2E I3 - M^2))`.
///
/// Substituting into `I1 Omega_1' = (I2 - I3) Omega_2 Omega_3` etc. shows that the signs of
/// `(Omega_1, Omega_2, Omega_3)` must have an even number of minus signs; `s = ±1` (the sign of
/// the component that never vanishes) selects the branch. L&L put the time origin where
/// `Omega_2 = 0`; here `u0` comes from the initial condition, as the `u` whose `(sn, cn)` are
/// the given normalised components, via [`inverse_am`]. `Pi` has period `4 K(m) / lambda`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FreeBodySolution {
    inertia: [f64; 3],
    amplitude: [f64; 3],
    sign: f64,
    /// True for `M^2 > 2 E I2`.
    about_third_axis: bool,
    /// `lambda`, the rate of the elliptic argument.
    pub lambda: f64,
    /// The parameter `m = k^2`.
    pub m: f64,
    u0: f64,
}

impl FreeBodySolution {
    /// The solution through `pi0` at `t = 0`. Panics unless `I1 < I2 < I3` and the motion is
    /// not on the separatrix (`M^2 != 2 E I2`).
    pub fn new(inertia: [f64; 3], pi0: [f64; 3]) -> Self {
        let [i1, i2, i3] = inertia;
        assert!(0.0 < i1 && i1 < i2 && i2 < i3, "need 0 < I1 < I2 < I3");
        let m2: f64 = pi0.iter().map(|p| p * p).sum();
        let e2: f64 = (0..3).map(|i| pi0[i] * pi0[i] / inertia[i]).sum();
        let w: [f64; 3] = std::array::from_fn(|i| pi0[i] / inertia[i]);
        assert!(
            (m2 - e2 * i2).abs() > 1e-12 * m2,
            "on the separatrix M^2 = 2 E I2"
        );
        let about_third_axis = m2 > e2 * i2;
        let (amplitude, lambda, m, sign, sn0, cn0);
        if about_third_axis {
            amplitude = [
                ((e2 * i3 - m2) / (i1 * (i3 - i1))).sqrt(),
                ((e2 * i3 - m2) / (i2 * (i3 - i2))).sqrt(),
                ((m2 - e2 * i1) / (i3 * (i3 - i1))).sqrt(),
            ];
            lambda = ((i3 - i2) * (m2 - e2 * i1) / (i1 * i2 * i3)).sqrt();
            m = (i2 - i1) * (e2 * i3 - m2) / ((i3 - i2) * (m2 - e2 * i1));
            sign = w[2].signum();
            sn0 = sign * w[1] / amplitude[1];
            cn0 = w[0] / amplitude[0];
        } else {
            amplitude = [
                ((e2 * i3 - m2) / (i1 * (i3 - i1))).sqrt(),
                ((m2 - e2 * i1) / (i2 * (i2 - i1))).sqrt(),
                ((m2 - e2 * i1) / (i3 * (i3 - i1))).sqrt(),
            ];
            lambda = ((i2 - i1) * (e2 * i3 - m2) / (i1 * i2 * i3)).sqrt();
            m = (i3 - i2) * (m2 - e2 * i1) / ((i2 - i1) * (e2 * i3 - m2));
            sign = w[0].signum();
            sn0 = sign * w[1] / amplitude[1];
            cn0 = w[2] / amplitude[2];
        }
        let u0 = inverse_am(sn0.atan2(cn0), m);
        FreeBodySolution {
            inertia,
            amplitude,
            sign,
            about_third_axis,
            lambda,
            m,
            u0,
        }
    }

    /// `Pi(t)`.
    pub fn pi(&self, t: f64) -> [f64; 3] {
        let f = jacobi(self.u0 + self.lambda * t, self.m);
        let [a1, a2, a3] = self.amplitude;
        let s = self.sign;
        let omega = if self.about_third_axis {
            [a1 * f.cn, s * a2 * f.sn, s * a3 * f.dn]
        } else {
            [s * a1 * f.dn, s * a2 * f.sn, a3 * f.cn]
        };
        std::array::from_fn(|i| self.inertia[i] * omega[i])
    }

    /// The period of `Pi(t)`, `4 K(m) / lambda`.
    pub fn period(&self) -> f64 {
        4.0 * complete_k(self.m) / self.lambda
    }
}

/// `Pi(t)` of a free rigid body with distinct principal moments in any order.
///
/// [`FreeBodySolution`] wants `I1 < I2 < I3`, so the axes are relabelled in increasing order of
/// inertia. An odd relabelling flips the sign of the cross product in `Pi' = Pi x Omega`: the
/// relabelled state then solves Euler's equations backwards in time, so it is evaluated at
/// `-t` before the axes are put back.
pub fn free_body_pi(inertia: [f64; 3], pi0: [f64; 3], t: f64) -> [f64; 3] {
    let mut order = [0usize, 1, 2];
    order.sort_by(|&a, &b| inertia[a].total_cmp(&inertia[b]));
    let inversions = (0..3)
        .flat_map(|a| (a + 1..3).map(move |b| (a, b)))
        .filter(|&(a, b)| order[a] > order[b])
        .count();
    let sorted = FreeBodySolution::new(order.map(|k| inertia[k]), order.map(|k| pi0[k]));
    let p = sorted.pi(if inversions % 2 == 1 { -t } else { t });
    let mut back = [0.0; 3];
    for (slot, &axis) in order.iter().enumerate() {
        back[axis] = p[slot];
    }
    back
}

/// The period of a free rigid body measured on a Gauss6 run of step `h`: the first return of
/// `Pi_2` to its initial value with the same slope after `t_min`, located by a linear guess
/// between recorded steps and refined by Newton on a partial Gauss6 step.
pub fn measured_period<S: ep_core::LiePoisson<3>>(
    body: &S,
    p0: ep_core::nalgebra::SVector<f64, 3>,
    h: f64,
    t_max: f64,
    t_min: f64,
) -> f64 {
    use ep_core::{Method, Simulation};
    let traj = Simulation::new(body, p0)
        .method(Method::Gauss6)
        .dt(h)
        .t_end(t_max)
        .run()
        .unwrap();
    let target = p0[1];
    let slope0 = body.rhs(&p0)[1];
    let (times, states) = (traj.times(), traj.states());
    let k = (1..states.len() - 1)
        .find(|&k| {
            let (a, b) = (states[k][1] - target, states[k + 1][1] - target);
            a * b <= 0.0 && a != b && body.rhs(&states[k])[1] * slope0 > 0.0 && times[k] > t_min
        })
        .expect("a return within t_max");
    let (tk, xk) = (times[k], states[k]);
    let mut delta = h * (target - xk[1]) / (states[k + 1][1] - xk[1]);
    for _ in 0..8 {
        let x = if delta > 0.0 {
            *Simulation::new(body, xk)
                .method(Method::Gauss6)
                .t0(tk)
                .dt(delta)
                .t_end(tk + delta)
                .run()
                .unwrap()
                .last()
        } else {
            xk
        };
        delta -= (x[1] - target) / body.rhs(&x)[1];
    }
    tk + delta
}
