//! How well a trajectory keeps what should be conserved.
//!
//! The point of the structure-preserving integrators is that energy and Casimirs stay at their
//! initial values (to round-off for quadratic ones, bounded for energy in general), while
//! explicit methods drift. These functions measure that over a recorded trajectory, for the CLI's
//! summary and for the tests' assertions.

use std::fmt;

use nalgebra::SVector;

use crate::{LiePoisson, Trajectory};

/// The largest deviation of a scalar quantity from its initial value along a trajectory.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Deviation {
    /// The initial value `q(x0)`.
    pub initial: f64,
    /// `max_k |q(x_k) - q(x_0)|` over the recorded states.
    pub absolute: f64,
    /// `absolute / |q(x_0)|`; when `q(x_0)` is zero (or subnormal) there is no meaningful
    /// scale, and this equals `absolute`.
    pub relative: f64,
    /// The (first) recorded time at which the maximum is attained.
    pub time: f64,
}

/// The maximum deviation of `q` from its initial value over the recorded states of `traj`.
/// A non-finite `q` anywhere makes the deviation infinite (never silently ignored).
pub fn max_deviation<const N: usize>(
    traj: &Trajectory<N>,
    q: impl Fn(&SVector<f64, N>) -> f64,
) -> Deviation {
    let values: Vec<f64> = traj.states().iter().map(q).collect();
    series_deviation(traj.times(), &values)
}

/// `max |q(t_k) - q(t_0)|` over recorded values `q(t_k)` at `times` (the first value is the
/// reference), with [`max_deviation`]'s conventions: NaN counts as infinite; relative to
/// `|q(t_0)|` unless that is zero (then absolute). Empty input gives a NaN initial value and
/// no deviation.
///
/// ```
/// let d = ep_core::diagnostics::series_deviation(&[0.0, 1.0, 2.0], &[2.0, 2.5, 1.0]);
/// assert_eq!((d.absolute, d.relative, d.time), (1.0, 0.5, 2.0));
/// ```
pub fn series_deviation(times: &[f64], values: &[f64]) -> Deviation {
    let initial = values.first().copied().unwrap_or(f64::NAN);
    let mut absolute = 0.0f64;
    let mut time = times.first().copied().unwrap_or(0.0);
    for (&t, &v) in times.iter().zip(values) {
        let d = (v - initial).abs();
        let d = if d.is_nan() { f64::INFINITY } else { d };
        if d > absolute {
            absolute = d;
            time = t;
        }
    }
    let relative = if initial.abs() >= f64::MIN_POSITIVE {
        absolute / initial.abs()
    } else {
        absolute
    };
    Deviation {
        initial,
        absolute,
        relative,
        time,
    }
}

/// Energy and every declared invariant of a Lie–Poisson system along a trajectory.
#[derive(Debug, Clone, PartialEq)]
pub struct InvariantReport {
    /// The energy `h(mu, a)`.
    pub energy: Deviation,
    /// The declared invariants, in declaration order, by name.
    pub invariants: Vec<(&'static str, Deviation)>,
}

impl InvariantReport {
    /// The largest absolute deviation among energy and invariants.
    pub fn worst_absolute(&self) -> f64 {
        self.invariants
            .iter()
            .map(|(_, d)| d.absolute)
            .fold(self.energy.absolute, f64::max)
    }
}

/// Measure the energy and every declared invariant of `sys` along `traj`.
pub fn invariant_report<S: LiePoisson<N> + ?Sized, const N: usize>(
    sys: &S,
    traj: &Trajectory<N>,
) -> InvariantReport {
    let energy = max_deviation(traj, |x| sys.energy(x));
    let invariants = sys
        .conserved_names()
        .iter()
        .enumerate()
        .map(|(k, &name)| {
            let d = max_deviation(traj, |x| {
                sys.conserved(x).get(k).copied().unwrap_or(f64::NAN)
            });
            (name, d)
        })
        .collect();
    InvariantReport { energy, invariants }
}

impl fmt::Display for InvariantReport {
    /// A small table: quantity, initial value, max absolute and relative deviation, and when.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let rows = std::iter::once(("energy", &self.energy))
            .chain(self.invariants.iter().map(|(n, d)| (*n, d)));
        let width = rows.clone().map(|(n, _)| n.len()).max().unwrap_or(0).max(8);
        writeln!(
            f,
            "{:<width$}  {:>22}  {:>10}  {:>10}  {:>10}",
            "quantity", "initial", "max |dev|", "relative", "at t"
        )?;
        for (name, d) in rows {
            writeln!(
                f,
                "{:<width$}  {:>22.15e}  {:>10.3e}  {:>10.3e}  {:>10.4}",
                name, d.initial, d.absolute, d.relative, d.time
            )?;
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{FnField, Method, Simulation};

    /// x' = 1 from x = 0 to t = 2 (RK4 is exact on it): x(t) = t.
    fn line() -> Trajectory<1> {
        let f = FnField::new(|_t, _x: &SVector<f64, 1>| SVector::<f64, 1>::new(1.0));
        Simulation::new(&f, SVector::<f64, 1>::new(0.0))
            .method(Method::Rk4)
            .dt(0.5)
            .t_end(2.0)
            .run()
            .unwrap()
    }

    #[test]
    fn deviation_absolute_relative_and_time() {
        let traj = line();
        let d = max_deviation(&traj, |x| x[0] + 4.0);
        assert_eq!(d.initial, 4.0);
        assert!((d.absolute - 2.0).abs() < 1e-15);
        assert!((d.relative - 0.5).abs() < 1e-15);
        assert_eq!(d.time, 2.0);
    }

    #[test]
    fn zero_initial_value_falls_back_to_absolute() {
        let d = max_deviation(&line(), |x| x[0]);
        assert_eq!(d.initial, 0.0);
        assert_eq!(d.relative, d.absolute);
    }

    #[test]
    fn nan_is_an_infinite_deviation() {
        let d = max_deviation(&line(), |x| if x[0] > 1.0 { f64::NAN } else { 0.0 });
        assert_eq!(d.absolute, f64::INFINITY);
        assert_eq!(d.time, 1.5);
    }
}
