//! External electromagnetic fields, given at run time as the mixed tensor `F^mu_nu(z)` and its
//! derivatives.
//!
//! Convention (natural units, `c = 1`, metric `diag(-1, 1, 1, 1)`): `F_{mu nu} = d_mu A_nu -
//! d_nu A_mu` with `A^mu = (phi, A)`, so `F^0_i = F^i_0 = E_i` and `F^i_j = eps_ijk B_k`. Then
//! the Lorentz force is `m du^mu/dtau = e F^mu_nu u^nu`, i.e. `dp/dt = e (E + v x B)`.

use ep_core::Error;
use ep_core::nalgebra::{Matrix4, Vector3, Vector4};

use super::real::Real;
use super::tensor::{M4, V4, zero44};

/// An external field: `F^mu_nu(z)`, its gradient `d_sigma F^mu_nu(z)` and (for exact
/// Jacobians) its second derivatives.
pub trait ExternalField {
    /// The mixed field tensor `F^mu_nu` at the event `z = (t, x, y, z)`.
    fn tensor(&self, z: &Vector4<f64>) -> Matrix4<f64>;

    /// `d_sigma F^mu_nu` at `z`: entry `sigma` is the matrix `d F / d z^sigma`.
    fn gradient(&self, z: &Vector4<f64>) -> [Matrix4<f64>; 4];

    /// `d_rho d_sigma F^mu_nu` at `z`, used only for exact Jacobians of the Stern–Gerlach term.
    /// The default is central differences of [`gradient`](Self::gradient) (accurate to about
    /// `1e-10` relative); an inexact Jacobian only slows Newton, it does not change the solution.
    fn second_gradient(&self, z: &Vector4<f64>) -> [[Matrix4<f64>; 4]; 4] {
        let mut out = [[Matrix4::zeros(); 4]; 4];
        for rho in 0..4 {
            let h = 1e-5 * (1.0 + z[rho].abs());
            let (mut zp, mut zm) = (*z, *z);
            zp[rho] += h;
            zm[rho] -= h;
            let (gp, gm) = (self.gradient(&zp), self.gradient(&zm));
            for sigma in 0..4 {
                out[rho][sigma] = (gp[sigma] - gm[sigma]) / (zp[rho] - zm[rho]);
            }
        }
        out
    }

    /// Whether the field is the same everywhere (then the gradient terms are skipped).
    fn is_uniform(&self) -> bool {
        false
    }
}

impl<F: ExternalField + ?Sized> ExternalField for &F {
    fn tensor(&self, z: &Vector4<f64>) -> Matrix4<f64> {
        (**self).tensor(z)
    }
    fn gradient(&self, z: &Vector4<f64>) -> [Matrix4<f64>; 4] {
        (**self).gradient(z)
    }
    fn second_gradient(&self, z: &Vector4<f64>) -> [[Matrix4<f64>; 4]; 4] {
        (**self).second_gradient(z)
    }
    fn is_uniform(&self) -> bool {
        (**self).is_uniform()
    }
}

/// The mixed tensor of fields `E` and `B`: `F^0_i = F^i_0 = E_i`, `F^i_j = eps_ijk B_k`.
pub fn field_tensor(e: &Vector3<f64>, b: &Vector3<f64>) -> Matrix4<f64> {
    Matrix4::new(
        0.0, e[0], e[1], e[2], //
        e[0], 0.0, b[2], -b[1], //
        e[1], -b[2], 0.0, b[0], //
        e[2], b[1], -b[0], 0.0,
    )
}

/// `(E, B)` read back from a mixed field tensor.
pub fn electric_magnetic(f: &Matrix4<f64>) -> (Vector3<f64>, Vector3<f64>) {
    (
        Vector3::new(f[(1, 0)], f[(2, 0)], f[(3, 0)]),
        Vector3::new(f[(2, 3)], f[(3, 1)], f[(1, 2)]),
    )
}

/// A field that is the same at every event (any constant `F`: pure `E`, pure `B`, or both).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct UniformField {
    /// Electric field.
    pub e: Vector3<f64>,
    /// Magnetic field.
    pub b: Vector3<f64>,
}

impl UniformField {
    /// The field with electric part `e` and magnetic part `b`.
    pub fn new(e: Vector3<f64>, b: Vector3<f64>) -> Self {
        UniformField { e, b }
    }

    /// A pure magnetic field.
    pub fn magnetic(b: Vector3<f64>) -> Self {
        UniformField {
            e: Vector3::zeros(),
            b,
        }
    }

    /// A pure electric field.
    pub fn electric(e: Vector3<f64>) -> Self {
        UniformField {
            e,
            b: Vector3::zeros(),
        }
    }
}

