//! The ep side of `bench/anchors.sh`: on the heavy top of `tests/data/reference.json` it times
//! the generated `rhs` and `jacobian` per call, integrates over t in [0, 100] with `Dopri5` and
//! `Dop853` at the anchors' tolerance (and tighter) and with the structure-preserving methods, and prints one JSON object
//! on stdout for `bench/anchors/table.py`.
//!
//! The per-call loop is the same as the C harness's (`bench/anchors/harness.c`): `calls`
//! evaluations at a state whose first component changes each call (without depending on the
//! previous call), the system and the state passed through `black_box` so nothing can be
//! hoisted or constant-folded, the best of
//! `repeats` passes reported. Speed is otherwise measured in criterion benchmarks; this binary
//! exists because the anchors compare against programs outside Rust and need one plain number
//! per side, measured the same way on each.
//!
//! Usage: `anchor_ep [--calls N] [--repeats R] [--runs K] [--per-call-only]`; with
//! `--per-call-only` only the per-call timings are printed, so that the script can interleave
//! them with the C harness's on a busy machine.

use std::hint::black_box;
use std::process::ExitCode;
use std::time::Instant;

use ep_core::prelude::*;
use ep_systems::HeavyTop;
use ep_tests::oracles;
use serde_json::{json, Value};

/// The initial state shared by every anchor (`reference.json`, "heavy_top").
const X0: [f64; 6] = [0.4, -0.3, 2.0, 0.1, 0.2, 0.9746794344808964];
const T_END: f64 = 100.0;
/// The anchors' tolerances: SciPy's `DOP853` runs at the same.
const RTOL: f64 = 1e-10;
const ATOL: f64 = 1e-12;
/// Tighter tolerances for the adaptive methods, so that `table.py` can pick the loosest one whose error at
/// `T_END` is no worse than SciPy's (the "equal or better accuracy" comparison).
const SWEEP_RTOL: [f64; 4] = [1e-10, 1e-11, 1e-12, 1e-13];
/// Step of the implicit midpoint run that shows round-off conservation.
const MIDPOINT_DT: f64 = 0.01;
/// Steps of the Gauss6 reference and of its half-resolution twin (their difference estimates
/// the reference's own error).
const REFERENCE_DT: f64 = 1e-3;

struct Settings {
    calls: usize,
    repeats: usize,
    runs: usize,
    per_call_only: bool,
}

fn parse_args() -> Result<Settings, String> {
    let mut s = Settings {
        calls: 10_000_000,
        repeats: 7,
        runs: 5,
        per_call_only: false,
    };
    let mut args = std::env::args().skip(1);
    while let Some(flag) = args.next() {
        let slot = match flag.as_str() {
            "--per-call-only" => {
                s.per_call_only = true;
                continue;
            }
            "--calls" => &mut s.calls,
            "--repeats" => &mut s.repeats,
            "--runs" => &mut s.runs,
            _ => {
                return Err(format!(
                    "unknown option {flag:?} (expected --calls, --repeats, --runs, --per-call-only)"
                ))
            }
        };
        let value = args.next().ok_or_else(|| format!("{flag} needs a value"))?;
        *slot = value
            .parse()
            .ok()
            .filter(|&n: &usize| n > 0)
            .ok_or_else(|| format!("{flag} needs a positive integer, got {value:?}"))?;
    }
    Ok(s)
}

/// Best-of-`repeats` nanoseconds per call of `f`, the loop of `harness.c`.
fn ns_per_call<S, R>(s: &Settings, sys: &S, f: impl Fn(&S, &SVector<f64, 6>) -> R) -> f64 {
    let mut best = f64::INFINITY;
    for _ in 0..s.repeats {
        let mut x = SVector::<f64, 6>::from(X0);
        let start = Instant::now();
        for i in 0..s.calls {
            // A fresh input each call, not `x[0] += ..`: that would chain every call to the
            // previous one through a load-add-store on x[0] (~10 cycles), a floor as large as
            // the rhs itself, and the comparison would measure the chain.
            x[0] = X0[0] + (i & 1023) as f64 * 1e-12;
            black_box(f(black_box(sys), black_box(&x)));
        }
        best = best.min(start.elapsed().as_secs_f64() * 1e9 / s.calls as f64);
    }
    best
}

/// Largest deviation of the energy and of each Casimir from its initial value over the recorded
/// (here: every accepted) step.
fn drift(top: &HeavyTop, traj: &Trajectory<6>) -> Value {
    let x0 = traj.first();
    let e0 = top.energy(x0);
    let c0 = top.conserved(x0);
    let mut de: f64 = 0.0;
    let mut dc = vec![0.0_f64; c0.len()];
    for x in traj.states() {
        de = de.max((top.energy(x) - e0).abs());
        for (d, (c, c_init)) in dc.iter_mut().zip(top.conserved(x).iter().zip(&c0)) {
            *d = d.max((c - c_init).abs());
        }
    }
    let mut out = json!({ "energy": de });
    for (name, d) in top.conserved_names().iter().zip(dc) {
        out[*name] = json!(d);
    }
    out
}

