//! The standard analytic estimates of the beam-dynamics corrections to `omega_a` in a ring with
//! a continuous electrostatic quadrupole (F. J. M. Farley, "Pitch correction in (g-2)
//! experiments", Phys. Lett. B 42, 66 (1972); the Fermilab Muon g-2 Run-1 beam-dynamics paper,
//! Phys. Rev. Accel. Beams 24, 044002 (2021), eqs. for `C_e` and `C_p`), both as fractions by
//! which the measured frequency falls short of `a e B / m`:
//! `omega_measured ~ omega_a (1 - C_e - C_p)`.

/// The pitch correction `C_p = n A^2 / (4 R0^2)` of vertical betatron amplitude `A`: the
/// momentum oscillates about the horizontal with the pitch angle `psi = (A sqrt(n) / R0) sin`,
/// and the spin, precessing about the vertical `B`, turns relative to the momentum slower by
/// `<psi^2> / 2`.
pub fn pitch_correction(field_index: f64, amplitude: f64, radius: f64) -> f64 {
    field_index * amplitude * amplitude / (4.0 * radius * radius)
}

/// The electric-field correction `C_e = 2 n (1 - n) beta^2 rho_e^2 / R0^2` of a particle on the
/// closed orbit `rho_e` (momentum offset `delta = (1 - n) rho_e / R0`): off the magic momentum
/// the factor `a - 1/(gamma^2 - 1) ~ 2 a beta^2 delta` of the BMT electric term no longer
/// vanishes, and the radial field `E = kappa rho_e` on that orbit turns the spin relative to the
/// momentum by `-(e/m)(a - 1/(gamma^2 - 1)) beta E`, a fraction `2 n beta^2 delta rho_e / R0` of
/// `omega_a`; both factors change sign with `delta`, so the shift always lowers the frequency.
pub fn electric_correction(field_index: f64, beta: f64, closed_orbit: f64, radius: f64) -> f64 {
    2.0 * field_index * (1.0 - field_index) * beta * beta * closed_orbit * closed_orbit
        / (radius * radius)
}
