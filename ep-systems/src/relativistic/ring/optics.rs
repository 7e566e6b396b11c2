//! The ring's lattice of discrete quadrupole stations and its linear optics: the thick-lens
//! transfer matrices of the stations and of the field-free arcs between them, the periodic
//! Twiss functions and dispersion they imply, and the betatron tunes.
//!
//! # The lattice
//!
//! `K` stations, station `k` covering the azimuth `[2 pi k / K, 2 pi k / K + 2 pi F / K)`
//! (measured from the `+x` axis in the direction the beam goes round), each an electrostatic
//! quadrupole of field index `n / F`, so the ring's average focusing is `n`; between stations
//! only the uniform `B0`. `K = 1, F = 1` is the continuous quadrupole. The edges are hard: the
//! field jumps there (no fringe field), which is why the tracker stops at every edge.
//!
//! # Linear optics in the azimuth
//!
//! With `s = R0 theta` the path length along the nominal orbit, the linear motion about it
//! obeys `x'' + K_x(s) x = delta / R0` and `y'' + K_y(s) y = 0` with, inside a station,
//! `K_x = (1 - n/F) / R0^2`, `K_y = (n/F) / R0^2`, and outside `K_x = 1 / R0^2` (the dipole's
//! weak focusing), `K_y = 0` (the continuous ring has `nu_x^2 = 1 - n`, `nu_y^2 = n`, the
//! same equations with `F = 1`). Each piece is a thick lens: for constant `K`,
//! `M = [[C, S], [C', S']]` with `C = cos(sqrt(K) L)`, `S = sin(sqrt(K) L) / sqrt(K)`
//! (`cosh`/`sinh` for `K < 0`, a drift `[[1, L], [0, 1]]` for `K = 0`), and the dispersion
//! column `d = (1 - C) / (K R0)`, `d' = S / R0`. One cell is `M_cell = M_arc M_station`; its
//! phase advance `mu_cell` has `cos mu_cell = tr(M_cell) / 2`, and the tune is
//! `K mu_cell / (2 pi)`. The branch of the arccosine (a cell may advance more than `pi`, the
//! continuous ring's single cell advances `2 pi sqrt(1 - n)`) is resolved by summing the phase
//! advances `atan2(M12, beta0 M11 - alpha0 M12)` of short slices of each element with the
//! periodic Twiss functions: the total is the continuous phase, whose cosine is `tr / 2`.

use ep_core::Error;

/// The pinned default number of quadrupole stations (with coverage 1: the continuous
/// quadrupole).
pub const DEFAULT_QUADS: usize = 1;
/// The pinned default fraction of the circumference the stations cover.
pub const DEFAULT_QUAD_COVERAGE: f64 = 1.0;

/// The quadrupole stations of a ring.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Lattice {
    /// The number of stations `K`.
    pub stations: usize,
    /// The fraction `F` of the circumference they cover, `0 < F <= 1`.
    pub coverage: f64,
}

impl Default for Lattice {
    /// The continuous quadrupole.
    fn default() -> Self {
        Lattice {
            stations: DEFAULT_QUADS,
            coverage: DEFAULT_QUAD_COVERAGE,
        }
    }
}

/// A 2x2 transfer matrix with its dispersion column, row-major `[[m11, m12, d], [m21, m22,
/// d']]`.
type Matrix = [[f64; 3]; 2];

/// The thick lens of constant focusing `k` (per length squared) and length `length`, with the
/// dispersion column of `x'' + k x = 1 / radius`.
fn thick_lens(k: f64, length: f64, radius: f64) -> Matrix {
    let (c, s, cp) = if k > 0.0 {
        let w = k.sqrt();
        (
            (w * length).cos(),
            (w * length).sin() / w,
            -w * (w * length).sin(),
        )
    } else if k < 0.0 {
        let w = (-k).sqrt();
        (
            (w * length).cosh(),
            (w * length).sinh() / w,
            w * (w * length).sinh(),
        )
    } else {
        (1.0, length, 0.0)
    };
    let d = if k == 0.0 {
        length * length / (2.0 * radius)
    } else {
        (1.0 - c) / (k * radius)
    };
    [[c, s, d], [cp, c, s / radius]]
}

