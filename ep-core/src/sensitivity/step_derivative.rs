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

use nalgebra::Const;
use nalgebra::allocator::Allocator;

use super::tableaus::Tableau;
use crate::dim::{
    DefaultAllocator, Dim, DimAlloc, OMatrix, OVector, VectorFieldOf, product, zeros_square,
};
use crate::integrators::newton;
use crate::{Error, Stats};

/// The storage of a tangent with `P` parameter columns: the state's, and `D x P` matrices.
pub(crate) trait TangentAlloc<D: Dim, const P: usize>:
    DimAlloc<D> + Allocator<D, Const<P>>
{
}

impl<D: Dim, const P: usize> TangentAlloc<D, P> for DefaultAllocator where
    DefaultAllocator: DimAlloc<D> + Allocator<D, Const<P>>
{
}

/// `W = [Phi | Psi]`: the derivative of the state with respect to the initial state (`Phi`,
/// `D x D`) and to the parameters (`Psi`, `D x P`).
#[derive(Clone, Debug)]
pub(crate) struct Tangent<D: Dim, const P: usize>
where
    DefaultAllocator: TangentAlloc<D, P>,
{
    pub(crate) phi: OMatrix<f64, D, D>,
    pub(crate) psi: OMatrix<f64, D, Const<P>>,
}

impl<D: Dim, const P: usize> Tangent<D, P>
where
    DefaultAllocator: TangentAlloc<D, P>,
{
    /// Zero blocks of the dimension `d`.
    pub(crate) fn zeros(d: D) -> Self {
        Tangent {
            phi: zeros_square(d),
            psi: OMatrix::<f64, D, Const<P>>::zeros_generic(d, Const::<P>),
        }
    }
}

/// Where a step is taken: its start, size, initial state and (for implicit methods) stages.
pub(crate) struct StepAt<'s, D: Dim>
where
    DefaultAllocator: DimAlloc<D>,
{
    pub(crate) t: f64,
    pub(crate) h: f64,
    pub(crate) x0: &'s OVector<f64, D>,
    /// The stage values of an implicit step (`None`: recompute the explicit stages from `x0`).
    pub(crate) stages: Option<&'s [OVector<f64, D>]>,
}

/// The parameter forcing `df/dp (t, x)` (`D x P`).
pub(crate) type Forcing<'f, D, const P: usize> =
    &'f dyn Fn(f64, &OVector<f64, D>) -> OMatrix<f64, D, Const<P>>;

/// The tangent after one step from the tangent `tangent` before it.
pub(crate) fn advance<F, D: Dim, const P: usize>(
    field: &F,
    tableau: &Tableau,
    forcing: Forcing<'_, D, P>,
    step: &StepAt<'_, D>,
    tangent: &Tangent<D, P>,
    stats: &mut Stats,
) -> Result<Tangent<D, P>, Error>
where
    F: VectorFieldOf<D> + ?Sized,
    DefaultAllocator: TangentAlloc<D, P>,
{
    match step.stages {
        Some(stages) => implicit(field, tableau, forcing, step, stages, tangent, stats),
        None => Ok(explicit(field, tableau, forcing, step, tangent, stats)),
    }
}

/// Forward substitution through an explicit tableau's stages.
fn explicit<F, D: Dim, const P: usize>(
    field: &F,
    tableau: &Tableau,
    forcing: Forcing<'_, D, P>,
    step: &StepAt<'_, D>,
    w: &Tangent<D, P>,
    stats: &mut Stats,
) -> Tangent<D, P>
where
    F: VectorFieldOf<D> + ?Sized,
    DefaultAllocator: TangentAlloc<D, P>,
{
    let s = tableau.b.len();
    let h = step.h;
    let mut k: Vec<OVector<f64, D>> = Vec::with_capacity(s);
    let mut k_phi: Vec<OMatrix<f64, D, D>> = Vec::with_capacity(s);
    let mut k_psi: Vec<OMatrix<f64, D, Const<P>>> = Vec::with_capacity(s);
    for i in 0..s {
        let (mut y, mut y_phi, mut y_psi) = (step.x0.clone(), w.phi.clone(), w.psi.clone());
        for (j, &a) in tableau.a[i].iter().enumerate().take(i) {
            if a != 0.0 {
                y += &k[j] * (h * a);
                y_phi += &k_phi[j] * (h * a);
                y_psi += &k_psi[j] * (h * a);
            }
        }
        let ti = step.t + tableau.c[i] * h;
        let mut ki = y.clone();
        field.derivative_into(ti, &y, &mut ki);
        k.push(ki);
        stats.evaluations += 1;
        let jac = newton::jacobian(field, ti, &y, stats);
        k_phi.push(product(&jac, &y_phi));
        k_psi.push(product(&jac, &y_psi) + forcing(ti, &y));
    }
    let mut out = w.clone();
    for i in 0..s {
        let hb = h * tableau.b[i];
        if hb != 0.0 {
            out.phi += &k_phi[i] * hb;
            out.psi += &k_psi[i] * hb;
        }
    }
    out
}

