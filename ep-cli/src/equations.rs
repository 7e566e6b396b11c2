//! `ep equations`: the equations of a system, as the macro derived and printed them (or, for
//! the hand-written relativistic models, as their modules state them).

use crate::args::EquationsArgs;
use crate::errors::CliError;
use crate::registry;
use crate::system::EquationFormat;

/// Run `ep equations`: a heading and the Unicode equations, or the bare LaTeX (so that it can
/// be pasted or piped as it is).
pub fn run(args: &EquationsArgs) -> Result<(), CliError> {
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
