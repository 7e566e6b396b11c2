//! How the `ep` program's failures become Python exceptions.
//!
//! ep-cli already sorts every failure into two kinds ([`ErrorKind`]): input it cannot accept
//! and runs that failed numerically. Python sees the first as `ValueError` (the convention for
//! a value of the right type that is out of its domain) and the second as [`NumericalError`],
//! a `RuntimeError` subclass, because a step budget that ran out or a Newton iteration that
//! did not converge is not the caller's value being wrong but the computation failing; a
//! notebook can catch it and retry with other settings while still seeing bad input loudly.

use ep_cli::errors::{CliError, ErrorKind};
use pyo3::create_exception;
use pyo3::exceptions::{PyRuntimeError, PyValueError};
use pyo3::PyErr;

create_exception!(
    ep,
    NumericalError,
    PyRuntimeError,
    "A correctly specified run failed numerically: the step budget ran out, a Newton iteration \
     did not converge, the state overflowed. A subclass of RuntimeError; bad input raises \
     ValueError instead."
);

/// `message` with every command-line flag (`--max-steps`, `--t-end`) written as the keyword
/// that means it from Python (`max_steps`, `t_end`): ep-cli's messages name the flag to
/// change, and a Python caller should read the keyword instead. A `--` not directly followed by
/// a lowercase letter, or inside a word, is left as it is.
pub fn keyword_names(message: &str) -> String {
    let chars: Vec<char> = message.chars().collect();
    let mut out = String::with_capacity(message.len());
    let mut k = 0;
    while k < chars.len() {
        let starts_flag = chars[k] == '-'
            && chars.get(k + 1) == Some(&'-')
            && chars.get(k + 2).is_some_and(char::is_ascii_lowercase)
            && (k == 0 || !chars[k - 1].is_alphanumeric() && chars[k - 1] != '-');
        if !starts_flag {
            out.push(chars[k]);
            k += 1;
            continue;
        }
        k += 2;
        while let Some(&c) = chars.get(k) {
            if c.is_ascii_lowercase() || c.is_ascii_digit() {
                out.push(c);
            } else if c == '-' && chars.get(k + 1).is_some_and(char::is_ascii_lowercase) {
                out.push('_');
            } else {
                break;
            }
            k += 1;
        }
    }
    out
}

/// `ValueError` for bad input, [`NumericalError`] for a failed run, `KeyboardInterrupt` for a
/// run stopped by a signal, with the flags in the message renamed to `ep.simulate`'s keywords.
pub fn to_py_err(e: CliError) -> PyErr {
    let message = keyword_names(e.message());
    match e.kind {
        ErrorKind::Usage => PyValueError::new_err(message),
        ErrorKind::Numerical => NumericalError::new_err(message),
        ErrorKind::Interrupted => pyo3::exceptions::PyKeyboardInterrupt::new_err(message),
    }
}

/// `ValueError(message)`: bad input found by this crate itself.
pub fn bad_input(message: impl Into<String>) -> PyErr {
    PyValueError::new_err(message.into())
}
