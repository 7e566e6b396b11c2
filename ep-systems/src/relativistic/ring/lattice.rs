//! The ring in the integrator's natural units and its closed orbits.
//!
//! Units (as in [`crate::relativistic::g2`]): `c = 1`, the particle's mass `m = 1`, charge
//! `e = +-1`, `B0 = 1`, so lengths are in `m c / (|e| B0)` and lab times in `1 / omega_0 =
//! m / (|e| B0)`. The nominal radius is then the magic momentum, `R0 = gamma_m beta_m`.

use ep_core::Error;

use super::field::RingField;
use super::optics::{Lattice, PlaneOptics};

/// A ring built for a particle of magic Lorentz factor `gamma_m`, in natural units.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Ring {
    /// The field (with `B0 = 1`, `R0 = gamma_m beta_m`).
    pub field: RingField,
    /// The field index `n`.
    pub field_index: f64,
    /// The magic Lorentz factor the ring is built for.
    pub gamma_magic: f64,
    /// The charge, `+1` or `-1`.
    pub charge: f64,
    /// The quadrupole stations (by default the continuous quadrupole).
    pub lattice: Lattice,
}

impl Ring {
    /// Errors unless `gamma_magic > 1` and `0 < n < 1`.
    pub fn new(field_index: f64, gamma_magic: f64, charge_sign: f64) -> Result<Self, Error> {
        if !(gamma_magic.is_finite() && gamma_magic > 1.0) {
            return Err(Error::invalid(
                "gamma",
                gamma_magic,
                "must be finite and > 1",
            ));
        }
        let p = (gamma_magic * gamma_magic - 1.0).sqrt();
        let beta = p / gamma_magic;
        let charge = if charge_sign < 0.0 { -1.0 } else { 1.0 };
        Ok(Ring {
            field: RingField::new(1.0, p, field_index, beta, charge)?,
            field_index,
            gamma_magic,
            charge,
            lattice: Lattice::default(),
        })
    }

    /// The ring with its quadrupole split into the stations of `lattice` (average field index
    /// unchanged). Errors when a plane of the lattice is unstable.
    pub fn with_lattice(mut self, lattice: Lattice) -> Result<Self, Error> {
        self.lattice = lattice;
        self.optics()?;
        Ok(self)
    }

    /// The field inside a quadrupole station (field index `n / F`).
    pub fn station_field(&self) -> RingField {
        self.field.scaled(1.0 / self.lattice.coverage)
    }

    /// The field between stations: the uniform `B0` alone.
    pub fn arc_field(&self) -> RingField {
        self.field.scaled(0.0)
    }

    /// The lattice's radial and vertical optics at the entrance of station 0 (the start).
    pub fn optics(&self) -> Result<(PlaneOptics, PlaneOptics), Error> {
        self.lattice.optics(self.field_index, self.radius())
    }

    /// The closed orbit at the start (the entrance of station 0) for momentum offset `delta`:
    /// the offset `rho_e` and the slope `d rho / ds`. For the continuous quadrupole (coverage of
    /// one) the orbit is the circle of [`closed_orbit`](Self::closed_orbit), slope 0; for discrete
    /// stations the exact circle's offset scaled by the lattice's periodic dispersion at the
    /// start against the continuous one, `D(0) / (R0 / (1 - n))` (and the slope `D'(0)` alike):
    /// the closed orbit to first order in `delta`, with the continuous ring's second-order
    /// terms.
    pub fn closed_orbit_at_start(&self, delta: f64) -> Result<(f64, f64), Error> {
        let rho = self.closed_orbit(delta)?;
        if self.lattice.is_uniform() {
            return Ok((rho, 0.0));
        }
        let (radial, _) = self.optics()?;
        let continuous = self.radius() / (1.0 - self.field_index);
        let (d, dp) = radial.dispersion;
        Ok((rho * d / continuous, rho * dp / continuous))
    }

