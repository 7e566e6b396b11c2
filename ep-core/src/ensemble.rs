//! Ensembles of independent trajectories (a beam), run in parallel and reduced so that the
//! answer is the same bit for bit whatever the thread count and however the ensemble is split
//! into shards.
//!
//! Three pieces make that so:
//!
//! - **Counter-based sampling.** Particle `i` draws its random numbers from
//!   [`SplitMix64::for_particle`]`(seed, i)`, a generator keyed by the seed and the index alone;
//!   no state is shared, so the sample of a particle does not depend on which thread draws it or
//!   on what was drawn before.
//! - **Exact reductions.** Each trajectory is reduced to a small value at once (memory stays
//!   that of the threads' accumulators, not of the beam), and values are combined with
//!   [`Reduction::merge`], which must be exactly associative and commutative. Floating-point
//!   addition is neither, so sums go into an [`ExactSum`]: a fixed-point accumulator wide enough
//!   for every `f64` (a Kulisch accumulator), in which addition is integer addition and so exact.
//!   Rayon may split and combine the work in any order; the total is the same.
//! - **Shards.** [`Shard`] `I/N` is a fixed range of particle indices; partial results of all
//!   shards, merged with the same exact [`Reduction::merge`], are the unsharded result.
//!
//! ```
//! use ep_core::ensemble::{run_ensemble, ExactSum, Reduction, SplitMix64};
//!
//! #[derive(Default)]
//! struct Mean { n: u64, sum: ExactSum }
//! impl Reduction for Mean {
//!     fn merge(&mut self, other: Self) { self.n += other.n; self.sum.merge(&other.sum); }
//! }
//! let sample = |i: u64| -> Result<Mean, ep_core::Error> {
//!     let mut sum = ExactSum::default();
//!     sum.add(SplitMix64::for_particle(7, i).standard_normal());
//!     Ok(Mean { n: 1, sum })
//! };
//! let one = run_ensemble(0..1000, Some(1), sample, &|_| {})?;
//! let three = run_ensemble(0..1000, Some(3), sample, &|_| {})?;
//! assert_eq!(one.sum.value().to_bits(), three.sum.value().to_bits());
//! assert!((one.sum.value() / one.n as f64).abs() < 0.1);
//! # Ok::<(), ep_core::Error>(())
//! ```

use std::ops::Range;
use std::str::FromStr;

use rayon::prelude::*;

use crate::Error;

/// The SplitMix64 generator (Steele, Lea and Flood, OOPSLA 2014): a 64-bit counter stepped by
/// the golden-ratio increment and finalized by a bijective mixer. Cheap, statistically sound
/// for simulation (it passes BigCrush), and splittable by keying: see
/// [`for_particle`](Self::for_particle).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct SplitMix64 {
    state: u64,
}

const GOLDEN: u64 = 0x9E37_79B9_7F4A_7C15;

fn mix(mut z: u64) -> u64 {
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^ (z >> 31)
}

impl SplitMix64 {
    /// The generator started at `seed`.
    pub fn new(seed: u64) -> Self {
        SplitMix64 { state: seed }
    }

    /// The generator of particle `index` in the ensemble of `seed`: started at
    /// `mix(seed) + mix(index + 1) * GOLDEN`, so distinct particles start far apart and no two
    /// particles' generators depend on each other.
    pub fn for_particle(seed: u64, index: u64) -> Self {
        SplitMix64::new(mix(seed).wrapping_add(mix(index.wrapping_add(1)).wrapping_mul(GOLDEN)))
    }

    /// The next 64 random bits.
    pub fn next_u64(&mut self) -> u64 {
        self.state = self.state.wrapping_add(GOLDEN);
        mix(self.state)
    }

    /// A uniform number in `(0, 1)` (53 random bits, never 0).
    pub fn uniform(&mut self) -> f64 {
        ((self.next_u64() >> 11) as f64 + 0.5) * (1.0 / (1u64 << 53) as f64)
    }

