//! Physical constants for the g-2 measurement, SI units, with their sources.
//!
//! The muon and electron values are those of the project's reference file
//! (`tests/data/reference.json`, a copy of `shared/references/reference.json`), which cites
//! them; the electron mass, not in that file, is CODATA 2022.

/// Speed of light in vacuum, m/s (exact in the SI since 1983).
pub const SPEED_OF_LIGHT: f64 = 299_792_458.0;

/// Elementary charge, C (exact in the SI since 2019; reference.json `muon_g2.sources`).
pub const ELEMENTARY_CHARGE: f64 = 1.602_176_634e-19;

/// Reduced Planck constant `h / (2 pi)`, J s (`h = 6.626 070 15e-34` J s exact in the SI since
/// 2019). Only sets the natural-units spin `lambda = hbar omega_0 / (2 m c^2)` of the seed model.
pub const HBAR: f64 = 1.054_571_817e-34;

/// Muon rest energy, MeV (CODATA 2018 and 2022: 105.658 375 5(23) MeV; reference.json
/// `muon_g2.sources`).
pub const MUON_MASS_MEV: f64 = 105.658_375_5;

/// Muon magnetic anomaly `a_mu = (g - 2)/2 = 116 592 0705e-12` (Fermilab Muon g-2 final
/// result, 2025; reference.json `muon_g2.a_mu`).
pub const MUON_ANOMALY: f64 = 0.001_165_920_705;

/// Electron rest energy, MeV (CODATA 2022: 0.510 998 950 69(16) MeV).
pub const ELECTRON_MASS_MEV: f64 = 0.510_998_950_69;

/// Electron magnetic anomaly `a_e = 0.001 159 652 180 59(13)` (Fan, Myers, Sukra, Gabrielse,
/// PRL 130, 071801 (2023); reference.json `electron_g2.a_e`).
pub const ELECTRON_ANOMALY: f64 = 0.001_159_652_180_59;
