//! The relativistic spinning particle (docs: to be written).

pub mod alternative;
pub mod bmt;
pub mod charged;
pub mod constants;
pub mod fields;
pub mod g2;
pub mod observe;
pub mod real;
pub mod tensor;

pub use alternative::AlternativeSpinningParticle;
pub use bmt::Bmt;
pub use charged::{ChargedSpinningParticle, Equations};
pub use fields::{ExternalField, MagneticQuadrupole, PlaneWave, UniformField};
pub use observe::SpinObservables;
