//! RKMK4 for a state that carries its group element (`group = [..]`, see docs/ARCHITECTURE.md,
//! "Group dependence"): `x = (y, g)` with `y = (mu, a)` and `g` row by row of the defining
//! matrices, `dy/dt = f_y(x)`, `dg/dt = g rho(xi(x))`.
//!
//! A Lagrangian that depends on g adds the torque `T_e^*L_g(dl/dg)` to `dmu/dt`, so the momentum
//! leaves its coadjoint orbit and the coadjoint action of [`OrbitAlgebra`](crate::orbit_algebra)
//! does not describe its motion. The state then lives on the product `R^m × G`, a homogeneous
//! space of the group `R^m × G` (translations times right multiplication), and RKMK on that
//! group (Munthe-Kaas 1998) is: RK4 in `y`, where the algebra is abelian and `dexp` is the
//! identity, and RKMK in `g`:
//!
//! ```text
//! g(t_n + s) = g_n exp(Theta(s)),   Theta' = dexp^{-1}_{-Theta}(xi) = xi + [Theta, xi]/2 + [Theta, [Theta, xi]]/12 + ..
//! ```
//!
//! (from `d/dt exp(Theta) = exp(Theta) dexp_{-Theta}(Theta')`). Every stage and the update put g
//! on the group by an exact exponential, so `g` stays on it to round-off (`g g^T = 1` for SO(3),
//! `g^T eta g = eta` for the Lorentz group) with an explicit method.

use nalgebra::SMatrix;

use crate::dim::{DefaultAllocator, Dim, DimAlloc, OVector, zeros};

use crate::groups::expm;
use crate::{Error, SystemInfo};

/// The group block of a state and the algebra's brackets, precomputed once per run.
#[derive(Debug, Clone)]
pub(crate) struct GroupProduct {
    /// The algebra's dimension: `xi` is the first `n` entries of the coadjoint generator.
    n: usize,
    /// Index of `g_11` in the state.
    offset: usize,
    /// The size of the defining matrices.
    dim: usize,
    /// The rows of g in the state: `dim`, or `dim - 1` for an affine group (se3, poincare),
    /// whose constant last row `(0, .., 0, 1)` is left out.
    rows: usize,
    /// The defining matrices, one `dim × dim` row-major slice per basis element.
    matrices: &'static [&'static [f64]],
    /// The nonzero structure constants `(i, j, k, c)`: `[e_i, e_j] = c e_k`.
    structure: &'static [(usize, usize, usize, f64)],
}

fn layout(info: &SystemInfo, why: String) -> Error {
    Error::invalid(
        "method",
        "rkmk4",
        format!(
            "rkmk4 cannot step the group entries of {}: {why}",
            info.name
        ),
    )
}

impl GroupProduct {
    /// The block for `info`'s group entries in an `n_state`-component state, when it has any.
    pub(crate) fn from_info(info: &SystemInfo, n_state: usize) -> Result<Option<Self>, Error> {
        if info.group.is_empty() {
            return Ok(None);
        }
        let dim = info.group_dim;
        if !(3..=5).contains(&dim) || info.matrices.len() != info.basis.len() {
            return Err(layout(
                info,
                format!(
                    "its defining matrices are {dim}×{dim} for {} basis elements",
                    info.basis.len()
                ),
            ));
        }
        let entries = info.group.len();
        let rows = entries / dim;
        if rows * dim != entries || !(rows == dim || rows + 1 == dim) || entries > n_state {
            return Err(layout(
                info,
                format!("{entries} group entries do not fill rows of {dim}"),
            ));
        }
        Ok(Some(GroupProduct {
            n: info.basis.len(),
            offset: n_state - entries,
            dim,
            rows,
            matrices: info.matrices,
            structure: info.structure_constants,
        }))
    }

    /// Index of `g_11` in the state.
    pub(crate) fn offset(&self) -> usize {
        self.offset
    }

