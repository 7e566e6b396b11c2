//! The built `ep` binary on a table of extreme and malformed values (NaN, inf,
//! 1e308, 5e-324, huge counts, negative numbers, unicode, empty strings) in every subcommand and
//! its main flags. Every case must end by itself with status 0, 1 or 2 (never 101, a panic, or
//! 134, an abort, or a signal), within [`CPU_LIMIT_SECONDS`] of CPU time and (on Linux)
//! [`MEMORY_LIMIT_KB`] of resident memory; a status 2 is exactly one line on stderr; a status 0 with `--json` prints
//! JSON (so no `inf` or `NaN`). The cases run on a few threads so the table stays in seconds.

use crate::support::{scratch, RELATIVISTIC, SYSTEMS};
use std::io::Read as _;
use std::process::{Command, Stdio};
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::Mutex;
use std::time::{Duration, Instant};

/// A case that has used this much CPU time is a failure (the program must refuse work it cannot
/// finish in seconds, not start it). CPU time, not the wall clock: the cases run several at a
/// time on a machine that may be busy, and the slowest legitimate one (`demo`, every method on
/// the heavy top, in the unoptimized test build) takes about 10 s of CPU.
const CPU_LIMIT_SECONDS: f64 = 20.0;

/// A case still running after this long on the wall clock is a failure too (a hang that uses
/// no CPU).
const WALL_LIMIT: Duration = Duration::from_secs(120);

/// Largest resident set a case may reach (checked while it runs, Linux only).
const MEMORY_LIMIT_KB: u64 = 1_500_000;

/// The values every flag is tried with.
const VALUES: [&str; 22] = [
    "nan",
    "NaN",
    "inf",
    "-inf",
    "1e308",
    "-1e308",
    "1.8e308",
    "5e-324",
    "-5e-324",
    "0",
    "-0",
    "-1",
    "-1.45",
    "1e20",
    "18446744073709551616",
    "",
    " ",
    "٣",
    "é",
    "1e",
    "0x10",
    "--",
];

/// The values every system parameter is set to (`--set NAME=V`): the domain edges.
const PARAMETER_VALUES: [&str; 7] = ["-1", "0", "-0", "5e-324", "1e308", "-1e308", "1e-300"];

/// Names tried where a system, method, particle or model name is expected.
const NAMES: [&str; 6] = ["", " ", "héavy-top", "💥", "-", "HEAVY_TOP"];

fn args(list: &[&str]) -> Vec<String> {
    list.iter().map(|s| s.to_string()).collect()
}

