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
//!
//! # Element by element
//!
//! With discrete quadrupole stations ([`Lattice`]) the field jumps at every station's edge, and
//! a step across a jump loses the method's order. So the run is integrated piecewise
//! ([`track_lattice`]): each piece with one element's field (a station's, or the arc's without
//! electric field), which is smooth everywhere, until a terminal event at the azimuth of the
//! next edge; the step that crosses the edge is computed with the element's field continued
//! past it, the crossing is located on that step's interpolant, and the next piece starts there
//! with the next element. The samples of each piece come from its own interpolants, so no
//! sample mixes two elements.
//!
//! # Losses
//!
//! With an aperture (a circle of radius `R` about the nominal orbit in the `(rho, y)` plane) a
//! second terminal event stops the particle where `rho^2 + y^2` first reaches `R^2`; the run
//! then reports the loss ([`Loss`]) instead of its rates.

use ep_core::nalgebra::{SVector, Vector3};
use ep_core::{Error, Event, Method, Simulation, Stats, Trajectory, VectorField};

use crate::relativistic::observe::{
    LabTimeField, PRECESSION_NEWTON_TOLERANCE, SpinObservables, instantaneous_rates,
};
use crate::relativistic::tensor::rest_frame_spin;

use super::optics::Lattice;
use super::rotating::{RotatingFrame, SpatialVectors};
use super::window::{CrossingCounter, WindowedMean};

/// The default samples of the observables per turn. The rate's betatron modulation lies below
/// 4 cycles a turn, so 8 samples resolve it: the windowed mean is the same at 8 and 32 samples
/// to `1e-14` relative (test `tests/tests/relativistic/ring_convergence.rs`).
pub const SAMPLES_PER_TURN: usize = 8;

/// Turns integrated per segment: the trajectory is handed over segment by segment, each started
/// with the last full step of the one before, so memory is one segment's interpolants.
pub const TURNS_PER_SEGMENT: usize = 20;

/// A piece shorter than this fraction of a turn is not integrated but carried across to
/// first order (its error, `(SLIVER T)^2 |y''|`, is far below round-off).
const SLIVER: f64 = 1e-9;

/// With an aperture, the pieces of a run are at most `1 / APERTURE_CHECKS_PER_TURN` of a turn
/// long: an excursion past the aperture that lasts longer is seen wherever it happens (a
/// betatron peak exceeding the aperture by about 2 % of its amplitude or more).
pub const APERTURE_CHECKS_PER_TURN: f64 = 16.0;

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
    /// The aperture radius about the nominal orbit (natural units); `None`: no aperture.
    pub aperture: Option<f64>,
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
        if let Some(r) = self.aperture
            && !(r.is_finite() && r > 0.0)
        {
            return Err(Error::invalid("aperture", r, "must be finite and > 0"));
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

/// Where a particle left the aperture.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Loss {
    /// The turn it was lost in (0 for a particle started outside).
    pub turn: usize,
    /// The lab time of the crossing (natural units, from the start).
    pub time: f64,
    /// The azimuth of the crossing in the beam's direction, in `[0, 2 pi)`.
    pub azimuth: f64,
}

/// What a tracked run measured (natural units: lab time in `1 / omega_0`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Tracked {
    /// Windowed mean of `d theta / dt` about `+y` (signed; NaN for a lost particle).
    pub omega_a: f64,
    /// Revolution frequency (cycles per unit lab time) from the azimuth's advance.
    pub revolution: f64,
    /// Radial betatron frequency (cycles per unit lab time), when the radius oscillates.
    pub radial: Option<f64>,
    /// Vertical betatron frequency, when the particle oscillates vertically.
    pub vertical: Option<f64>,
    /// The amplitude of the vertical component of the rest-frame spin (unit), `sqrt(2)` times
    /// its windowed RMS about its windowed mean, signed with the correlation of the vertical
    /// and the radial spin components (the tilt of the precession plane is its arcsine).
    pub vertical_spin_amplitude: f64,
    /// Where the particle was lost, if it was.
    pub loss: Option<Loss>,
    /// The element edges the run stopped at.
    pub edges: u64,
    /// The integrator's counters, summed over the segments.
    pub stats: Stats,
}

