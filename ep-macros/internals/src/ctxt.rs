//! The error context: every check reports into one [`Ctxt`], so that a declaration with several
//! independent mistakes gets all of them at once (as serde_derive's `Ctxt` does), each a
//! `syn::Error` at the offending tokens.
//!
//! The passes are gated (see [`crate::check`]): a later pass runs only when the passes it depends
//! on found nothing, so one mistake never produces a cascade of follow-up errors.
//!
//! Like serde_derive's, a `Ctxt` must be consumed by [`Ctxt::finish`]: one dropped unchecked
//! would lose its errors, which is a bug in the macro, so in debug builds the drop panics.

use std::cell::RefCell;
use std::fmt::Display;

use proc_macro2::Span;
use quote::ToTokens;

/// Collects `syn::Error`s; [`Ctxt::finish`] combines them into one.
pub struct Ctxt {
    /// `None` once [`Ctxt::finish`] took them.
    errors: RefCell<Option<Vec<syn::Error>>>,
}

impl Default for Ctxt {
    fn default() -> Self {
        Ctxt {
            errors: RefCell::new(Some(Vec::new())),
        }
    }
}

impl Drop for Ctxt {
    fn drop(&mut self) {
        if cfg!(debug_assertions) && !std::thread::panicking() && self.errors.get_mut().is_some() {
            panic!("internal error in #[euler_poincare]: an error context was dropped without `finish()`");
        }
    }
}

impl Ctxt {
    /// An empty context.
    pub fn new() -> Self {
        Ctxt::default()
    }

    fn push(&self, err: syn::Error) {
        self.errors
            .borrow_mut()
            .as_mut()
            .expect("errors are reported before `finish()`")
            .push(err);
    }

    /// Report `msg` at the span of `tokens` (its first to last token).
    pub fn error_spanned_by<T: ToTokens, M: Display>(&self, tokens: T, msg: M) {
        self.push(syn::Error::new_spanned(tokens.into_token_stream(), msg));
    }

    /// Report `msg` at `span`.
    pub fn error_at<M: Display>(&self, span: Span, msg: M) {
        self.push(syn::Error::new(span, msg));
    }

    /// Report an error produced elsewhere (a parse error, say).
    pub fn syn_error(&self, err: syn::Error) {
        self.push(err);
    }

    /// How many errors so far; passes compare counts before and after to gate later passes.
    pub fn error_count(&self) -> usize {
        self.errors.borrow().as_ref().map_or(0, Vec::len)
    }

    /// Whether any error was reported.
    pub fn has_errors(&self) -> bool {
        self.error_count() > 0
    }

    /// `Ok(())` if nothing was reported, otherwise all errors combined into one `syn::Error`
    /// (which renders as one `compile_error!` per reported error).
    pub fn finish(self) -> syn::Result<()> {
        let errors = self.errors.borrow_mut().take().unwrap_or_default();
        let mut errors = errors.into_iter();
        match errors.next() {
            None => Ok(()),
            Some(mut first) => {
                for e in errors {
                    first.combine(e);
                }
                Err(first)
            }
        }
    }
}

/// Levenshtein distance, for "did you mean" suggestions.
fn edit_distance(a: &str, b: &str) -> usize {
    let b: Vec<char> = b.chars().collect();
    let mut prev: Vec<usize> = (0..=b.len()).collect();
    for (i, ca) in a.chars().enumerate() {
        let mut cur = vec![i + 1; b.len() + 1];
        for (j, cb) in b.iter().enumerate() {
            let sub = prev[j] + usize::from(ca != *cb);
            cur[j + 1] = sub.min(prev[j + 1] + 1).min(cur[j] + 1);
        }
        prev = cur;
    }
    prev[b.len()]
}

/// The candidate closest to `name`, if it is close enough to be a plausible typo (a
/// case-insensitive match, or an edit distance of at most one third of the length, at least 1)
/// and no other candidate is as close: `e4` among `e1, e2, e3` suggests nothing.
pub fn closest<'a, I>(name: &str, candidates: I) -> Option<&'a str>
where
    I: IntoIterator<Item = &'a str>,
{
    let lower = name.to_lowercase();
    let limit = (name.chars().count() / 3).max(1);
    let mut best: Option<(usize, &'a str)> = None;
    let mut tied = false;
    for c in candidates {
        if c == name {
            continue;
        }
        let d = if c.to_lowercase() == lower {
            0
        } else {
            edit_distance(name, c)
        };
        if d > limit {
            continue;
        }
        match best {
            Some((bd, _)) if d > bd => {}
            Some((bd, b)) if d == bd => tied |= b != c,
            _ => {
                best = Some((d, c));
                tied = false;
            }
        }
    }
    best.filter(|_| !tied).map(|(_, c)| c)
}

/// `"; did you mean `x`?"` or nothing.
pub fn did_you_mean<'a, I>(name: &str, candidates: I) -> String
where
    I: IntoIterator<Item = &'a str>,
{
    match closest(name, candidates) {
        Some(c) => format!("; did you mean `{c}`?"),
        None => String::new(),
    }
}

/// `a, b and c` with backticks, for messages listing what is allowed.
pub fn list<S: AsRef<str>>(items: &[S]) -> String {
    let quoted: Vec<String> = items.iter().map(|s| format!("`{}`", s.as_ref())).collect();
    match quoted.len() {
        0 => "none".to_string(),
        1 => quoted[0].clone(),
        n => format!("{} and {}", quoted[..n - 1].join(", "), quoted[n - 1]),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn collects_all_errors() {
        let cx = Ctxt::new();
        cx.error_at(Span::call_site(), "first");
        cx.error_at(Span::call_site(), "second");
        assert_eq!(cx.error_count(), 2);
        let err = cx.finish().unwrap_err();
        let msgs: Vec<String> = err.into_iter().map(|e| e.to_string()).collect();
        assert_eq!(msgs, ["first", "second"]);
    }

    #[test]
    fn empty_context_is_ok() {
        assert!(Ctxt::new().finish().is_ok());
    }

    #[test]
    #[cfg(debug_assertions)]
    #[should_panic(expected = "dropped without `finish()`")]
    fn a_context_dropped_unchecked_is_a_bug() {
        let cx = Ctxt::new();
        cx.error_at(Span::call_site(), "lost");
        drop(cx);
    }

    #[test]
    fn suggestions() {
        assert_eq!(edit_distance("kitten", "sitting"), 3);
        assert_eq!(closest("w4", ["w1", "p1", "g1"]), Some("w1"));
        assert_eq!(
            closest("e4", ["e1", "e2", "e3"]),
            None,
            "a tie suggests nothing"
        );
        assert_eq!(closest("ww3", ["w1", "w2", "w3"]), Some("w3"));
        assert_eq!(
            closest("Lagrangian", ["lagrangian", "velocity"]),
            Some("lagrangian")
        );
        assert_eq!(closest("zzz", ["velocity", "momentum"]), None);
        assert_eq!(
            did_you_mean("momentun", ["momentum"]),
            "; did you mean `momentum`?"
        );
        assert_eq!(list(&["a", "b", "c"]), "`a`, `b` and `c`");
    }
}
