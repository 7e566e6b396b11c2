//! A beam run that is stopped by SIGTERM at any moment and resumed from its checkpoint ends
//! with the result of a run that never stopped, in every key but the timings.

use std::process::{Command, Stdio};
use std::time::Duration;

use serde_json::Value;

use crate::support::{scratch, stderr};

/// A beam of a few seconds (about 400,000 particle-turns), long enough that five stops of at
/// most half a second each leave work for the next run.
const BEAM: [&str; 16] = [
    "g2",
    "--particle",
    "muon",
    "--magic",
    "--ring",
    "--beam",
    "4096",
    "--turns",
    "100",
    "--sigma-delta",
    "0.001",
    "--sigma-y",
    "0.001",
    "--threads",
    "2",
    "--json",
];

/// The result without the keys that measure time (they differ between any two runs).
fn without_timings(mut v: Value) -> Value {
    let m = v.as_object_mut().expect("a JSON object");
    for key in ["wall_seconds", "particle_turns_per_second"] {
        assert!(m.remove(key).is_some(), "no `{key}` in {m:?}");
    }
    v
}

#[test]
fn a_beam_stopped_by_sigterm_and_resumed_equals_an_uninterrupted_run() {
    let dir = scratch("checkpoint");
    let o = Command::new(env!("CARGO_BIN_EXE_ep"))
        .args(BEAM)
        .current_dir(&dir)
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", stderr(&o));
    let reference = without_timings(serde_json::from_slice(&o.stdout).unwrap());

    let checkpoint = dir.join("beam.checkpoint.json");
    let mut interruptions = 0;
    let mut result = None;
    // Stop points 120 to 480 ms after each start (a fixed pseudo-random sequence, so every run
    // of this test is the same test); the uninterrupted run takes several seconds.
    let delays_ms = [230, 120, 370, 170, 290, 480, 190, 330, 130, 410];
    for (k, delay) in delays_ms.iter().cycle().take(40).enumerate() {
        let mut args: Vec<String> = BEAM.iter().map(|s| s.to_string()).collect();
        args.push("--checkpoint".into());
        args.push(checkpoint.display().to_string());
        if checkpoint.exists() {
            args.push("--resume".into());
            args.push(checkpoint.display().to_string());
        }
        let child = Command::new(env!("CARGO_BIN_EXE_ep"))
            .args(&args)
            .current_dir(&dir)
            .stdout(Stdio::piped())
            .stderr(Stdio::piped())
            .spawn()
            .unwrap();
        if interruptions < 5 {
            std::thread::sleep(Duration::from_millis(*delay));
            let _ = Command::new("kill")
                .args(["-TERM", &child.id().to_string()])
                .status();
        }
        let o = child.wait_with_output().unwrap();
        match o.status.code() {
            Some(3) => {
                interruptions += 1;
                let err = stderr(&o);
                assert!(err.contains("--resume"), "run {k}: {err}");
                assert!(
                    checkpoint.exists(),
                    "run {k}: interrupted without a checkpoint"
                );
            }
            Some(0) => {
                result = Some(serde_json::from_slice::<Value>(&o.stdout).unwrap());
                break;
            }
            other => panic!("run {k}: exit status {other:?}: {}", stderr(&o)),
        }
    }
    assert!(interruptions >= 5, "only {interruptions} interruptions");
    let result = without_timings(result.expect("the resumed runs finished"));
    assert_eq!(result, reference, "after {interruptions} interruptions");

    // A checkpoint of other flags (another seed) is refused, naming why.
    let mut other: Vec<&str> = BEAM.to_vec();
    other.extend(["--seed", "2"]);
    let path = checkpoint.display().to_string();
    other.extend(["--resume", &path]);
    let o = Command::new(env!("CARGO_BIN_EXE_ep"))
        .args(&other)
        .current_dir(&dir)
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(
        stderr(&o).contains("other flags or another seed"),
        "{}",
        stderr(&o)
    );
}
