//! [`DeclareError`]: the checker's message and where in the declaration's text it points.

use std::fmt;

/// A declaration that was refused: the message of the check that failed (the same text the
/// macro reports as a compile error) and the position it points at in the declaration's text,
/// 1-based line and column (column counted in characters).
///
/// The checks report every independent mistake they find, as the macro does (one compile
/// error each): the first is this error's own message and position, the others are in
/// [`DeclareError::more`], in the order the macro prints them.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct DeclareError {
    /// What is wrong and what holds instead.
    pub message: String,
    /// 1-based line in the text.
    pub line: usize,
    /// 1-based column (characters) in that line.
    pub column: usize,
    /// The further independent mistakes, each with its own position (empty for most).
    pub more: Vec<DeclareError>,
}

impl DeclareError {
    /// An error at `span` (a span of the tokens parsed from the declaration's text).
    pub fn at(span: proc_macro2::Span, message: impl Into<String>) -> Self {
        let start = span.start();
        DeclareError {
            message: message.into(),
            line: start.line.max(1),
            column: start.column + 1,
            more: Vec::new(),
        }
    }

    /// The errors in `err` (the checks report every independent mistake): the first, the one
    /// the user reads first in the macro's output too, with the others in `more`.
    pub fn from_syn(err: syn::Error) -> Self {
        let mut all = err
            .into_iter()
            .map(|e| DeclareError::at(e.span(), e.to_string()));
        match all.next() {
            Some(mut first) => {
                first.more = all.collect();
                first
            }
            None => DeclareError::at(proc_macro2::Span::call_site(), "invalid declaration"),
        }
    }
}

/// `line L, column C: message`, then ` (and K more: line .., column ..: ..; ..)` when there
/// are further mistakes: one line, as the command line prints it.
impl fmt::Display for DeclareError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "line {}, column {}: {}",
            self.line, self.column, self.message
        )?;
        if self.more.is_empty() {
            return Ok(());
        }
        write!(f, " (and {} more: ", self.more.len())?;
        for (k, e) in self.more.iter().enumerate() {
            if k > 0 {
                f.write_str("; ")?;
            }
            write!(f, "line {}, column {}: {}", e.line, e.column, e.message)?;
        }
        f.write_str(")")
    }
}

impl std::error::Error for DeclareError {}
