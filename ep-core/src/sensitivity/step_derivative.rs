//! The derivative of one integration step with respect to the initial state and the
//! parameters: the discrete variational equation of a Runge–Kutta method.
//!
//! A step maps `(x0, p)` to `x1 = x0 + h sum_i b_i k_i` with stages `k_i = f(t_i, Y_i, p)`,
//! `Y_i = x0 + h sum_j a_ij k_j`. Differentiating the stage equations at the stages the
//! integrator used gives, for `W = dx0/d(x0, p)` (`N x (N + P)`: `[Phi | Psi]`), the stage
//! derivatives `D_i = dY_i - W`:
//!
//! ```text
//! D_i = h sum_j a_ij (J_j (W + D_j) + [0 | F_j]),   J_j = df/dx (Y_j),  F_j = df/dp (Y_j)
//! W1  = W + h sum_i b_i (J_i (W + D_i) + [0 | F_i])
//! ```
//!
//! Explicit tableaus give `D_i` by forward substitution; Gauss–Legendre collocation gives one
//! linear system `(I - h (A ⊗ I) diag(J)) D = h (A ⊗ I) (J W + [0 | F])` of size `s N`, solved
//! by block elimination over static `N x N` blocks with the `N + P` columns at once. The result is the derivative of the discrete map itself
//! (with the step sizes held fixed), so it agrees with differences of whole numerical runs, not
//! only with the exact flow's derivative.

// Index loops mirror the block elimination (M_ij -= L M_kj reads row k while writing row i).
#![allow(clippy::needless_range_loop)]

use nalgebra::{SMatrix, SVector};

use super::tableaus::Tableau;
use crate::integrators::newton;
use crate::{Error, Stats, VectorField};

/// The sensitivities carried along a run: `Phi = dx/dx0` and `Psi = dx/dp`.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Tangent<const N: usize, const P: usize> {
    pub(crate) phi: SMatrix<f64, N, N>,
    pub(crate) psi: SMatrix<f64, N, P>,
}

/// One step's inputs: where it starts, its size, and its stage values `Y_i`.
pub(crate) struct StepAt<'s, const N: usize> {
    pub(crate) t: f64,
    pub(crate) h: f64,
    pub(crate) x0: &'s SVector<f64, N>,
    /// The stage values of an implicit step (`None`: recompute the explicit stages from `x0`).
    pub(crate) stages: Option<&'s [SVector<f64, N>]>,
}

/// `df/dp` at a stage (zero columns for state sensitivities only).
pub(crate) type Forcing<'f, const N: usize, const P: usize> =
    &'f dyn Fn(f64, &SVector<f64, N>) -> SMatrix<f64, N, P>;

/// Advance `tangent` over one step of `tableau`.
pub(crate) fn advance<F, const N: usize, const P: usize>(
    field: &F,
    tableau: &Tableau,
    forcing: Forcing<'_, N, P>,
    step: &StepAt<'_, N>,
    tangent: &Tangent<N, P>,
    stats: &mut Stats,
) -> Result<Tangent<N, P>, Error>
where
    F: VectorField<N> + ?Sized,
{
    match step.stages {
        Some(stages) => implicit(field, tableau, forcing, step, stages, tangent, stats),
        None => Ok(explicit(field, tableau, forcing, step, tangent, stats)),
    }
}

fn explicit<F, const N: usize, const P: usize>(
    field: &F,
    tableau: &Tableau,
    forcing: Forcing<'_, N, P>,
    step: &StepAt<'_, N>,
    w: &Tangent<N, P>,
    stats: &mut Stats,
) -> Tangent<N, P>
where
    F: VectorField<N> + ?Sized,
{
    let s = tableau.b.len();
    let h = step.h;
    let mut k: Vec<SVector<f64, N>> = Vec::with_capacity(s);
    let mut k_phi: Vec<SMatrix<f64, N, N>> = Vec::with_capacity(s);
    let mut k_psi: Vec<SMatrix<f64, N, P>> = Vec::with_capacity(s);
    for i in 0..s {
        let (mut y, mut y_phi, mut y_psi) = (*step.x0, w.phi, w.psi);
        for (j, &a) in tableau.a[i].iter().enumerate().take(i) {
            if a != 0.0 {
                y += k[j] * (h * a);
                y_phi += k_phi[j] * (h * a);
                y_psi += k_psi[j] * (h * a);
            }
        }
        let ti = step.t + tableau.c[i] * h;
        k.push(field.derivative(ti, &y));
        stats.evaluations += 1;
        let jac = newton::jacobian(field, ti, &y, stats);
        k_phi.push(jac * y_phi);
        k_psi.push(jac * y_psi + forcing(ti, &y));
    }
    let mut out = *w;
    for i in 0..s {
        let hb = h * tableau.b[i];
        if hb != 0.0 {
            out.phi += k_phi[i] * hb;
            out.psi += k_psi[i] * hb;
        }
    }
    out
}