/// The collocation stages' linear system, by block elimination.
fn implicit<F, D: Dim, const P: usize>(
    field: &F,
    tableau: &Tableau,
    forcing: Forcing<'_, D, P>,
    step: &StepAt<'_, D>,
    stages: &[OVector<f64, D>],
    w: &Tangent<D, P>,
    stats: &mut Stats,
) -> Result<Tangent<D, P>, Error>
where
    F: VectorFieldOf<D> + ?Sized,
    DefaultAllocator: TangentAlloc<D, P>,
{
    let s = tableau.b.len();
    let h = step.h;
    let d0 = step.x0.shape_generic().0;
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
            phi: product(&jac, &w.phi),
            psi: product(&jac, &w.psi) + forcing(tj, y),
        });
        jacobians.push(jac);
    }
    // Blocks M_ij = delta_ij I - h a_ij J_j and right-hand sides R_i = h sum_j a_ij G_j.
    let mut m: Vec<Vec<OMatrix<f64, D, D>>> = (0..s)
        .map(|i| {
            (0..s)
                .map(|j| {
                    let d = if i == j {
                        OMatrix::<f64, D, D>::identity_generic(d0, d0)
                    } else {
                        zeros_square(d0)
                    };
                    d - &jacobians[j] * (h * tableau.a[i][j])
                })
                .collect()
        })
        .collect();
    let mut r: Vec<Tangent<D, P>> = (0..s)
        .map(|i| {
            let mut acc = Tangent::zeros(d0);
            for (j, gj) in g.iter().enumerate() {
                let ha = h * tableau.a[i][j];
                acc.phi += &gj.phi * ha;
                acc.psi += &gj.psi * ha;
            }
            acc
        })
        .collect();
    // Block Gaussian elimination (the diagonal blocks are I - O(h) J, invertible for the step
    // sizes the Newton iteration converged with), then back substitution.
    let mut inverses = Vec::with_capacity(s);
    for k in 0..s {
        let inv = m[k][k].clone().try_inverse().ok_or_else(singular)?;
        for i in k + 1..s {
            let l = product(&m[i][k], &inv);
            for j in k + 1..s {
                let update = product(&l, &m[k][j]);
                m[i][j] -= update;
            }
            let (phi, psi) = (product(&l, &r[k].phi), product(&l, &r[k].psi));
            r[i].phi -= phi;
            r[i].psi -= psi;
        }
        inverses.push(inv);
    }
    let mut d = r.clone();
    for k in (0..s).rev() {
        let mut acc = r[k].clone();
        for j in k + 1..s {
            acc.phi -= product(&m[k][j], &d[j].phi);
            acc.psi -= product(&m[k][j], &d[j].psi);
        }
        d[k] = Tangent {
            phi: product(&inverses[k], &acc.phi),
            psi: product(&inverses[k], &acc.psi),
        };
    }
    // W1 = W + h sum_i b_i (G_i + J_i D_i).
    let mut out = w.clone();
    for i in 0..s {
        let hb = h * tableau.b[i];
        out.phi += (&g[i].phi + product(&jacobians[i], &d[i].phi)) * hb;
        out.psi += (&g[i].psi + product(&jacobians[i], &d[i].psi)) * hb;
    }
    if out.phi.iter().chain(out.psi.iter()).all(|v| v.is_finite()) {
        Ok(out)
    } else {
        Err(singular())
    }
}
