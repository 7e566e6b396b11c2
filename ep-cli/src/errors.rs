//! What the `ep` program reports when something goes wrong, and with which exit status.
//!
//! Every failure is one line on stderr and a status a script can branch on: 2 for input the
//! program cannot accept (unknown names, malformed numbers, settings out of their domain,
//! unwritable paths), 1 for a run that was set up correctly but failed numerically (an
//! [`ep_core::Error`] such as a Newton iteration that did not converge). For names the message
//! carries the closest valid ones, because a typo is the usual cause.

use std::fmt;

/// Exit status for bad input.
pub const EXIT_USAGE: u8 = 2;
/// Exit status for a numerical failure of a correctly specified run.
pub const EXIT_NUMERICAL: u8 = 1;
/// Exit status for a run stopped by SIGTERM or SIGINT after writing its checkpoint (so a batch
/// system can tell "requeue me" from a failure).
pub const EXIT_INTERRUPTED: u8 = 3;

/// Which of the two kinds of failure this is.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ErrorKind {
    /// The input cannot be accepted (exit status [`EXIT_USAGE`]).
    Usage,
    /// The run failed numerically (exit status [`EXIT_NUMERICAL`]).
    Numerical,
    /// The run was stopped by a signal and left a checkpoint (exit status
    /// [`EXIT_INTERRUPTED`]).
    Interrupted,
}

/// A failure of the `ep` program: a kind and a one-line message.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct CliError {
    /// Usage or numerical.
    pub kind: ErrorKind,
    message: String,
}

impl CliError {
    /// Bad input.
    pub fn usage(message: impl Into<String>) -> Self {
        CliError {
            kind: ErrorKind::Usage,
            message: one_line(message.into()),
        }
    }

    /// A numerical failure.
    pub fn numerical(message: impl Into<String>) -> Self {
        CliError {
            kind: ErrorKind::Numerical,
            message: one_line(message.into()),
        }
    }

    /// A run stopped by a signal, its checkpoint written.
    pub fn interrupted(message: impl Into<String>) -> Self {
        CliError {
            kind: ErrorKind::Interrupted,
            message: one_line(message.into()),
        }
    }

    /// The message, guaranteed to be a single line.
    pub fn message(&self) -> &str {
        &self.message
    }

    /// The process exit status for this error.
    pub fn exit_code(&self) -> u8 {
        match self.kind {
            ErrorKind::Usage => EXIT_USAGE,
            ErrorKind::Numerical => EXIT_NUMERICAL,
            ErrorKind::Interrupted => EXIT_INTERRUPTED,
        }
    }

    /// The same error with `context` (e.g. the system's name) in front of the message.
    pub fn context(self, context: impl fmt::Display) -> Self {
        CliError {
            kind: self.kind,
            message: format!("{context}: {}", self.message),
        }
    }
}

impl fmt::Display for CliError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.message)
    }
}

impl std::error::Error for CliError {}

impl From<ep_core::Error> for CliError {
    /// Settings out of their domain are the user's input (status 2); everything else ep-core
    /// reports is a failure of the run itself (status 1).
    fn from(e: ep_core::Error) -> Self {
        match e {
            ep_core::Error::InvalidSetting { .. } | ep_core::Error::UnknownParameter { .. } => {
                CliError::usage(e.to_string())
            }
            _ => CliError::numerical(e.to_string()),
        }
    }
}

/// Collapse a multi-line message into one line, so stderr always gets exactly one.
fn one_line(message: String) -> String {
    if !message.contains('\n') {
        return message;
    }
    message
        .lines()
        .map(str::trim)
        .filter(|l| !l.is_empty())
        .collect::<Vec<_>>()
        .join("; ")
}

/// "unknown {what} `given`; did you mean `a`? (valid: a, b, c)".
pub fn unknown_name(what: &str, given: &str, valid: &[&str]) -> CliError {
    let close = closest(given, valid);
    let hint = match close.as_slice() {
        [] => String::new(),
        [one] => format!("; did you mean `{one}`?"),
        many => format!(
            "; did you mean {}?",
            many.iter()
                .map(|n| format!("`{n}`"))
                .collect::<Vec<_>>()
                .join(" or ")
        ),
    };
    let list = if valid.is_empty() {
        "none".to_string()
    } else {
        valid.join(", ")
    };
    CliError::usage(format!("unknown {what} `{given}`{hint} (valid: {list})"))
}

