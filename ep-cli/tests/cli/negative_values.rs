//! Every flag that takes a value takes a negative number as that value: `-0.002` after
//! `--momentum-offset` is the offset, not an unknown short flag. Walks the real clap command
//! (the one `ep` parses with), so a flag added later is covered without being listed here.

use clap::error::ErrorKind;

/// Each subcommand's flags that take a value, as (subcommand, long name).
fn flags_with_values() -> Vec<(String, String)> {
    let cmd = ep_cli::cli::command();
    let mut flags = Vec::new();
    for sub in cmd.get_subcommands() {
        for arg in sub.get_arguments() {
            let takes_value = arg.get_action().takes_values();
            if let (true, Some(long)) = (takes_value, arg.get_long()) {
                flags.push((sub.get_name().to_string(), long.to_string()));
            }
        }
    }
    flags
}

#[test]
fn every_flag_with_a_value_accepts_a_negative_number() {
    let flags = flags_with_values();
    // The walk found the flags the complaint was about (so it cannot pass by finding none).
    for (sub, long) in [("g2", "momentum-offset"), ("g2", "radial-amplitude")] {
        assert!(
            flags.iter().any(|(s, l)| s == sub && l == long),
            "ep {sub} --{long} not found among {} flags",
            flags.len()
        );
    }
    assert!(flags.len() >= 40, "only {} flags with values", flags.len());
    let mut refused = Vec::new();
    for (sub, long) in &flags {
        for value in ["-0.002", "-1", "-1e-3"] {
            let flag = format!("--{long}");
            let result = ep_cli::cli::command().try_get_matches_from(["ep", sub, &flag, value]);
            if let Err(e) = result {
                let text = e.to_string();
                // A value the flag refuses (a negative step, say) is the flag's own check,
                // with its own message; what must not happen is the value read as a flag.
                let misread = e.kind() == ErrorKind::UnknownArgument
                    || text.contains(&format!("unexpected argument '{value}'"))
                    || (e.kind() == ErrorKind::InvalidValue
                        && text.contains("a value is required"));
                if misread {
                    refused.push(format!(
                        "ep {sub} {flag} {value}: {}",
                        text.lines().next().unwrap_or("")
                    ));
                }
            }
        }
    }
    assert!(
        refused.is_empty(),
        "negative values read as flags:\n{}",
        refused.join("\n")
    );
}
