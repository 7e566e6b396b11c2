//! Runge–Kutta–Munthe-Kaas of order 4 on the coadjoint orbit ([`Method::Rkmk4`]).
//!
//! The flow is `dx/dt = A(z(x)) x` with `z = (xi, dl/da)` the system's
//! [`coadjoint_generator`](crate::LiePoisson::coadjoint_generator) and `A` the coadjoint action
//! ([`OrbitAlgebra`]). RKMK writes `x(t_n + s) = exp(A(Theta(s))) x_n` and integrates
//! `Theta' = dexp^{-1}_Theta (h z(exp(A(Theta)) x_n))` with the classical RK4 tableau in the
//! algebra (Munthe-Kaas, "Runge–Kutta methods on Lie groups", BIT 38 (1998); Iserles,
//! Munthe-Kaas, Nørsett, Zanna, "Lie-group methods", Acta Numerica 9 (2000), §4.2):
//!
//! ```text
//! k1 = h z(x_n)
//! u2 = k1/2,  k2 = dexpinv(u2, h z(exp(u2) x_n))
//! u3 = k2/2,  k3 = dexpinv(u3, h z(exp(u3) x_n))
//! u4 = k3,    k4 = dexpinv(u4, h z(exp(u4) x_n))
//! Theta = (k1 + 2 k2 + 2 k3 + k4)/6,   x_{n+1} = exp(A(Theta)) x_n
//! ```
//!
//! Every stage and the update are coadjoint actions, so `x_{n+1}` lies on the orbit of `x_n` and
//! every Casimir is kept to round-off, for any algebra; the energy is not kept exactly (its error
//! is `O(h^4)` over a fixed interval).
//!
//! [`Method::Rkmk4`]: crate::Method::Rkmk4

use super::FixedStepper;
use super::group_product::GroupProduct;
use super::lie_mode::{LieMode, no_generator};
use crate::dim::{DefaultAllocator, Dim, DimAlloc, OVector, VectorFieldOf};
use crate::orbit_algebra::OrbitAlgebra;
use crate::{Error, Stats};

const SIXTH: f64 = 1.0 / 6.0;

/// The RKMK4 stepper with its run's precomputed algebra.
#[derive(Debug, Clone)]
pub(crate) struct Rkmk4<D: Dim>
where
    DefaultAllocator: DimAlloc<D>,
{
    mode: LieMode<D>,
}

impl<D: Dim> Rkmk4<D>
where
    DefaultAllocator: DimAlloc<D>,
{
    /// The stepper for `field`, or [`Error::InvalidSetting`] (`method`) when the field is not a
    /// Lie–Poisson system with metadata or its state has components the algebra does not move.
    pub(crate) fn for_field<F: VectorFieldOf<D> + ?Sized>(
        field: &F,
        t0: f64,
        x0: &OVector<f64, D>,
    ) -> Result<Self, Error> {
        Ok(Rkmk4 {
            mode: LieMode::for_field("rkmk4", field, t0, x0)?,
        })
    }

    /// [`for_field`](Self::for_field) for a state whose entries from `group.offset` on are a
    /// group element, row by row of the defining representation.
    #[cfg(test)]
    pub(crate) fn with_group<F: VectorFieldOf<D> + ?Sized>(
        field: &F,
        t0: f64,
        x0: &OVector<f64, D>,
        group: Option<crate::orbit_algebra::GroupBlock>,
    ) -> Result<Self, Error> {
        Ok(Rkmk4 {
            mode: LieMode::with_group("rkmk4", field, t0, x0, group)?,
        })
    }

    fn generator<F: VectorFieldOf<D> + ?Sized>(
        field: &F,
        t: f64,
        x: &OVector<f64, D>,
        stats: &mut Stats,
    ) -> Result<OVector<f64, D>, Error> {
        stats.evaluations += 1;
        field
            .field_algebra_generator(t, x)
            .ok_or_else(|| no_generator("rkmk4", "this system stopped giving a generating element"))
    }
}