/// The valid names closest to `given`: those at the smallest edit distance when it is small
/// against the name's length (at most 2, or a third of the length), else those that contain
/// `given` or that it contains (e.g. `heavy` for `heavy-top`). Case-insensitive; `_` counts
/// as `-`.
pub fn closest<'a>(given: &str, valid: &[&'a str]) -> Vec<&'a str> {
    let norm = |s: &str| s.to_ascii_lowercase().replace('_', "-");
    let g = norm(given);
    let distances: Vec<(usize, &'a str)> = valid
        .iter()
        .map(|&v| (levenshtein(&g, &norm(v)), v))
        .collect();
    let threshold = 2.max(g.chars().count() / 3);
    if let Some(best) = distances
        .iter()
        .map(|&(d, _)| d)
        .min()
        .filter(|&d| d <= threshold)
    {
        return distances
            .iter()
            .filter(|&&(d, _)| d == best)
            .map(|&(_, v)| v)
            .collect();
    }
    if g.is_empty() {
        return Vec::new();
    }
    valid
        .iter()
        .copied()
        .filter(|v| {
            let n = norm(v);
            n.contains(&g) || g.contains(&n)
        })
        .collect()
}

/// The Levenshtein distance (insertions, deletions, substitutions) between two strings, by
/// characters.
pub fn levenshtein(a: &str, b: &str) -> usize {
    let b: Vec<char> = b.chars().collect();
    let mut row: Vec<usize> = (0..=b.len()).collect();
    for (i, ca) in a.chars().enumerate() {
        let mut diagonal = row[0];
        row[0] = i + 1;
        for (j, &cb) in b.iter().enumerate() {
            let substitute = diagonal + usize::from(ca != cb);
            diagonal = row[j + 1];
            row[j + 1] = substitute.min(row[j] + 1).min(row[j + 1] + 1);
        }
    }
    row[b.len()]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn levenshtein_textbook_cases() {
        // kitten -> sitting: 3 (two substitutions, one insertion), the classic example.
        assert_eq!(levenshtein("kitten", "sitting"), 3);
        assert_eq!(levenshtein("", "abc"), 3);
        assert_eq!(levenshtein("abc", "abc"), 0);
        assert_eq!(levenshtein("flaw", "lawn"), 2);
    }

    #[test]
    fn closest_prefers_small_edits_then_containment() {
        let systems = ["free-rigid-body", "heavy-top", "lagrange-top", "kirchhoff"];
        assert_eq!(closest("heavy-tp", &systems), vec!["heavy-top"]);
        assert_eq!(closest("heavy_top", &systems), vec!["heavy-top"]);
        assert_eq!(closest("lagrange", &systems), vec!["lagrange-top"]);
        assert_eq!(closest("pendulum", &systems), Vec::<&str>::new());
        assert_eq!(
            closest("i4", &["i1", "i2", "i3", "m"]),
            vec!["i1", "i2", "i3"]
        );
    }

    #[test]
    fn unknown_name_is_one_line_with_hint_and_list() {
        let e = unknown_name("parameter", "i9", &["i1", "m"]);
        assert_eq!(e.exit_code(), EXIT_USAGE);
        assert_eq!(
            e.message(),
            "unknown parameter `i9`; did you mean `i1`? (valid: i1, m)"
        );
    }

    #[test]
    fn messages_are_single_lines_and_ep_core_errors_are_classified() {
        assert_eq!(CliError::usage("a\n\n  b\n").message(), "a; b");
        let newton = ep_core::Error::NewtonDidNotConverge {
            t: 0.0,
            step: 1,
            h: 1.0,
            residual: 1.0,
            iterations: 100,
        };
        assert_eq!(CliError::from(newton).exit_code(), EXIT_NUMERICAL);
        let bad = ep_core::Error::invalid("dt", -1.0, "must be finite and > 0");
        assert_eq!(CliError::from(bad).exit_code(), EXIT_USAGE);
    }
}
