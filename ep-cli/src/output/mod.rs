//! The program's output infrastructure, shared by the commands: output files checked before a
//! run ([`files`]), a trajectory as CSV ([`csv`]), the JSON summaries ([`json`]) and the ring
//! measurements' JSON with the partial results `ep merge` reads back ([`beam`]) and the beam's
//! checkpoints ([`checkpoint`]), the standard
//! panels of a run ([`panels`]); with the feature `cli`, the SVG renderer (`plot`) and the
//! progress bars on stderr (`bar`).

#[cfg(feature = "cli")]
pub mod bar;
pub mod beam;
pub mod checkpoint;
pub mod csv;
pub mod files;
pub mod json;
pub mod panels;
#[cfg(feature = "cli")]
pub mod plot;