impl<D: Dim> Rkmk4<D>
where
    DefaultAllocator: DimAlloc<D>,
{
    /// One step on the coadjoint orbit.
    fn orbit_step<F: VectorFieldOf<D> + ?Sized>(
        alg: &OrbitAlgebra<D>,
        field: &F,
        t: f64,
        h: f64,
        x: &OVector<f64, D>,
        step: usize,
        stats: &mut Stats,
    ) -> Result<OVector<f64, D>, Error> {
        let non_finite = || Error::NonFiniteState { t, step };
        let half = 0.5 * h;
        // The stages need exp(A(u)) x only; the update is the full exponential.
        let flow = |u: &OVector<f64, D>| alg.exp_times(u, x).ok_or_else(non_finite);
        let k1 = Self::generator(field, t, x, stats)? * h;
        let u2 = &k1 * 0.5;
        let k2 = alg.dexp_inv(
            &u2,
            &(Self::generator(field, t + half, &flow(&u2)?, stats)? * h),
        );
        let u3 = &k2 * 0.5;
        let k3 = alg.dexp_inv(
            &u3,
            &(Self::generator(field, t + half, &flow(&u3)?, stats)? * h),
        );
        let u4 = &k3;
        let k4 = alg.dexp_inv(u4, &(Self::generator(field, t + h, &flow(u4)?, stats)? * h));
        let theta = (k1 + (k2 + &k3) * 2.0 + k4) * SIXTH;
        Ok(alg.exp_action(&theta).ok_or_else(non_finite)? * x - x)
    }

    /// One step on `R^m × G`: RK4 in the momenta and advected quantities, RKMK4 in g.
    #[allow(clippy::too_many_arguments)]
    fn group_step<F: VectorFieldOf<D> + ?Sized>(
        group: &GroupProduct,
        field: &F,
        t: f64,
        h: f64,
        x: &OVector<f64, D>,
        step: usize,
        stats: &mut Stats,
    ) -> Result<OVector<f64, D>, Error> {
        let non_finite = || Error::NonFiniteState { t, step };
        let offset = group.offset();
        // (h f_y(x), h xi(x)) at a stage: the rate of the vector part and the algebra element.
        let mut rates = |s: f64, at: &OVector<f64, D>| -> Result<_, Error> {
            stats.evaluations += 1;
            let mut f = at.clone();
            field.derivative_into(s, at, &mut f);
            let y =
                OVector::<f64, D>::from_fn_generic(at.shape_generic().0, nalgebra::U1, |k, _| {
                    if k < offset { h * f[k] } else { 0.0 }
                });
            let xi = group.algebra_part(&Self::generator(field, s, at, stats)?) * h;
            Ok((y, xi))
        };
        let stage = |uy: &OVector<f64, D>, ut: &OVector<f64, D>| {
            group.move_group(&(x + uy), ut).ok_or_else(non_finite)
        };
        let half = 0.5 * h;
        let (k1y, k1t) = rates(t, x)?;
        let (u2y, u2t) = (&k1y * 0.5, &k1t * 0.5);
        let (k2y, xi2) = rates(t + half, &stage(&u2y, &u2t)?)?;
        let k2t = group.dexp_inv(&u2t, &xi2);
        let (u3y, u3t) = (&k2y * 0.5, &k2t * 0.5);
        let (k3y, xi3) = rates(t + half, &stage(&u3y, &u3t)?)?;
        let k3t = group.dexp_inv(&u3t, &xi3);
        let (k4y, xi4) = rates(t + h, &stage(&k3y, &k3t)?)?;
        let k4t = group.dexp_inv(&k3t, &xi4);
        let theta_y = (k1y + (k2y + &k3y) * 2.0 + k4y) * SIXTH;
        let theta_t = (k1t + (k2t + &k3t) * 2.0 + k4t) * SIXTH;
        Ok(stage(&theta_y, &theta_t)? - x)
    }
}

