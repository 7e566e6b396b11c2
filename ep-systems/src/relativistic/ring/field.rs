//! The storage-ring field: a uniform vertical `B` and a continuous electrostatic quadrupole.
//!
//! Natural units of the [`ExternalField`] convention (`c = 1`): with `r = sqrt(x^2 + z^2)` and
//! `rho = r - R0`, the potential is `phi = (kappa / 2) (y^2 - rho^2)`, so
//!
//! ```text
//! E = -grad phi = kappa (rho x / r, -y, rho z / r),   B = (0, B0, 0),
//! ```
//!
//! and `kappa = sign(e) n beta_m B0 / R0` focuses the stored particle vertically (`e E_y =
//! -|e kappa| y`) whatever the sign of its charge. The gradient and the second gradient are
//! written out (the Jacobians of the seed model need them exactly); the field is singular on the
//! axis `r = 0`, far outside any orbit, where it returns non-finite numbers and the integrator
//! stops with [`ep_core::Error::NonFiniteState`].

use ep_core::Error;
use ep_core::nalgebra::{Matrix4, Vector3, Vector4};

use crate::relativistic::fields::{ExternalField, field_tensor};

/// The pinned ring field: uniform `B0` along `+y`, quadrupole of strength `kappa` about the
/// circle `r = R0` in the `x-z` plane.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RingField {
    b0: f64,
    radius: f64,
    kappa: f64,
}

impl RingField {
    /// The field of a ring of nominal radius `radius` in a vertical field `b0 > 0`, with field
    /// index `n` for a particle of velocity `beta` and charge sign `charge_sign` (`kappa =
    /// sign n beta b0 / radius`). Errors unless `b0 > 0`, `radius > 0`, `0 < n < 1` (both
    /// planes stable) and `0 < beta < 1`.
    pub fn new(
        b0: f64,
        radius: f64,
        field_index: f64,
        beta: f64,
        charge_sign: f64,
    ) -> Result<Self, Error> {
        if !(b0.is_finite() && b0 > 0.0) {
            return Err(Error::invalid("field", b0, "must be finite and > 0"));
        }
        if !(radius.is_finite() && radius > 0.0) {
            return Err(Error::invalid("radius", radius, "must be finite and > 0"));
        }
        if !(field_index > 0.0 && field_index < 1.0) {
            return Err(Error::invalid(
                "field index n",
                field_index,
                "must be in (0, 1): n <= 0 defocuses vertically, n >= 1 radially",
            ));
        }
        if !(beta > 0.0 && beta < 1.0) {
            return Err(Error::invalid("beta", beta, "must be in (0, 1)"));
        }
        let sign = if charge_sign < 0.0 { -1.0 } else { 1.0 };
        Ok(RingField {
            b0,
            radius,
            kappa: sign * field_index * beta * b0 / radius,
        })
    }

    /// The vertical field `B0`.
    pub fn b0(&self) -> f64 {
        self.b0
    }

    /// The nominal radius `R0`.
    pub fn radius(&self) -> f64 {
        self.radius
    }

    /// The quadrupole strength `kappa` (signed with the charge).
    pub fn kappa(&self) -> f64 {
        self.kappa
    }

    /// The same ring with the quadrupole strength scaled by `scale`: a station of a lattice
    /// covering the fraction `F` of the circumference is `scaled(1 / F)`, the field-free arc
    /// between stations `scaled(0)` (see [`Lattice`](super::Lattice)). Each is smooth
    /// everywhere: the tracker continues an element's field past its edge within the step that
    /// crosses it and restarts at the edge with the next element.
    pub fn scaled(&self, scale: f64) -> RingField {
        RingField {
            kappa: self.kappa * scale,
            ..*self
        }
    }

    /// The potential `phi = (kappa / 2) (y^2 - rho^2)` at the point `(x, y, z)`.
    pub fn potential(&self, x: f64, y: f64, z: f64) -> f64 {
        let rho = (x * x + z * z).sqrt() - self.radius;
        0.5 * self.kappa * (y * y - rho * rho)
    }

    /// The electric field at `(x, y, z)`.
    pub fn electric(&self, x: f64, y: f64, z: f64) -> Vector3<f64> {
        let r = (x * x + z * z).sqrt();
        let k = self.kappa * (1.0 - self.radius / r);
        Vector3::new(k * x, -self.kappa * y, k * z)
    }
}

