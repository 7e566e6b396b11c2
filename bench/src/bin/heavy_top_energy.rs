//! The heavy top's energy error over t = 1e5 at h = 0.05 (2e6 steps) with the two variational
//! Lie–Poisson methods and Gauss6 beside them: `cargo run --release -p ep-bench --bin
//! heavy_top_energy` writes `bench/heavy-top-energy.svg` (the energy error against time, log
//! scale) and `bench/heavy-top-energy.md` (the worst energy error per decade of time, the
//! Casimirs' worst relative change and the wall time of each run, measured one after the other
//! in this one process).
//!
//! The state is recorded every 20 steps (t = 1, 2, ..): 1e5 points per run.

use std::fmt::Write as _;
use std::path::Path;
use std::time::Instant;

use ep_core::prelude::*;
use ep_systems::HeavyTop;
use plotters::prelude::*;

const H: f64 = 0.05;
const T_END: f64 = 1e5;
const RECORD_EVERY: usize = 20;

struct Run {
    method: Method,
    times: Vec<f64>,
    energy_errors: Vec<f64>,
    casimir_drift: f64,
    seconds: f64,
    evaluations: usize,
}

fn casimirs(x: &SVector<f64, 6>) -> [f64; 2] {
    let (pi, gamma) = (x.fixed_rows::<3>(0), x.fixed_rows::<3>(3));
    [gamma.norm_squared(), pi.dot(&gamma)]
}

fn run(method: Method) -> Result<Run, ep_core::Error> {
    let top = HeavyTop::default();
    let x0 = SVector::<f64, 6>::from([0.4, -0.3, 2.0, 0.1, 0.2, 0.9746794344808964]);
    let start = Instant::now();
    let traj = Simulation::new(&top, x0)
        .method(method)
        .dt(H)
        .t_end(T_END)
        .record_every(RECORD_EVERY)
        .max_steps(usize::MAX)
        .max_recorded(usize::MAX)
        .run()?;
    let seconds = start.elapsed().as_secs_f64();
    let e0 = top.energy(&x0);
    let c0 = casimirs(&x0);
    let casimir_drift = traj
        .states()
        .iter()
        .flat_map(|x| {
            let c = casimirs(x);
            (0..2).map(move |i| ((c[i] - c0[i]) / c0[i]).abs())
        })
        .fold(0.0, f64::max);
    Ok(Run {
        method,
        times: traj.times().to_vec(),
        energy_errors: traj
            .states()
            .iter()
            .map(|x| ((top.energy(x) - e0) / e0).abs())
            .collect(),
        casimir_drift,
        seconds,
        evaluations: traj.stats().evaluations,
    })
}

/// The worst error over `(lo, hi]`.
fn worst(run: &Run, lo: f64, hi: f64) -> f64 {
    run.times
        .iter()
        .zip(&run.energy_errors)
        .filter(|(t, _)| **t > lo && **t <= hi)
        .map(|(_, e)| *e)
        .fold(0.0, f64::max)
}

fn draw(runs: &[Run], path: &Path) -> Result<(), Box<dyn std::error::Error>> {
    let root = SVGBackend::new(path, (900, 460)).into_drawing_area();
    root.fill(&WHITE)?;
    let mut chart = ChartBuilder::on(&root)
        .caption(
            "Heavy top, h = 0.05: relative energy error to t = 1e5 (2e6 steps)",
            ("sans-serif", 18),
        )
        .margin(12)
        .x_label_area_size(45)
        .y_label_area_size(70)
        .build_cartesian_2d((1.0..T_END).log_scale(), (1e-14..1e-1).log_scale())?;
    chart
        .configure_mesh()
        .x_desc("t")
        .y_desc("|E(t) - E(0)| / |E(0)|")
        .x_label_formatter(&|x| format!("{x:.0e}"))
        .y_label_formatter(&|y| format!("{y:.0e}"))
        .draw()?;
    let colours = [
        RGBColor(31, 119, 180),
        RGBColor(214, 39, 40),
        RGBColor(44, 160, 44),
    ];
    for (run, &c) in runs.iter().zip(&colours) {
        // The envelope per 1/100 of a decade: the plot stays small and shows the worst error.
        let mut curve = Vec::new();
        let mut lo = 1.0f64;
        while lo < T_END {
            let hi = lo * 10f64.powf(0.01);
            let w = worst(run, lo, hi);
            if w > 0.0 {
                curve.push((hi, w.max(1e-14)));
            }
            lo = hi;
        }
        chart
            .draw_series(LineSeries::new(curve, c.stroke_width(2)))?
            .label(run.method.name())
            .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 18, y)], c.stroke_width(2)));
    }
    chart
        .configure_series_labels()
        .position(SeriesLabelPosition::UpperLeft)
        .background_style(WHITE.mix(0.85))
        .border_style(BLACK)
        .draw()?;
    root.present()?;
    Ok(())
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let methods = [
        Method::LiePoissonVariational,
        Method::LiePoissonVariational4,
        Method::Gauss6,
    ];
    let mut runs = Vec::new();
    for method in methods {
        let r = run(method)?;
        eprintln!("{method}: {:.1} s", r.seconds);
        runs.push(r);
    }
    let dir = Path::new(env!("CARGO_MANIFEST_DIR"));
    draw(&runs, &dir.join("heavy-top-energy.svg"))?;
    let mut md = String::from(
        "| method | worst rel. energy error t <= 10 | 10 < t <= 1e3 | 1e3 < t <= 1e5 | worst rel. Casimir change | evaluations | wall time [s] |\n|---|---|---|---|---|---|---|\n",
    );
    for r in &runs {
        writeln!(
            md,
            "| {} | {:.2e} | {:.2e} | {:.2e} | {:.1e} | {} | {:.2} |",
            r.method,
            worst(r, 0.0, 10.0),
            worst(r, 10.0, 1e3),
            worst(r, 1e3, T_END),
            r.casimir_drift,
            r.evaluations,
            r.seconds
        )?;
    }
    std::fs::write(dir.join("heavy-top-energy.md"), &md)?;
    print!("{md}");
    Ok(())
}
