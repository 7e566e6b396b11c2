//! The lifts that read a system's [`EulerPoincare`] metadata: the velocity from the system
//! (the inverse Legendre map `xi(mu, a)`), the algebra (names, structure constants, defining
//! matrices) from [`EulerPoincare::info`]. What each lift is for is in the
//! [parent module](super); why the adjoint lift with the Cayley midpoint keeps the spatial
//! momentum exactly is in docs/derivations.md, "Reconstruction".

use nalgebra::{Matrix3, Matrix4, SMatrix, SVector, Vector3};

use super::lifting::Reconstruction;
use crate::{Error, EulerPoincare, groups};

/// The adjoint representation `ad(e_i)`, `(ad e_i)_{kj} = c_ij^k`, of a `K`-dimensional algebra
/// from its nonzero structure constants `(i, j, k, c_ij^k)` (the format of
/// [`SystemInfo::structure_constants`](crate::SystemInfo)). Then `ad(xi) eta = [xi, eta]` and
/// `ad([x, y]) = [ad x, ad y]` (the Jacobi identity).
///
/// ```
/// use ep_core::groups::so3;
/// use ep_core::reconstruction::adjoint_matrices;
/// // so(3): [e_i, e_j] = eps_ijk e_k, so ad(e_i) = hat(e_i).
/// let c = [(0, 1, 2, 1.0), (1, 0, 2, -1.0), (1, 2, 0, 1.0), (2, 1, 0, -1.0),
///          (2, 0, 1, 1.0), (0, 2, 1, -1.0)];
/// let ad = adjoint_matrices::<3>(&c).unwrap();
/// assert_eq!(ad, so3::basis());
/// ```
///
/// Errors if an index is not below `K` or a constant is not finite.
pub fn adjoint_matrices<const K: usize>(
    structure_constants: &[(usize, usize, usize, f64)],
) -> Result<[SMatrix<f64, K, K>; K], Error> {
    let mut ad = [SMatrix::<f64, K, K>::zeros(); K];
    for &(i, j, k, c) in structure_constants {
        if i >= K || j >= K || k >= K || !c.is_finite() {
            return Err(Error::invalid(
                "structure_constants",
                format!("({i}, {j}, {k}, {c})"),
                format!("indices must be below the dimension {K} and constants finite"),
            ));
        }
        ad[i][(k, j)] += c;
    }
    Ok(ad)
}

/// The spatial momentum `Ad*_{g^-1} mu = Ad_g^{-T} mu` from the adjoint matrix `Ad_g` (as
/// returned by [`Reconstruction::adjoint`]) and the body momentum `mu`. For a system without
/// advected quantities it is conserved (Noether), and implicit midpoint with the
/// Cayley-midpoint adjoint lift keeps it exactly. `None` if `Ad_g` is numerically singular.
pub fn spatial_momentum<const K: usize>(
    ad_g: &SMatrix<f64, K, K>,
    mu: &SVector<f64, K>,
) -> Option<SVector<f64, K>> {
    groups::solve(&ad_g.transpose(), mu)
}

/// The momentum part `mu = (x_0..x_{K-1})` of a state `x = (mu, a)`.
pub fn momentum_part<const K: usize, const N: usize>(x: &SVector<f64, N>) -> SVector<f64, K> {
    SVector::<f64, K>::from_fn(|i, _| x.get(i).copied().unwrap_or(f64::NAN))
}

/// The first `K` components of the generated velocity, NaN where there are none (a NaN is
/// reported by the reconstruction as a non-finite state, never used silently).
fn velocity_part<S, const K: usize, const N: usize>(sys: &S, x: &SVector<f64, N>) -> SVector<f64, K>
where
    S: EulerPoincare<N> + ?Sized,
{
    let v = sys.velocity(x);
    SVector::<f64, K>::from_fn(|i, _| v.get(i).copied().unwrap_or(f64::NAN))
}

fn require_algebra<S, const N: usize>(sys: &S, allowed: &[&str], what: &str) -> Result<(), Error>
where
    S: EulerPoincare<N> + ?Sized,
{
    let info = sys.info();
    if allowed.contains(&info.algebra) {
        Ok(())
    } else {
        Err(Error::invalid(
            "algebra",
            format!("{} (of {})", info.algebra, info.name),
            format!(
                "{what} needs a system on {}; use `adjoint` for any other algebra",
                allowed.join(" or ")
            ),
        ))
    }
}

