//! One generated method's body from its description ([`crate::methods::Method`]): its
//! prologue (the velocity, and a Jacobian's derivative of it), then its outputs after CSE.

use proc_macro2::TokenStream;

use super::body::Body;
use super::sources::Sources;
use super::velocity;
use crate::derive::Derived;
use crate::methods::{Method, Prologue, VelocityForm};
use crate::symbolic::{Expr, Pool};

/// The statements of `m`'s body and one expression per output, its inputs read from
/// `sources` (the state, and the inputs and time of a controlled system) and the velocity
/// obtained as `form` says.
pub fn body(
    d: &mut Derived,
    form: &VelocityForm,
    sources: &Sources,
    m: &Method,
) -> (TokenStream, Vec<TokenStream>) {
    let Derived {
        pool,
        syms,
        param_jacobian,
        ..
    } = d;
    let source = |_: &Pool, e: Expr| sources.get(&e).cloned();
    let mut body = Body::new(pool, &source);
    let big_n = syms.state().len();
    match m.prologue {
        Prologue::None => {}
        Prologue::Velocity => velocity::prologue(&mut body, form, &syms.velocity, big_n, false),
        Prologue::VelocityAndDerivative => {
            velocity::prologue(&mut body, form, &syms.velocity, big_n, true)
        }
        Prologue::VelocityAndParameterDerivative => {
            velocity::prologue(&mut body, form, &syms.velocity, big_n, false);
            if let Some(implicit) = &param_jacobian.implicit {
                velocity::bind_dxi_dp(&mut body, implicit);
            }
        }
    }
    let outs = body.compute(&m.outputs);
    (body.finish(), outs)
}
