//! [`DeclareError`]: the checker's message and where in the declaration's text it points.

use std::fmt;

/// A declaration that was refused: the message of the check that failed (the same text the
/// macro reports as a compile error) and the position it points at in the declaration's text,
/// 1-based line and column (column counted in characters).
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct DeclareError {
    /// What is wrong and what holds instead.
    pub message: String,
    /// 1-based line in the text.
    pub line: usize,
    /// 1-based column (characters) in that line.
    pub column: usize,
}

impl DeclareError {
    /// An error at `span` (a span of the tokens parsed from the declaration's text).
    pub fn at(span: proc_macro2::Span, message: impl Into<String>) -> Self {
        let start = span.start();
        DeclareError {
            message: message.into(),
            line: start.line.max(1),
            column: start.column + 1,
        }
    }

    /// The first of the errors in `err` (the checks report every independent mistake; the
    /// first is the one the user reads first in the macro's output too).
    pub fn from_syn(err: syn::Error) -> Self {
        let first = err.into_iter().next();
        match first {
            Some(e) => DeclareError::at(e.span(), e.to_string()),
            None => DeclareError::at(proc_macro2::Span::call_site(), "invalid declaration"),
        }
    }
}

impl fmt::Display for DeclareError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "line {}, column {}: {}",
            self.line, self.column, self.message
        )
    }
}

impl std::error::Error for DeclareError {}