impl ExternalField for UniformField {
    fn tensor(&self, _z: &Vector4<f64>) -> Matrix4<f64> {
        field_tensor(&self.e, &self.b)
    }
    fn gradient(&self, _z: &Vector4<f64>) -> [Matrix4<f64>; 4] {
        [Matrix4::zeros(); 4]
    }
    fn second_gradient(&self, _z: &Vector4<f64>) -> [[Matrix4<f64>; 4]; 4] {
        [[Matrix4::zeros(); 4]; 4]
    }
    fn is_uniform(&self) -> bool {
        true
    }
}

/// A static magnetic quadrupole on the `z` axis over a uniform background:
/// `B = b0 + G (y, x, 0)`, curl- and divergence-free, `|B - b0|` growing linearly off the
/// axis. The field of a Stern–Gerlach gradient.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MagneticQuadrupole {
    /// The uniform background field.
    pub b0: Vector3<f64>,
    /// The gradient `G = dB_x/dy = dB_y/dx`.
    pub gradient: f64,
}

impl ExternalField for MagneticQuadrupole {
    fn tensor(&self, z: &Vector4<f64>) -> Matrix4<f64> {
        let b = self.b0 + Vector3::new(z[2], z[1], 0.0) * self.gradient;
        field_tensor(&Vector3::zeros(), &b)
    }
    fn gradient(&self, _z: &Vector4<f64>) -> [Matrix4<f64>; 4] {
        let zero = Vector3::zeros();
        let g = self.gradient;
        [
            Matrix4::zeros(),
            field_tensor(&zero, &Vector3::new(0.0, g, 0.0)),
            field_tensor(&zero, &Vector3::new(g, 0.0, 0.0)),
            Matrix4::zeros(),
        ]
    }
    fn second_gradient(&self, _z: &Vector4<f64>) -> [[Matrix4<f64>; 4]; 4] {
        [[Matrix4::zeros(); 4]; 4]
    }
}

/// A linearly polarized monochromatic plane wave in vacuum:
/// `E = E0 cos(phase) e`, `B = n x E`, `phase = omega (t - n.x) + phase0`, for a unit
/// propagation direction `n` and a unit polarization `e` orthogonal to it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PlaneWave {
    amplitude: f64,
    omega: f64,
    direction: Vector3<f64>,
    polarization: Vector3<f64>,
    phase0: f64,
}

impl PlaneWave {
    /// A wave of peak field `amplitude` and angular frequency `omega` travelling along
    /// `direction`, polarized along the part of `polarization` orthogonal to it (both are
    /// normalized here). Errors when a number is not finite, a direction vanishes, or the
    /// polarization is parallel to the direction.
    pub fn new(
        amplitude: f64,
        omega: f64,
        direction: Vector3<f64>,
        polarization: Vector3<f64>,
        phase0: f64,
    ) -> Result<Self, Error> {
        if !(amplitude.is_finite() && omega.is_finite() && phase0.is_finite()) {
            return Err(Error::invalid(
                "plane wave",
                format!("amplitude {amplitude}, omega {omega}, phase {phase0}"),
                "must be finite",
            ));
        }
        let n = direction.try_normalize(1e-300).ok_or_else(|| {
            Error::invalid(
                "direction",
                format!("{direction:?}"),
                "must be nonzero and finite",
            )
        })?;
        let e = (polarization - n * n.dot(&polarization))
            .try_normalize(1e-12 * polarization.norm().max(1e-300))
            .ok_or_else(|| {
                Error::invalid(
                    "polarization",
                    format!("{polarization:?}"),
                    "must have a part orthogonal to the direction",
                )
            })?;
        Ok(PlaneWave {
            amplitude,
            omega,
            direction: n,
            polarization: e,
            phase0,
        })
    }

    fn phase(&self, z: &Vector4<f64>) -> f64 {
        let x = Vector3::new(z[1], z[2], z[3]);
        self.omega * (z[0] - self.direction.dot(&x)) + self.phase0
    }

    /// `d_sigma phase = omega (1, -n)`.
    fn phase_gradient(&self) -> [f64; 4] {
        let n = self.direction;
        [
            self.omega,
            -self.omega * n[0],
            -self.omega * n[1],
            -self.omega * n[2],
        ]
    }

    /// The field tensor at unit `cos(phase)`.
    fn shape(&self) -> Matrix4<f64> {
        let e = self.polarization * self.amplitude;
        field_tensor(&e, &self.direction.cross(&e))
    }
}

impl ExternalField for PlaneWave {
    fn tensor(&self, z: &Vector4<f64>) -> Matrix4<f64> {
        self.shape() * self.phase(z).cos()
    }
    fn gradient(&self, z: &Vector4<f64>) -> [Matrix4<f64>; 4] {
        let (s, k, f0) = (self.phase(z).sin(), self.phase_gradient(), self.shape());
        std::array::from_fn(|sigma| f0 * (-s * k[sigma]))
    }
    fn second_gradient(&self, z: &Vector4<f64>) -> [[Matrix4<f64>; 4]; 4] {
        let (c, k, f0) = (self.phase(z).cos(), self.phase_gradient(), self.shape());
        std::array::from_fn(|rho| std::array::from_fn(|sigma| f0 * (-c * k[rho] * k[sigma])))
    }
}