    /// A standard normal number (Box–Muller from two uniforms; one value per call).
    pub fn standard_normal(&mut self) -> f64 {
        let (u, v) = (self.uniform(), self.uniform());
        (-2.0 * u.ln()).sqrt() * (std::f64::consts::TAU * v).cos()
    }
}

/// Limbs of 32 bits in `i64`: bit 0 of limb 0 is `2^-1074` (the smallest subnormal), and the
/// largest finite `f64` ends below bit 2099; two limbs of headroom take the carries.
const LIMBS: usize = 68;
/// Additions between carry propagations (each limb takes less than `2^33` per addition).
const CARRY_EVERY: u32 = 1 << 29;

/// An exact sum of `f64` values: a fixed-point integer covering the whole `f64` range, so that
/// adding is exact, and any grouping or order of additions and merges gives the same sum. The
/// value is rounded to `f64` only when read ([`value`](Self::value)), from the canonical form,
/// so equal sums read equal bits. Non-finite inputs are counted apart (the value is then NaN or
/// an infinity, as IEEE addition would give).
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct ExactSum {
    limbs: [i64; LIMBS],
    pending: u32,
    nan: bool,
    positive_infinity: bool,
    negative_infinity: bool,
}

impl Default for ExactSum {
    fn default() -> Self {
        ExactSum {
            limbs: [0; LIMBS],
            pending: 0,
            nan: false,
            positive_infinity: false,
            negative_infinity: false,
        }
    }
}

/// `2^k` for `-1022 <= k <= 1023`.
fn power_of_two(k: i32) -> f64 {
    f64::from_bits(((k + 1023) as u64) << 52)
}

impl ExactSum {
    /// Add `x` exactly.
    pub fn add(&mut self, x: f64) {
        if !x.is_finite() {
            if x.is_nan() {
                self.nan = true;
            } else if x > 0.0 {
                self.positive_infinity = true;
            } else {
                self.negative_infinity = true;
            }
            return;
        }
        let bits = x.to_bits();
        let biased = ((bits >> 52) & 0x7ff) as i64;
        let fraction = bits & ((1u64 << 52) - 1);
        let mantissa = if biased == 0 {
            fraction
        } else {
            fraction | (1u64 << 52)
        };
        if mantissa == 0 {
            return;
        }
        // x = mantissa * 2^(max(biased, 1) - 1075); bit offset from 2^-1074.
        let offset = (biased.max(1) - 1) as usize;
        let (limb, shift) = (offset / 32, offset % 32);
        let wide = (mantissa as u128) << shift;
        let sign = if x < 0.0 { -1 } else { 1 };
        for k in 0..3 {
            let digit = ((wide >> (32 * k)) & 0xffff_ffff) as i64;
            self.limbs[limb + k] += sign * digit;
        }
        self.pending += 1;
        if self.pending >= CARRY_EVERY {
            self.normalize();
        }
    }

    /// Add another sum exactly.
    pub fn merge(&mut self, other: &ExactSum) {
        let mut other = other.clone();
        other.normalize();
        self.normalize();
        for (a, b) in self.limbs.iter_mut().zip(other.limbs.iter()) {
            *a += b;
        }
        self.nan |= other.nan;
        self.positive_infinity |= other.positive_infinity;
        self.negative_infinity |= other.negative_infinity;
        self.normalize();
    }

    /// Propagate carries: every limb but the last in `[0, 2^32)`, the last signed.
    fn normalize(&mut self) {
        for i in 0..LIMBS - 1 {
            let carry = self.limbs[i] >> 32;
            self.limbs[i] -= carry << 32;
            self.limbs[i + 1] += carry;
        }
        self.pending = 0;
    }