impl<D: Dim> FixedStepper<D> for Rkmk4<D>
where
    DefaultAllocator: DimAlloc<D>,
{
    fn step<F: VectorFieldOf<D> + ?Sized>(
        &mut self,
        field: &F,
        t: f64,
        h: f64,
        x: &OVector<f64, D>,
        step: usize,
        stats: &mut Stats,
        increment: &mut OVector<f64, D>,
    ) -> Result<(), Error> {
        *increment = match &self.mode {
            LieMode::Orbit(alg) => Self::orbit_step(alg, field, t, h, x, step, stats),
            LieMode::Group(group) => Self::group_step(group, field, t, h, x, step, stats),
        }?;
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::integrators::rk4::Rk4;
    use crate::orbit_algebra::GroupBlock;
    use crate::orbit_algebra::tests::{SO3_INFO, SO3_MATRICES};
    use crate::{LiePoisson, SystemInfo};
    use nalgebra::{Matrix3, SMatrix, SVector, Vector3};

    static SO3: SystemInfo = SystemInfo {
        name: "body-with-rotation",
        ..SO3_INFO
    };

    /// A free rigid body with its attitude in the state, written by hand: `Pi' = Pi × Omega`,
    /// `R' = R hat(Omega)`, `R` row by row after `Pi`, the layout of `group = [..]` entries in the state.
    struct BodyWithRotation;

    impl BodyWithRotation {
        fn omega(x: &SVector<f64, 12>) -> Vector3<f64> {
            Vector3::new(x[0] / 2.0, x[1], x[2] * 1.5)
        }
    }

    impl LiePoisson<12> for BodyWithRotation {
        fn rhs(&self, x: &SVector<f64, 12>) -> SVector<f64, 12> {
            let w = Self::omega(x);
            let pi = Vector3::new(x[0], x[1], x[2]);
            let r = Matrix3::from_fn(|i, j| x[3 + 3 * i + j]);
            let dr = r * crate::groups::so3::hat(&w);
            let dpi = pi.cross(&w);
            SVector::<f64, 12>::from_fn(|k, _| {
                if k < 3 {
                    dpi[k]
                } else {
                    dr[((k - 3) / 3, (k - 3) % 3)]
                }
            })
        }
        fn jacobian(&self, _x: &SVector<f64, 12>) -> SMatrix<f64, 12, 12> {
            SMatrix::zeros()
        }
        fn energy(&self, x: &SVector<f64, 12>) -> f64 {
            0.5 * Self::omega(x).dot(&Vector3::new(x[0], x[1], x[2]))
        }
        fn conserved(&self, _x: &SVector<f64, 12>) -> Vec<f64> {
            Vec::new()
        }
        fn conserved_names(&self) -> &'static [&'static str] {
            &[]
        }
        fn velocity(&self, x: &SVector<f64, 12>) -> Vec<f64> {
            Self::omega(x).as_slice().to_vec()
        }
        fn equations_latex(&self) -> &'static str {
            ""
        }
        fn coadjoint_generator(&self, x: &SVector<f64, 12>) -> Option<SVector<f64, 12>> {
            let w = Self::omega(x);
            Some(SVector::<f64, 12>::from_fn(
                |k, _| if k < 3 { w[k] } else { 0.0 },
            ))
        }
        fn system_info(&self) -> Option<&'static SystemInfo> {
            Some(&SO3)
        }
    }

    fn orthogonality_defect(x: &SVector<f64, 12>) -> f64 {
        let r = Matrix3::from_fn(|i, j| x[3 + 3 * i + j]);
        (r.transpose() * r - Matrix3::identity()).amax()
    }

    /// With the group block, Rkmk4 keeps `R` on SO(3) to round-off over 2000 steps of 0.05,
    /// where RK4 drifts off it; and without the block the 12-component state is refused.
    #[test]
    fn group_entries_stay_on_the_group() {
        let body = BodyWithRotation;
        let mut x0 = SVector::<f64, 12>::zeros();
        x0[0] = 0.4;
        x0[1] = -0.8;
        x0[2] = 0.6;
        for i in 0..3 {
            x0[3 + 4 * i] = 1.0;
        }
        let block = GroupBlock {
            offset: 3,
            matrices: &SO3_MATRICES,
            dim: 3,
        };
        let mut stats = Stats::default();
        let mut rkmk = Rkmk4::with_group(&body, 0.0, &x0, Some(block)).unwrap();
        let (mut x, mut y) = (x0, x0);
        let mut rk4 = Rk4::new(nalgebra::Const::<12>);
        let mut increment = x0;
        for k in 1..=2000 {
            rkmk.step(&body, 0.0, 0.05, &x, k, &mut stats, &mut increment)
                .unwrap();
            x += increment;
            rk4.step(&body, 0.0, 0.05, &y, k, &mut stats, &mut increment)
                .unwrap();
            y += increment;
        }
        let (on, off) = (orthogonality_defect(&x), orthogonality_defect(&y));
        assert!(on < 1e-13, "rkmk4: {on:e}");
        assert!(off > 1e-9, "rk4 should drift off SO(3): {off:e}");
        // The two agree as trajectories (same flow, both of order 4).
        assert!((x - y).amax() < 1e-3, "{}", (x - y).amax());
        assert!(Rkmk4::for_field(&body, 0.0, &x0).is_err());
    }
}