impl Tracked {
    /// The run of a particle started outside the aperture: lost at once, nothing measured.
    pub fn lost_at_start() -> Self {
        Tracked {
            omega_a: f64::NAN,
            revolution: f64::NAN,
            radial: None,
            vertical: None,
            vertical_spin_amplitude: f64::NAN,
            loss: Some(Loss {
                turn: 0,
                time: 0.0,
                azimuth: 0.0,
            }),
            edges: 0,
            stats: Stats::default(),
        }
    }

    /// The measured spin tune: spin rotations relative to the momentum per turn,
    /// `|omega_a| / (2 pi f_rev)`.
    pub fn spin_tune(&self) -> f64 {
        self.omega_a.abs() / (std::f64::consts::TAU * self.revolution)
    }
}

/// The streaming reduction of the samples: the windowed precession rate, the crossings of the
/// closed orbit and of the midplane, the unwrapped azimuth, and the windowed moments of the
/// rest-frame spin's vertical component.
struct SampleReduction {
    window: WindowedMean,
    radial: CrossingCounter,
    vertical: CrossingCounter,
    spin_y: WindowedMean,
    spin_y_sq: WindowedMean,
    spin_y_radial: WindowedMean,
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
        let a: [f64; N] = std::array::from_fn(|i| x[i]);
        let u = sys.four_velocity(&a);
        let s = rest_frame_spin(&u, &sys.spin_vector(&a));
        let norm = (s[0] * s[0] + s[1] * s[1] + s[2] * s[2]).sqrt();
        let r = px.hypot(pz);
        let radial = (s[0] * px + s[2] * pz) / (r * norm);
        let sy = s[1] / norm;
        self.spin_y.push(t, sy);
        self.spin_y_sq.push(t, sy * sy);
        self.spin_y_radial.push(t, sy * radial);
    }

    fn vertical_spin_amplitude(&self) -> f64 {
        let mean = self.spin_y.mean();
        let variance = (self.spin_y_sq.mean() - mean * mean).max(0.0);
        let sign = if self.spin_y_radial.mean() < 0.0 {
            -1.0
        } else {
            1.0
        };
        sign * (2.0 * variance).sqrt()
    }
}

/// Track `sys` from `x0` (lab time `x0[0]`; event at components `0..4`) around a ring of
/// nominal radius `radius` with one continuous element (the continuous quadrupole), whose
/// closed orbit for this particle is `radius + closed_orbit`.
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
    track_lattice(
        [sys, sys],
        &Lattice::default(),
        x0,
        radius,
        closed_orbit,
        plan,
    )
}

/// Which element a piece integrates and the edge that ends it.
struct Edges<'l> {
    lattice: &'l Lattice,
    /// The number of the next edge ([`Lattice::edge_azimuth`]).
    next: u64,
}

impl Edges<'_> {
    /// 0 inside a station, 1 in an arc: after an odd edge the particle is in an arc.
    fn element(&self) -> usize {
        if self.lattice.is_uniform() {
            0
        } else {
            ((self.next - 1) % 2) as usize
        }
    }
}