/// `a b` (apply `b` first).
fn compose(a: &Matrix, b: &Matrix) -> Matrix {
    let mut m = [[0.0; 3]; 2];
    for (i, row) in m.iter_mut().enumerate() {
        for (j, entry) in row.iter_mut().enumerate().take(2) {
            *entry = a[i][0] * b[0][j] + a[i][1] * b[1][j];
        }
        row[2] = a[i][0] * b[0][2] + a[i][1] * b[1][2] + a[i][2];
    }
    m
}

/// The periodic optics of one plane at the entrance of station 0.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PlaneOptics {
    /// The tune: betatron oscillations per turn.
    pub tune: f64,
    /// The periodic `beta` at the entrance of station 0 (length).
    pub beta: f64,
    /// The periodic `alpha = -beta' / 2` there.
    pub alpha: f64,
    /// The periodic dispersion `(D, D')` there, per unit `delta` (radial plane; zero
    /// vertically).
    pub dispersion: (f64, f64),
}

impl Lattice {
    /// `K` stations covering the fraction `F`. Errors unless `K >= 1` and `0 < F <= 1`.
    pub fn new(stations: usize, coverage: f64) -> Result<Self, Error> {
        if stations == 0 {
            return Err(Error::invalid("quads", 0, "must be >= 1"));
        }
        if !(coverage > 0.0 && coverage <= 1.0) {
            return Err(Error::invalid(
                "quad coverage",
                coverage,
                "must be in (0, 1] (the fraction of the circumference the stations cover)",
            ));
        }
        Ok(Lattice { stations, coverage })
    }

    /// Whether this is the continuous quadrupole (one station covering the whole ring: no
    /// edges at all).
    pub fn is_continuous(&self) -> bool {
        self.stations == 1 && self.coverage == 1.0
    }

    /// Whether the field is the same on both sides of every edge (coverage 1).
    pub fn is_uniform(&self) -> bool {
        self.coverage == 1.0
    }

    /// The azimuth (in the beam's direction, unwrapped) of the `e`-th edge after the start at
    /// the entrance of station 0: odd `e` leave a station, even `e` enter the next.
    pub fn edge_azimuth(&self, e: u64) -> f64 {
        let cell = std::f64::consts::TAU / self.stations as f64;
        (e / 2) as f64 * cell + (e % 2) as f64 * cell * self.coverage
    }

    /// The quadrupole field index inside a station, `n / F`.
    pub fn station_index(&self, field_index: f64) -> f64 {
        field_index / self.coverage
    }

    /// The transfer matrices of one cell's station and arc for focusing `inside` and
    /// `outside` (per `R0^2`).
    fn cell_elements(&self, radius: f64, inside: f64, outside: f64) -> [(f64, f64); 2] {
        let cell = std::f64::consts::TAU * radius / self.stations as f64;
        let r2 = radius * radius;
        [
            (inside / r2, cell * self.coverage),
            (outside / r2, cell * (1.0 - self.coverage)),
        ]
    }

    /// The periodic optics of the plane whose focusing is `inside` in a station and `outside`
    /// between stations (in units of `1 / R0^2`), for a ring of radius `radius`. Errors when
    /// the plane is unstable (`|tr M_cell| >= 2`).
    pub fn plane(&self, radius: f64, inside: f64, outside: f64) -> Result<PlaneOptics, Error> {
        let elements = self.cell_elements(radius, inside, outside);
        let m = elements
            .iter()
            .fold([[1.0, 0.0, 0.0], [0.0, 1.0, 0.0]], |acc, &(k, l)| {
                compose(&thick_lens(k, l, radius), &acc)
            });
        let half_trace = 0.5 * (m[0][0] + m[1][1]);
        if half_trace.is_nan() || half_trace.abs() >= 1.0 {
            return Err(Error::invalid(
                "lattice",
                format!(
                    "{} stations covering {}, focusing {inside} / {outside}",
                    self.stations, self.coverage
                ),
                format!("is unstable: tr(M_cell) / 2 = {half_trace}"),
            ));
        }
        // sin(mu) takes the sign of M12, so that beta > 0.
        let sin_mu = m[0][1].signum() * (1.0 - half_trace * half_trace).sqrt();
        let beta = m[0][1] / sin_mu;
        let alpha = (m[0][0] - m[1][1]) / (2.0 * sin_mu);
        // The phase advance, slice by slice (each well below pi).
        let (mut b, mut a, mut phase) = (beta, alpha, 0.0);
        for &(k, l) in &elements {
            if l == 0.0 {
                continue;
            }
            let slices = 64;
            let piece = thick_lens(k, l / slices as f64, radius);
            for _ in 0..slices {
                let (m11, m12, m21, m22) = (piece[0][0], piece[0][1], piece[1][0], piece[1][1]);
                phase += m12.atan2(b * m11 - a * m12);
                let g = (1.0 + a * a) / b;
                let (b1, a1) = (
                    m11 * m11 * b - 2.0 * m11 * m12 * a + m12 * m12 * g,
                    -m11 * m21 * b + (m11 * m22 + m12 * m21) * a - m12 * m22 * g,
                );
                b = b1;
                a = a1;
            }
        }
        // (I - M) D = d: the periodic dispersion.
        let (p, q, r, s) = (1.0 - m[0][0], -m[0][1], -m[1][0], 1.0 - m[1][1]);
        let det = p * s - q * r;
        let dispersion = (
            (s * m[0][2] - q * m[1][2]) / det,
            (p * m[1][2] - r * m[0][2]) / det,
        );
        Ok(PlaneOptics {
            tune: self.stations as f64 * phase / std::f64::consts::TAU,
            beta,
            alpha,
            dispersion,
        })
    }

