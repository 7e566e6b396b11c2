//! Beam ensembles are deterministic: the same bits on 1, 2 and 3 threads (local rayon pools),
//! and merged shards are exactly the unsharded run. The reference for each comparison is the
//! single-threaded unsharded run (an independent execution order).

use ep_core::ensemble::{run_ensemble, ExactSum, Reduction, Shard, SplitMix64};
use ep_systems::relativistic::g2::Particle;
use ep_systems::relativistic::ring::{
    beam_result, merge_partials, run_beam_shard, BeamConfig, BeamPartial, BeamSums, RingConfig,
};

fn beam() -> BeamConfig {
    let mut ring = RingConfig::new(Particle::muon());
    ring.turns = 8;
    BeamConfig {
        ring,
        particles: 13,
        sigma_delta: 1e-3,
        sigma_y: 0.01,
        sigma_x: 0.005,
        seed: 42,
    }
}

fn run(config: &BeamConfig, shard: Shard, threads: usize) -> BeamSums {
    run_beam_shard(config, shard, Some(threads), &|_| {}).unwrap()
}

#[test]
fn beam_result_does_not_depend_on_the_thread_count() {
    let config = beam();
    let one = beam_result(&config, &run(&config, Shard::WHOLE, 1)).unwrap();
    for threads in [2, 3] {
        let other = beam_result(&config, &run(&config, Shard::WHOLE, threads)).unwrap();
        assert_eq!(one, other, "{threads} threads");
        assert_eq!(one.f_a_hz.to_bits(), other.f_a_hz.to_bits());
    }
    assert_eq!(one.particles, 13);
    assert!(one.pitch_correction > 0.0 && one.electric_correction > 0.0);
}

#[test]
fn merged_shards_are_the_unsharded_run_bit_for_bit() {
    let config = beam();
    let whole = beam_result(&config, &run(&config, Shard::WHOLE, 2)).unwrap();
    // Through the text form the files carry, in a scrambled order.
    let part = |config: &BeamConfig, i: u64| {
        let shard = Shard::new(i, 4).unwrap();
        let text = run(config, shard, 1).encode();
        BeamPartial {
            fingerprint: config.fingerprint(),
            shard,
            sums: BeamSums::decode(&text).unwrap(),
        }
    };
    let parts: Vec<BeamPartial> = [3, 1, 4, 2].iter().map(|&i| part(&config, i)).collect();
    let merged = merge_partials(&parts).unwrap();
    let result = beam_result(&config, &merged).unwrap();
    assert_eq!(result, whole);
    assert_eq!(result.f_a_hz.to_bits(), whole.f_a_hz.to_bits());
    // Bad merges are errors: a shard missing, given twice, or from another configuration.
    assert!(merge_partials(&parts[..3]).is_err());
    let mut twice = parts.clone();
    twice[0] = parts[1].clone();
    assert!(merge_partials(&twice).is_err());
    let mut other = beam();
    other.seed = 7;
    let mut mixed = parts.clone();
    mixed[0] = part(&other, 3);
    assert!(merge_partials(&mixed).is_err());
}

#[derive(Default)]
struct Moments {
    n: u64,
    sum: ExactSum,
    squares: ExactSum,
}

impl Reduction for Moments {
    fn merge(&mut self, other: Self) {
        self.n += other.n;
        self.sum.merge(&other.sum);
        self.squares.merge(&other.squares);
    }
}

fn moments(range: std::ops::Range<u64>, threads: usize) -> Moments {
    run_ensemble(
        range,
        Some(threads),
        |i| {
            let x = SplitMix64::for_particle(3, i).standard_normal() * 1e3;
            let mut m = Moments {
                n: 1,
                ..Moments::default()
            };
            m.sum.add(x);
            m.squares.add(x * x);
            Ok(m)
        },
        &|_| {},
    )
    .unwrap()
}

#[test]
fn core_ensemble_sums_are_exact_and_thread_independent() {
    let n = 100_000;
    let one = moments(0..n, 1);
    for threads in [2, 3] {
        let m = moments(0..n, threads);
        assert_eq!(m.sum.value().to_bits(), one.sum.value().to_bits());
        assert_eq!(m.squares.value().to_bits(), one.squares.value().to_bits());
    }
    let mut shards = Moments::default();
    for i in (1..=5).rev() {
        shards.merge(moments(Shard::new(i, 5).unwrap().range(n), 2));
    }
    assert_eq!(shards.n, n);
    assert_eq!(shards.sum.value().to_bits(), one.sum.value().to_bits());
    // Independent statistics: standard normal samples (x 1e3) have mean ~ 0 and variance ~ 1e6.
    let mean = one.sum.value() / n as f64;
    let var = one.squares.value() / n as f64 - mean * mean;
    assert!(mean.abs() < 5.0 * 1e3 / (n as f64).sqrt(), "{mean}");
    assert!((var / 1e6 - 1.0).abs() < 0.02, "{var}");
}

#[test]
fn a_failing_particle_gives_the_lowest_index_error_on_any_thread_count() {
    for threads in [1, 3] {
        let r: Result<Moments, _> = run_ensemble(
            0..50,
            Some(threads),
            |i| {
                if i % 7 == 5 {
                    Err(ep_core::Error::invalid("particle", i, "fails"))
                } else {
                    Ok(Moments::default())
                }
            },
            &|_| {},
        );
        let e = r.err().expect("an error").to_string();
        assert!(e.contains("= 5:"), "{e}");
    }
}
