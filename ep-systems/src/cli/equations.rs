//! `ep equations`: the equations the macro derived, as it printed them.

use super::args::EquationsArgs;
use super::errors::CliError;
use super::registry;
use super::system::EquationFormat;
use crate::relativistic::bmt::Bmt;
use crate::relativistic::charged::ChargedSpinningParticle;
use crate::relativistic::fields::UniformField;
use crate::{FreeSpinningParticle, ReducedChargedParticle};
use ep_core::nalgebra::Vector3;
use ep_core::FirstOrder;

/// The relativistic systems, which have equations but are not (yet) simulated by `ep
/// simulate`: `(name, description, unicode, latex)`.
fn relativistic(name: &str) -> Option<(&'static str, &'static str, String, String)> {
    let wanted = name.trim().to_ascii_lowercase().replace('_', "-");
    match wanted.as_str() {
        "free-spinning-particle" => {
            let p = FreeSpinningParticle::default();
            Some((
                "free-spinning-particle",
                "the seed's free spinning particle on the Poincaré group (first order, derived by the macro)",
                p.info().equations_unicode.to_string(),
                p.equations_latex().to_string(),
            ))
        }
        "reduced-charged-particle" => {
            let p = ReducedChargedParticle::default();
            Some((
                "reduced-charged-particle",
                "the charged spinning particle fully reduced in a homogeneous field (first order, derived by the macro)",
                p.info().equations_unicode.to_string(),
                p.equations_latex().to_string(),
            ))
        }
        "charged-spinning-particle" => {
            let field = UniformField::magnetic(Vector3::z());
            let p = ChargedSpinningParticle::new(1.0, 1.0, 2.0, 0.5, field).ok()?;
            let latex = p.equations_latex().to_string();
            Some((
                "charged-spinning-particle",
                "the seed's force and torque equations in an external field, with the sign correction (hand-derived)",
                latex.clone(),
                latex,
            ))
        }
        "bmt" => {
            let p = Bmt::new(1.0, 1.0, 2.0, UniformField::magnetic(Vector3::z())).ok()?;
            let latex = p.equations_latex().to_string();
            Some((
                "bmt",
                "the Thomas–BMT equation with the Lorentz force",
                latex.clone(),
                latex,
            ))
        }
        _ => None,
    }
}

/// Run `ep equations`: a heading and the Unicode equations, or the bare LaTeX (so that it can
/// be pasted or piped as it is).
pub fn run(args: &EquationsArgs) -> Result<(), CliError> {
    if let Some((name, description, unicode, latex)) = relativistic(&args.system) {
        if args.latex {
            say!("{}", latex.trim_end());
        } else {
            say!("{name}: {description}");
            say!();
            say!("{}", unicode.trim_end());
        }
        return Ok(());
    }
    let sys = registry::find(&args.system)?;
    if args.latex {
        say!("{}", sys.equations(EquationFormat::Latex).trim_end());
    } else {
        say!("{} on {}: {}", sys.name(), sys.algebra(), sys.description());
        say!("state: {}", sys.state_names().join(", "));
        say!();
        say!("{}", sys.equations(EquationFormat::Unicode).trim_end());
    }
    Ok(())
}
