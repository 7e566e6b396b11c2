//! The work–precision study on the Hairer–Lubich–Wanner rigid body (`benches/work_precision.rs`):
//! the runs, their error against the closed-form solution, and the diagram.
//!
//! The problem is HLW's (Geometric Numerical Integration, sec. IV.1): `I = (2, 1, 2/3)`,
//! `Pi0 = (cos 1.1, 0, sin 1.1)`, integrated to `t = 100`. The reference is Euler's equations
//! solved in Jacobi elliptic functions ([`ep_tests::elliptic::free_body_pi`], written
//! independently of ep and checked against a 30-digit mpmath integration in the tests crate),
//! so the error of every run is measured against something no integrator here produced. Its
//! own error at `t = 100` is a few 1e-14 (the argument `lambda t` carries ~100 ulps), which is
//! the floor of the diagram.

use std::path::Path;

use ep_core::nalgebra::SVector;
use ep_core::prelude::*;
use ep_systems::FreeRigidBody;
use ep_tests::elliptic::free_body_pi;
use plotters::prelude::*;

/// The end time of every run.
pub const T_END: f64 = 100.0;

/// The HLW body.
pub fn body() -> FreeRigidBody {
    FreeRigidBody {
        i1: 2.0,
        i2: 1.0,
        i3: 2.0 / 3.0,
    }
}

/// The HLW initial state.
pub fn initial_state() -> SVector<f64, 3> {
    SVector::<f64, 3>::new(1.1f64.cos(), 0.0, 1.1f64.sin())
}

/// `Pi(T_END)` in closed form ([`free_body_pi`] relabels the axes for the elliptic solution,
/// which wants increasing moments; checked against tight Gauss6 runs in the tests crate).
pub fn exact_final_state() -> SVector<f64, 3> {
    let b = body();
    let p0 = initial_state();
    let p = free_body_pi([b.i1, b.i2, b.i3], [p0[0], p0[1], p0[2]], T_END);
    SVector::<f64, 3>::new(p[0], p[1], p[2])
}

/// The settings of one run: a step for a fixed-step method, a tolerance for an adaptive one.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Setting {
    /// Fixed step `h`.
    Step(f64),
    /// `rtol` (with `atol = rtol / 100`).
    Tolerance(f64),
}

impl Setting {
    /// `h=0.01` or `rtol=1e-8`, as criterion ids and table rows spell it.
    pub fn label(self) -> String {
        match self {
            Setting::Step(h) => format!("h={h}"),
            Setting::Tolerance(r) => format!("rtol={r:e}"),
        }
    }
}

/// The range of settings of `method`: steps chosen by its order so that each curve spans
/// from about 1e-2 down to the reference floor, or tolerances from 1e-4 to 1e-13.
pub fn settings(method: Method) -> Vec<Setting> {
    if method.is_adaptive() {
        return [1e-4, 1e-6, 1e-8, 1e-10, 1e-12, 1e-13]
            .into_iter()
            .map(Setting::Tolerance)
            .collect();
    }
    let steps: &[f64] = match method.order() {
        0..=2 => &[0.1, 0.05, 0.02, 0.01, 0.005, 0.002, 0.001],
        3..=4 => &[0.2, 0.1, 0.05, 0.02, 0.01, 0.005, 0.0025],
        _ => &[0.5, 0.25, 0.1, 0.05, 0.025, 0.0125],
    };
    steps.iter().copied().map(Setting::Step).collect()
}

/// One run of `method` with `setting` over `[0, T_END]`, recording only the end points.
pub fn run(
    body: &FreeRigidBody,
    method: Method,
    setting: Setting,
) -> Result<Trajectory<3>, ep_core::Error> {
    let sim = Simulation::new(body, initial_state())
        .method(method)
        .t_end(T_END)
        .record_every(usize::MAX);
    match setting {
        Setting::Step(h) => sim.dt(h).run(),
        Setting::Tolerance(r) => sim.tolerance(r, r / 100.0).run(),
    }
}

/// One point of the study.
#[derive(Debug, Clone, PartialEq)]
pub struct Point {
    /// The method.
    pub method: Method,
    /// Its step or tolerance.
    pub setting: Setting,
    /// `max_i |Pi_i(100) - Pi_i^exact(100)|`.
    pub error: f64,
    /// Right-hand-side evaluations of the run.
    pub evaluations: usize,
    /// Accepted steps.
    pub steps: usize,
    /// The median time of one run (criterion's samples), in seconds.
    pub seconds: f64,
}

