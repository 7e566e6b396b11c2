//! A Poincaré section of a generated system, generically: initial conditions scattered about a
//! base state and moved onto one level set of the generated energy and invariants (and onto the
//! plane), then each orbit followed with a section event until it has crossed the plane often
//! enough (see [`SectionQuery`]).
//!
//! One [`SimulationWithEvents`](ep_core::SimulationWithEvents) per stretch of an orbit, with
//! `record_every(usize::MAX)`: only the crossings are kept, so memory grows with the number of
//! points, not with the number of steps. Orbits are followed in order with draws keyed by
//! (seed, orbit), so the section is the same on every machine.

use crate::energy_surface::{project, ProjectionFailure};
use crate::errors::CliError;
use crate::interface::{Crossing, SectionPoint, SectionQuery, SectionResult};
use crate::numbers::short;
use ep_core::dim::{Const, DefaultAllocator, Dim, DimAlloc, OVector, VectorFieldOf};
use ep_core::ensemble::SplitMix64;
use ep_core::{Error, EulerPoincare, EventOf, SimulationOf, Stats};

/// What a section needs of a system besides its field: the energy and invariants whose level
/// set it draws starts on, and the names for messages. Every generated system has it at its
/// `Const<N>`; a run-time declaration at `Dyn` (`crate::declared_system`).
pub trait Sectioned<D: Dim>: VectorFieldOf<D>
where
    DefaultAllocator: DimAlloc<D>,
{
    /// The energy at `x`.
    fn energy_at(&self, x: &OVector<f64, D>) -> f64;
    /// The declared invariants at `x`.
    fn conserved_at(&self, x: &OVector<f64, D>) -> Vec<f64>;
    /// The invariants' names.
    fn invariant_names(&self) -> &'static [&'static str];
    /// The state's names.
    fn state_names(&self) -> &'static [&'static str];
}

impl<S: EulerPoincare<N>, const N: usize> Sectioned<Const<N>> for S {
    fn energy_at(&self, x: &OVector<f64, Const<N>>) -> f64 {
        self.energy(x)
    }
    fn conserved_at(&self, x: &OVector<f64, Const<N>>) -> Vec<f64> {
        self.conserved(x)
    }
    fn invariant_names(&self) -> &'static [&'static str] {
        self.conserved_names()
    }
    fn state_names(&self) -> &'static [&'static str] {
        self.info().state
    }
}

/// Draws of a starting point per orbit before giving up: a draw fails when Gauss–Newton does
/// not reach the level set from it (far from it, or where the constraints are dependent).
const DRAWS_PER_ORBIT: usize = 50;

/// The scaled residual a start must reach on the level set.
const LEVEL_TOLERANCE: f64 = 1e-13;

