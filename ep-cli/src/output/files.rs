//! Output files opened before a run starts, so that a long run is never lost to a typo in a
//! directory name: [`OutputFile::open`] checks the extension and creates the file's temporary
//! sibling (so the directory is known to be writable), the run goes ahead, and
//! [`OutputFile::write_all`] (or [`OutputFile::discard`] after a failure) finishes the job.
//!
//! Every file is written atomically ([`write_atomically`]): the bytes go to a temporary file in
//! the same directory, are synced, and the temporary is renamed over the target. A run that
//! fails or is killed at any moment leaves the old file (or none) or the whole new one, never
//! half of one; what it can leave is a stray `.NAME.tmp-PID` beside it.

use crate::errors::CliError;
use std::fs::{File, OpenOptions};
use std::io::{BufWriter, Write};
use std::path::{Path, PathBuf};

/// The temporary sibling `path` is written through: same directory (so the rename stays on one
/// file system and is atomic), hidden, named after the process so two runs cannot share one.
fn temporary_sibling(path: &Path) -> PathBuf {
    let name = path
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_default();
    path.with_file_name(format!(".{name}.tmp-{}", std::process::id()))
}

/// Write `bytes` to `file` (the temporary), sync it, and rename `temporary` over `path`.
fn finish(file: &File, temporary: &Path, path: &Path, bytes: &[u8]) -> std::io::Result<()> {
    let mut w = BufWriter::new(file);
    w.write_all(bytes)?;
    w.flush()?;
    file.sync_all()?;
    std::fs::rename(temporary, path)
}

/// Replace `path`'s contents with `bytes` atomically (see the module docs); on failure the
/// temporary is removed and `path` is untouched.
pub fn write_atomically(path: &Path, bytes: &[u8]) -> Result<(), CliError> {
    let temporary = temporary_sibling(path);
    let result = File::create(&temporary).and_then(|f| finish(&f, &temporary, path, bytes));
    result.map_err(|e| {
        let _ = std::fs::remove_file(&temporary);
        CliError::usage(format!("cannot write `{}`: {e}", path.display()))
    })
}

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

/// An output file whose temporary sibling is open (so the directory is known to be writable)
/// before the run; the target is replaced only by [`OutputFile::write_all`].
#[derive(Debug)]
pub struct OutputFile {
    path: PathBuf,
    temporary: PathBuf,
    file: File,
    /// The format its extension asks for.
    pub format: Format,
}

impl OutputFile {
    /// Prepare `path` for one of `allowed` formats (by extension), leaving any existing file as
    /// it is until the run has finished. A missing directory, a read-only location or a wrong
    /// extension is a usage error.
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
        if path.is_dir() {
            return Err(CliError::usage(format!(
                "{flag} `{}`: cannot write: it is a directory",
                path.display()
            )));
        }
        let temporary = temporary_sibling(path);
        let file = OpenOptions::new()
            .write(true)
            .create(true)
            .truncate(true)
            .open(&temporary)
            .map_err(|e| {
                CliError::usage(format!("{flag} `{}`: cannot write: {e}", path.display()))
            })?;
        Ok(OutputFile {
            path: path.to_path_buf(),
            temporary,
            file,
            format,
        })
    }

    /// The path.
    pub fn path(&self) -> &Path {
        &self.path
    }

    /// Replace the file's contents with `bytes`, atomically.
    pub fn write_all(self, bytes: &[u8]) -> Result<(), CliError> {
        finish(&self.file, &self.temporary, &self.path, bytes).map_err(|e| {
            let _ = std::fs::remove_file(&self.temporary);
            CliError::usage(format!("cannot write `{}`: {e}", self.path.display()))
        })
    }

    /// Leave the target as it was (after a failed run): remove the temporary.
    pub fn discard(self) {
        let _ = std::fs::remove_file(&self.temporary);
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
