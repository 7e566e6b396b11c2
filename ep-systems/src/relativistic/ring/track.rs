//! Tracking one particle through the ring and reducing its run, on the fly, to what the g-2
//! analysis needs: the mean spin-momentum precession rate (windowed, [`WindowedMean`]), the
//! revolution frequency and the betatron frequencies ([`CrossingCounter`]).
//!
//! # One continuous integration in the turning frame, sampled from the dense output
//!
//! The run is integrated in lab time ([`LabTimeField`]) and in the frame turning with the beam
//! ([`RotatingFrame`], an exact change of variables that takes the known rotation out, so the
//! integrator resolves only the betatron motion and the spin's slow precession). It is one
//! continuous trajectory: the integrator takes the steps its tolerance needs, never a step cut
//! short for a sample. The observables are sampled `samples_per_turn` times a turn, equally
//! spaced, from each step's interpolant (the method's dense output, [`ep_core::Trajectory::at`]),
//! mapped back to the lab. The trajectory is handed over in segments of [`TURNS_PER_SEGMENT`]
//! turns, each started with the last full step of the one before, so memory is that of one
//! segment's interpolants however many turns are tracked.
//!
//! What the turning frame saves against restarting or running in the lab:
//! docs/measurements.md, "The storage ring".

use ep_core::nalgebra::{SVector, Vector3};
use ep_core::{Error, Method, Simulation, Stats, VectorField};

use crate::relativistic::observe::{
    instantaneous_rates, LabTimeField, SpinObservables, PRECESSION_NEWTON_TOLERANCE,
};

use super::rotating::{RotatingFrame, SpatialVectors};
use super::window::{CrossingCounter, WindowedMean};

/// The default samples of the observables per turn. The rate's betatron modulation lies below
/// 4 cycles a turn, so 8 samples resolve it: the windowed mean is the same at 8 and 32 samples
/// to `1e-14` relative (test `tests/tests/relativistic/ring_convergence.rs`).
pub const SAMPLES_PER_TURN: usize = 8;

/// Turns integrated per segment: the trajectory is handed over segment by segment, each started
/// with the last full step of the one before, so memory is one segment's interpolants.
pub const TURNS_PER_SEGMENT: usize = 20;

/// Runs longer than this many integration steps (or samples) are refused.
pub const MAX_TRACK_STEPS: f64 = 2.0e8;

/// How to track.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TrackPlan {
    /// Turns to track (the window of the f_a measurement).
    pub turns: usize,
    /// Integration steps per nominal turn: the step of a fixed-step method, the first step of
    /// an adaptive one.
    pub steps_per_turn: usize,
    /// Samples of the observables per turn (at least 4).
    pub samples_per_turn: usize,
    /// The lab time of one nominal turn, `2 pi gamma_m` in natural units.
    pub turn_duration: f64,
    /// The integrator.
    pub method: Method,
    /// Relative tolerance of an adaptive method.
    pub rtol: f64,
    /// Absolute tolerance of an adaptive method.
    pub atol: f64,
}