/// The field and its gradient at a (possibly dual) event, as arrays: `f[mu][nu] = F^mu_nu`,
/// `df[sigma][mu][nu] = d_sigma F^mu_nu`. At a dual event the values carry their first-order
/// change, `F + d_sigma F dz^sigma` and `dF + d_rho dF dz^rho`, so the Jacobian is exact.
pub(crate) struct FieldAt<T> {
    pub(crate) f: M4<T>,
    pub(crate) df: [M4<T>; 4],
    pub(crate) uniform: bool,
}

/// The field tensor alone at a (possibly dual) event, for models without a Stern–Gerlach term
/// (BMT): the gradient is evaluated only to carry a dual event's first-order change, so a plain
/// evaluation costs one [`ExternalField::tensor`] call.
pub(crate) fn tensor_at<T: Real, F: ExternalField + ?Sized>(field: &F, z: &V4<T>) -> M4<T> {
    let zr = Vector4::new(z[0].re(), z[1].re(), z[2].re(), z[3].re());
    let f0 = field.tensor(&zr);
    if !T::IS_DUAL || field.is_uniform() {
        return std::array::from_fn(|r| std::array::from_fn(|c| T::cst(f0[(r, c)])));
    }
    let g = field.gradient(&zr);
    let dz: V4<T> = std::array::from_fn(|i| z[i].infinitesimal());
    std::array::from_fn(|r| {
        std::array::from_fn(|c| {
            (0..4).fold(T::cst(f0[(r, c)]), |v, s| v + dz[s].scale(g[s][(r, c)]))
        })
    })
}

pub(crate) fn field_at<T: Real, F: ExternalField + ?Sized>(field: &F, z: &V4<T>) -> FieldAt<T> {
    let zr = Vector4::new(z[0].re(), z[1].re(), z[2].re(), z[3].re());
    let dz: V4<T> = std::array::from_fn(|i| z[i].infinitesimal());
    let f0 = field.tensor(&zr);
    let uniform = field.is_uniform();
    if uniform {
        return FieldAt {
            f: std::array::from_fn(|r| std::array::from_fn(|c| T::cst(f0[(r, c)]))),
            df: [zero44(); 4],
            uniform,
        };
    }
    let g = field.gradient(&zr);
    let lift = |value: f64, slope: [f64; 4]| {
        let mut v = T::cst(value);
        if T::IS_DUAL {
            for (s, d) in slope.iter().zip(dz.iter()) {
                v = v + d.scale(*s);
            }
        }
        v
    };
    let f = std::array::from_fn(|r| {
        std::array::from_fn(|c| lift(f0[(r, c)], std::array::from_fn(|s| g[s][(r, c)])))
    });
    let df = if T::IS_DUAL {
        let h = field.second_gradient(&zr);
        std::array::from_fn(|s| {
            std::array::from_fn(|r| {
                std::array::from_fn(|c| {
                    lift(g[s][(r, c)], std::array::from_fn(|q| h[q][s][(r, c)]))
                })
            })
        })
    } else {
        std::array::from_fn(|s| {
            std::array::from_fn(|r| std::array::from_fn(|c| T::cst(g[s][(r, c)])))
        })
    };
    FieldAt { f, df, uniform }
}

/// `ep_core::VectorField` for a model in an external field whose right-hand side
/// `rhs<T: Real>(&self, &[T; N]) -> [T; N]` is written once for numbers and dual numbers: the
/// derivative evaluates it on `f64`, the exact Jacobian on [`Dual`] (forward mode, exact to
/// rounding), so the implicit methods never fall back to finite differences. It lives with the
/// fields (not with [`Real`]) so that `real` stays below `fields`.
macro_rules! real_vector_field {
    ($model:ident, $n:expr) => {
        impl<F: $crate::relativistic::fields::ExternalField> ::ep_core::VectorField<$n>
            for $model<F>
        {
            fn derivative(
                &self,
                _t: f64,
                x: &::ep_core::nalgebra::SVector<f64, $n>,
            ) -> ::ep_core::nalgebra::SVector<f64, $n> {
                let a: [f64; $n] = ::std::array::from_fn(|i| x[i]);
                ::ep_core::nalgebra::SVector::<f64, $n>::from(self.rhs(&a))
            }

            fn exact_jacobian(
                &self,
                _t: f64,
                x: &::ep_core::nalgebra::SVector<f64, $n>,
            ) -> ::core::option::Option<::ep_core::nalgebra::SMatrix<f64, $n, $n>> {
                ::core::option::Option::Some($crate::relativistic::real::jacobian(x, |xd| {
                    self.rhs(xd)
                }))
            }
        }
    };
}
pub(crate) use real_vector_field;