    /// The nominal radius `R0 = p_magic` (natural units).
    pub fn radius(&self) -> f64 {
        self.field.radius()
    }

    /// The magic momentum `gamma_m beta_m`.
    pub fn magic_momentum(&self) -> f64 {
        self.field.radius()
    }

    /// The first-order closed-orbit offset `rho_e = R0 delta / (1 - n)` of momentum offset
    /// `delta = dp / p`.
    pub fn closed_orbit_first_order(&self, delta: f64) -> f64 {
        self.radius() * delta / (1.0 - self.field_index)
    }

    /// The exact closed-orbit offset `rho_e` for kinetic momentum `p_magic (1 + delta)`: the root
    /// of the radial force balance `p v / r = |e| (v B0 - |kappa| rho)` (circular motion in the
    /// midplane at speed `v`), by Newton's method from the first-order value. Errors when
    /// `delta <= -1`, or no orbit exists inside the ring (the electric defocusing beats the
    /// magnetic field: `delta` of order one).
    pub fn closed_orbit(&self, delta: f64) -> Result<f64, Error> {
        if !(delta.is_finite() && delta > -1.0) {
            return Err(Error::invalid(
                "momentum offset",
                delta,
                "must be finite and > -1",
            ));
        }
        let (r0, k) = (self.radius(), self.field.kappa().abs());
        let p = self.magic_momentum() * (1.0 + delta);
        let v = p / (1.0 + p * p).sqrt();
        let balance = |rho: f64| p / (r0 + rho) - 1.0 + k * rho / v;
        let slope = |rho: f64| -p / ((r0 + rho) * (r0 + rho)) + k / v;
        let mut rho = self.closed_orbit_first_order(delta);
        for _ in 0..50 {
            let step = balance(rho) / slope(rho);
            rho -= step;
            if !(rho.is_finite() && rho > -r0) {
                break;
            }
            if step.abs() <= 1e-15 * r0 {
                return Ok(rho);
            }
        }
        Err(Error::invalid(
            "momentum offset",
            delta,
            "no closed orbit: the radial force balance has no root near the ring",
        ))
    }

    /// The linear betatron tunes `(radial, vertical)`: for coverage 1 the continuous
    /// quadrupole's closed forms `(sqrt(1 - n), sqrt(n))`, otherwise the lattice's
    /// `K mu_cell / (2 pi)` from the one-turn transfer matrix ([`Lattice::optics`]; NaN for an
    /// unstable lattice, which [`with_lattice`](Self::with_lattice) refuses).
    pub fn linear_tunes(&self) -> (f64, f64) {
        if self.lattice.is_uniform() {
            return ((1.0 - self.field_index).sqrt(), self.field_index.sqrt());
        }
        self.optics()
            .map_or((f64::NAN, f64::NAN), |(x, y)| (x.tune, y.tune))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn closed_orbit_balances_the_radial_force_and_agrees_to_first_order() {
        let ring = Ring::new(0.108, 29.3, 1.0).unwrap();
        assert_eq!(ring.closed_orbit(0.0).unwrap(), 0.0);
        for delta in [-1e-3, 1e-4, 2e-3] {
            let rho = ring.closed_orbit(delta).unwrap();
            let first = ring.closed_orbit_first_order(delta);
            // The second-order terms are O(delta) relative.
            assert!(
                ((rho - first) / first).abs() < 5.0 * delta.abs(),
                "{rho} {first}"
            );
            // Independent check of the balance: centripetal p v / r against e (v B - E_r).
            let p = ring.magic_momentum() * (1.0 + delta);
            let v = p / (1.0 + p * p).sqrt();
            let r = ring.radius() + rho;
            let e_r = ring.field.electric(r, 0.0, 0.0)[0];
            assert!((p * v / r - (v - e_r)).abs() < 1e-14);
        }
        assert!(ring.closed_orbit(-1.0).is_err());
    }
}
