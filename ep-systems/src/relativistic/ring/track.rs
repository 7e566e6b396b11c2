//! Tracking one particle through the ring and reducing its run, on the fly, to what the g-2
//! analysis needs: the mean spin-momentum precession rate (windowed, [`WindowedMean`]), the
//! revolution frequency and the betatron frequencies ([`CrossingCounter`]).
//!
//! The run is integrated in lab time ([`LabTimeField`]) one turn at a time with a fixed step,
//! so memory is that of one turn's samples however many turns are tracked.

use ep_core::nalgebra::{SVector, Vector3};
use ep_core::{Error, Method, Simulation, Stats, VectorField};

use crate::relativistic::observe::{
    instantaneous_rates, LabTimeField, SpinObservables, PRECESSION_NEWTON_TOLERANCE,
};

use super::window::{CrossingCounter, WindowedMean};

/// Samples of the observables per turn.
pub const SAMPLES_PER_TURN: usize = 16;

/// Runs longer than this many integration steps are refused.
pub const MAX_TRACK_STEPS: f64 = 2.0e8;

/// How to track.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TrackPlan {
    /// Turns to track (the window of the f_a measurement).
    pub turns: usize,
    /// Integration steps per nominal turn (rounded up to a multiple of [`SAMPLES_PER_TURN`]).
    pub steps_per_turn: usize,
    /// The lab time of one nominal turn, `2 pi gamma_m` in natural units.
    pub turn_duration: f64,
    /// The integrator. A fixed-step method takes `steps_per_turn` steps per turn; an adaptive one
    /// starts each sample interval with that step and keeps `rtol` and `atol`.
    pub method: Method,
    /// Relative tolerance of an adaptive method.
    pub rtol: f64,
    /// Absolute tolerance of an adaptive method.
    pub atol: f64,
}

impl TrackPlan {
    fn validate(&self) -> Result<usize, Error> {
        if self.turns < 4 {
            return Err(Error::invalid("turns", self.turns, "must be >= 4"));
        }
        if self.steps_per_turn < 8 {
            return Err(Error::invalid(
                "steps_per_turn",
                self.steps_per_turn,
                "must be >= 8",
            ));
        }
        let per_sample = self.steps_per_turn.div_ceil(SAMPLES_PER_TURN);
        let total = (per_sample * SAMPLES_PER_TURN) as f64 * self.turns as f64;
        if total > MAX_TRACK_STEPS {
            return Err(Error::invalid(
                "turns",
                self.turns,
                format!("the run would take {total:.3e} steps (limit {MAX_TRACK_STEPS:e})"),
            ));
        }
        Ok(per_sample)
    }
}

/// What a tracked run measured (natural units: lab time in `1 / omega_0`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Tracked {
    /// Windowed mean of `d theta / dt` about `+y` (signed).
    pub omega_a: f64,
    /// Revolution frequency (cycles per unit lab time) from the azimuth's advance.
    pub revolution: f64,
    /// Radial betatron frequency (cycles per unit lab time), when the radius oscillates.
    pub radial: Option<f64>,
    /// Vertical betatron frequency, when the particle oscillates vertically.
    pub vertical: Option<f64>,
    /// The integrator's counters, summed over the turns.
    pub stats: Stats,
}

/// Track `sys` from `x0` (lab time `x0[0]`; event at components `0..4`) around a ring of
/// nominal radius `radius` whose closed orbit for this particle is `radius + closed_orbit`.
pub fn track<S, const N: usize>(
    sys: &S,
    x0: SVector<f64, N>,
    radius: f64,
    closed_orbit: f64,
    plan: &TrackPlan,
) -> Result<Tracked, Error>
where
    S: SpinObservables<N> + VectorField<N>,
{
    let per_sample = plan.validate()?;
    let k = sys.lab_time_index();
    let steps = per_sample * SAMPLES_PER_TURN;
    let dt = plan.turn_duration / steps as f64;
    let axis = Vector3::y();
    let t_start = x0[k];
    let duration = plan.turn_duration * plan.turns as f64;
    let mut window = WindowedMean::new(t_start, duration);
    let mut radial = CrossingCounter::new(radius + closed_orbit);
    let mut vertical = CrossingCounter::new(0.0);
    let (mut azimuth, mut last_angle) = (0.0, None::<f64>);
    let mut stats = Stats::default();
    let field = LabTimeField::new(sys, k);
    let mut y = x0;
    y[k] = 0.0;
    let mut t = t_start;
    let mut observe = |t: f64, y: &SVector<f64, N>| {
        let mut x = *y;
        x[k] += t;
        let rates = instantaneous_rates(sys, &x, &axis);
        window.push(t, rates.precession);
        let (px, py, pz) = (x[k + 1], x[k + 2], x[k + 3]);
        radial.push(t, px.hypot(pz));
        vertical.push(t, py);
        let angle = pz.atan2(px);
        if let Some(prev) = last_angle {
            let d = angle - prev;
            azimuth += d - (d / std::f64::consts::TAU).round() * std::f64::consts::TAU;
        }
        last_angle = Some(angle);
    };
    observe(t, &y);
    let samples = plan.turns * SAMPLES_PER_TURN;
    let sample_duration = plan.turn_duration / SAMPLES_PER_TURN as f64;
    for sample in 0..samples {
        // Each sample interval is its own run, so the samples are equally spaced whatever the
        // method (an adaptive method lands on the interval's end).
        let t_end = t_start + sample_duration * (sample + 1) as f64;
        let traj = Simulation::new(&field, y)
            .method(plan.method)
            .dt(dt)
            .tolerance(plan.rtol, plan.atol)
            .newton_tolerance(PRECESSION_NEWTON_TOLERANCE)
            .t0(t)
            .t_end(t_end)
            .record_every(usize::MAX)
            .run()?;
        y = *traj.last();
        t = traj.last_time();
        observe(t, &y);
        let s = traj.stats();
        stats.steps += s.steps;
        stats.evaluations += s.evaluations;
        stats.jacobian_evaluations += s.jacobian_evaluations;
        stats.factorizations += s.factorizations;
        stats.rejections += s.rejections;
        stats.newton_iterations += s.newton_iterations;
        stats.max_newton_iterations_per_step = stats
            .max_newton_iterations_per_step
            .max(s.max_newton_iterations_per_step);
        stats.wall_time += s.wall_time;
    }
    let min_excursion = 1e-9 * radius;
    Ok(Tracked {
        omega_a: window.mean(),
        revolution: azimuth.abs() / std::f64::consts::TAU / duration,
        radial: radial.frequency(min_excursion),
        vertical: vertical.frequency(min_excursion),
        stats,
    })
}
