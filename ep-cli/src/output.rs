//! Files and machine-readable output: the trajectory as CSV or JSON, the JSON summaries of
//! `simulate` and `stability` (whose keys scripts rely on), and output paths that are checked
//! before a run starts, so a long run is never lost to a typo in a directory name.

use crate::errors::CliError;
use crate::numbers::short;
use crate::system::{CliSystem, Linearization, RunResult, Series};
use serde_json::{json, Map, Value};
use std::fs::{File, OpenOptions};
use std::io::{BufWriter, Write};
use std::path::{Path, PathBuf};

/// What a trajectory file holds, by its extension.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Format {
    /// Comma-separated values with a header.
    Csv,
    /// One JSON object.
    Json,
    /// An SVG picture.
    Svg,
}

/// An output file opened (and so known to be writable) before the run.
#[derive(Debug)]
pub struct OutputFile {
    path: PathBuf,
    file: File,
    created: bool,
    /// The format its extension asks for.
    pub format: Format,
}

impl OutputFile {
    /// Open `path` for one of `allowed` formats (by extension), without truncating yet. A
    /// missing directory, a read-only location or a wrong extension is a usage error.
    pub fn open(path: &Path, flag: &str, allowed: &[Format]) -> Result<OutputFile, CliError> {
        let ext = path
            .extension()
            .and_then(|e| e.to_str())
            .map(str::to_ascii_lowercase);
        let format = match ext.as_deref() {
            Some("csv") => Format::Csv,
            Some("json") => Format::Json,
            Some("svg") => Format::Svg,
            _ => Format::Csv,
        };
        let ok_ext = matches!(ext.as_deref(), Some("csv" | "json" | "svg"));
        if !ok_ext || !allowed.contains(&format) {
            let names: Vec<&str> = allowed
                .iter()
                .map(|f| match f {
                    Format::Csv => ".csv",
                    Format::Json => ".json",
                    Format::Svg => ".svg",
                })
                .collect();
            return Err(CliError::usage(format!(
                "{flag} `{}`: the file name must end in {}",
                path.display(),
                names.join(" or ")
            )));
        }
        let existed = path.exists();
        let file = OpenOptions::new()
            .write(true)
            .create(true)
            .truncate(false)
            .open(path)
            .map_err(|e| {
                CliError::usage(format!("{flag} `{}`: cannot write: {e}", path.display()))
            })?;
        Ok(OutputFile {
            path: path.to_path_buf(),
            file,
            created: !existed,
            format,
        })
    }

    /// The path.
    pub fn path(&self) -> &Path {
        &self.path
    }

    /// Replace the file's contents.
    pub fn write_all(self, bytes: &[u8]) -> Result<(), CliError> {
        let fail = |e: std::io::Error| {
            CliError::usage(format!("cannot write `{}`: {e}", self.path.display()))
        };
        self.file.set_len(0).map_err(fail)?;
        let mut w = BufWriter::new(&self.file);
        w.write_all(bytes).map_err(fail)?;
        w.flush().map_err(fail)
    }

    /// Remove the file if this program created it (after a failed run).
    pub fn discard(self) {
        if self.created {
            let _ = std::fs::remove_file(&self.path);
        }
    }
}

/// The diagnostic series of a run: energy (when there is one) then the invariants.
fn diagnostics(run: &RunResult) -> impl Iterator<Item = &Series> {
    run.energy.iter().chain(run.invariants.iter())
}

/// The trajectory as CSV: `t`, the state components, then energy and invariants; one row per
/// recorded time; numbers in Rust's shortest round-trip form.
pub fn csv(run: &RunResult) -> String {
    let mut header: Vec<&str> = vec!["t"];
    header.extend(run.state_names.iter().copied());
    header.extend(diagnostics(run).map(|s| s.name));
    let mut out = header.join(",");
    out.push('\n');
    for (k, t) in run.times.iter().enumerate() {
        let mut row: Vec<String> = vec![t.to_string()];
        row.extend(run.state(k).iter().map(f64::to_string));
        row.extend(diagnostics(run).map(|s| s.values[k].to_string()));
        out.push_str(&row.join(","));
        out.push('\n');
    }
    out
}

/// The parameters as a JSON object.
fn parameters(sys: &dyn CliSystem) -> Value {
    Value::Object(
        sys.parameters()
            .into_iter()
            .map(|(n, v)| (n.to_string(), json!(v)))
            .collect(),
    )
}