fn implicit<F, const N: usize, const P: usize>(
    field: &F,
    tableau: &Tableau,
    forcing: Forcing<'_, N, P>,
    step: &StepAt<'_, N>,
    stages: &[SVector<f64, N>],
    w: &Tangent<N, P>,
    stats: &mut Stats,
) -> Result<Tangent<N, P>, Error>
where
    F: VectorField<N> + ?Sized,
{
    let s = tableau.b.len();
    let h = step.h;
    let singular = || Error::Singular {
        what: "the linearized stage equations I - h (A ⊗ I) diag(J) of a sensitivity step",
        t: step.t,
    };
    // G_j = J_j W + [0 | F_j], the stage derivatives' forcing, split into its two blocks.
    let mut jacobians = Vec::with_capacity(s);
    let mut g = Vec::with_capacity(s);
    for (j, y) in stages.iter().enumerate() {
        let tj = step.t + tableau.c[j] * h;
        let jac = newton::jacobian(field, tj, y, stats);
        g.push(Tangent {
            phi: jac * w.phi,
            psi: jac * w.psi + forcing(tj, y),
        });
        jacobians.push(jac);
    }
    // Blocks M_ij = delta_ij I - h a_ij J_j and right-hand sides R_i = h sum_j a_ij G_j.
    let mut m: Vec<Vec<SMatrix<f64, N, N>>> = (0..s)
        .map(|i| {
            (0..s)
                .map(|j| {
                    let d = if i == j {
                        SMatrix::identity()
                    } else {
                        SMatrix::zeros()
                    };
                    d - jacobians[j] * (h * tableau.a[i][j])
                })
                .collect()
        })
        .collect();
    let mut r: Vec<Tangent<N, P>> = (0..s)
        .map(|i| {
            let mut acc = Tangent {
                phi: SMatrix::zeros(),
                psi: SMatrix::zeros(),
            };
            for (j, gj) in g.iter().enumerate() {
                let ha = h * tableau.a[i][j];
                acc.phi += gj.phi * ha;
                acc.psi += gj.psi * ha;
            }
            acc
        })
        .collect();
    // Block Gaussian elimination (the diagonal blocks are I - O(h) J, invertible for the step
    // sizes the Newton iteration converged with), then back substitution.
    let mut inverses = Vec::with_capacity(s);
    for k in 0..s {
        let inv = m[k][k].try_inverse().ok_or_else(singular)?;
        for i in k + 1..s {
            let l = m[i][k] * inv;
            for j in k + 1..s {
                let update = l * m[k][j];
                m[i][j] -= update;
            }
            let (phi, psi) = (l * r[k].phi, l * r[k].psi);
            r[i].phi -= phi;
            r[i].psi -= psi;
        }
        inverses.push(inv);
    }
    let mut d = r.clone();
    for k in (0..s).rev() {
        let mut acc = r[k];
        for j in k + 1..s {
            acc.phi -= m[k][j] * d[j].phi;
            acc.psi -= m[k][j] * d[j].psi;
        }
        d[k] = Tangent {
            phi: inverses[k] * acc.phi,
            psi: inverses[k] * acc.psi,
        };
    }
    // W1 = W + h sum_i b_i (G_i + J_i D_i).
    let mut out = *w;
    for i in 0..s {
        let hb = h * tableau.b[i];
        out.phi += (g[i].phi + jacobians[i] * d[i].phi) * hb;
        out.psi += (g[i].psi + jacobians[i] * d[i].psi) * hb;
    }
    if out.phi.iter().chain(out.psi.iter()).all(|v| v.is_finite()) {
        Ok(out)
    } else {
        Err(singular())
    }
}
