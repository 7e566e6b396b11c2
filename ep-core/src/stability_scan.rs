//! Every change of stability along a one-parameter family, not just one.
//!
//! Bisection ([`loss_of_stability_jacobian`]) needs a sign change between two ends, and a family
//! stable at both ends of `[from, to]` can still lose stability inside and regain it (the
//! sleeping Lagrange top, stable for `|spin|` above a threshold, is stable at spin = -5 and +5
//! and unstable between -4 and +4). [`stability_changes_jacobian`] samples the interval at
//! evenly spaced points, and bisects every neighbouring pair whose stability differs.
//!
//! What it cannot see: two changes between neighbouring samples (a window of instability
//! narrower than the spacing `(to - from) / (samples - 1)`) cancel out and are missed; raise
//! `samples` to look closer.

use nalgebra::SMatrix;

use crate::error::Error;
use crate::stability::{Spectrum, Transition, loss_of_stability_jacobian};

/// The fewest sample points [`stability_changes_jacobian`] accepts: the two ends alone would
/// be the single bisection it replaces.
pub const MIN_SAMPLES: usize = 2;

/// The most sample points (each is an eigenvalue problem): a bound on the work one call can
/// cause.
pub const MAX_SAMPLES: usize = 1_000_000;

/// Every parameter in `[from, to]` at which the family whose equilibrium Jacobian is
/// `jacobian(p)` changes spectral stability, in the order met going from `from` to `to`.
///
/// The interval is sampled at `samples` evenly spaced points (ends included); each
/// neighbouring pair of different stability is bisected to a bracket of relative width `rtol`,
/// as [`loss_of_stability_jacobian`] does. A family of one stability at every sample is
/// [`Error::NoStabilityChange`] (the ends' largest real parts in it). See the module docs for
/// what sampling cannot see.
///
/// ```
/// use ep_core::nalgebra::SMatrix;
/// use ep_core::stability_scan::stability_changes_jacobian;
/// // Growth rate p^2 - 1: unstable for |p| < 1 only, stable at both ends of [-2, 2].
/// let changes = stability_changes_jacobian(
///     |p| Ok(SMatrix::<f64, 1, 1>::new(1.0 - p * p)),
///     -2.0, 2.0, 32, 1e-12, 1e-9,
/// )?;
/// assert_eq!(changes.len(), 2);
/// assert!((changes[0].critical + 1.0).abs() < 1e-9 && (changes[1].critical - 1.0).abs() < 1e-9);
/// # Ok::<(), ep_core::Error>(())
/// ```
pub fn stability_changes_jacobian<F, const N: usize>(
    mut jacobian: F,
    from: f64,
    to: f64,
    samples: usize,
    rtol: f64,
    neutral_tolerance: f64,
) -> Result<Vec<Transition>, Error>
where
    F: FnMut(f64) -> Result<SMatrix<f64, N, N>, Error>,
{
    if !(MIN_SAMPLES..=MAX_SAMPLES).contains(&samples) {
        return Err(Error::invalid(
            "samples",
            samples,
            format!("must be between {MIN_SAMPLES} and {MAX_SAMPLES}"),
        ));
    }
    if !from.is_finite() || !to.is_finite() || from == to {
        return Err(Error::invalid(
            "interval",
            format!("[{from}, {to}]"),
            "ends must be finite and distinct",
        ));
    }
    if !(neutral_tolerance.is_finite() && neutral_tolerance >= 0.0) {
        return Err(Error::invalid(
            "neutral_tolerance",
            neutral_tolerance,
            "must be finite and >= 0",
        ));
    }
    let last = (samples - 1) as f64;
    // The ends exactly, and the points between by interpolation from both ends, so the sample
    // grid is symmetric when the interval is.
    let point = |k: usize| -> f64 {
        match k {
            0 => from,
            k if k == samples - 1 => to,
            k => {
                let s = k as f64 / last;
                from * (1.0 - s) + to * s
            }
        }
    };
    let mut unstable_at = |p: f64| -> Result<(bool, f64), Error> {
        let s = Spectrum::of_jacobian(&jacobian(p)?)?;
        Ok((
            !s.is_stable_within(neutral_tolerance),
            s.largest_real_part(),
        ))
    };
    let mut stability = Vec::with_capacity(samples);
    for k in 0..samples {
        stability.push(unstable_at(point(k))?);
    }
    let mut changes = Vec::new();
    for k in 1..samples {
        if stability[k - 1].0 != stability[k].0 {
            changes.push(loss_of_stability_jacobian(
                &mut jacobian,
                point(k - 1),
                point(k),
                rtol,
                neutral_tolerance,
            )?);
        }
    }
    if changes.is_empty() {
        return Err(Error::NoStabilityChange {
            from,
            to,
            unstable: stability[0].0,
            re_from: stability[0].1,
            re_to: stability[samples - 1].1,
            samples,
        });
    }
    Ok(changes)
}
