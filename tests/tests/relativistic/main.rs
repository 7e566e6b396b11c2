//! The integration tests of the relativistic models, one module per topic: the spinning
//! particles (free, charged, reduced; their constraints, conventions and alternatives), the
//! seed particle against the BMT equation and Stern–Gerlach, g - 2, and the storage-ring
//! tracking (tunes, corrections, convergence, the derived seed model). They share one binary so
//! that nalgebra, the systems and the integrators are linked once for all of them.

mod alternative;
mod constraints;
mod conventions;
mod full_vs_partial;
mod g2;
mod reduced;
mod ring_convergence;
mod ring_corrections;
mod ring_lattice;
mod ring_seed_derived;
mod ring_tunes;
mod seed_particle_bmt;
mod seed_particle_hand;
mod seed_particle_stern_gerlach;
mod seed_sign;
mod spinning_free;
mod spinning_reduced;
mod uniform_b;
mod uniform_e;