impl ExternalField for RingField {
    fn tensor(&self, z: &Vector4<f64>) -> Matrix4<f64> {
        field_tensor(
            &self.electric(z[1], z[2], z[3]),
            &Vector3::new(0.0, self.b0, 0.0),
        )
    }

    fn gradient(&self, z: &Vector4<f64>) -> [Matrix4<f64>; 4] {
        let (x, zz, k, r0) = (z[1], z[3], self.kappa, self.radius);
        let r = x.hypot(zz);
        let r3 = r * r * r;
        // E_x = k (x - R0 x / r), E_z = k (z - R0 z / r), E_y = -k y.
        let mixed = k * r0 * x * zz / r3;
        let de_dx = Vector3::new(k * (1.0 - r0 * zz * zz / r3), 0.0, mixed);
        let de_dz = Vector3::new(mixed, 0.0, k * (1.0 - r0 * x * x / r3));
        let zero = Vector3::zeros();
        [
            Matrix4::zeros(),
            field_tensor(&de_dx, &zero),
            field_tensor(&Vector3::new(0.0, -k, 0.0), &zero),
            field_tensor(&de_dz, &zero),
        ]
    }

    fn second_gradient(&self, z: &Vector4<f64>) -> [[Matrix4<f64>; 4]; 4] {
        let (x, zz, k, r0) = (z[1], z[3], self.kappa, self.radius);
        let r = x.hypot(zz);
        let r5 = r.powi(5);
        // Second derivatives of x / r and z / r; E_x and E_z carry -k R0 times them.
        let (xx, xz, zzz) = (
            -3.0 * x * zz * zz / r5,
            zz * (2.0 * x * x - zz * zz) / r5,
            x * (2.0 * zz * zz - x * x) / r5,
        );
        let (zxx, zxz, zzz2) = (
            zz * (2.0 * x * x - zz * zz) / r5,
            x * (2.0 * zz * zz - x * x) / r5,
            -3.0 * zz * x * x / r5,
        );
        let s = -k * r0;
        let zero = Vector3::zeros();
        let t = |ex: f64, ez: f64| field_tensor(&Vector3::new(s * ex, 0.0, s * ez), &zero);
        let mut out = [[Matrix4::zeros(); 4]; 4];
        out[1][1] = t(xx, zxx);
        out[1][3] = t(xz, zxz);
        out[3][1] = out[1][3];
        out[3][3] = t(zzz, zzz2);
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn ring() -> RingField {
        RingField::new(1.0, 29.3, 0.108, 0.9994, 1.0).unwrap()
    }

    /// Independent path: central differences of the potential and of the field.
    #[test]
    fn field_is_minus_grad_phi_and_gradients_match_differences() {
        let f = ring();
        let p = Vector4::new(0.0, 21.0, 0.03, -20.1);
        let h = 1e-5;
        let e = f.electric(p[1], p[2], p[3]);
        for i in 0..3 {
            let mut a = [p[1], p[2], p[3]];
            let mut b = a;
            a[i] += h;
            b[i] -= h;
            let d = (f.potential(a[0], a[1], a[2]) - f.potential(b[0], b[1], b[2])) / (2.0 * h);
            assert!((e[i] + d).abs() < 1e-9, "E_{i}: {} vs {}", e[i], -d);
        }
        let g = f.gradient(&p);
        let gg = f.second_gradient(&p);
        for s in 0..4 {
            let (mut a, mut b) = (p, p);
            a[s] += h;
            b[s] -= h;
            let d = (f.tensor(&a) - f.tensor(&b)) / (2.0 * h);
            assert!((g[s] - d).norm() < 1e-9, "gradient {s}");
            let (ga, gb) = (f.gradient(&a), f.gradient(&b));
            for q in 0..4 {
                let d2 = (ga[q] - gb[q]) / (2.0 * h);
                assert!((gg[s][q] - d2).norm() < 1e-9, "second gradient {s} {q}");
            }
        }
    }

    #[test]
    fn bad_parameters_are_errors() {
        assert!(RingField::new(1.0, 7.0, 1.2, 0.9, 1.0).is_err());
        assert!(RingField::new(-1.0, 7.0, 0.1, 0.9, 1.0).is_err());
        assert!(RingField::new(1.0, 0.0, 0.1, 0.9, 1.0).is_err());
        assert!(RingField::new(1.0, 7.0, 0.1, 1.0, 1.0).is_err());
    }
}
