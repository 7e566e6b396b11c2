//! `ep export`: a system's equations as C source, plain or behind CasADi's external-function
//! interface (`ep_declare::export`). A built-in system exports from the declaration text its
//! macro recorded (`SystemInfo::declaration`) with its struct's fields as the parameters, in
//! field order; a declaration file from its text, parameters in order of first use. The files
//! are `DIR/NAME.h` and `DIR/NAME.c`, NAME the system's name or the file's stem with `-` (and
//! anything else a C name cannot hold) as `_`.

use std::path::{Path, PathBuf};

use crate::declared_system::read_declaration_file;
use crate::errors::CliError;
use crate::systems;
pub use ep_declare::export::{Exported, Language};

/// What to export.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum ExportSource {
    /// A built-in system, as `ep list` names it.
    System(String),
    /// A declaration file (`.ep`).
    Declaration(PathBuf),
}

/// `ep export`'s request: the system, the interface, the directory.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct ExportRequest {
    /// What to export.
    pub source: ExportSource,
    /// Plain C or CasADi.
    pub language: Language,
    /// The directory the two files go to (created if missing).
    pub out: PathBuf,
}

/// The export of `source` in `language` (nothing written): a usage error for an unknown
/// system, a hand-written one, or a declaration the export refuses (with its reason).
pub fn run(source: &ExportSource, language: Language) -> Result<Exported, CliError> {
    match source {
        ExportSource::System(name) => {
            let sys = systems::find(name)?;
            let info = sys
                .system_info()
                .filter(|i| !i.declaration.is_empty())
                .ok_or_else(|| {
                    CliError::usage(format!(
                        "{} runs through hand-written code in the ep program, not a \
                         #[euler_poincare] declaration it can export; the generated systems \
                         (the first {} of `ep list`) and declaration files export",
                        sys.name(),
                        systems::generated().len()
                    ))
                })?;
            let c = ep_declare::export::c_name(sys.name());
            ep_declare::export::export(info.declaration, &c, Some(info.parameters), language)
                .map_err(|e| CliError::usage(format!("{}: {}", sys.name(), e.message)))
        }
        ExportSource::Declaration(path) => {
            let shown = path.display().to_string();
            let content = std::fs::read_to_string(path).map_err(|e| {
                CliError::usage(format!("--declaration {shown}: cannot read it: {e}"))
            })?;
            let file = read_declaration_file(&shown, &content)?;
            let stem = path
                .file_stem()
                .map(|s| s.to_string_lossy().into_owned())
                .unwrap_or_default();
            let c = ep_declare::export::c_name(&stem);
            ep_declare::export::export(&file.text, &c, None, language)
                .map_err(|e| CliError::usage(format!("{shown}: {e}")))
        }
    }
}

/// Write `exported` as `dir/NAME.h` and `dir/NAME.c` (the directory created if missing);
/// the two paths.
pub fn write(exported: &Exported, dir: &Path) -> Result<[PathBuf; 2], CliError> {
    std::fs::create_dir_all(dir)
        .map_err(|e| CliError::usage(format!("--out {}: cannot create it: {e}", dir.display())))?;
    let header = dir.join(format!("{}.h", exported.name));
    let source = dir.join(format!("{}.c", exported.name));
    for (path, text) in [(&header, &exported.header), (&source, &exported.source)] {
        std::fs::write(path, text)
            .map_err(|e| CliError::usage(format!("cannot write {}: {e}", path.display())))?;
    }
    Ok([header, source])
}

/// `ep export`: write the files and say what they hold.
#[cfg(feature = "cli")]
pub fn main(request: &ExportRequest) -> Result<(), CliError> {
    let exported = run(&request.source, request.language)?;
    let [h, c] = write(&exported, &request.out)?;
    let name = &exported.name;
    let inputs = if exported.inputs.is_empty() {
        String::new()
    } else {
        format!(", inputs u = [{}]", exported.inputs.join(", "))
    };
    say!(
        "wrote {} and {}: {name}, N = {}, parameters p = [{}]{inputs}",
        h.display(),
        c.display(),
        exported.state_len,
        exported.parameters.join(", ")
    );
    match request.language {
        Language::C => say!(
            "compile with: cc -std=c99 -O2 -c {} (link with -lm)",
            c.display()
        ),
        Language::Casadi => say!(
            "build with: cc -std=c99 -O2 -shared -fPIC {} -o {name}.so -lm; then in Python: \
             casadi.external(\"{name}_rhs\", \"./{name}.so\")",
            c.display()
        ),
    }
    Ok(())
}
