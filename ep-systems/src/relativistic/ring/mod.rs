//! Spin tracking in a storage ring (issue 17): the pinned ring field ([`RingField`]), the ring's
//! closed orbits and linear tunes ([`Ring`]), the initial conditions a beam physicist gives
//! ([`BeamParticle`]), the tracking in the frame turning with the beam ([`rotating`]) and its
//! streaming reduction ([`track`](mod@track)), the analytic
//! beam-dynamics corrections ([`estimates`]) and the measurement in SI units ([`run`]).
//!
//! Models: [`crate::relativistic::Bmt`] and the seed's particle
//! [`crate::relativistic::ChargedSpinningParticle`] take the ring as an [`ExternalField`](crate::relativistic::ExternalField)
//! (`crate::relativistic::ExternalField`) with exact gradients. The fully reduced model
//! (`crate::spinning::ReducedChargedParticle`) is a system on the Poincaré algebra that only
//! exists for a homogeneous field (the reduction uses the field's invariance under
//! translations); the ring's quadrupole is not homogeneous, so [`run`] refuses it with an error.

pub mod beam;
pub mod derived;
pub mod estimates;
pub mod field;
pub mod lattice;
pub mod measure;
pub mod particle;
pub mod rotating;
pub mod track;
pub mod window;

pub use beam::{
    beam_result, merge_partials, run_beam_shard, BeamConfig, BeamPartial, BeamResult, BeamSums,
};
pub use field::RingField;
pub use lattice::Ring;
pub use measure::{run, RingConfig, RingResult};
pub use particle::{BeamParticle, Launch};
pub use track::{track, TrackPlan, Tracked};
