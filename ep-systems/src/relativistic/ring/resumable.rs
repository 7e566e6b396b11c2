//! A beam shard tracked in chunks of particles, in index order, so that it can stop between two
//! chunks and continue later, in this process or another, from what it had.
//!
//! What a stopped run keeps is [`BeamProgress`]: the next particle index and the exact sums of
//! every particle before it. Because the sums are exact ([`ep_core::ensemble::ExactSum`]) and
//! each particle depends only on the seed and its index, a run stopped and continued any number
//! of times ends with the same sums, bit for bit, as one that never stopped.

use ep_core::Error;
use ep_core::ensemble::{Reduction, Shard};

use super::beam::{BeamConfig, BeamSums, run_beam_particles};

/// How far a shard's run has got: particles `[start of the shard, next)` are done and summed.
#[derive(Debug, Clone, PartialEq)]
pub struct BeamProgress {
    /// The shard being run.
    pub shard: Shard,
    /// The first particle not yet tracked.
    pub next: u64,
    /// The sums of the particles done.
    pub sums: BeamSums,
}

impl BeamProgress {
    /// Nothing done yet.
    pub fn start(config: &BeamConfig, shard: Shard) -> Self {
        BeamProgress {
            shard,
            next: shard.range(config.particles).start,
            sums: BeamSums::default(),
        }
    }

    /// Check that this progress belongs to `shard` of `config`'s beam (a checkpoint read back
    /// from a file may not).
    pub fn check(&self, config: &BeamConfig, shard: Shard) -> Result<(), Error> {
        let range = shard.range(config.particles);
        if self.shard != shard {
            return Err(Error::invalid(
                "checkpoint",
                self.shard,
                format!("is of another shard than this run's {shard}"),
            ));
        }
        if self.next < range.start
            || self.next > range.end
            || self.sums.particles != self.next - range.start
        {
            return Err(Error::invalid(
                "checkpoint",
                format!(
                    "next particle {}, {} summed",
                    self.next, self.sums.particles
                ),
                format!(
                    "does not fit the shard's particles {}..{}",
                    range.start, range.end
                ),
            ));
        }
        Ok(())
    }

    /// Particles done, of the shard's.
    pub fn done(&self, config: &BeamConfig) -> u64 {
        self.next - self.shard.range(config.particles).start
    }

    /// Whether every particle of the shard is done.
    pub fn is_finished(&self, config: &BeamConfig) -> bool {
        self.next >= self.shard.range(config.particles).end
    }
}

/// Continue `progress` in chunks of `chunk` particles (each tracked on `threads` threads),
/// calling `after_chunk` with the progress after each: it returns whether to go on (a caller
/// writes its checkpoint there, and stops on a signal). Returns whether the shard finished.
/// `on_particle` is called once per tracked particle, as in
/// [`run_beam_shard`](super::run_beam_shard).
pub fn continue_beam_shard(
    config: &BeamConfig,
    progress: &mut BeamProgress,
    threads: Option<usize>,
    chunk: u64,
    on_particle: &(dyn Fn(u64) + Sync),
    after_chunk: &mut dyn FnMut(&BeamProgress) -> bool,
) -> Result<bool, Error> {
    if chunk == 0 {
        return Err(Error::invalid("chunk", 0, "must be >= 1"));
    }
    let end = progress.shard.range(config.particles).end;
    while progress.next < end {
        let stop = (progress.next + chunk).min(end);
        let sums = run_beam_particles(config, progress.next..stop, threads, on_particle)?;
        progress.sums.merge(sums);
        progress.next = stop;
        if !after_chunk(progress) {
            return Ok(progress.is_finished(config));
        }
    }
    Ok(true)
}