    /// The sum, rounded to `f64` (to within an ulp: the three leading limbs, 65 to 96 bits,
    /// rounded once).
    pub fn value(&self) -> f64 {
        if self.nan || (self.positive_infinity && self.negative_infinity) {
            return f64::NAN;
        }
        if self.positive_infinity {
            return f64::INFINITY;
        }
        if self.negative_infinity {
            return f64::NEG_INFINITY;
        }
        let mut s = self.clone();
        s.normalize();
        let negative = s.limbs[LIMBS - 1] < 0;
        if negative {
            for l in s.limbs.iter_mut() {
                *l = -*l;
            }
            s.normalize();
        }
        let Some(top) = s.limbs.iter().rposition(|&l| l != 0) else {
            return 0.0;
        };
        let low = top.saturating_sub(2);
        let mut wide: u128 = 0;
        for i in (low..=top).rev() {
            wide = (wide << 32) | s.limbs[i] as u128;
        }
        let scale = 32 * low as i32 - 1074;
        let half = scale / 2;
        let magnitude = (wide as f64) * power_of_two(half) * power_of_two(scale - half);
        if negative { -magnitude } else { magnitude }
    }

    /// A text form that [`decode`](Self::decode) reads back exactly: `flags;index=limb,...`
    /// (canonical limbs, zeros left out). For partial results written to files.
    pub fn encode(&self) -> String {
        let mut s = self.clone();
        s.normalize();
        let flags = format!(
            "{}{}{}",
            u8::from(s.nan),
            u8::from(s.positive_infinity),
            u8::from(s.negative_infinity)
        );
        let limbs: Vec<String> = s
            .limbs
            .iter()
            .enumerate()
            .filter(|&(_, &l)| l != 0)
            .map(|(i, l)| format!("{i}={l}"))
            .collect();
        format!("{flags};{}", limbs.join(","))
    }

    /// Read [`encode`](Self::encode)'s form. Errors on anything else.
    pub fn decode(text: &str) -> Result<Self, Error> {
        let bad = || Error::invalid("exact sum", text, "is not an encoded ExactSum");
        let (flags, limbs) = text.split_once(';').ok_or_else(bad)?;
        let f: Vec<bool> = flags.chars().map(|c| c == '1').collect();
        if flags.len() != 3 || !flags.chars().all(|c| c == '0' || c == '1') {
            return Err(bad());
        }
        let mut s = ExactSum {
            nan: f[0],
            positive_infinity: f[1],
            negative_infinity: f[2],
            ..ExactSum::default()
        };
        for part in limbs.split(',').filter(|p| !p.is_empty()) {
            let (i, l) = part.split_once('=').ok_or_else(bad)?;
            let i: usize = i.parse().map_err(|_| bad())?;
            let l: i64 = l.parse().map_err(|_| bad())?;
            if i >= LIMBS || (i < LIMBS - 1 && !(0..1i64 << 32).contains(&l)) {
                return Err(bad());
            }
            s.limbs[i] = l;
        }
        Ok(s)
    }
}

/// A slice `index/count` of an ensemble (`1 <= index <= count`): particles
/// `[(index - 1) P / count, index P / count)` of `P`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct Shard {
    /// 1-based shard number.
    pub index: u64,
    /// Number of shards.
    pub count: u64,
}

impl Shard {
    /// The whole ensemble, `1/1`.
    pub const WHOLE: Shard = Shard { index: 1, count: 1 };

    /// Errors unless `1 <= index <= count`.
    pub fn new(index: u64, count: u64) -> Result<Self, Error> {
        if count == 0 || index == 0 || index > count {
            return Err(Error::invalid(
                "shard",
                format!("{index}/{count}"),
                "must be I/N with 1 <= I <= N",
            ));
        }
        Ok(Shard { index, count })
    }

    /// The particle indices of this shard of an ensemble of `particles`.
    pub fn range(&self, particles: u64) -> Range<u64> {
        let edge = |k: u64| ((particles as u128 * k as u128) / self.count as u128) as u64;
        edge(self.index - 1)..edge(self.index)
    }
}

