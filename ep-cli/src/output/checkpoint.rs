//! The checkpoint of a beam run (`ep g2 --ring --beam N --checkpoint FILE`): the beam's
//! configuration, the shard, the next particle and the exact sums of the particles before it,
//! as one JSON object, written atomically ([`write_atomically`]) so a run killed while writing
//! leaves the previous checkpoint whole. `--resume FILE` reads it back ([`read`]) and refuses a
//! checkpoint of other flags, another seed, another shard or another version of ep.

use std::path::Path;

use ep_core::ensemble::Shard;
use ep_systems::relativistic::ring::{BeamConfig, BeamProgress, BeamSums};
use serde_json::{json, Value};

use super::beam::{beam_config_from_json, beam_config_json, VERSION};
use super::files::write_atomically;
use crate::errors::CliError;

/// The marker of a checkpoint file.
pub const CHECKPOINT_KIND: &str = "ep g2 --ring --beam checkpoint";

/// `progress` of the run of `config` as JSON.
pub fn to_json(config: &BeamConfig, progress: &BeamProgress) -> Value {
    json!({
        "kind": CHECKPOINT_KIND,
        "version": VERSION,
        "config": beam_config_json(config),
        "shard": progress.shard.to_string(),
        "next": progress.next,
        "sums": progress.sums.encode(),
    })
}

/// Write `progress` to `path`, atomically.
pub fn write(path: &Path, config: &BeamConfig, progress: &BeamProgress) -> Result<(), CliError> {
    write_atomically(path, to_json(config, progress).to_string().as_bytes())
}

fn refused(path: &Path, why: impl std::fmt::Display) -> CliError {
    CliError::usage(format!("--resume `{}`: {why}", path.display()))
}

/// Read the checkpoint at `path` for `shard` of `config`'s beam.
pub fn read(path: &Path, config: &BeamConfig, shard: Shard) -> Result<BeamProgress, CliError> {
    let text = std::fs::read_to_string(path).map_err(|e| refused(path, e))?;
    let v: Value =
        serde_json::from_str(&text).map_err(|e| refused(path, format!("not JSON ({e})")))?;
    if v.get("kind").and_then(Value::as_str) != Some(CHECKPOINT_KIND) {
        return Err(refused(path, "not a checkpoint of `ep g2 --ring --beam`"));
    }
    let version = v.get("version").and_then(Value::as_str).unwrap_or("none");
    if version != VERSION {
        return Err(refused(
            path,
            format!("written by ep {version}, this is ep {VERSION}"),
        ));
    }
    let theirs = beam_config_from_json(v.get("config").unwrap_or(&Value::Null))
        .map_err(|e| refused(path, e.message()))?;
    if theirs.fingerprint() != config.fingerprint() {
        return Err(refused(
            path,
            "it was written by a run with other flags or another seed",
        ));
    }
    let field = |key: &str| {
        v.get(key)
            .ok_or_else(|| refused(path, format!("no `{key}`")))
    };
    let shard_text = field("shard")?.as_str().unwrap_or("");
    let their_shard: Shard = shard_text
        .parse()
        .map_err(|_| refused(path, format!("bad shard `{shard_text}`")))?;
    let next = field("next")?
        .as_u64()
        .ok_or_else(|| refused(path, "bad `next`"))?;
    let sums =
        BeamSums::decode(field("sums")?.as_str().unwrap_or("")).map_err(|e| refused(path, e))?;
    let progress = BeamProgress {
        shard: their_shard,
        next,
        sums,
    };
    progress
        .check(config, shard)
        .map_err(|e| refused(path, e))?;
    Ok(progress)
}