/// The section of `sys` that `q` asks for; `default_dt` is the system's step for a fixed-step
/// method without `--dt`, `stretch` the time one run covers before the orbit's crossings are
/// counted (a restart costs one step's setup).
pub fn section<S: Sectioned<D>, D: Dim>(
    sys: &S,
    dim: D,
    name: &str,
    q: &SectionQuery,
    default_dt: f64,
    stretch: f64,
) -> Result<SectionResult, CliError>
where
    DefaultAllocator: DimAlloc<D>,
{
    let n = dim.value();
    if q.base.len() != n {
        return Err(CliError::usage(format!(
            "{name}: the state has {} components, expected {n}",
            q.base.len()
        )));
    }
    let vector = |x: &[f64]| {
        OVector::<f64, D>::from_iterator_generic(dim, ep_core::dim::U1, x.iter().copied())
    };
    let base = vector(&q.base);
    let energy = q.energy.unwrap_or_else(|| sys.energy_at(&base));
    let invariant_values = sys.conserved_at(&base);
    if !energy.is_finite() || invariant_values.iter().any(|v| !v.is_finite()) {
        return Err(CliError::usage(format!(
            "{name}: the energy or an invariant of the base state is not finite"
        )));
    }
    let mut targets = vec![energy];
    targets.extend(&invariant_values);
    targets.push(q.value);
    let constraints = |x: &[f64]| {
        let v = vector(x);
        let mut c = vec![sys.energy_at(&v)];
        c.extend(sys.conserved_at(&v));
        c.push(x[q.plane]);
        c
    };
    let st = &q.settings;
    let dt = st.dt.unwrap_or(default_dt);
    let per_orbit = q.count.div_ceil(q.orbits);
    let scale = q.spread * base.norm().max(1.0);
    let mut points: Vec<SectionPoint> = Vec::with_capacity(q.count);
    let mut stats = Stats::default();
    let mut short_orbits = 0;
    let mut energy_drift = 0.0f64;
    for orbit in 0..q.orbits {
        let mut rng = SplitMix64::for_particle(q.seed, orbit as u64);
        let mut start = None;
        let mut last_failure = ProjectionFailure::Singular;
        for _ in 0..DRAWS_PER_ORBIT {
            let trial: Vec<f64> = base
                .iter()
                .map(|b| b + scale * rng.standard_normal())
                .collect();
            match project(&constraints, &trial, &targets, LEVEL_TOLERANCE) {
                Ok(x) => {
                    start = Some(vector(&x));
                    break;
                }
                Err(e) => last_failure = e,
            }
        }
        let Some(mut x) = start else {
            return Err(CliError::usage(format!(
                "{name}: no start on the level set energy = {}{} with {} = {} was found in {DRAWS_PER_ORBIT} draws ({last_failure:?}); choose another --energy, --state or a smaller --spread",
                short(energy),
                describe_invariants(sys.invariant_names(), &invariant_values),
                sys.state_names()[q.plane],
                short(q.value),
            )));
        };
        let mut t = 0.0;
        let mut found = 0;
        while found < per_orbit && t < q.t_max {
            let t1 = (t + stretch).min(q.t_max);
            let budget = st.max_steps.saturating_sub(stats.steps);
            if budget == 0 {
                return Err(CliError::numerical(format!(
                    "{name}: the section used its step budget (--max-steps {}) after {} crossings; raise --max-steps or lower --count",
                    st.max_steps,
                    points.len()
                )));
            }
            let plane = q.plane;
            let value = q.value;
            let event = EventOf::new("section", move |_t, x: &OVector<f64, D>| x[plane] - value);
            let event = match q.crossing {
                Crossing::Rising => event.rising(),
                Crossing::Falling => event.falling(),
                Crossing::Both => event,
            };
            let sim = SimulationOf::new(sys, x)
                .method(st.method)
                .t0(t)
                .t_end(t1)
                .tolerance(st.rtol, st.atol)
                .record_every(usize::MAX)
                .max_steps(budget)
                .dt(dt)
                .event(event);
            let traj = sim.run().map_err(|e| match e {
                Error::TooManySteps { .. } => CliError::numerical(format!(
                    "{name}: the section used its step budget (--max-steps {}); raise --max-steps or lower --count",
                    st.max_steps
                )),
                other => CliError::from(other),
            })?;
            stats.absorb(traj.stats());
            for hit in traj.events() {
                // A start that sits on the plane is not one of the orbit's crossings.
                if found == per_orbit || (t == 0.0 && hit.t <= 1e-12 * dt) {
                    continue;
                }
                let drift = (sys.energy_at(&hit.x) - energy).abs() / energy.abs().max(1.0);
                energy_drift = energy_drift.max(drift);
                points.push(SectionPoint {
                    orbit,
                    t: hit.t,
                    state: hit.x.iter().copied().collect(),
                });
                found += 1;
            }
            x = traj.last().clone();
            t = traj.last_time();
        }
        if found < per_orbit {
            short_orbits += 1;
        }
    }
    let invariants = sys
        .invariant_names()
        .iter()
        .copied()
        .zip(invariant_values)
        .collect();
    Ok(SectionResult {
        energy,
        invariants,
        points,
        energy_drift,
        short_orbits,
        stats,
    })
}

/// `, name = value` for every invariant, for messages.
fn describe_invariants(names: &[&str], values: &[f64]) -> String {
    names
        .iter()
        .zip(values)
        .map(|(n, v)| format!(", {n} = {}", short(*v)))
        .collect()
}
