//! A vector field sampled on a regular 3D grid (a measured field map), interpolated tricubically
//! with exact derivatives of the interpolant, for the `external(..)` functions of a declaration
//! (`ep_core::ExternalFunctions`).
//!
//! The interpolant is the tensor product of Catmull–Rom cubics (Keys' cubic convolution with
//! a = -1/2): it passes through the samples, is C¹ across cell faces, and reproduces every
//! polynomial of degree ≤ 2 in each coordinate exactly (so a field linear or quadratic in each
//! coordinate, such as a quadrupole, is recovered to round-off). At the grid's edges the
//! missing outer samples are extrapolated quadratically (`f₋₁ = 3f₀ − 3f₁ + f₂`), which keeps
//! that reproduction up to the boundary. Derivatives are those of the piecewise cubic, of any
//! order: the second derivatives (needed by the exact Jacobian of a Lagrangian term) are exact
//! inside a cell and jump across its faces, as for any C¹ interpolant.
//!
//! Outside the grid the field has no value: every query there returns NaN, which the integrators
//! report as a non-finite state rather than extrapolating silently.

use ep_core::{Error, ExternalFunctions};

/// Samples of a vector field with `C` components on an `nx × ny × nz` grid with origin
/// `origin` and spacing `spacing`; component `c` is external function number `c`.
#[derive(Debug, Clone, PartialEq)]
pub struct FieldMap<const C: usize> {
    origin: [f64; 3],
    spacing: [f64; 3],
    shape: [usize; 3],
    /// `values[((i * ny) + j) * nz + k][c]`.
    values: Vec<[f64; C]>,
}

/// The weights of the four samples `f₋₁, f₀, f₁, f₂` around `t ∈ [0, 1]` for the `order`-th
/// derivative in `t` of the Catmull–Rom cubic (orders above 3 are zero).
fn catmull_rom_weights(t: f64, order: u8) -> [f64; 4] {
    // p(t) = 1/2 [ 2 f0 + (f1 - f-1) t + (2 f-1 - 5 f0 + 4 f1 - f2) t² + (-f-1 + 3 f0 - 3 f1 + f2) t³ ]
    // written as the weights of (1, t, t², t³) per sample.
    const COEFF: [[f64; 4]; 4] = [
        [0.0, -0.5, 1.0, -0.5],
        [1.0, 0.0, -2.5, 1.5],
        [0.0, 0.5, 2.0, -1.5],
        [0.0, 0.0, -0.5, 0.5],
    ];
    let powers: [f64; 4] = match order {
        0 => [1.0, t, t * t, t * t * t],
        1 => [0.0, 1.0, 2.0 * t, 3.0 * t * t],
        2 => [0.0, 0.0, 2.0, 6.0 * t],
        3 => [0.0, 0.0, 0.0, 6.0],
        _ => [0.0; 4],
    };
    COEFF.map(|c| c.iter().zip(&powers).map(|(a, b)| a * b).sum())
}

impl<const C: usize> FieldMap<C> {
    /// Sample `field` at the grid points `origin + (i, j, k) * spacing`, `0 ≤ i < shape[0]`, ..
    ///
    /// # Errors
    ///
    /// [`Error::InvalidSetting`] if a dimension has fewer than 3 points (the edge extrapolation
    /// needs three), the spacing is not finite and positive, the origin not finite, or a sample
    /// is not finite.
    ///
    /// # Example
    ///
    /// ```
    /// use ep_core::ExternalFunctions;
    /// use ep_systems::field_map::FieldMap;
    ///
    /// // A quadrupole B = b'(y, x, 0), b' = 2, on [-1, 1]^3 with 9 points per axis.
    /// let map = FieldMap::<3>::sample([-1.0; 3], [0.25; 3], [9; 3], |[x, y, _z]| [2.0 * y, 2.0 * x, 0.0])?;
    /// let bx = map.external(0, &[0, 0, 0], &[0.3, -0.41, 0.2]);
    /// let dby_dx = map.external(1, &[1, 0, 0], &[0.3, -0.41, 0.2]);
    /// assert!((bx + 0.82).abs() < 1e-14 && (dby_dx - 2.0).abs() < 1e-14);
    /// # Ok::<(), ep_core::Error>(())
    /// ```
    pub fn sample(
        origin: [f64; 3],
        spacing: [f64; 3],
        shape: [usize; 3],
        field: impl Fn([f64; 3]) -> [f64; C],
    ) -> Result<Self, Error> {
        if let Some(n) = shape.iter().find(|&&n| n < 3) {
            return Err(Error::InvalidSetting {
                name: "shape",
                value: format!("{shape:?}"),
                reason: format!("every dimension needs at least 3 points, found {n}"),
            });
        }
        if spacing.iter().any(|h| !(h.is_finite() && *h > 0.0)) {
            return Err(Error::InvalidSetting {
                name: "spacing",
                value: format!("{spacing:?}"),
                reason: "must be finite and > 0".to_string(),
            });
        }
        if origin.iter().any(|o| !o.is_finite()) {
            return Err(Error::InvalidSetting {
                name: "origin",
                value: format!("{origin:?}"),
                reason: "must be finite".to_string(),
            });
        }
        let mut values = Vec::with_capacity(shape.iter().product());
        for i in 0..shape[0] {
            for j in 0..shape[1] {
                for k in 0..shape[2] {
                    let p = [
                        origin[0] + i as f64 * spacing[0],
                        origin[1] + j as f64 * spacing[1],
                        origin[2] + k as f64 * spacing[2],
                    ];
                    let v = field(p);
                    if v.iter().any(|x| !x.is_finite()) {
                        return Err(Error::InvalidSetting {
                            name: "field",
                            value: format!("{v:?} at {p:?}"),
                            reason: "every sample must be finite".to_string(),
                        });
                    }
                    values.push(v);
                }
            }
        }
        Ok(FieldMap {
            origin,
            spacing,
            shape,
            values,
        })
    }

