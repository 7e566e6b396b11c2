//! `ep merge PARTS...`: the partial results of beam shards (`ep g2 --ring --beam N --shard
//! I/N`) combined into the full beam's result, exactly (bit for bit) what the unsharded run
//! prints (without its timing).

use std::path::PathBuf;

use ep_systems::relativistic::ring::{beam_result, merge_partials, BeamConfig, BeamResult};
use serde_json::Value;

use crate::errors::CliError;
use crate::output::beam::{beam_result_json, partial_from_json};

/// The partial-result files to merge, one per shard, in any order.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct MergeRequest {
    /// The files (JSON).
    pub parts: Vec<PathBuf>,
}

/// The full beam's result.
#[derive(Debug, Clone)]
pub struct Merged {
    /// The beam (from the first part; the merge checks the others against it).
    pub config: BeamConfig,
    /// Its result.
    pub result: BeamResult,
}

impl Merged {
    /// The JSON `ep merge` prints: the keys of `ep g2 --ring --beam N --json`.
    pub fn json(&self) -> Value {
        beam_result_json(&self.config, &self.result)
    }
}

/// Read the parts and merge them; a usage error for a file that is not a partial result or a
/// set of parts that do not make one beam.
pub fn run(request: &MergeRequest) -> Result<Merged, CliError> {
    let mut config = None;
    let mut parts = Vec::new();
    for path in &request.parts {
        let text = std::fs::read_to_string(path)
            .map_err(|e| CliError::usage(format!("cannot read {}: {e}", path.display())))?;
        let value: Value = serde_json::from_str(&text)
            .map_err(|e| CliError::usage(format!("{}: not JSON: {e}", path.display())))?;
        let (c, part) =
            partial_from_json(&value).map_err(|e| e.context(path.display().to_string()))?;
        config.get_or_insert(c);
        parts.push(part);
    }
    let config = config.ok_or_else(|| CliError::usage("give at least one part".to_string()))?;
    let sums = merge_partials(&parts)?;
    let result = beam_result(&config, &sums)?;
    Ok(Merged { config, result })
}

/// `ep merge`: print [`Merged::json`].
#[cfg(feature = "cli")]
pub fn main(request: &MergeRequest) -> Result<(), CliError> {
    say!("{}", run(request)?.json());
    Ok(())
}
