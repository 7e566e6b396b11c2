//! `ep equations`: the equations of a system, as the macro derived and printed them (or, for
//! the hand-written relativistic models, as their modules state them), in readable Unicode and
//! in LaTeX; the Python package's `ep.equations` returns both.

use crate::errors::CliError;
use crate::interface::EquationFormat;
use crate::systems;

/// Which system's equations.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct EquationsRequest {
    /// The system, as `ep list` names it.
    pub system: String,
}

/// A system's equations, both renderings.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Equations {
    /// The system's name.
    pub name: &'static str,
    /// Its algebra.
    pub algebra: String,
    /// One line on what it is.
    pub description: &'static str,
    /// The state components' names.
    pub state_names: Vec<&'static str>,
    /// The equations in readable Unicode.
    pub unicode: String,
    /// The equations in LaTeX.
    pub latex: String,
}

impl Equations {
    /// What `ep equations` prints: a heading and the Unicode equations, or with `--latex` the
    /// bare LaTeX (so that it can be pasted or piped as it is).
    pub fn text(&self, format: EquationFormat) -> String {
        match format {
            EquationFormat::Latex => format!("{}\n", self.latex.trim_end()),
            EquationFormat::Unicode => format!(
                "{} on {}: {}\nstate: {}\n\n{}\n",
                self.name,
                self.algebra,
                self.description,
                self.state_names.join(", "),
                self.unicode.trim_end()
            ),
        }
    }
}

/// The equations of the requested system (a usage error with the closest names for an
/// unknown one).
pub fn run(request: &EquationsRequest) -> Result<Equations, CliError> {
    let sys = systems::find(&request.system)?;
    Ok(Equations {
        name: sys.name(),
        algebra: sys.algebra(),
        description: sys.description(),
        state_names: sys.state_names(),
        unicode: sys.equations(EquationFormat::Unicode),
        latex: sys.equations(EquationFormat::Latex),
    })
}

/// `ep equations SYSTEM [--latex]`: print [`Equations::text`].
#[cfg(feature = "cli")]
pub fn main(request: &EquationsRequest, format: EquationFormat) -> Result<(), CliError> {
    say_raw!("{}", run(request)?.text(format));
    Ok(())
}
