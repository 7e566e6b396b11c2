//! Output files opened before a run starts, so that a long run is never lost to a typo in a
//! directory name: [`OutputFile::open`] checks the extension and that the path is writable, the
//! run goes ahead, and [`OutputFile::write_all`] (or [`OutputFile::discard`] after a failure)
//! finishes the job.

use crate::errors::CliError;
use std::fs::{File, OpenOptions};
use std::io::{BufWriter, Write};
use std::path::{Path, PathBuf};

/// What a trajectory file holds, by its extension.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Format {
    /// Comma-separated values with a header.
    Csv,
    /// One JSON object.
    Json,
    /// An SVG picture.
    Svg,
}

/// An output file opened (and so known to be writable) before the run.
#[derive(Debug)]
pub struct OutputFile {
    path: PathBuf,
    file: File,
    created: bool,
    /// The format its extension asks for.
    pub format: Format,
}

impl OutputFile {
    /// Open `path` for one of `allowed` formats (by extension), without truncating yet. A
    /// missing directory, a read-only location or a wrong extension is a usage error.
    pub fn open(path: &Path, flag: &str, allowed: &[Format]) -> Result<OutputFile, CliError> {
        let ext = path
            .extension()
            .and_then(|e| e.to_str())
            .map(str::to_ascii_lowercase);
        let format = match ext.as_deref() {
            Some("csv") => Format::Csv,
            Some("json") => Format::Json,
            Some("svg") => Format::Svg,
            _ => Format::Csv,
        };
        let ok_ext = matches!(ext.as_deref(), Some("csv" | "json" | "svg"));
        if !ok_ext || !allowed.contains(&format) {
            let names: Vec<&str> = allowed
                .iter()
                .map(|f| match f {
                    Format::Csv => ".csv",
                    Format::Json => ".json",
                    Format::Svg => ".svg",
                })
                .collect();
            return Err(CliError::usage(format!(
                "{flag} `{}`: the file name must end in {}",
                path.display(),
                names.join(" or ")
            )));
        }
        let existed = path.exists();
        let file = OpenOptions::new()
            .write(true)
            .create(true)
            .truncate(false)
            .open(path)
            .map_err(|e| {
                CliError::usage(format!("{flag} `{}`: cannot write: {e}", path.display()))
            })?;
        Ok(OutputFile {
            path: path.to_path_buf(),
            file,
            created: !existed,
            format,
        })
    }

    /// The path.
    pub fn path(&self) -> &Path {
        &self.path
    }

    /// Replace the file's contents.
    pub fn write_all(self, bytes: &[u8]) -> Result<(), CliError> {
        let fail = |e: std::io::Error| {
            CliError::usage(format!("cannot write `{}`: {e}", self.path.display()))
        };
        self.file.set_len(0).map_err(fail)?;
        let mut w = BufWriter::new(&self.file);
        w.write_all(bytes).map_err(fail)?;
        w.flush().map_err(fail)
    }

    /// Remove the file if this program created it (after a failed run).
    pub fn discard(self) {
        if self.created {
            let _ = std::fs::remove_file(&self.path);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn wrong_extension_and_missing_directory_are_usage_errors() {
        let dir = std::env::temp_dir();
        let e = OutputFile::open(&dir.join("x.txt"), "--out", &[Format::Csv, Format::Json])
            .unwrap_err();
        assert!(e.message().contains("must end in .csv or .json"), "{e}");
        let e = OutputFile::open(
            Path::new("/nonexistent-dir-ep/x.csv"),
            "--out",
            &[Format::Csv],
        )
        .unwrap_err();
        assert_eq!(e.exit_code(), 2);
        assert!(e.message().contains("cannot write"), "{e}");
    }
}
