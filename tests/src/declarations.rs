//! The attribute text of a `#[euler_poincare(...)]` declaration in a source file, for the tests
//! and benchmarks that declare the same system at run time (`ep_declare::declare`): read from
//! the source the macro compiled, so both sides are exactly the same declaration.

/// The text inside the first `#[euler_poincare(...)]` at or after byte `from` of `source`,
/// with the 1-based line and column in `source` where it starts; `None` without one or when
/// its parentheses do not close.
pub fn attribute_after(source: &str, from: usize) -> Option<(String, usize, usize)> {
    let key = "#[euler_poincare(";
    let open = from + source[from..].find(key)? + key.len();
    let mut depth = 1;
    for (k, c) in source[open..].char_indices() {
        match c {
            '(' => depth += 1,
            ')' => {
                depth -= 1;
                if depth == 0 {
                    let before = &source[..open];
                    let line = before.matches('\n').count() + 1;
                    let line_start = before.rfind('\n').map_or(0, |p| p + 1);
                    let column = before[line_start..].chars().count() + 1;
                    return Some((source[open..open + k].to_string(), line, column));
                }
            }
            _ => {}
        }
    }
    None
}

/// The text of the `#[euler_poincare(...)]` in front of `pub struct NAME` in `source`.
pub fn attribute_of(source: &str, name: &str) -> Option<String> {
    let at = source.find(&format!("pub struct {name} "))?;
    let start = source[..at].rfind("#[euler_poincare(")?;
    attribute_after(source, start).map(|(text, _, _)| text)
}
