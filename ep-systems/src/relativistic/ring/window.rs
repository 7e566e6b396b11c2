//! Streaming estimators for a tracked run: the windowed mean of a rate and the frequency of an
//! oscillation from its upward crossings. Both keep a few numbers, not the samples, so memory
//! does not grow with the run.
//!
//! # Why a window
//!
//! The spin-momentum angle of a particle with betatron motion advances at the mean rate
//! `omega_a` plus oscillations at the betatron frequencies, their harmonics and their
//! combinations with `omega_a` (the horizontal projection of a tilted spin turns unevenly). A
//! least-squares line over a run of length `T` leaks an oscillation of amplitude `d theta` and
//! frequency `w` into the slope as `d theta / (w T)`; at the pitch amplitudes of a g-2 ring that
//! is `1e-7` of `omega_a` after a hundred turns, as large as the pitch correction itself. The
//! weighted mean of the instantaneous rate with the weight `w(t) = sin^4(pi t / T)` (a squared
//! Hann window) leaks `~ (w T)^-5` instead: its Fourier transform decays with the fifth power,
//! because the weight and its first three derivatives vanish at both ends. The instantaneous
//! rates are exact (dual numbers through the angle, [`crate::relativistic::observe`]), and the
//! sum over equally spaced samples is the trapezoidal rule for an integrand that vanishes to
//! third order at the ends, whose error falls faster than any power of the sample spacing
//! beyond the fourth.

/// The weighted mean `sum w_i r_i / sum w_i` of samples `r_i` at times in `[t0, t0 + T]`, with
/// `w = sin^4(pi (t - t0) / T)`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WindowedMean {
    t0: f64,
    duration: f64,
    weight: f64,
    weighted: f64,
}

impl WindowedMean {
    /// A window over `[t0, t0 + duration]`.
    pub fn new(t0: f64, duration: f64) -> Self {
        WindowedMean {
            t0,
            duration,
            weight: 0.0,
            weighted: 0.0,
        }
    }

    /// Add the sample `rate` at time `t`.
    pub fn push(&mut self, t: f64, rate: f64) {
        let s = (std::f64::consts::PI * (t - self.t0) / self.duration).sin();
        let w = (s * s) * (s * s);
        self.weight += w;
        self.weighted += w * rate;
    }

    /// The weighted mean (NaN before any sample with nonzero weight).
    pub fn mean(&self) -> f64 {
        self.weighted / self.weight
    }
}

/// The frequency of an oscillating signal from the times it crosses a level upwards (linearly
/// interpolated between samples): `(crossings - 1) / (last - first)`.
///
/// Only upward crossings are counted, so a level a little off the signal's centre (a closed
/// orbit known to first order) shifts every crossing alike and does not bias the period.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CrossingCounter {
    level: f64,
    previous: Option<(f64, f64)>,
    first: f64,
    last: f64,
    crossings: usize,
    low: f64,
    high: f64,
}

impl CrossingCounter {
    /// A counter of upward crossings of `level`.
    pub fn new(level: f64) -> Self {
        CrossingCounter {
            level,
            previous: None,
            first: f64::NAN,
            last: f64::NAN,
            crossings: 0,
            low: f64::INFINITY,
            high: f64::NEG_INFINITY,
        }
    }

    /// Add the sample `value` at time `t`.
    pub fn push(&mut self, t: f64, value: f64) {
        let v = value - self.level;
        self.low = self.low.min(value);
        self.high = self.high.max(value);
        if let Some((tp, vp)) = self.previous
            && vp < 0.0
            && v >= 0.0
        {
            let tc = tp + (t - tp) * (-vp) / (v - vp);
            if self.crossings == 0 {
                self.first = tc;
            }
            self.last = tc;
            self.crossings += 1;
        }
        self.previous = Some((t, v));
    }

    /// The frequency in cycles per unit time, when the signal crossed at least three times and
    /// its peak-to-peak excursion exceeds `min_excursion` (below that it is not an oscillation
    /// but round-off).
    pub fn frequency(&self, min_excursion: f64) -> Option<f64> {
        (self.crossings >= 3 && self.high - self.low > min_excursion)
            .then(|| (self.crossings - 1) as f64 / (self.last - self.first))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Closed form: a constant rate plus an oscillation the window must suppress.
    #[test]
    fn window_suppresses_an_oscillation_that_a_plain_mean_keeps() {
        let (rate, amp, w) = (0.2, 0.05, 2.0 * std::f64::consts::PI * 0.3137);
        let n = 4000;
        let duration = 100.0;
        let mut windowed = WindowedMean::new(0.0, duration);
        let mut plain = 0.0;
        for i in 0..=n {
            let t = duration * i as f64 / n as f64;
            let r = rate + amp * (w * t + 0.4).cos();
            windowed.push(t, r);
            plain += r / (n + 1) as f64;
        }
        assert!(
            (windowed.mean() - rate).abs() < 1e-10 * rate,
            "{}",
            windowed.mean()
        );
        assert!((plain - rate).abs() > 1e-5 * rate);
    }

    #[test]
    fn crossings_give_the_frequency_of_an_offset_sine() {
        let f = 0.3286;
        let mut c = CrossingCounter::new(0.01);
        for i in 0..5000 {
            let t = i as f64 * 0.01;
            c.push(t, 0.02 + (std::f64::consts::TAU * f * t).sin());
        }
        let measured = c.frequency(1e-6).unwrap();
        assert!((measured - f).abs() < 1e-6 * f, "{measured}");
        assert_eq!(CrossingCounter::new(0.0).frequency(0.0), None);
    }
}