/// What a panel plots the error against.
type Abscissa = fn(&Point) -> f64;

fn colour(i: usize) -> RGBColor {
    // Distinct colours: one per method of `Method::ALL` (13) with room to spare.
    const PALETTE: [RGBColor; 15] = [
        RGBColor(31, 119, 180),
        RGBColor(255, 127, 14),
        RGBColor(44, 160, 44),
        RGBColor(214, 39, 40),
        RGBColor(148, 103, 189),
        RGBColor(140, 86, 75),
        RGBColor(227, 119, 194),
        RGBColor(23, 190, 207),
        RGBColor(188, 189, 34),
        RGBColor(127, 127, 127),
        RGBColor(0, 0, 0),
        RGBColor(255, 215, 0),
        RGBColor(0, 0, 139),
        RGBColor(139, 0, 0),
        RGBColor(0, 100, 0),
    ];
    PALETTE[i % PALETTE.len()]
}

/// Draw error against time (left) and against right-hand-side evaluations (right), log–log,
/// one curve per method, to an SVG file.
pub fn draw(points: &[Point], path: &Path) -> Result<(), Box<dyn std::error::Error>> {
    let root = SVGBackend::new(path, (1200, 520)).into_drawing_area();
    root.fill(&WHITE)?;
    let (title, body) = root.split_vertically(40);
    title.titled(
        "Work-precision, HLW free rigid body (I = (2, 1, 2/3), Π0 = (cos 1.1, 0, sin 1.1)), error at t = 100",
        ("sans-serif", 18),
    )?;
    let (left, right) = body.split_horizontally(600);
    let errors = points.iter().map(|p| p.error.max(1e-16));
    let (emin, emax) = errors.fold((f64::INFINITY, 0.0f64), |(a, b), e| (a.min(e), b.max(e)));
    let y_range = (emin / 3.0)..(emax * 3.0);
    let methods: Vec<Method> = {
        let mut m: Vec<Method> = points.iter().map(|p| p.method).collect();
        m.dedup();
        m
    };
    let panels: [(_, &str, Abscissa); 2] = [
        (left, "wall time of one run [s]", |p| p.seconds),
        (right, "right-hand-side evaluations", |p| {
            p.evaluations as f64
        }),
    ];
    for (area, x_label, x_of) in panels {
        let xs = points.iter().map(x_of);
        let (xmin, xmax) = xs.fold((f64::INFINITY, 0.0f64), |(a, b), x| (a.min(x), b.max(x)));
        let mut chart = ChartBuilder::on(&area)
            .margin(12)
            .x_label_area_size(45)
            .y_label_area_size(70)
            .build_cartesian_2d(
                ((xmin / 2.0)..(xmax * 2.0)).log_scale(),
                y_range.clone().log_scale(),
            )?;
        chart
            .configure_mesh()
            .x_desc(x_label)
            .y_desc("max-norm error of Π(100)")
            .x_label_formatter(&|x| format!("{x:.0e}"))
            .y_label_formatter(&|y| format!("{y:.0e}"))
            .draw()?;
        for (i, &method) in methods.iter().enumerate() {
            let c = colour(i);
            let curve: Vec<(f64, f64)> = points
                .iter()
                .filter(|p| p.method == method)
                .map(|p| (x_of(p), p.error.max(1e-16)))
                .collect();
            chart
                .draw_series(LineSeries::new(curve.clone(), c.stroke_width(2)))?
                .label(method.name())
                .legend(move |(x, y)| {
                    PathElement::new(vec![(x, y), (x + 18, y)], c.stroke_width(2))
                });
            chart.draw_series(curve.into_iter().map(|xy| Circle::new(xy, 3, c.filled())))?;
        }
        chart
            .configure_series_labels()
            .position(SeriesLabelPosition::LowerLeft)
            .background_style(WHITE.mix(0.85))
            .border_style(BLACK)
            .draw()?;
    }
    root.present()?;
    Ok(())
}

/// The study as a Markdown table.
pub fn table(points: &[Point]) -> String {
    let mut out = String::from(
        "| method | setting | steps | evaluations | time [ms] | error at t = 100 |\n|---|---|---|---|---|---|\n",
    );
    for p in points {
        out.push_str(&format!(
            "| {} | {} | {} | {} | {:.3} | {:.2e} |\n",
            p.method.name(),
            p.setting.label(),
            p.steps,
            p.evaluations,
            p.seconds * 1e3,
            p.error
        ));
    }
    out
}
