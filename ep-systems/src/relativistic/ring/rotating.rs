//! The equations of motion in a frame turning with the stored beam.
//!
//! In the lab every spatial vector of the state (position, momentum, spin) turns once a turn
//! about the vertical, and a generic integrator spends its steps resolving that rotation: at
//! `rtol = 1e-12` DOP853 takes about 30 steps a turn, and the rotation phase error it leaves
//! is what limits `f_a`. That rotation is known in closed form, so it is taken out: with
//! `R(theta)` the rotation about `+y` and `theta = Omega t`, the state is integrated as
//! `y_v = R(-Omega t) x_v` for each spatial 3-vector `v`, which obeys
//!
//! ```text
//! dy_v/dt = R(-Omega t) f_v(R(Omega t) y) - Omega (e_y x y_v)
//! ```
//!
//! (the time-like components are unchanged). On the closed orbit of the reference momentum
//! `y` is constant but for the spin's slow `omega_a` precession; what is left to integrate is
//! the betatron motion, whose amplitude is a small fraction of the state. This is an exact
//! change of variables, not an approximation: [`RotatingFrame::to_lab`] maps back.

use ep_core::VectorField;
use ep_core::nalgebra::{SMatrix, SVector};

/// Where a model's spatial 3-vectors `(x, y, z)` start in its state: each turns as a vector
/// under rotations (polar or axial alike).
pub trait SpatialVectors {
    /// The index of the `x` component of each spatial 3-vector.
    const STARTS: &'static [usize];
}

impl<F> SpatialVectors for crate::relativistic::bmt::Bmt<F> {
    /// `z^1..z^3`, `u^1..u^3`, `W^1..W^3`.
    const STARTS: &'static [usize] = &[1, 5, 9];
}

impl<F> SpatialVectors for crate::relativistic::charged::ChargedSpinningParticle<F> {
    /// `z^1..z^3`, `p^1..p^3`, `(s^23, s^31, s^12)` (axial) and `(s^01, s^02, s^03)`.
    const STARTS: &'static [usize] = &[1, 5, 8, 11];
}

/// `field` seen from a frame turning at `omega` (radians per unit time, signed, about `+y`);
/// `starts` lists the spatial 3-vectors of the state.
#[derive(Debug, Clone, Copy)]
pub struct RotatingFrame<'a, F: ?Sized> {
    field: &'a F,
    omega: f64,
    starts: &'static [usize],
}

/// `v` turned by the angle with cosine `c` and sine `s` about `+y`, in place, at `i..i + 3`.
#[inline(always)]
fn turn<const N: usize>(v: &mut SVector<f64, N>, i: usize, c: f64, s: f64) {
    let (x, z) = (v[i], v[i + 2]);
    v[i] = c * x + s * z;
    v[i + 2] = c * z - s * x;
}

impl<'a, F: ?Sized> RotatingFrame<'a, F> {
    /// The frame turning at `omega` about `+y`.
    pub fn new(field: &'a F, omega: f64, starts: &'static [usize]) -> Self {
        RotatingFrame {
            field,
            omega,
            starts,
        }
    }

    /// The lab state of the frame's state `y` at time `t`.
    pub fn to_lab<const N: usize>(&self, t: f64, y: &SVector<f64, N>) -> SVector<f64, N> {
        let (s, c) = (self.omega * t).sin_cos();
        let mut x = *y;
        for &i in self.starts {
            turn(&mut x, i, c, s);
        }
        x
    }

    /// The frame's state of the lab state `x` at time `t`.
    pub fn from_lab<const N: usize>(&self, t: f64, x: &SVector<f64, N>) -> SVector<f64, N> {
        let (s, c) = (self.omega * t).sin_cos();
        let mut y = *x;
        for &i in self.starts {
            turn(&mut y, i, c, -s);
        }
        y
    }
}

