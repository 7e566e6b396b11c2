//! [`Backend`]: what evaluates a declaration's programs, native code or the tape's
//! interpreter, and the default (`EP_JIT`).

/// What evaluates a declaration: both compute the same values bit for bit (they run the
/// same operations in the same order); native code is several times faster, the tape needs no
/// executable memory and starts a little sooner.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Backend {
    /// Machine code compiled at run time by Cranelift (the default).
    Native,
    /// The register tape's interpreter (`EP_JIT=0`, or where executable memory cannot be
    /// mapped).
    Tape,
}

impl Backend {
    /// The back end new declarations use: [`Backend::Tape`] when the environment variable
    /// `EP_JIT` is `0`, [`Backend::Native`] otherwise.
    pub fn from_env() -> Backend {
        match std::env::var_os("EP_JIT") {
            Some(v) if v == "0" => Backend::Tape,
            _ => Backend::Native,
        }
    }

    /// `native` or `tape`.
    pub fn name(self) -> &'static str {
        match self {
            Backend::Native => "native",
            Backend::Tape => "tape",
        }
    }
}