impl TrackPlan {
    fn validate(&self) -> Result<(), Error> {
        if self.turns < 4 {
            return Err(Error::invalid("turns", self.turns, "must be >= 4"));
        }
        if self.steps_per_turn < 1 {
            return Err(Error::invalid("steps_per_turn", 0, "must be >= 1"));
        }
        if self.samples_per_turn < 4 {
            return Err(Error::invalid(
                "samples_per_turn",
                self.samples_per_turn,
                "must be >= 4",
            ));
        }
        let per_turn = self.steps_per_turn.max(self.samples_per_turn) as f64;
        let total = per_turn * self.turns as f64;
        if total > MAX_TRACK_STEPS {
            return Err(Error::invalid(
                "turns",
                self.turns,
                format!("the run would take {total:.3e} steps (limit {MAX_TRACK_STEPS:e})"),
            ));
        }
        Ok(())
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
    /// The integrator's counters, summed over the segments.
    pub stats: Stats,
}

/// The streaming reduction of the samples: the windowed precession rate, the crossings of the
/// closed orbit and of the midplane, and the unwrapped azimuth.
struct SampleReduction {
    window: WindowedMean,
    radial: CrossingCounter,
    vertical: CrossingCounter,
    azimuth: f64,
    last_angle: Option<f64>,
}

impl SampleReduction {
    /// Add the lab state `x` at lab time `t` (the event starts at component `k`).
    fn push<S, const N: usize>(&mut self, sys: &S, k: usize, t: f64, x: &SVector<f64, N>)
    where
        S: SpinObservables<N> + VectorField<N>,
    {
        let rates = instantaneous_rates(sys, x, &Vector3::y());
        self.window.push(t, rates.precession);
        let (px, py, pz) = (x[k + 1], x[k + 2], x[k + 3]);
        self.radial.push(t, px.hypot(pz));
        self.vertical.push(t, py);
        let angle = pz.atan2(px);
        if let Some(prev) = self.last_angle {
            let d = angle - prev;
            self.azimuth += d - (d / std::f64::consts::TAU).round() * std::f64::consts::TAU;
        }
        self.last_angle = Some(angle);
    }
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
    S: SpinObservables<N> + VectorField<N> + SpatialVectors,
{
    plan.validate()?;
    let k = sys.lab_time_index();
    let t_start = x0[k];
    let duration = plan.turn_duration * plan.turns as f64;
    let mut reduction = SampleReduction {
        window: WindowedMean::new(t_start, duration),
        radial: CrossingCounter::new(radius + closed_orbit),
        vertical: CrossingCounter::new(0.0),
        azimuth: 0.0,
        last_angle: None,
    };
    reduction.push(sys, k, t_start, &x0);
    let lab = LabTimeField::new(sys, k);
    // The frame turns at the nominal revolution frequency, in the sense of the start's angular
    // momentum about +y.
    let (r, v) = (S::STARTS[0], S::STARTS[1]);
    let sense = (x0[r + 2] * x0[v] - x0[r] * x0[v + 2]).signum();
    let omega = sense * std::f64::consts::TAU / plan.turn_duration;
    let frame = RotatingFrame::new(&lab, omega, S::STARTS);
    let mut start = x0;
    start[k] = 0.0;
    let mut y = frame.from_lab(t_start, &start);
    let samples = plan.turns * plan.samples_per_turn;
    let sample_time = |s: usize| t_start + duration * (s as f64 / samples as f64);
    let mut dt = plan.turn_duration / plan.steps_per_turn as f64;
    let mut stats = Stats::default();
    let per_segment = TURNS_PER_SEGMENT * plan.samples_per_turn;
    let mut done = 0;
    while done < samples {
        let end = (done + per_segment).min(samples);
        let traj = Simulation::new(&frame, y)
            .method(plan.method)
            .dt(dt)
            .tolerance(plan.rtol, plan.atol)
            .newton_tolerance(PRECESSION_NEWTON_TOLERANCE)
            .t0(sample_time(done))
            .t_end(sample_time(end))
            .dense_output(true)
            .run()?;
        for s in done + 1..=end {
            let t = sample_time(s);
            let mut x = frame.to_lab(t, &traj.at(t)?);
            x[k] += t;
            reduction.push(sys, k, t, &x);
        }
        y = *traj.last();
        let times = traj.times();
        if plan.method.is_adaptive() && times.len() >= 3 {
            // The next segment starts with the last step that was not clipped to land here.
            dt = times[times.len() - 2] - times[times.len() - 3];
        }
        stats.absorb(traj.stats());
        done = end;
    }
    let min_excursion = 1e-9 * radius;
    Ok(Tracked {
        omega_a: reduction.window.mean(),
        revolution: reduction.azimuth.abs() / std::f64::consts::TAU / duration,
        radial: reduction.radial.frequency(min_excursion),
        vertical: reduction.vertical.frequency(min_excursion),
        stats,
    })
}