/// The table: every case is the argument list after `ep`.
fn cases() -> Vec<Vec<String>> {
    let mut cases: Vec<Vec<String>> = Vec::new();
    let short_run = |system: &str| args(&["simulate", system, "--t-end", "0.05", "--json"]);
    for system in ["heavy-top", "bmt", "free-rigid-body"] {
        for v in VALUES {
            for flag in ["--t-end", "--dt", "--record-every", "--max-steps"] {
                let mut c = args(&["simulate", system, "--json", flag, v]);
                if flag != "--t-end" {
                    c.extend(args(&["--t-end", "0.05"]));
                }
                cases.push(c);
            }
            for flag in ["--rtol", "--atol"] {
                let mut c = short_run(system);
                c.extend(args(&["--method", "dopri5", flag, v]));
                cases.push(c);
            }
            let mut c = short_run(system);
            c.extend(args(&["--state", &[v; 6].join(",")]));
            cases.push(c);
            let mut c = short_run(system);
            c.extend(args(&["--state", v]));
            cases.push(c);
        }
        for name in NAMES {
            let mut c = short_run(system);
            c.extend(args(&["--method", name]));
            cases.push(c);
        }
    }
    // Every parameter of every system at the edges of the reals.
    for system in SYSTEMS.iter().chain(RELATIVISTIC.iter()) {
        for name in parameter_names(system) {
            for v in PARAMETER_VALUES {
                let mut c = short_run(system);
                c.extend(args(&["--set", &format!("{name}={v}")]));
                cases.push(c);
            }
        }
    }
    for v in VALUES {
        for c in [
            args(&[
                "stability",
                "free-rigid-body",
                "--json",
                "--equilibrium",
                &format!("axis=2,spin={v}"),
            ]),
            args(&[
                "stability",
                "free-rigid-body",
                "--json",
                "--equilibrium",
                &format!("axis={v}"),
            ]),
            args(&[
                "stability",
                "lagrange-top",
                "--json",
                "--sweep",
                &format!("spin={v}..10"),
            ]),
            args(&[
                "stability",
                "free-rigid-body",
                "--json",
                "--sweep",
                &format!("i1=0.5..{v}"),
            ]),
            args(&[
                "stability",
                "lagrange-top",
                "--json",
                "--sweep",
                "spin=0..10",
                "--rtol",
                v,
            ]),
            args(&[
                "stability",
                "free-rigid-body",
                "--json",
                "--state",
                &[v; 3].join(","),
            ]),
            args(&[
                "stability",
                "heavy-top",
                "--json",
                "--set",
                &format!("i1={v}"),
            ]),
            args(&["g2", "--json", "--magic", "--field", v]),
            args(&["g2", "--json", "--field", "1.45", "--gamma", v]),
            args(&["g2", "--json", "--field", "1.45", "--magic", "--anomaly", v]),
            args(&[
                "g2",
                "--json",
                "--field",
                "1.45",
                "--magic",
                "--mass-mev",
                v,
            ]),
            args(&["g2", "--json", "--field", "1.45", "--magic", "--charge", v]),
            args(&["g2", "--json", "--field", "1.45", "--magic", "--periods", v]),
            args(&[
                "simulate",
                "heavy-top",
                "--json",
                "--t-end",
                "0.05",
                "--set",
                v,
            ]),
        ] {
            cases.push(c);
        }
    }
    for name in NAMES {
        cases.push(args(&["simulate", name, "--t-end", "0.05"]));
        cases.push(args(&["equations", name]));
        cases.push(args(&["stability", name]));
        cases.push(args(&["stability", "heavy-top", "--equilibrium", name]));
        cases.push(args(&[
            "g2",
            "--magic",
            "--field",
            "1.45",
            "--particle",
            name,
        ]));
        cases.push(args(&["g2", "--magic", "--field", "1.45", "--model", name]));
        cases.push(args(&[name]));
    }
    cases.push(args(&["list", "--json"]));
    cases.push(args(&["--quiet", "demo", "--out-dir", "ünïcode dir"]));
    cases.push(args(&["demo", "--out-dir", ""]));
    // An adaptive run with nowhere near enough steps, and one with an impossible tolerance.
    cases.push(args(&[
        "simulate",
        "heavy-top",
        "--method",
        "dopri5",
        "--t-end",
        "1e308",
        "--max-steps",
        "1e5",
    ]));
    cases.push(args(&[
        "simulate",
        "heavy-top",
        "--method",
        "dopri5",
        "--rtol",
        "1e-30",
        "--atol",
        "5e-324",
        "--t-end",
        "1",
    ]));
    cases
}

/// The parameter names of `system`, from `ep list --json` (inputs for the table, not expected
/// values).
fn parameter_names(system: &str) -> Vec<String> {
    let list = crate::support::json(&["list", "--json"]);
    let entry = list["systems"]
        .as_array()
        .expect("systems")
        .iter()
        .find(|s| s["name"] == system)
        .unwrap_or_else(|| panic!("{system} is listed"))
        .clone();
    entry["parameters"]
        .as_object()
        .expect("parameters")
        .keys()
        .cloned()
        .collect()
}

/// The resident set of a running process, in kB (Linux); `None` elsewhere or once it exited.
/// The CPU time (user + system, seconds) process `pid` has used, from `/proc/PID/stat`
/// (Linux; `None` elsewhere or once it has ended).
fn cpu_seconds(pid: u32) -> Option<f64> {
    let stat = std::fs::read_to_string(format!("/proc/{pid}/stat")).ok()?;
    // The fields after the command name (in parentheses, which may contain spaces): state is
    // field 3, utime and stime fields 14 and 15, in clock ticks (100 per second on Linux).
    let rest = &stat[stat.rfind(')')? + 2..];
    let fields: Vec<&str> = rest.split_whitespace().collect();
    let ticks: u64 = fields.get(11)?.parse::<u64>().ok()? + fields.get(12)?.parse::<u64>().ok()?;
    Some(ticks as f64 / 100.0)
}

