//! Work–precision study on the Hairer–Lubich–Wanner rigid body: every method of
//! [`Method::ALL`] over a range of steps or tolerances, the error at `t = 100` against the
//! closed-form solution, against the time criterion measures for one run and against the
//! number of right-hand-side evaluations.
//!
//! `cargo bench -p ep-bench --bench work_precision` writes the diagram to
//! `bench/work-precision.svg` and the numbers to `bench/work-precision.md` (only under
//! `cargo bench`: a `cargo test --benches` smoke run times each run once and writes nothing).
//!
//! The time of a run is the median over criterion's samples of one run's time, captured inside
//! `iter_custom` from the same measurements criterion reports.

use std::cell::RefCell;
use std::hint::black_box;
use std::path::Path;
use std::time::{Duration, Instant};

use criterion::{criterion_group, Criterion};
use ep_bench::work_precision::{self, Point};
use ep_core::Method;

thread_local! {
    static POINTS: RefCell<Vec<Point>> = const { RefCell::new(Vec::new()) };
}

fn median(mut xs: Vec<f64>) -> f64 {
    xs.sort_by(f64::total_cmp);
    let n = xs.len();
    if n % 2 == 1 {
        xs[n / 2]
    } else {
        0.5 * (xs[n / 2 - 1] + xs[n / 2])
    }
}

fn study(c: &mut Criterion) {
    let body = work_precision::body();
    let exact = work_precision::exact_final_state();
    for method in Method::ALL {
        let mut group = c.benchmark_group(format!("work-precision/{}", method.name()));
        group.sample_size(10);
        group.warm_up_time(Duration::from_millis(300));
        group.measurement_time(Duration::from_secs(1));
        for setting in work_precision::settings(method) {
            let traj = match work_precision::run(&body, method, setting) {
                Ok(t) => t,
                Err(e) => {
                    eprintln!("{} {}: {e}; left out", method.name(), setting.label());
                    continue;
                }
            };
            let stats = traj.stats();
            let mut per_run = Vec::new();
            group.bench_function(setting.label(), |b| {
                b.iter_custom(|iters| {
                    let start = Instant::now();
                    for _ in 0..iters {
                        black_box(
                            work_precision::run(black_box(&body), method, setting)
                                .map(|t| *t.last()),
                        )
                        .ok();
                    }
                    let elapsed = start.elapsed();
                    per_run.push(elapsed.as_secs_f64() / iters as f64);
                    elapsed
                })
            });
            POINTS.with_borrow_mut(|p| {
                p.push(Point {
                    method,
                    setting,
                    error: (traj.last() - exact).amax(),
                    evaluations: stats.evaluations,
                    steps: stats.steps,
                    seconds: median(per_run),
                })
            });
        }
        group.finish();
    }
}

fn write_outputs() {
    if !std::env::args().any(|a| a == "--bench") {
        return;
    }
    let dir = Path::new(env!("CARGO_MANIFEST_DIR"));
    let points = POINTS.with_borrow(|p| p.clone());
    let svg = dir.join("work-precision.svg");
    match work_precision::draw(&points, &svg) {
        Ok(()) => println!("work-precision diagram: {}", svg.display()),
        Err(e) => eprintln!("could not draw {}: {e}", svg.display()),
    }
    let md = dir.join("work-precision.md");
    let text = format!(
        "# Work–precision, HLW rigid body, t = 100\n\nWritten by `cargo bench -p ep-bench --bench work_precision`; error = max-norm distance from the closed-form (Jacobi elliptic) solution; time = median of one run over criterion's samples.\n\n{}",
        work_precision::table(&points)
    );
    match std::fs::write(&md, text) {
        Ok(()) => println!("work-precision table: {}", md.display()),
        Err(e) => eprintln!("could not write {}: {e}", md.display()),
    }
}

criterion_group!(benches, study);

fn main() {
    benches();
    Criterion::default().configure_from_args().final_summary();
    write_outputs();
}
