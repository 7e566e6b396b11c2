//! The checks behind the `#[cfg(test)]` module that `#[euler_poincare]` emits beside each system
//! (unless `self_tests = false`). They run in the user's crate under `cargo test`, at seeded
//! pseudo-random states, and test the generated code against the declaration itself:
//!
//! - the generated Jacobian against central finite differences of the generated right-hand side;
//! - `<ad*_xi mu, eta> = <mu, [xi, eta]>` for the generated `ad*` against the bracket table;
//! - the Legendre map and its inverse: `dl/dxi (xi(mu, a), a) = mu`;
//! - the energy identity `h = <mu, xi> - l(xi, a)` with `l` evaluated as declared;
//! - for a forced system, the energy balance `dh/dt = <f, xi>` (the generated `power`) against
//!   a central difference of the energy along the flow;
//! - the energy (unforced systems only) and the declared invariants constant along a short
//!   `Gauss6` run;
//! - the generated parameter Jacobian against central differences in each field
//!   ([`check_param_jacobian`]);
//! - for a system with inputs or time ([`crate::ControlSystem`]), [`check_control`]: `df/dx`,
//!   `df/du` and `df/dp` against central differences and the energy balance, at random
//!   `(t, x, u)`.
//!
//! Each check returns a message describing the first failure, so the generated test can panic
//! with it. The module is public because the generated test module, compiled in the user's
//! crate, calls it by its `::ep_core::self_test` path; it is hidden from the docs because it is
//! the macro's implementation detail, whose signatures follow what the macro emits, not an API
//! to build on.

use crate::groups::expm;
use crate::system_info::{SystemInfo, bracket};
use crate::{
    ControlParamJacobian, ControlSystem, EulerPoincare, Method, ParamJacobian, Simulation,
};
use nalgebra::{SMatrix, SVector};

/// A small deterministic generator (SplitMix64), so self-tests are reproducible without a
/// dependency.
#[derive(Debug, Clone)]
pub struct SplitMix(u64);

impl SplitMix {
    /// Seeded generator.
    pub fn new(seed: u64) -> Self {
        SplitMix(seed)
    }

    /// Next uniform value in `[lo, hi)`.
    pub fn uniform(&mut self, lo: f64, hi: f64) -> f64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^= z >> 31;
        lo + (hi - lo) * ((z >> 11) as f64 / (1u64 << 53) as f64)
    }
}

fn close(a: f64, b: f64, rel: f64, abs: f64) -> bool {
    (a - b).abs() <= abs + rel * a.abs().max(b.abs())
}

/// A random state with components in `[-1, 1]`, away from zero-measure special points.
pub fn random_state<const N: usize>(rng: &mut SplitMix) -> SVector<f64, N> {
    SVector::<f64, N>::from_fn(|_, _| rng.uniform(-1.0, 1.0))
}

/// `exp(sum_i c_i E_i)` for random `c_i` in `[-1, 1]` and the defining matrices `E_i`, as `D × D`
/// entries row by row; `None` if the exponential fails.
fn random_group_matrix<const D: usize>(info: &SystemInfo, rng: &mut SplitMix) -> Option<Vec<f64>> {
    let mut a = SMatrix::<f64, D, D>::zeros();
    for m in info.matrices {
        let c = rng.uniform(-1.0, 1.0);
        a += SMatrix::<f64, D, D>::from_row_slice(m) * c;
    }
    let g = expm(&a)?;
    Some(
        (0..D)
            .flat_map(|r| (0..D).map(move |c| g[(r, c)]))
            .collect(),
    )
}

/// A random state whose group entries (a declaration with `group = [..]`) lie on the group, so
/// that invariants which hold only there are tested where they hold; otherwise [`random_state`].
pub fn random_state_on_group<const N: usize>(
    info: &SystemInfo,
    rng: &mut SplitMix,
) -> SVector<f64, N> {
    let mut x = random_state(rng);
    if info.group.is_empty() {
        return x;
    }
    let entries = match info.group_dim {
        3 => random_group_matrix::<3>(info, rng),
        4 => random_group_matrix::<4>(info, rng),
        5 => random_group_matrix::<5>(info, rng),
        _ => None,
    };
    if let Some(entries) = entries {
        // The named entries are the first rows of g, row by row, at the end of the state.
        let start = N - info.group.len();
        for (k, v) in entries.iter().take(info.group.len()).enumerate() {
            x[start + k] = *v;
        }
    }
    x
}

/// What the generated self-test of a system without `external(..)` runs: [`check_all`] at 16
/// random states and [`check_param_jacobian`] at 4, from fixed seeds. Tests that check a
/// declaration by hand (one compiled without its test module) call this, so they check exactly
/// what the generated module would.
pub fn check_generated<S, const N: usize, const P: usize>(system: &mut S) -> Result<(), String>
where
    S: EulerPoincare<N> + ParamJacobian<N, P>,
{
    check_all(system, 0x00c0_ffee, 16)?;
    check_param_jacobian::<S, N, P>(system, 0x00c0_ffee, 4)
}