impl FromStr for Shard {
    type Err = Error;
    /// `"I/N"`.
    fn from_str(s: &str) -> Result<Self, Error> {
        let bad = || Error::invalid("shard", s, "must be I/N with 1 <= I <= N, e.g. 2/8");
        let (i, n) = s.trim().split_once('/').ok_or_else(bad)?;
        let i = i.trim().parse().map_err(|_| bad())?;
        let n = n.trim().parse().map_err(|_| bad())?;
        Shard::new(i, n)
    }
}

impl std::fmt::Display for Shard {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{}/{}", self.index, self.count)
    }
}

/// A per-trajectory result that can be combined. `merge` must be exactly associative and
/// commutative (integer counts, [`ExactSum`]s, minima and maxima), which is what makes the
/// ensemble's result independent of the thread count and of sharding.
pub trait Reduction: Default + Send {
    /// Combine `other` into `self`.
    fn merge(&mut self, other: Self);
}

/// Run `per_particle` for every index in `range` on `threads` threads (`None`: rayon's global
/// pool) and merge the results. `progress` is called with each finished index (from worker
/// threads, in no particular order). When particles fail, the error of the lowest index is
/// returned, so the outcome is deterministic too.
pub fn run_ensemble<R, F>(
    range: Range<u64>,
    threads: Option<usize>,
    per_particle: F,
    progress: &(dyn Fn(u64) + Sync),
) -> Result<R, Error>
where
    R: Reduction,
    F: Fn(u64) -> Result<R, Error> + Sync,
{
    type Partial<R> = Result<R, (u64, Error)>;
    fn combine<R: Reduction>(a: Partial<R>, b: Partial<R>) -> Partial<R> {
        match (a, b) {
            (Ok(mut a), Ok(b)) => {
                a.merge(b);
                Ok(a)
            }
            (Err(e), Ok(_)) | (Ok(_), Err(e)) => Err(e),
            (Err(a), Err(b)) => Err(if a.0 <= b.0 { a } else { b }),
        }
    }
    let work = || {
        range
            .clone()
            .into_par_iter()
            .map(|i| {
                let r = per_particle(i).map_err(|e| (i, e));
                progress(i);
                r
            })
            .fold(|| Ok(R::default()), combine)
            .reduce(|| Ok(R::default()), combine)
            .map_err(|(_, e)| e)
    };
    match threads {
        None => work(),
        Some(0) => Err(Error::invalid("threads", 0, "must be >= 1")),
        Some(t) => rayon::ThreadPoolBuilder::new()
            .num_threads(t)
            .build()
            .map_err(|e| Error::invalid("threads", t, format!("no thread pool: {e}")))?
            .install(work),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn exact_sum_is_exact_where_floating_point_is_not() {
        let mut s = ExactSum::default();
        for x in [1e16, 1.0, -1e16, 1.0, 1e-300, -1e-300, f64::MAX, -f64::MAX] {
            s.add(x);
        }
        assert_eq!(s.value(), 2.0);
        let mut t = ExactSum::default();
        t.add(-3.0 * 2f64.powi(-1074));
        assert_eq!(t.value(), -3.0 * 2f64.powi(-1074));
        assert_eq!(ExactSum::decode(&s.encode()).unwrap().value(), 2.0);
        assert!(ExactSum::decode("x").is_err());
    }

    #[test]
    fn shards_partition_the_ensemble() {
        let n = 1001;
        let parts: Vec<_> = (1..=7)
            .map(|i| Shard::new(i, 7).unwrap().range(n))
            .collect();
        assert_eq!(parts[0].start, 0);
        assert_eq!(parts[6].end, n);
        assert!(parts.windows(2).all(|w| w[0].end == w[1].start));
        assert!("0/3".parse::<Shard>().is_err());
        assert!("4/3".parse::<Shard>().is_err());
        assert_eq!("2/3".parse::<Shard>().unwrap(), Shard::new(2, 3).unwrap());
    }
}
