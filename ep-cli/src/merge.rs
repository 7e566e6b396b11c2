//! `ep merge PARTS...`: the partial results of beam shards combined into the full beam's result,
//! exactly (bit for bit) what the unsharded run prints (without its timing).

use crate::args::MergeArgs;
use crate::beam_json::{beam_result_json, partial_from_json};
use crate::errors::CliError;
use ep_systems::relativistic::ring::{beam_result, merge_partials};

/// Run `ep merge`.
pub fn run(args: &MergeArgs) -> Result<(), CliError> {
    let mut config = None;
    let mut parts = Vec::new();
    for path in &args.parts {
        let text = std::fs::read_to_string(path)
            .map_err(|e| CliError::usage(format!("cannot read {}: {e}", path.display())))?;
        let value: serde_json::Value = serde_json::from_str(&text)
            .map_err(|e| CliError::usage(format!("{}: not JSON: {e}", path.display())))?;
        let (c, part) =
            partial_from_json(&value).map_err(|e| e.context(path.display().to_string()))?;
        config.get_or_insert(c);
        parts.push(part);
    }
    let config = config.ok_or_else(|| CliError::usage("give at least one part".to_string()))?;
    let sums = merge_partials(&parts)?;
    let result = beam_result(&config, &sums)?;
    say!("{}", beam_result_json(&config, &result));
    Ok(())
}
