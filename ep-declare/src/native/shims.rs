//! The Rust functions native code calls: each is the very expression the generated Rust and
//! the tape evaluate (`x.powi(k)`, [`Func::apply`]), compiled into this crate with the
//! C calling convention so that Cranelift's code can call it by address. Native code
//! therefore rounds exactly as they do: the same machine code computes `sin`, `exp`, ... and
//! the power (`powi` with an exponent known only at run time, as in the tape's interpreter,
//! which the twin tests check against the macro's code bit for bit).

use ep_macros_internals::symbolic::Func;

/// `x.powi(k)`.
pub(super) extern "C" fn powi(x: f64, k: i32) -> f64 {
    x.powi(k)
}

extern "C" fn sin(x: f64) -> f64 {
    Func::Sin.apply(x)
}

extern "C" fn cos(x: f64) -> f64 {
    Func::Cos.apply(x)
}

extern "C" fn exp(x: f64) -> f64 {
    Func::Exp.apply(x)
}

extern "C" fn ln(x: f64) -> f64 {
    Func::Ln.apply(x)
}

/// The address of the shim computing `f`, or `None` for a function native code computes with
/// one instruction (`sqrt`, correctly rounded by IEEE 754 as Rust's `f64::sqrt` is).
pub(super) fn call(f: Func) -> Option<extern "C" fn(f64) -> f64> {
    match f {
        Func::Sin => Some(sin),
        Func::Cos => Some(cos),
        Func::Exp => Some(exp),
        Func::Ln => Some(ln),
        Func::Sqrt => None,
    }
}