/// Run every check on `system` at `samples` random states. `Err` describes the first failure.
pub fn check_all<S, const N: usize>(system: &S, seed: u64, samples: usize) -> Result<(), String>
where
    S: EulerPoincare<N>,
{
    let info = system.info();
    let n = info.basis.len();
    let mut rng = SplitMix::new(seed);
    let mut forced = false;
    for sample in 0..samples {
        let x: SVector<f64, N> = random_state(&mut rng);
        let mu: Vec<f64> = x.iter().take(n).copied().collect();
        let a: Vec<f64> = x.iter().skip(n).copied().collect();
        let xi = system.velocity(&x);

        // Jacobian against central differences (relative step).
        let jac = system.jacobian(&x);
        for k in 0..N {
            let h = 1e-6 * x[k].abs().max(1.0);
            let mut xp = x;
            let mut xm = x;
            xp[k] += h;
            xm[k] -= h;
            let fd = (system.rhs(&xp) - system.rhs(&xm)) / (2.0 * h);
            for i in 0..N {
                if !close(jac[(i, k)], fd[i], 1e-6, 1e-6) {
                    return Err(format!(
                        "sample {sample}: Jacobian entry d{}/d{} = {} but central differences give {}",
                        info.state[i],
                        info.state[k],
                        jac[(i, k)],
                        fd[i]
                    ));
                }
            }
        }

        // <ad*_xi mu, eta> = <mu, [xi, eta]>.
        let eta: Vec<f64> = (0..n).map(|_| rng.uniform(-1.0, 1.0)).collect();
        let ad = system.ad_star(&xi, &mu);
        let lhs: f64 = ad.iter().zip(&eta).map(|(p, q)| p * q).sum();
        let br = bracket(info.structure_constants, &xi, &eta);
        let rhs: f64 = mu.iter().zip(&br).map(|(p, q)| p * q).sum();
        if !close(lhs, rhs, 1e-12, 1e-12) {
            return Err(format!(
                "sample {sample}: <ad*_xi mu, eta> = {lhs} but <mu, [xi, eta]> = {rhs}"
            ));
        }

        // The Legendre map inverts the velocity: dl/dxi(xi(mu, a), a) = mu.
        let back = system.momentum(&xi, &a);
        for i in 0..n {
            if !close(back[i], mu[i], 1e-10, 1e-10) {
                return Err(format!(
                    "sample {sample}: dl/d{} at the derived velocity is {} but the momentum {} is {}",
                    info.velocity[i], back[i], info.momentum[i], mu[i]
                ));
            }
        }

        // Energy identity.
        let pairing: f64 = mu.iter().zip(&xi).map(|(p, q)| p * q).sum();
        let h_expected = pairing - system.lagrangian(&xi, &a);
        let h = system.energy(&x);
        if !close(h, h_expected, 1e-10, 1e-10) {
            return Err(format!(
                "sample {sample}: energy() = {h} but <mu, xi> - l = {h_expected}"
            ));
        }

        // Energy balance dh/dt = <f, xi>: the energy's central difference along the flow.
        let power = system.power(&x);
        forced |= power != 0.0;
        let f = system.rhs(&x);
        let eps = 1e-6 / f.amax().max(1.0);
        let dh = (system.energy(&(x + f * eps)) - system.energy(&(x - f * eps))) / (2.0 * eps);
        if !close(dh, power, 1e-6, 1e-6) {
            return Err(format!(
                "sample {sample}: dh/dt along the flow is {dh} but the power <f, xi> is {power}"
            ));
        }
    }

    // Conservation along a short Gauss6 run.
    let x0: SVector<f64, N> = random_state_on_group(info, &mut rng);
    let traj = Simulation::new(system, x0)
        .method(Method::Gauss6)
        .dt(0.01)
        .t_end(1.0)
        .run()
        .map_err(|e| format!("Gauss6 run failed: {e}"))?;
    let e0 = system.energy(&x0);
    let c0 = system.conserved(&x0);
    for x in traj.states() {
        let e = system.energy(x);
        if !forced && !close(e, e0, 1e-9, 1e-11) {
            return Err(format!(
                "energy drifted from {e0} to {e} along a Gauss6 run"
            ));
        }
        for (k, c) in system.conserved(x).iter().enumerate() {
            if !close(*c, c0[k], 1e-9, 1e-11) {
                return Err(format!(
                    "invariant `{}` drifted from {} to {c} along a Gauss6 run",
                    info.conserved[k], c0[k]
                ));
            }
        }
    }
    Ok(())
}