/// The summary of a run (`ep simulate --json`). Pinned keys: `system`, `method`, `t_end`,
/// `state_names`, `final_state`, `max_energy_deviation`, `max_invariant_deviation`, `steps`,
/// `wall_time_s`. Deviations are `max |q(t) - q(0)| / |q(0)|` over the recorded states
/// (absolute when `q(0) = 0`); `energy` and `invariants` also give the absolute values.
pub fn summary_json(sys: &dyn CliSystem, run: &RunResult, settings: Value) -> Value {
    let detail = |s: &Series| {
        json!({
            "initial": s.deviation.initial,
            "max_abs": s.deviation.absolute,
            "max_rel": s.deviation.relative,
            "at_t": s.deviation.time,
        })
    };
    let max_inv: Map<String, Value> = run
        .invariants
        .iter()
        .map(|s| (s.name.to_string(), json!(s.deviation.relative)))
        .collect();
    let inv_detail: Map<String, Value> = run
        .invariants
        .iter()
        .map(|s| (s.name.to_string(), detail(s)))
        .collect();
    let stats = &run.stats;
    json!({
        "system": sys.name(),
        "algebra": sys.algebra(),
        "method": run.method.name(),
        "t_end": run.times.last().copied().unwrap_or(0.0),
        "settings": settings,
        "parameters": parameters(sys),
        "state_names": run.state_names,
        "initial_state": run.state(0),
        "final_state": run.final_state(),
        "max_energy_deviation": run.energy.as_ref().map(|s| s.deviation.relative),
        "energy_conserved": run.energy_conserved,
        "max_invariant_deviation": max_inv,
        "energy": run.energy.as_ref().map(detail),
        "invariants": inv_detail,
        "steps": stats.steps,
        "evaluations": stats.evaluations,
        "rejections": stats.rejections,
        "newton_iterations": stats.newton_iterations,
        "recorded": run.times.len(),
        "wall_time_s": stats.wall_time.as_secs_f64(),
        "steps_per_second": stats.steps_per_second(),
    })
}

/// The whole trajectory as JSON (`--out FILE.json`): the summary plus `times`, `states` (one
/// array per time), `energy_values` and `invariant_values`.
pub fn trajectory_json(sys: &dyn CliSystem, run: &RunResult, settings: Value) -> Value {
    let mut v = summary_json(sys, run, settings);
    let states: Vec<&[f64]> = (0..run.times.len()).map(|k| run.state(k)).collect();
    let invariants: Map<String, Value> = run
        .invariants
        .iter()
        .map(|s| (s.name.to_string(), json!(s.values)))
        .collect();
    if let Value::Object(m) = &mut v {
        m.insert("times".into(), json!(run.times));
        m.insert("states".into(), json!(states));
        m.insert(
            "energy_values".into(),
            json!(run.energy.as_ref().map(|s| &s.values)),
        );
        m.insert("invariant_values".into(), Value::Object(invariants));
    }
    v
}

/// A linearization as JSON: `eigenvalues` as `[re, im]` pairs (pinned), the state, `|J|_F`
/// and the verdict.
pub fn linearization_json(state_names: &[&str], lin: &Linearization) -> Map<String, Value> {
    let mut m = Map::new();
    m.insert(
        "eigenvalues".into(),
        json!(lin
            .eigenvalues
            .iter()
            .map(|&(re, im)| [re, im])
            .collect::<Vec<_>>()),
    );
    m.insert("state_names".into(), json!(state_names));
    m.insert("equilibrium_state".into(), json!(lin.state));
    m.insert("jacobian_norm".into(), json!(lin.jacobian_norm));
    m.insert(
        "largest_real_part".into(),
        json!(lin
            .eigenvalues
            .iter()
            .map(|e| e.0)
            .fold(f64::NEG_INFINITY, f64::max)),
    );
    m.insert("spectrally_stable".into(), json!(lin.spectrally_stable));
    m
}

/// `name=value` pairs for people.
pub fn assignments(pairs: &[(&str, f64)]) -> String {
    pairs
        .iter()
        .map(|(n, v)| format!("{n}={}", short(*v)))
        .collect::<Vec<_>>()
        .join(" ")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn short_numbers() {
        assert_eq!(short(1.0), "1");
        assert_eq!(short(2.0 / 3.0), "0.666667");
        assert_eq!(short(1.5), "1.5");
        assert_eq!(short(-0.1), "-0.1");
        assert_eq!(short(123456.0), "123456");
        assert_eq!(short(1234567.0), "1.23457e6");
        assert_eq!(short(1e-12), "1e-12");
        assert_eq!(short(0.0), "0");
    }

    #[test]
    fn wrong_extension_and_missing_directory_are_usage_errors() {
        let dir = std::env::temp_dir();
        let e = OutputFile::open(&dir.join("x.txt"), "--out", &[Format::Csv, Format::Json])
            .unwrap_err();
        assert!(e.message().contains("must end in .csv or .json"), "{e}");
        let e = OutputFile::open(
            Path::new("/nonexistent-dir-ep/x.csv"),
            "--out",
            &[Format::Csv],
        )
        .unwrap_err();
        assert_eq!(e.exit_code(), 2);
        assert!(e.message().contains("cannot write"), "{e}");
    }
}
