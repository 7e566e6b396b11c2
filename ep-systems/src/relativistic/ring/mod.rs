//! Spin tracking in a storage ring (issue 17): the pinned ring field ([`RingField`]), the ring's
//! closed orbits and linear tunes ([`Ring`]), the initial conditions a beam physicist gives
//! ([`BeamParticle`]), the tracking in the frame turning with the beam ([`rotating`]) and its
//! streaming reduction ([`track`](mod@track)), the analytic
//! beam-dynamics corrections ([`estimates`]) and the measurement in SI units ([`run`]).
//!
//! Models: [`crate::relativistic::Bmt`] takes the ring as an
//! [`ExternalField`](crate::relativistic::ExternalField) with exact gradients. The seed's
//! particle (`--model seed`) is tracked with the model derived by `#[euler_poincare]` from the
//! seed's Lagrangian, [`SeedParticleRing`](crate::seed_particle_ring::SeedParticleRing) (the
//! ring field written as expressions of the event through `B0`, `kappa`, `R0`), in the column
//! layout the turning frame needs ([`derived`]). The hand-derived
//! [`crate::relativistic::ChargedSpinningParticle`] in the same [`RingField`] gives its initial
//! state and is the independent check: for the magic muon at a 1 cm vertical amplitude the two
//! agree to 1.4e-12 in `(z, p, S / lambda)` and 1.4e-13 in the spin phase advance over three
//! turns, and the tracker measures `omega_a` with them to 1.3e-11 over 40 turns (test
//! `ring_seed_derived`). A right-hand side of the derived model in the turning frame costs 1.7
//! times the hand one's (620 ns against 370 ns, `bench/benches/ring.rs`; it solves its 10 x 10
//! constraint at each evaluation), but DOP853 needs 613 of them a turn against the hand model's
//! 1582 (a beam with `sigma_delta = 1e-3`, `sigma_y = 1 cm`), so a turn is cheaper.
//!
//! The fully reduced model (`crate::spinning::ReducedChargedParticle`, the field advected as a
//! homogeneous one) does not apply here: it is a system on the Poincaré algebra that only
//! exists for a homogeneous field (the reduction uses the field's invariance under
//! translations), and the ring's quadrupole is not homogeneous, so [`run`] refuses it with an
//! error.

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