impl<F, const N: usize> Reconstruction<'_, F, N>
where
    F: EulerPoincare<N> + ?Sized,
{
    /// The attitude `R(t_n)` of a system on `so3` or `se3`, from `dR/dt = R hat(Omega)`
    /// with `Omega` the first three components of the generated velocity, starting from `r0`.
    ///
    /// ```
    /// use ep_core::prelude::*;
    /// use ep_core::nalgebra::{Matrix3, Vector3};
    /// use ep_core::reconstruction::{spatial_angular_momentum, Reconstruction, Scheme};
    /// #[euler_poincare(
    ///     algebra = so3,
    ///     velocity = [w1, w2, w3],
    ///     momentum = [p1, p2, p3],
    ///     lagrangian = 0.5 * (i1 * w1 * w1 + i2 * w2 * w2 + i3 * w3 * w3),
    /// )]
    /// struct Body { i1: f64, i2: f64, i3: f64 }
    /// let body = Body { i1: 2.0, i2: 1.0, i3: 2.0 / 3.0 };
    /// let pi0 = SVector::<f64, 3>::new(1.1f64.cos(), 0.0, 1.1f64.sin());
    /// let traj = Simulation::new(&body, pi0)
    ///     .method(Method::ImplicitMidpoint).dt(0.1).t_end(10.0).run()?;
    /// let r = Reconstruction::new(&body, &traj, Scheme::CayleyMidpoint)
    ///     .attitude(&Matrix3::identity())?;
    /// // The spatial angular momentum R Pi is kept exactly by this pairing.
    /// let pi = |x: &SVector<f64, 3>| Vector3::new(x[0], x[1], x[2]);
    /// let drift = (spatial_angular_momentum(&r[100], &pi(traj.last())) - pi(&pi0)).norm();
    /// assert!(drift < 1e-14);
    /// # Ok::<(), ep_core::Error>(())
    /// ```
    pub fn attitude(&self, r0: &Matrix3<f64>) -> Result<Vec<Matrix3<f64>>, Error> {
        require_algebra(self.field, &["so3", "se3"], "attitude")?;
        let sys = self.field;
        self.so3(|x| Vector3::from(velocity_part::<F, 3, N>(sys, x)), r0)
    }

    /// The rigid motion `g(t_n) = [[R, x], [0, 1]]` of a system on `se3`, from
    /// `dg/dt = g xi` with the generated velocity `xi = (Omega, v)`, starting from `g0`.
    pub fn rigid_motion(&self, g0: &Matrix4<f64>) -> Result<Vec<Matrix4<f64>>, Error> {
        require_algebra(self.field, &["se3"], "rigid_motion")?;
        let sys = self.field;
        self.se3(|x| velocity_part::<F, 6, N>(sys, x), g0)
    }

    /// The group motion `g(t_n)` in the defining representation of a built-in algebra (the
    /// `D x D` matrices of [`SystemInfo::matrices`](crate::SystemInfo::matrices): 3x3 for so3,
    /// 4x4 for se3 and so31, 5x5 for poincare), from `dg/dt = g xi` with the generated velocity
    /// and the general matrix exponential and Cayley transform, starting from `g0`. For so3 and
    /// se3 it agrees with [`attitude`](Self::attitude) and [`rigid_motion`](Self::rigid_motion)
    /// (which use the closed forms); it also serves so31 and poincare. An algebra declared by
    /// brackets has no defining matrices: use [`adjoint`](Self::adjoint).
    pub fn defining<const K: usize, const D: usize>(
        &self,
        g0: &SMatrix<f64, D, D>,
    ) -> Result<Vec<SMatrix<f64, D, D>>, Error> {
        let info = self.field.info();
        if info.matrices.is_empty() {
            return Err(Error::invalid(
                "algebra",
                format!("{} (of {})", info.algebra, info.name),
                "an algebra declared by brackets has no defining matrices; use `adjoint`",
            ));
        }
        if info.group_dim != D || info.matrices.iter().any(|m| m.len() != D * D) {
            return Err(Error::invalid(
                "D",
                D,
                format!(
                    "the defining matrices of {} are {g} x {g}",
                    info.algebra,
                    g = info.group_dim
                ),
            ));
        }
        if info.matrices.len() != K || info.basis.len() != K {
            return Err(Error::invalid(
                "K",
                K,
                format!(
                    "the algebra of {} has dimension {}",
                    info.name,
                    info.basis.len()
                ),
            ));
        }
        let basis: [SMatrix<f64, D, D>; K] =
            std::array::from_fn(|i| SMatrix::<f64, D, D>::from_row_slice(info.matrices[i]));
        let sys = self.field;
        self.matrix(&basis, |x| velocity_part::<F, K, N>(sys, x), g0)
    }

    /// The path `Ad_{g(t_n)}` in the adjoint representation of the system's algebra (dimension
    /// `K`, checked), from `d Ad_g/dt = Ad_g ad(xi)` with the generated velocity, starting from
    /// `ad_g0` (the identity for `g(0) = e`). Works for every algebra, including ones declared
    /// by brackets; with [`Scheme::CayleyMidpoint`](super::Scheme::CayleyMidpoint) after
    /// implicit midpoint it keeps [`spatial_momentum`] to round-off.
    pub fn adjoint<const K: usize>(
        &self,
        ad_g0: &SMatrix<f64, K, K>,
    ) -> Result<Vec<SMatrix<f64, K, K>>, Error> {
        let info = self.field.info();
        if info.basis.len() != K {
            return Err(Error::invalid(
                "K",
                K,
                format!(
                    "the algebra of {} has dimension {}",
                    info.name,
                    info.basis.len()
                ),
            ));
        }
        let basis = adjoint_matrices::<K>(info.structure_constants)?;
        let sys = self.field;
        self.matrix(&basis, |x| velocity_part::<F, K, N>(sys, x), ad_g0)
    }
}