    /// Component `c` at grid point `(i, j, k)`, with the quadratic extrapolation one point
    /// beyond each edge.
    fn node(&self, c: usize, idx: [isize; 3]) -> f64 {
        // Extrapolate one axis at a time: f(-1) = 3 f(0) - 3 f(1) + f(2), f(n) likewise.
        for axis in 0..3 {
            let n = self.shape[axis] as isize;
            let (edge, step) = if idx[axis] < 0 {
                (0, 1)
            } else if idx[axis] >= n {
                (n - 1, -1)
            } else {
                continue;
            };
            let at = |offset: isize| {
                let mut q = idx;
                q[axis] = edge + offset * step;
                self.node(c, q)
            };
            return 3.0 * at(0) - 3.0 * at(1) + at(2);
        }
        let [i, j, k] = idx.map(|v| v as usize);
        self.values[(i * self.shape[1] + j) * self.shape[2] + k][c]
    }

    /// The partial derivative of component `c` of the interpolant, `orders[a]` times in
    /// coordinate `a`, at `p`; NaN outside the grid or for a bad `c` or `orders`.
    pub fn partial(&self, c: usize, orders: [u8; 3], p: [f64; 3]) -> f64 {
        if c >= C {
            return f64::NAN;
        }
        let mut cell = [0isize; 3];
        let mut weights = [[0.0; 4]; 3];
        for a in 0..3 {
            let s = (p[a] - self.origin[a]) / self.spacing[a];
            let last = (self.shape[a] - 1) as f64;
            if !(0.0..=last).contains(&s) {
                return f64::NAN;
            }
            let i = (s.floor() as isize).min(self.shape[a] as isize - 2);
            cell[a] = i;
            let w = catmull_rom_weights(s - i as f64, orders[a]);
            let scale = self.spacing[a].powi(-i32::from(orders[a]));
            weights[a] = w.map(|x| x * scale);
        }
        let mut sum = 0.0;
        for (di, wi) in weights[0].iter().enumerate() {
            for (dj, wj) in weights[1].iter().enumerate() {
                for (dk, wk) in weights[2].iter().enumerate() {
                    let idx = [
                        cell[0] + di as isize - 1,
                        cell[1] + dj as isize - 1,
                        cell[2] + dk as isize - 1,
                    ];
                    sum += wi * wj * wk * self.node(c, idx);
                }
            }
        }
        sum
    }
}

impl<const C: usize> ExternalFunctions for FieldMap<C> {
    /// Function `c` is component `c`, of the three coordinates.
    fn external(&self, function: usize, orders: &[u8], args: &[f64]) -> f64 {
        match (orders, args) {
            (&[ox, oy, oz], &[x, y, z]) => self.partial(function, [ox, oy, oz], [x, y, z]),
            _ => f64::NAN,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A field quadratic in each coordinate (degree ≤ 2 per axis) and its exact partials.
    fn field([x, y, z]: [f64; 3]) -> [f64; 1] {
        [1.0 + 2.0 * x - y * y + 0.5 * x * y * z + 3.0 * z * z * x]
    }

    #[test]
    fn quadratics_per_axis_are_reproduced_with_their_derivatives() {
        let map =
            FieldMap::<1>::sample([-1.0, -0.5, 0.0], [0.3, 0.2, 0.25], [7, 8, 6], field).unwrap();
        // Points inside, near and on the edges.
        for p in [
            [0.1, 0.3, 0.7],
            [-1.0, -0.5, 0.0],
            [0.79, 0.9, 1.25],
            [-0.95, 0.55, 0.01],
        ] {
            let [x, y, z] = p;
            let exact = [
                ([0, 0, 0], field(p)[0]),
                ([1, 0, 0], 2.0 + 0.5 * y * z + 3.0 * z * z),
                ([0, 1, 0], -2.0 * y + 0.5 * x * z),
                ([0, 0, 1], 0.5 * x * y + 6.0 * z * x),
                ([0, 2, 0], -2.0),
                ([1, 1, 0], 0.5 * z),
                ([1, 0, 1], 0.5 * y + 6.0 * z),
                ([0, 0, 2], 6.0 * x),
                ([2, 0, 0], 0.0),
            ];
            for (orders, value) in exact {
                let got = map.partial(0, orders, p);
                assert!(
                    (got - value).abs() < 1e-12,
                    "{orders:?} at {p:?}: {got} vs {value}"
                );
            }
        }
    }

    #[test]
    fn outside_the_grid_and_bad_settings_are_refused() {
        let map = FieldMap::<1>::sample([0.0; 3], [1.0; 3], [3; 3], field).unwrap();
        assert!(map.partial(0, [0, 0, 0], [2.5, 1.0, 1.0]).is_nan());
        assert!(map.partial(1, [0, 0, 0], [1.0, 1.0, 1.0]).is_nan());
        assert!(map.external(0, &[0, 0], &[1.0, 1.0]).is_nan());
        assert!(FieldMap::<1>::sample([0.0; 3], [1.0; 3], [3, 2, 3], field).is_err());
        assert!(FieldMap::<1>::sample([0.0; 3], [1.0, 0.0, 1.0], [3; 3], field).is_err());
        assert!(FieldMap::<1>::sample([0.0; 3], [1.0; 3], [3; 3], |_| [f64::NAN]).is_err());
    }
}