/// Runs `sim` `runs` times; the best wall time, the counters, the drifts and the final state.
fn integrate(
    top: &HeavyTop,
    sim: &Simulation<'_, HeavyTop, 6>,
    runs: usize,
) -> Result<Value, Error> {
    let mut best = f64::INFINITY;
    let mut traj = sim.run()?;
    best = best.min(traj.stats().wall_time.as_secs_f64());
    for _ in 1..runs {
        traj = sim.run()?;
        best = best.min(traj.stats().wall_time.as_secs_f64());
    }
    let st = traj.stats();
    Ok(json!({
        "method": traj.method().name(),
        "wall_time_s": best,
        "steps": st.steps,
        "evaluations": st.evaluations,
        "jacobian_evaluations": st.jacobian_evaluations,
        "rejections": st.rejections,
        "t_end": traj.last_time(),
        "final_state": traj.last().iter().copied().collect::<Vec<f64>>(),
        "drift": drift(top, &traj),
    }))
}

fn run(s: &Settings) -> Result<Value, Error> {
    let top = HeavyTop::default();
    let hand = oracles::HeavyTop::reference();
    let x0 = SVector::<f64, 6>::from(X0);

    let per_call = json!({
        "calls": s.calls,
        "repeats": s.repeats,
        "rhs_ns": ns_per_call(s, &top, |t, x| t.rhs(x)),
        "jacobian_ns": ns_per_call(s, &top, |t, x| t.jacobian(x)),
        "hand_rhs_ns": ns_per_call(s, &hand, |t, x| t.rhs(x)),
        "hand_jacobian_ns": ns_per_call(s, &hand, |t, x| t.jacobian(x)),
    });
    if s.per_call_only {
        return Ok(json!({ "per_call": per_call }));
    }

    let mut sweeps = serde_json::Map::new();
    let mut anchored = serde_json::Map::new();
    for method in [Method::Dopri5, Method::Dop853] {
        let mut sweep = Vec::new();
        for rtol in SWEEP_RTOL {
            let atol = rtol * (ATOL / RTOL);
            let sim = Simulation::new(&top, x0)
                .method(method)
                .tolerance(rtol, atol)
                .t_end(T_END);
            sweep
                .push(json!({ "rtol": rtol, "atol": atol, "run": integrate(&top, &sim, s.runs)? }));
        }
        sweeps.insert(format!("{}_sweep", method.name()), Value::Array(sweep));
        let sim = Simulation::new(&top, x0)
            .method(method)
            .tolerance(RTOL, ATOL)
            .t_end(T_END);
        anchored.insert(
            method.name().to_string(),
            json!({ "rtol": RTOL, "atol": ATOL, "run": integrate(&top, &sim, s.runs)? }),
        );
    }

    let midpoint = Simulation::new(&top, x0)
        .method(Method::ImplicitMidpoint)
        .dt(MIDPOINT_DT)
        .t_end(T_END);
    let gauss6 = Simulation::new(&top, x0)
        .method(Method::Gauss6)
        .dt(MIDPOINT_DT)
        .t_end(T_END);
    let reference = Simulation::new(&top, x0)
        .method(Method::Gauss6)
        .dt(REFERENCE_DT)
        .t_end(T_END)
        .record_every(usize::MAX);
    let reference_coarse = Simulation::new(&top, x0)
        .method(Method::Gauss6)
        .dt(2.0 * REFERENCE_DT)
        .t_end(T_END)
        .record_every(usize::MAX);

    Ok(json!({
        "system": "ep_systems::HeavyTop::default()",
        "x0": X0,
        "t_end": T_END,
        "runs": s.runs,
        "per_call": per_call,
        // For the cross-check against CasADi's generated C at the same point.
        "rhs_at_x0": top.rhs(&x0).iter().copied().collect::<Vec<f64>>(),
        "jacobian_at_x0_row_major": top.jacobian(&x0).transpose().iter().copied().collect::<Vec<f64>>(),
        "adaptive_sweeps": sweeps,
        "adaptive": anchored,
        "implicit_midpoint": { "dt": MIDPOINT_DT, "run": integrate(&top, &midpoint, s.runs)? },
        "gauss6": { "dt": MIDPOINT_DT, "run": integrate(&top, &gauss6, 1)? },
        "reference": {
            "method": "gauss6",
            "dt": REFERENCE_DT,
            "final_state": reference.run()?.last().iter().copied().collect::<Vec<f64>>(),
            "coarse_dt": 2.0 * REFERENCE_DT,
            "coarse_final_state":
                reference_coarse.run()?.last().iter().copied().collect::<Vec<f64>>(),
        },
    }))
}

fn main() -> ExitCode {
    let settings = match parse_args() {
        Ok(s) => s,
        Err(msg) => {
            eprintln!("anchor_ep: {msg}");
            return ExitCode::from(2);
        }
    };
    match run(&settings) {
        Ok(v) => {
            println!("{v:#}");
            ExitCode::SUCCESS
        }
        Err(e) => {
            eprintln!("anchor_ep: {e}");
            ExitCode::FAILURE
        }
    }
}