    /// `[u, v]` in the basis, from the structure constants.
    pub(crate) fn bracket<D: Dim>(
        &self,
        u: &OVector<f64, D>,
        v: &OVector<f64, D>,
    ) -> OVector<f64, D>
    where
        DefaultAllocator: DimAlloc<D>,
    {
        let mut out = zeros(u.shape_generic().0);
        for &(i, j, k, c) in self.structure {
            out[k] += c * u[i] * v[j];
        }
        out
    }

    /// `dexp^{-1}_{-theta}(xi) = xi + [theta, xi]/2 + [theta, [theta, xi]]/12`, enough for order 4
    /// (the next term is `O(h^5)`); `theta` and `xi` are the first `n` entries.
    pub(crate) fn dexp_inv<D: Dim>(
        &self,
        theta: &OVector<f64, D>,
        xi: &OVector<f64, D>,
    ) -> OVector<f64, D>
    where
        DefaultAllocator: DimAlloc<D>,
    {
        let once = self.bracket(theta, xi);
        let twice = self.bracket(theta, &once);
        xi + once * 0.5 + twice * (1.0 / 12.0)
    }

    /// `xi`: the first `n` entries of the coadjoint generator, zero elsewhere.
    pub(crate) fn algebra_part<D: Dim>(&self, z: &OVector<f64, D>) -> OVector<f64, D>
    where
        DefaultAllocator: DimAlloc<D>,
    {
        OVector::<f64, D>::from_fn_generic(z.shape_generic().0, nalgebra::U1, |k, _| {
            if k < self.n { z[k] } else { 0.0 }
        })
    }

    /// `g exp(rho(theta))` written back into the group entries of `x` (`theta` the first `n`
    /// entries); `None` when the exponential is not finite.
    pub(crate) fn move_group<D: Dim>(
        &self,
        x: &OVector<f64, D>,
        theta: &OVector<f64, D>,
    ) -> Option<OVector<f64, D>>
    where
        DefaultAllocator: DimAlloc<D>,
    {
        match self.dim {
            3 => self.move_group_d::<D, 3>(x, theta),
            4 => self.move_group_d::<D, 4>(x, theta),
            5 => self.move_group_d::<D, 5>(x, theta),
            _ => None,
        }
    }

    /// `g rho(theta)` in the group entries of the result (zero elsewhere): the velocity of g under
    /// `theta`, to first order (`theta` the first `n` entries).
    pub(crate) fn group_velocity<D: Dim>(
        &self,
        x: &OVector<f64, D>,
        theta: &OVector<f64, D>,
    ) -> OVector<f64, D>
    where
        DefaultAllocator: DimAlloc<D>,
    {
        let d = self.dim;
        let mut out = zeros(x.shape_generic().0);
        for r in 0..self.rows {
            for c in 0..d {
                let mut v = 0.0;
                for m in 0..d {
                    let g_rm = x[self.offset + r * d + m];
                    let rho_mc: f64 = (0..self.n)
                        .map(|i| theta[i] * self.matrices[i][m * d + c])
                        .sum();
                    v += g_rm * rho_mc;
                }
                out[self.offset + r * d + c] = v;
            }
        }
        out
    }

    fn move_group_d<D: Dim, const G: usize>(
        &self,
        x: &OVector<f64, D>,
        theta: &OVector<f64, D>,
    ) -> Option<OVector<f64, D>>
    where
        DefaultAllocator: DimAlloc<D>,
    {
        let generator = SMatrix::<f64, G, G>::from_fn(|r, c| {
            (0..self.n)
                .map(|i| theta[i] * self.matrices[i][r * G + c])
                .sum()
        });
        let step = expm::<nalgebra::Const<G>>(&generator)?;
        // The affine groups' last row is the constant (0, .., 0, 1).
        let g = SMatrix::<f64, G, G>::from_fn(|r, c| {
            if r < self.rows {
                x[self.offset + r * G + c]
            } else if c + 1 == G {
                1.0
            } else {
                0.0
            }
        });
        let moved = g * step;
        let mut out = x.clone();
        for r in 0..self.rows {
            for c in 0..G {
                out[self.offset + r * G + c] = moved[(r, c)];
            }
        }
        out.iter().all(|v| v.is_finite()).then_some(out)
    }
}