impl<F: VectorField<N> + ?Sized, const N: usize> VectorField<N> for RotatingFrame<'_, F> {
    fn derivative(&self, t: f64, y: &SVector<f64, N>) -> SVector<f64, N> {
        let (s, c) = (self.omega * t).sin_cos();
        let mut x = *y;
        for &i in self.starts {
            turn(&mut x, i, c, s);
        }
        let mut g = self.field.derivative(t, &x);
        for &i in self.starts {
            turn(&mut g, i, c, -s);
            // - omega e_y x y_v = -omega (y_z, 0, -y_x).
            g[i] -= self.omega * y[i + 2];
            g[i + 2] += self.omega * y[i];
        }
        g
    }

    /// `P(-theta) J P(theta) - Omega K`: the lab Jacobian with rows and columns turned, and the
    /// constant frame term.
    fn exact_jacobian(&self, t: f64, y: &SVector<f64, N>) -> Option<SMatrix<f64, N, N>> {
        let (s, c) = (self.omega * t).sin_cos();
        let x = self.to_lab(t, y);
        let mut j = self.field.exact_jacobian(t, &x)?;
        for &i in self.starts {
            for r in 0..N {
                let (a, b) = (j[(r, i)], j[(r, i + 2)]);
                j[(r, i)] = c * a - s * b;
                j[(r, i + 2)] = s * a + c * b;
            }
            for col in 0..N {
                let (a, b) = (j[(i, col)], j[(i + 2, col)]);
                j[(i, col)] = c * a - s * b;
                j[(i + 2, col)] = s * a + c * b;
            }
            j[(i, i + 2)] -= self.omega;
            j[(i + 2, i)] += self.omega;
        }
        Some(j)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::relativistic::bmt::Bmt;
    use crate::relativistic::g2::Particle;
    use crate::relativistic::observe::LabTimeField;
    use crate::relativistic::ring::lattice::Ring;
    use crate::relativistic::ring::particle::BeamParticle;
    use ep_core::{Method, Simulation};

    fn muon_in_ring() -> (
        Bmt<crate::relativistic::ring::field::RingField>,
        SVector<f64, 12>,
        f64,
    ) {
        let p = Particle::muon();
        let ring = Ring::new(0.108, p.magic_gamma().unwrap(), 1.0).unwrap();
        let start = BeamParticle::with_amplitudes(2e-3, 0.05, 0.1);
        let launch = start.launch(&ring).unwrap();
        let sys = Bmt::new(1.0, 1.0, p.g(), ring.field).unwrap();
        let x0 = sys
            .initial_state(
                &launch.position,
                &launch.proper_velocity,
                &launch.proper_velocity,
            )
            .unwrap();
        (sys, x0, ring.gamma_magic)
    }

    /// An independent path: one turn integrated in the lab and in the turning frame (mapped
    /// back) land on the same state.
    #[test]
    fn the_frame_is_an_exact_change_of_variables() {
        let (sys, x0, gamma) = muon_in_ring();
        let lab = LabTimeField::new(&sys, 0);
        let omega = -1.0 / gamma;
        let frame = RotatingFrame::new(&lab, omega, Bmt::<()>::STARTS);
        let mut y0 = x0;
        y0[0] = 0.0;
        let t_end = 1.3 * std::f64::consts::TAU * gamma;
        let run = |f: &dyn VectorField<12>, x: SVector<f64, 12>| {
            Simulation::new(f, x)
                .method(Method::Dop853)
                .tolerance(1e-13, 1e-13)
                .t_end(t_end)
                .record_every(usize::MAX)
                .run()
                .unwrap()
        };
        let in_lab = *run(&lab, y0).last();
        let turned = run(&frame, frame.from_lab(0.0, &y0));
        let back = frame.to_lab(t_end, turned.last());
        assert!(
            (back - in_lab).amax() < 1e-9 * in_lab.amax(),
            "{}",
            back - in_lab
        );
        // The frame state moves far less than the lab state: that is the point.
        assert!((turned.last() - turned.first()).amax() < 0.1 * (in_lab - y0).amax());
        let round_trip = frame.to_lab(3.0, &frame.from_lab(3.0, &x0));
        assert!((round_trip - x0).amax() < 1e-14 * x0.amax());
    }

    /// Reference: central differences of the frame's own derivative.
    #[test]
    fn the_frame_jacobian_matches_finite_differences() {
        let (sys, x0, gamma) = muon_in_ring();
        let lab = LabTimeField::new(&sys, 0);
        let frame = RotatingFrame::new(&lab, -1.0 / gamma, Bmt::<()>::STARTS);
        let (t, mut y) = (7.0, frame.from_lab(7.0, &x0));
        y[0] = 0.0;
        let j = frame.exact_jacobian(t, &y).unwrap();
        for col in 0..12 {
            let h = 1e-6 * y[col].abs().max(1.0);
            let mut e = SVector::<f64, 12>::zeros();
            e[col] = h;
            let d = (frame.derivative(t, &(y + e)) - frame.derivative(t, &(y - e))) / (2.0 * h);
            assert!((d - j.column(col)).amax() < 1e-7, "column {col}");
        }
    }
}
