//! Files are written whole or not at all: a run killed at any moment leaves the file it was
//! replacing as it was, or the whole new one.

use std::process::Command;
use std::time::Instant;

use crate::support::{ep_in, scratch, stderr};

/// A run whose CSV is large (about 9 MB), so that writing it takes a while.
const RUN: [&str; 10] = [
    "simulate",
    "heavy-top",
    "--method",
    "rk4",
    "--dt",
    "0.001",
    "--t-end",
    "50",
    "--out",
    "run.csv",
];

#[test]
fn a_killed_run_leaves_the_old_file_or_the_whole_new_one() {
    let dir = scratch("atomic");
    // The reference: the whole new file, from a run nobody interrupts (its time sets the
    // moments of the kills below).
    let started = Instant::now();
    let o = ep_in(&dir, &RUN);
    let duration = started.elapsed();
    assert!(o.status.success(), "{}", stderr(&o));
    let whole = std::fs::read(dir.join("run.csv")).unwrap();
    assert!(whole.len() > 1_000_000, "{} bytes", whole.len());
    let old = b"t,old\n0,1\n".to_vec();
    let mut outcomes = (0, 0);
    // Kills spread over the run, the last ones late, where the file is being written.
    for k in 1..=6u32 {
        std::fs::write(dir.join("run.csv"), &old).unwrap();
        let mut child = Command::new(env!("CARGO_BIN_EXE_ep"))
            .args(RUN)
            .current_dir(&dir)
            .stdout(std::process::Stdio::null())
            .stderr(std::process::Stdio::null())
            .spawn()
            .unwrap();
        std::thread::sleep(duration.mul_f64(0.5 + 0.09 * f64::from(k)));
        let _ = child.kill(); // SIGKILL: no handler runs, no clean-up.
        let _ = child.wait();
        let now = std::fs::read(dir.join("run.csv")).unwrap();
        if now == old {
            outcomes.0 += 1;
        } else {
            assert!(
                now == whole,
                "kill {k}: the file is neither the old one nor the whole new one ({} of {} bytes)",
                now.len(),
                whole.len()
            );
            outcomes.1 += 1;
        }
    }
    // And a run that fails (a usage error after the file was prepared is not possible; a
    // missing directory is refused before anything is written) leaves nothing behind.
    let o = ep_in(
        &dir,
        &[
            "simulate",
            "heavy-top",
            "--t-end",
            "1",
            "--out",
            "no-such-dir/run.csv",
        ],
    );
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(!dir.join("no-such-dir").exists());
    eprintln!(
        "kills: {} left the old file, {} the new one",
        outcomes.0, outcomes.1
    );
}
