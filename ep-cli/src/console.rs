//! Writing to the terminal without panicking (feature `cli`): [`emit`] and the `say!`,
//! `say_raw!` and `note!` macros every command's front end prints through (a closed pipe, as in
//! `ep list | head -1`, must not panic the way `println!` does). The library itself prints
//! nothing.

use std::io::Write as _;

/// Write to stdout, ignoring a reader that has gone away (`ep list | head -1` must not panic).
pub fn emit(text: &str) {
    let _ = std::io::stdout().lock().write_all(text.as_bytes());
}

/// `println!` through [`emit`].
macro_rules! say {
    () => { $crate::console::emit("\n") };
    ($($t:tt)*) => { $crate::console::emit(&format!("{}\n", format_args!($($t)*))) };
}

/// `print!` through [`emit`].
macro_rules! say_raw {
    ($($t:tt)*) => { $crate::console::emit(&format!($($t)*)) };
}

/// `eprintln!` that cannot panic.
macro_rules! note {
    ($($t:tt)*) => {{
        use std::io::Write as _;
        let _ = writeln!(std::io::stderr(), $($t)*);
    }};
}