/// Track element by element: `elements[0]` is the model in a quadrupole station, `elements[1]`
/// between stations, `lattice` where they are. The particle starts at the entrance of station
/// 0 (azimuth zero, the `+x` axis); see the module docs.
pub fn track_lattice<S, const N: usize>(
    elements: [&S; 2],
    lattice: &Lattice,
    x0: SVector<f64, N>,
    radius: f64,
    closed_orbit: f64,
    plan: &TrackPlan,
) -> Result<Tracked, Error>
where
    S: SpinObservables<N> + VectorField<N> + SpatialVectors,
{
    plan.validate()?;
    let sys = elements[0];
    let k = sys.lab_time_index();
    let t_start = x0[k];
    let duration = plan.turn_duration * plan.turns as f64;
    let mut reduction = SampleReduction {
        window: WindowedMean::new(t_start, duration),
        radial: CrossingCounter::new(radius + closed_orbit),
        vertical: CrossingCounter::new(0.0),
        spin_y: WindowedMean::new(t_start, duration),
        spin_y_sq: WindowedMean::new(t_start, duration),
        spin_y_radial: WindowedMean::new(t_start, duration),
        azimuth: 0.0,
        last_angle: None,
    };
    reduction.push(sys, k, t_start, &x0);
    let labs = elements.map(|e| LabTimeField::new(e, k));
    // The frame turns at the nominal revolution frequency, in the sense of the start's angular
    // momentum about +y.
    let (r, v) = (S::STARTS[0], S::STARTS[1]);
    let sense = (x0[r + 2] * x0[v] - x0[r] * x0[v + 2]).signum();
    let omega = sense * std::f64::consts::TAU / plan.turn_duration;
    let frames = [
        RotatingFrame::new(&labs[0], omega, S::STARTS),
        RotatingFrame::new(&labs[1], omega, S::STARTS),
    ];
    // The azimuth in the beam's direction, unwrapped: the frame's angle plus the particle's in
    // the frame (the rotation angle about +y of the position is atan2(-z, x)), the latter
    // unwrapped about `reference` (it moves by far less than pi within a piece), so that the
    // edge events' functions increase monotonically however long a step is.
    let rate = std::f64::consts::TAU / plan.turn_duration;
    let unwrap = |angle: f64, reference: f64| {
        let d = angle - reference;
        reference + d - (d / std::f64::consts::TAU).round() * std::f64::consts::TAU
    };
    let frame_angle =
        move |y: &SVector<f64, N>, reference: f64| unwrap((-y[r + 2]).atan2(y[r]), reference);
    let azimuth = move |t: f64, y: &SVector<f64, N>, reference: f64| {
        rate * (t - t_start) + sense * frame_angle(y, reference)
    };
    let mut start = x0;
    start[k] = 0.0;
    let mut y = frames[0].from_lab(t_start, &start);
    let samples = plan.turns * plan.samples_per_turn;
    let sample_time = |s: usize| t_start + duration * (s as f64 / samples as f64);
    let mut dt = plan.turn_duration / plan.steps_per_turn as f64;
    let mut stats = Stats::default();
    let per_segment = TURNS_PER_SEGMENT * plan.samples_per_turn;
    let mut edges = Edges { lattice, next: 1 };
    let has_edges = !lattice.is_continuous();
    // With an aperture, pieces are at most this long, so that an excursion past it lasting
    // longer than this is seen (the sign test of an event looks at the ends of each step).
    let longest = if plan.aperture.is_some() {
        plan.turn_duration / APERTURE_CHECKS_PER_TURN
    } else {
        f64::INFINITY
    };
    let mut reference = frame_angle(&y, 0.0);
    let mut stops = 0;
    let mut done = 0;
    let mut loss = None;
    'run: while done < samples {
        let end = (done + per_segment).min(samples);
        let (mut t, t_end) = (sample_time(done), sample_time(end));
        while t < t_end {
            let element = edges.element();
            let frame = &frames[element];
            if t_end - t < SLIVER * plan.turn_duration {
                // An edge a few ulps before the segment's end (the ideal orbit meets an edge
                // exactly at every segment's end) leaves a sliver no step can take: the state
                // is carried across it to first order, exact to round-off at this length.
                let v = frame.derivative(t, &y);
                while done < end {
                    done += 1;
                    let ts = sample_time(done);
                    let mut x = frame.to_lab(ts, &(y + v * (ts - t)));
                    x[k] += ts;
                    reduction.push(elements[element], k, ts, &x);
                }
                y += v * (t_end - t);
                break;
            }
            let piece_end = t_end.min(t + longest);
            let mut events: Vec<Event<'_, N>> = Vec::new();
            let mut step = dt;
            if has_edges {
                let edge = lattice.edge_azimuth(edges.next);
                let at = reference;
                // Start with a step that just covers the piece when the steps taken so far
                // allow one that long: one step an element.
                let ahead = (edge - azimuth(t, &y, at)) / rate;
                step = dt.min(1.02 * ahead.max(0.0) + SLIVER * plan.turn_duration);
                events.push(
                    Event::new("edge", move |t, y: &SVector<f64, N>| {
                        azimuth(t, y, at) - edge
                    })
                    .rising()
                    .terminal(),
                );
            }
            if let Some(aperture) = plan.aperture {
                events.push(
                    Event::new("aperture", move |_t, y: &SVector<f64, N>| {
                        let rho = y[r].hypot(y[r + 2]) - radius;
                        rho * rho + y[r + 1] * y[r + 1] - aperture * aperture
                    })
                    .rising()
                    .terminal(),
                );
            }
            let traj = run_piece(frame, y, t, piece_end, step, plan, events)?;
            let hit = traj.events().last().map(|hit| hit.name);
            // A piece without a hit ran to its end: at the segment's end, all its samples are
            // in it.
            let t_piece = if hit.is_some() {
                traj.last_time()
            } else {
                piece_end
            };
            let to_end = hit.is_none() && piece_end == t_end;
            while done < end && (to_end || sample_time(done + 1) <= t_piece) {
                done += 1;
                let ts = sample_time(done);
                let mut x = frame.to_lab(ts, &traj.at(ts.min(traj.last_time()))?);
                x[k] += ts;
                reduction.push(elements[element], k, ts, &x);
            }
            y = *traj.last();
            let times = traj.times();
            if plan.method.is_adaptive() && times.len() >= 3 {
                // The next piece starts with the last step that was not clipped to land here.
                dt = times[times.len() - 2] - times[times.len() - 3];
            }
            if has_edges && plan.method.is_adaptive() {
                // Steps clipped by an edge say only that the controller accepted at least
                // that much. Without a rejection the step may grow (to twice the longest
                // taken; never shrinking on a short piece's evidence), which lets it reach an
                // element's length (one step an element, the first step of a piece being
                // clipped to it above); after a rejection it is the longest accepted.
                let longest_step = times.windows(2).map(|w| w[1] - w[0]).fold(0.0, f64::max);
                dt = if traj.stats().rejections == 0 {
                    dt.max(2.0 * longest_step)
                } else {
                    longest_step
                };
            }
            stats.absorb(traj.stats());
            t = t_piece;
            reference = frame_angle(&y, reference);
            match hit {
                Some("aperture") => {
                    let turn = ((t - t_start) / plan.turn_duration).floor() as usize;
                    loss = Some(Loss {
                        turn: turn.min(plan.turns - 1),
                        time: t - t_start,
                        azimuth: azimuth(t, &y, reference).rem_euclid(std::f64::consts::TAU),
                    });
                    break 'run;
                }
                Some(_) => {
                    // With coverage 1 a station's exit is the next one's entrance: one stop.
                    edges.next += if lattice.is_uniform() { 2 } else { 1 };
                    stops += 1;
                }
                None if to_end => break,
                None => {}
            }
        }
        done = end;
    }
    if loss.is_some() {
        return Ok(Tracked {
            stats,
            loss,
            edges: stops,
            ..Tracked::lost_at_start()
        });
    }
    let min_excursion = 1e-9 * radius;
    Ok(Tracked {
        omega_a: reduction.window.mean(),
        revolution: reduction.azimuth.abs() / std::f64::consts::TAU / duration,
        radial: reduction.radial.frequency(min_excursion),
        vertical: reduction.vertical.frequency(min_excursion),
        vertical_spin_amplitude: reduction.vertical_spin_amplitude(),
        loss: None,
        edges: stops,
        stats,
    })
}

/// One piece of the run: from `(t0, y0)` to `t_end` or the first terminal event, with dense
/// output.
fn run_piece<F: VectorField<N>, const N: usize>(
    field: &F,
    y0: SVector<f64, N>,
    t0: f64,
    t_end: f64,
    dt: f64,
    plan: &TrackPlan,
    events: Vec<Event<'_, N>>,
) -> Result<Trajectory<N>, Error> {
    let sim = Simulation::new(field, y0)
        .method(plan.method)
        .dt(dt.min(t_end - t0))
        .tolerance(plan.rtol, plan.atol)
        .newton_tolerance(PRECESSION_NEWTON_TOLERANCE)
        .t0(t0)
        .t_end(t_end)
        .dense_output(true);
    let mut events = events.into_iter();
    match events.next() {
        None => sim.run(),
        Some(first) => events.fold(sim.event(first), |s, e| s.event(e)).run(),
    }
}
