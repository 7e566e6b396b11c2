//! Spin tracking in the storage ring: particle-turns per second for BMT and the
//! seed's model on 1 and 2 threads (a beam through `ep_core::ensemble`, side by side in one run
//! so the parallel efficiency is a ratio of neighbours), and the time of one right-hand side of
//! each model in the ring field, in the lab and in the turning frame the tracker integrates
//! (the seed's model both hand-derived and derived by the macro; the tracker runs the derived one).
//! Evaluations per turn are printed once (they do not depend on the machine): with those and
//! the time per right-hand side the reader sees how close a turn is to its floor.
//!
//! `cargo bench -p ep-bench --bench ring -- --warm-up-time 1 --measurement-time 3`

use std::hint::black_box;

use criterion::{criterion_group, criterion_main, Criterion, Throughput};
use ep_core::ensemble::Shard;
use ep_core::nalgebra::SVector;
use ep_core::VectorField;
use ep_systems::relativistic::bmt::Bmt;
use ep_systems::relativistic::charged::ChargedSpinningParticle;
use ep_systems::relativistic::g2::{G2Model, Particle};
use ep_systems::relativistic::observe::LabTimeField;
use ep_systems::relativistic::ring::{
    run_beam_shard, BeamConfig, BeamParticle, Ring, RingConfig, RotatingFrame, SeedColumns,
    SeedParticleRing, SpatialVectors,
};

const TURNS: usize = 100;
const PARTICLES: u64 = 16;

fn beam(model: G2Model) -> BeamConfig {
    let mut ring = RingConfig::new(Particle::muon());
    ring.turns = TURNS;
    ring.model = model;
    BeamConfig {
        ring,
        particles: PARTICLES,
        sigma_delta: 1e-3,
        sigma_y: 0.01,
        sigma_x: 0.0,
        seed: 1,
    }
}

fn tracking(c: &mut Criterion) {
    let mut group = c.benchmark_group("ring particle-turns");
    group.sample_size(10);
    group.throughput(Throughput::Elements(PARTICLES * TURNS as u64));
    for model in [G2Model::Bmt, G2Model::Seed] {
        let config = beam(model);
        let sums = run_beam_shard(&config, Shard::WHOLE, Some(1), &|_| {}).unwrap();
        let particle_turns = PARTICLES as f64 * TURNS as f64;
        println!(
            "{model}: {:.1} evaluations and {:.2} steps per turn",
            sums.evaluations as f64 / particle_turns,
            sums.steps as f64 / particle_turns
        );
        for threads in [1, 2] {
            group.bench_function(format!("{model} {threads} thread(s)"), |b| {
                b.iter(|| {
                    run_beam_shard(black_box(&config), Shard::WHOLE, Some(threads), &|_| {})
                        .unwrap()
                })
            });
        }
    }
    group.finish();
}

fn rhs(c: &mut Criterion) {
    let ring = Ring::new(0.108, Particle::muon().magic_gamma().unwrap(), 1.0).unwrap();
    let launch = BeamParticle::with_amplitudes(1e-3, 0.0, 1e-3)
        .launch(&ring)
        .unwrap();
    let g = Particle::muon().g();
    let bmt = Bmt::new(1.0, 1.0, g, ring.field).unwrap();
    let xb = bmt
        .initial_state(
            &launch.position,
            &launch.proper_velocity,
            &launch.proper_velocity,
        )
        .unwrap();
    let seed = ChargedSpinningParticle::new(1.0, 1.0, g, 4e-15, ring.field).unwrap();
    let xs = seed
        .initial_state(
            &launch.position,
            &launch.proper_velocity,
            &launch.proper_velocity,
        )
        .unwrap();
    let derived = SeedParticleRing::in_field(1.0, 1.0, g, 4e-15, &ring.field);
    let derived = SeedColumns::new(&derived).unwrap();
    let xd = derived.state_of_spacetime(&xs).unwrap();
    let omega = -1.0 / ring.gamma_magic;
    let bmt_lab = LabTimeField::new(&bmt, 0);
    let bmt_frame = RotatingFrame::new(&bmt_lab, omega, Bmt::<()>::STARTS);
    let seed_lab = LabTimeField::new(&seed, 0);
    let seed_frame = RotatingFrame::new(&seed_lab, omega, ChargedSpinningParticle::<()>::STARTS);
    let derived_lab = LabTimeField::new(&derived, 16);
    let derived_frame = RotatingFrame::new(&derived_lab, omega, SeedColumns::STARTS);
    let mut group = c.benchmark_group("ring rhs");
    group.bench_function("bmt", |b| b.iter(|| bmt.derivative(0.0, black_box(&xb))));
    group.bench_function("bmt turning frame", |b| {
        b.iter(|| bmt_frame.derivative(black_box(3.0), black_box(&xb)))
    });
    group.bench_function("seed", |b| b.iter(|| seed.derivative(0.0, black_box(&xs))));
    group.bench_function("seed turning frame", |b| {
        b.iter(|| seed_frame.derivative(black_box(3.0), black_box(&xs)))
    });
    group.bench_function("seed derived", |b| {
        b.iter(|| derived.derivative(0.0, black_box(&xd)))
    });
    group.bench_function("seed derived turning frame", |b| {
        b.iter(|| derived_frame.derivative(black_box(3.0), black_box(&xd)))
    });
    group.finish();
    let _: (SVector<f64, 12>, SVector<f64, 14>) = (xb, xs);
}

criterion_group!(benches, tracking, rhs);
criterion_main!(benches);