/// The generated `param_jacobian` against central differences of `rhs` in each parameter (a
/// relative step; every field is restored afterwards), at `samples` random states.
pub fn check_param_jacobian<S, const N: usize, const P: usize>(
    system: &mut S,
    seed: u64,
    samples: usize,
) -> Result<(), String>
where
    S: EulerPoincare<N> + ParamJacobian<N, P>,
{
    let params = system.parameters();
    let mut rng = SplitMix::new(seed);
    for sample in 0..samples {
        let x: SVector<f64, N> = random_state(&mut rng);
        let exact = system.param_jacobian(&x);
        for (k, &(name, value)) in params.iter().enumerate() {
            let h = 1e-6 * value.abs().max(1.0);
            let set = |s: &mut S, v: f64| {
                s.set_parameter(name, v)
                    .map_err(|e| format!("set_parameter({name}): {e}"))
            };
            set(system, value + h)?;
            let plus = system.rhs(&x);
            set(system, value - h)?;
            let minus = system.rhs(&x);
            set(system, value)?;
            let fd = (plus - minus) / (2.0 * h);
            for i in 0..N {
                if !close(exact[(i, k)], fd[i], 1e-6, 1e-6) {
                    return Err(format!(
                        "sample {sample}: parameter Jacobian entry d(rhs {i})/d{name} = {} but central differences give {}",
                        exact[(i, k)],
                        fd[i]
                    ));
                }
            }
        }
    }
    Ok(())
}

/// Central differences of `f` (a map to `R^N`) at `z` in coordinate direction `k` of its `M`
/// arguments, with a relative step.
fn central_difference<const M: usize, const N: usize>(
    f: impl Fn(&SVector<f64, M>) -> SVector<f64, N>,
    z: &SVector<f64, M>,
    k: usize,
) -> SVector<f64, N> {
    let h = 1e-6 * z[k].abs().max(1.0);
    let (mut zp, mut zm) = (*z, *z);
    zp[k] += h;
    zm[k] -= h;
    (f(&zp) - f(&zm)) / (2.0 * h)
}

/// Compare an exact Jacobian's column `k` with central differences.
fn compare_column<const N: usize>(
    what: &str,
    sample: usize,
    k: usize,
    exact: impl Fn(usize) -> f64,
    fd: &SVector<f64, N>,
) -> Result<(), String> {
    for i in 0..N {
        if !close(exact(i), fd[i], 1e-6, 1e-6) {
            return Err(format!(
                "sample {sample}: {what} entry ({i}, {k}) = {} but central differences give {}",
                exact(i),
                fd[i]
            ));
        }
    }
    Ok(())
}

/// The generated code of a system with inputs or time, at `samples` random `(t, x, u)` (`t` in
/// `[0, 2)`, `x` and `u` in `[-1, 1]`): `jacobian` (df/dx), `input_jacobian` (df/du) and
/// `param_jacobian` (df/dp, through `set_param`, which sets parameter `k` of a copy) against
/// central differences of `rhs`, and the energy balance `dh/dt = power` along the flow.
pub fn check_control<S, const N: usize, const U: usize, const P: usize>(
    system: &S,
    set_param: impl Fn(&S, usize, f64) -> S,
    params: [f64; P],
    seed: u64,
    samples: usize,
) -> Result<(), String>
where
    S: ControlSystem<N, U> + ControlParamJacobian<N, U, P>,
{
    let mut rng = SplitMix::new(seed);
    for sample in 0..samples {
        let t = rng.uniform(0.0, 2.0);
        let x: SVector<f64, N> = random_state(&mut rng);
        let u: SVector<f64, U> = random_state(&mut rng);
        let jac = system.jacobian(t, &x, &u);
        for k in 0..N {
            let fd = central_difference(|y| system.rhs(t, y, &u), &x, k);
            compare_column("Jacobian df/dx", sample, k, |i| jac[(i, k)], &fd)?;
        }
        let b = system.input_jacobian(t, &x, &u);
        for k in 0..U {
            let fd = central_difference(|v| system.rhs(t, &x, v), &u, k);
            compare_column("input Jacobian df/du", sample, k, |i| b[(i, k)], &fd)?;
        }
        let dp = system.param_jacobian(t, &x, &u);
        let p = SVector::<f64, P>::from(params);
        for k in 0..P {
            let fd = central_difference(|q| set_param(system, k, q[k]).rhs(t, &x, &u), &p, k);
            compare_column("parameter Jacobian df/dp", sample, k, |i| dp[(i, k)], &fd)?;
        }
        let power = system.power(t, &x, &u);
        let f = system.rhs(t, &x, &u);
        let eps = 1e-6 / f.amax().max(1.0);
        let dh = (system.energy(&(x + f * eps)) - system.energy(&(x - f * eps))) / (2.0 * eps);
        if !close(dh, power, 1e-6, 1e-6) {
            return Err(format!(
                "sample {sample}: dh/dt along the flow is {dh} but the power <f, xi> is {power}"
            ));
        }
    }
    Ok(())
}