fn resident_kb(pid: u32) -> Option<u64> {
    let status = std::fs::read_to_string(format!("/proc/{pid}/status")).ok()?;
    let line = status.lines().find(|l| l.starts_with("VmRSS:"))?;
    line.split_whitespace().nth(1)?.parse().ok()
}

/// Run one case to its end (or kill it) and return what is wrong with it, if anything.
fn check(case: &[String], dir: &std::path::Path) -> Option<String> {
    let mut child = Command::new(env!("CARGO_BIN_EXE_ep"))
        .args(case)
        .current_dir(dir)
        .stdin(Stdio::null())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("the ep binary starts");
    // Read both pipes on their own threads so a chatty case cannot block on a full pipe.
    let mut out_pipe = child.stdout.take().expect("stdout");
    let mut err_pipe = child.stderr.take().expect("stderr");
    let out_reader = std::thread::spawn(move || {
        let mut s = Vec::new();
        let _ = out_pipe.read_to_end(&mut s);
        s
    });
    let err_reader = std::thread::spawn(move || {
        let mut s = Vec::new();
        let _ = err_pipe.read_to_end(&mut s);
        s
    });
    let start = Instant::now();
    let mut peak_kb = 0;
    let mut cpu = 0.0;
    let status = loop {
        if let Some(status) = child.try_wait().expect("wait") {
            break status;
        }
        peak_kb = peak_kb.max(resident_kb(child.id()).unwrap_or(0));
        cpu = cpu_seconds(child.id()).unwrap_or(cpu);
        if peak_kb > MEMORY_LIMIT_KB || cpu > CPU_LIMIT_SECONDS || start.elapsed() > WALL_LIMIT {
            let _ = child.kill();
            let _ = child.wait();
            return Some(format!(
                "killed after {:.1} s ({cpu:.1} s of CPU) at {peak_kb} kB resident",
                start.elapsed().as_secs_f64()
            ));
        }
        std::thread::sleep(Duration::from_millis(5));
    };
    let stdout = String::from_utf8_lossy(&out_reader.join().expect("stdout thread")).to_string();
    let stderr = String::from_utf8_lossy(&err_reader.join().expect("stderr thread")).to_string();
    let Some(code) = status.code() else {
        return Some(format!("ended by a signal ({status}); stderr: {stderr}"));
    };
    match code {
        0 => {
            if case.iter().any(|a| a == "--json") {
                let text = stdout.trim();
                if let Err(e) = serde_json::from_str::<serde_json::Value>(text) {
                    return Some(format!("status 0 but stdout is not JSON ({e}): {text}"));
                }
            }
            None
        }
        1 => (stderr.trim().is_empty()).then(|| "status 1 without a message".to_string()),
        2 => {
            let lines = stderr.lines().count();
            (lines != 1).then(|| format!("status 2 with {lines} lines on stderr: {stderr}"))
        }
        other => Some(format!("status {other}; stderr: {stderr}")),
    }
}

#[test]
fn extreme_values_end_with_status_0_1_or_2_in_bounded_time_and_memory() {
    let cases = cases();
    assert!(cases.len() > 500, "the table has {} cases", cases.len());
    let dir = scratch("extremes");
    let next = AtomicUsize::new(0);
    let failures = Mutex::new(Vec::new());
    let threads = std::thread::available_parallelism().map_or(2, |n| n.get()) * 2;
    let start = Instant::now();
    std::thread::scope(|s| {
        for _ in 0..threads {
            s.spawn(|| loop {
                let k = next.fetch_add(1, Ordering::Relaxed);
                let Some(case) = cases.get(k) else { break };
                if let Some(problem) = check(case, &dir) {
                    failures
                        .lock()
                        .expect("no thread panics holding the lock")
                        .push(format!("ep {case:?}: {problem}"));
                }
            });
        }
    });
    let failures = failures.into_inner().expect("lock");
    assert!(
        failures.is_empty(),
        "{} of {} cases failed (in {:.1} s):\n{}",
        failures.len(),
        cases.len(),
        start.elapsed().as_secs_f64(),
        failures.join("\n")
    );
    let _ = std::fs::remove_dir_all(&dir);
}
