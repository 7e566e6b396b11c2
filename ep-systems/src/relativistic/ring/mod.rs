//! Spin tracking in a storage ring: the pinned ring field ([`RingField`]), the ring's closed
//! orbits and linear tunes ([`Ring`]), its quadrupole stations and their transfer matrices
//! ([`Lattice`], tracked element by element by [`track_lattice`], with an aperture and losses,
//! [`Loss`]), the initial conditions a beam physicist gives
//! ([`BeamParticle`]), the tracking in the frame turning with the beam ([`RotatingFrame`]) with
//! its streaming reduction ([`track()`]), the analytic beam-dynamics corrections
//! ([`pitch_correction`], [`electric_correction`]), the measurement in SI units ([`run()`]) and
//! beams of many particles ([`run_beam_shard`], [`merge_partials`], [`beam_result`]).
//!
//! Models: [`Bmt`](crate::relativistic::bmt::Bmt) takes the ring as an
//! [`ExternalField`](crate::relativistic::fields::ExternalField) with exact gradients. The seed's
//! particle (`--model seed`) is tracked with the model `#[euler_poincare]` generates from the
//! seed's Lagrangian, [`SeedParticleRing`] (the ring field written as expressions of the event
//! through `B0`, `kappa`, `R0`), in the column layout the turning frame needs
//! ([`SeedColumns`]). The hand-derived
//! [`ChargedSpinningParticle`](crate::relativistic::charged::ChargedSpinningParticle) in the same
//! [`RingField`] gives its initial state and is the independent check (how closely the two
//! agree, and what each costs a turn: docs/measurements.md, "The storage ring").
//!
//! The fully reduced model
//! ([`ReducedChargedParticle`](crate::relativistic::spinning::ReducedChargedParticle)) does not
//! apply here: its reduction uses the field's invariance under translations, which only a
//! homogeneous field has, and the ring's quadrupole is not homogeneous, so [`run()`] refuses it
//! with an error.
//!
//! The files behind this module are private and every public item is re-exported here, so each
//! has the one path `ring::Item`:
//! `field.rs` (the field and its exact gradients), `lattice.rs` (closed orbits, tunes), `optics.rs` (the quadrupole stations and their
//! transfer matrices),
//! `particle.rs` (launch conditions), `rotating.rs` (the turning frame), `window.rs` (streaming
//! estimators), `track.rs` (one particle, turn by turn), `estimates.rs`, `measure.rs` (one
//! particle in SI units), `beam.rs` (sampled beams, exact sums), `seed_particle.rs` and
//! `derived.rs` (the generated seed model and its column layout).

mod beam;
mod derived;
mod estimates;
mod field;
mod lattice;
mod measure;
mod optics;
mod particle;
mod resumable;
mod rotating;
mod seed_particle;
mod track;
mod window;

pub use beam::{
    BeamConfig, BeamPartial, BeamResult, BeamSums, beam_result, merge_partials, run_beam_particles,
    run_beam_shard,
};
pub use derived::{SeedColumns, to_columns, to_rows};
pub use estimates::{electric_correction, pitch_correction};
pub use field::RingField;
pub use lattice::Ring;
pub use measure::{
    DEFAULT_BMT_STEPS_PER_TURN, DEFAULT_FIELD_INDEX, DEFAULT_FIELD_TESLA, DEFAULT_METHOD,
    DEFAULT_RTOL, DEFAULT_TURNS, RingConfig, RingResult, RingUnits, SEED_LATTICE_RTOL, run,
    track_particle,
};
pub use optics::{DEFAULT_QUAD_COVERAGE, DEFAULT_QUADS, Lattice, PlaneOptics};
pub use particle::{BeamParticle, Launch};
pub use resumable::{BeamProgress, continue_beam_shard};
pub use rotating::{RotatingFrame, SpatialVectors};
pub use seed_particle::SeedParticleRing;
pub use track::{
    APERTURE_CHECKS_PER_TURN, Loss, MAX_TRACK_STEPS, SAMPLES_PER_TURN, TURNS_PER_SEGMENT,
    TrackPlan, Tracked, track, track_lattice,
};
pub use window::{CrossingCounter, WindowedMean};
