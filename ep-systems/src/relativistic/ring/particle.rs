//! The initial conditions a beam physicist gives, turned into an event and a 4-velocity.
//!
//! A particle starts at azimuth zero (the `+x` axis), moving along `+z` for a positive charge
//! (`v x B` then points to the centre) and `-z` for a negative one. It is given by its momentum
//! offset `delta = dp / p_magic`, which fixes its closed orbit `rho_e` ([`Ring::closed_orbit`])
//! and its total energy (that of the closed-orbit particle), and by betatron coordinates about
//! that orbit: radial `x` (from the closed orbit), vertical `y`, and the slopes `x' = dx/ds`,
//! `y' = dy/ds` of the momentum. The kinetic energy where it starts follows from energy
//! conservation in the quadrupole potential, `gamma = gamma_e + e (phi(rho_e, 0) - phi(x, y))`,
//! so that a particle started at a betatron turning point oscillates about its own closed orbit.
//! A betatron amplitude `A` is a start at the turning point: `y = A, y' = 0`.
//!
//! With discrete quadrupole stations ([`Ring::with_lattice`]) the start is the entrance of
//! station 0, the potential there the station's, and the closed orbit that of the lattice
//! ([`Ring::closed_orbit_at_start`]: an offset and a slope).

use ep_core::Error;
use ep_core::nalgebra::{Vector3, Vector4};

use super::lattice::Ring;

/// A particle's offsets from the magic orbit, in natural units (lengths in `m c / (|e| B0)`).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct BeamParticle {
    /// Momentum offset `dp / p_magic` on the particle's closed orbit.
    pub delta: f64,
    /// Radial betatron offset from the closed orbit (outward).
    pub x: f64,
    /// Radial slope `dx/ds`.
    pub x_slope: f64,
    /// Vertical offset.
    pub y: f64,
    /// Vertical slope `dy/ds`.
    pub y_slope: f64,
}

/// Where a particle starts: the event, the spatial 4-velocity `gamma v`, the closed orbit.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Launch {
    /// The event `(0, x, y, z)`.
    pub position: Vector4<f64>,
    /// The spatial part of the 4-velocity, `gamma v`.
    pub proper_velocity: Vector3<f64>,
    /// The exact closed-orbit offset `rho_e` of the particle's momentum.
    pub closed_orbit: f64,
}

impl BeamParticle {
    /// A particle on its closed orbit with vertical and radial betatron amplitudes (started at
    /// both turning points).
    pub fn with_amplitudes(delta: f64, radial: f64, vertical: f64) -> Self {
        BeamParticle {
            delta,
            x: radial,
            y: vertical,
            ..BeamParticle::default()
        }
    }

    /// The event and 4-velocity in `ring`. Errors on non-finite offsets, no closed orbit, or a
    /// start so far out that the quadrupole potential exceeds the kinetic energy.
    pub fn launch(&self, ring: &Ring) -> Result<Launch, Error> {
        let v = [self.delta, self.x, self.x_slope, self.y, self.y_slope];
        if v.iter().any(|c| !c.is_finite()) {
            return Err(Error::invalid(
                "beam particle",
                format!("{self:?}"),
                "offsets must be finite",
            ));
        }
        let (rho_e, slope_e) = ring.closed_orbit_at_start(self.delta)?;
        let r = ring.radius() + rho_e + self.x;
        if r <= 0.0 {
            return Err(Error::invalid(
                "radial offset",
                self.x,
                "puts the particle past the axis",
            ));
        }
        let p_e = ring.magic_momentum() * (1.0 + self.delta);
        let gamma_e = (1.0 + p_e * p_e).sqrt();
        // The start is the entrance of station 0: the station's potential.
        let f = &ring.station_field();
        let gamma = gamma_e
            + ring.charge
                * (f.potential(ring.radius() + rho_e, 0.0, 0.0) - f.potential(r, self.y, 0.0));
        if gamma.is_nan() || gamma <= 1.0 {
            return Err(Error::invalid(
                "betatron amplitude",
                format!("x {}, y {}", self.x, self.y),
                "the quadrupole potential there exceeds the kinetic energy",
            ));
        }
        let p = (gamma * gamma - 1.0).sqrt();
        let direction = Vector3::new(self.x_slope + slope_e, self.y_slope, ring.charge).normalize();
        Ok(Launch {
            position: Vector4::new(0.0, r, self.y, 0.0),
            proper_velocity: direction * p,
            closed_orbit: rho_e,
        })
    }
}