    /// The radial and vertical optics of a ring of average field index `n` and radius
    /// `radius`.
    pub fn optics(
        &self,
        field_index: f64,
        radius: f64,
    ) -> Result<(PlaneOptics, PlaneOptics), Error> {
        let n = self.station_index(field_index);
        let radial = self.plane(radius, 1.0 - n, 1.0)?;
        let mut vertical = self.plane(radius, n, 0.0)?;
        vertical.dispersion = (0.0, 0.0);
        Ok((radial, vertical))
    }

    /// `cos(mu_cell) = tr(M_cell) / 2` of the plane with focusing `inside` / `outside`: the
    /// closed form the tunes are defined by.
    pub fn half_trace(&self, radius: f64, inside: f64, outside: f64) -> f64 {
        let elements = self.cell_elements(radius, inside, outside);
        let m = elements
            .iter()
            .fold([[1.0, 0.0, 0.0], [0.0, 1.0, 0.0]], |acc, &(k, l)| {
                compose(&thick_lens(k, l, radius), &acc)
            });
        0.5 * (m[0][0] + m[1][1])
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Closed form: one station covering the ring is the continuous quadrupole, tunes
    /// `sqrt(1 - n)`, `sqrt(n)`, constant `beta = R0 / nu` and dispersion `R0 / (1 - n)`.
    #[test]
    fn the_continuous_lattice_has_the_closed_form_optics() {
        let n = 0.108;
        for stations in [1, 4] {
            let l = Lattice::new(stations, 1.0).unwrap();
            let (x, y) = l.optics(n, 7.0).unwrap();
            assert!((x.tune - (1.0 - n).sqrt()).abs() < 1e-13, "{}", x.tune);
            assert!((y.tune - n.sqrt()).abs() < 1e-13, "{}", y.tune);
            assert!((y.beta - 7.0 / n.sqrt()).abs() < 1e-11);
            assert!(y.alpha.abs() < 1e-11);
            assert!((x.dispersion.0 - 7.0 / (1.0 - n)).abs() < 1e-10);
            assert!(x.dispersion.1.abs() < 1e-11);
        }
    }

    /// The tune's cosine is the trace: `cos(2 pi nu / K) = tr(M_cell) / 2`.
    #[test]
    fn the_tune_is_the_cell_trace() {
        let l = Lattice::new(4, 0.43).unwrap();
        let n = 0.108;
        let (x, y) = l.optics(n, 7.112).unwrap();
        let cell = |nu: f64| (std::f64::consts::TAU * nu / 4.0).cos();
        let nq = n / 0.43;
        assert!((cell(x.tune) - l.half_trace(7.112, 1.0 - nq, 1.0)).abs() < 1e-13);
        assert!((cell(y.tune) - l.half_trace(7.112, nq, 0.0)).abs() < 1e-13);
        // Discrete focusing is not the continuous closed form.
        assert!((y.tune - n.sqrt()).abs() > 1e-3, "{}", y.tune);
    }

    #[test]
    fn bad_lattices_are_errors() {
        assert!(Lattice::new(0, 0.5).is_err());
        assert!(Lattice::new(4, 0.0).is_err());
        assert!(Lattice::new(4, 1.5).is_err());
        // One short, strong station: the vertical cell is unstable.
        let l = Lattice::new(1, 0.02).unwrap();
        assert!(l.optics(0.9, 7.0).is_err());
    }
}
