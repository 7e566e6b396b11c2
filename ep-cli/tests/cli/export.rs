//! `ep export`: every generated system written as plain C and as CasADi functions (the files
//! exist, name the system's sizes and compile with `cc -std=c99 -Wall -Wextra -Werror
//! -pedantic -O2`; their values are compared bit for bit in `tests/tests/declare/export_c.rs`),
//! a declaration file, and the refusals as one line with exit status 2.

use crate::support::{ep, scratch, stderr, stdout, RELATIVISTIC, SYSTEMS};
use std::process::Command;

fn compiles(dir: &std::path::Path, file: &str) {
    let out = Command::new("cc")
        .args([
            "-std=c99",
            "-Wall",
            "-Wextra",
            "-Werror",
            "-pedantic",
            "-O2",
            "-c",
            file,
        ])
        .current_dir(dir)
        .output()
        .expect("cc");
    assert!(
        out.status.success(),
        "{file}: {}",
        String::from_utf8_lossy(&out.stderr)
    );
}

#[test]
fn every_generated_system_exports_as_c_and_casadi() {
    for name in SYSTEMS {
        for lang in ["c", "casadi"] {
            let dir = scratch(&format!("export-{name}-{lang}"));
            let d = dir.to_string_lossy().into_owned();
            let out = ep(&["export", name, "--lang", lang, "--out", &d]);
            assert!(out.status.success(), "{name} {lang}: {}", stderr(&out));
            let c = name.replace('-', "_");
            assert!(stdout(&out).contains(&format!("{c}.h")), "{}", stdout(&out));
            let header = std::fs::read_to_string(dir.join(format!("{c}.h"))).unwrap();
            assert!(header.contains(&format!("#define {c}_N ")), "{header}");
            let rhs = if lang == "c" {
                format!("void {c}_rhs(const double *x, const double *p, double *dx);")
            } else {
                format!("int jac_{c}_rhs(")
            };
            assert!(header.contains(&rhs), "{name} {lang}: {header}");
            compiles(&dir, &format!("{c}.c"));
        }
    }
}

#[test]
fn a_declaration_file_exports_under_its_stem() {
    let dir = scratch("export-declaration");
    let d = dir.to_string_lossy().into_owned();
    let file = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../examples/declarations/heavy-top.ep"
    );
    let out = ep(&["export", "--declaration", file, "--lang", "c", "--out", &d]);
    assert!(out.status.success(), "{}", stderr(&out));
    let header = std::fs::read_to_string(dir.join("heavy_top.h")).unwrap();
    assert!(header.contains("#define heavy_top_P 8"), "{header}");
    compiles(&dir, "heavy_top.c");
}

#[test]
fn refusals_are_one_line_and_exit_status_2() {
    let dir = scratch("export-refused");
    let d = dir.to_string_lossy().into_owned();
    for (args, says) in [
        (
            vec!["export", "heavy-tp", "--lang", "c", "--out", &d],
            "heavy-top",
        ),
        (
            vec!["export", RELATIVISTIC[3], "--lang", "c", "--out", &d],
            "hand-written",
        ),
        (
            vec!["export", "heavy-top", "--lang", "fortran", "--out", &d],
            "c or casadi",
        ),
        (
            vec![
                "export",
                "--declaration",
                "/nonexistent.ep",
                "--lang",
                "c",
                "--out",
                &d,
            ],
            "cannot read",
        ),
    ] {
        let out = ep(&args);
        assert_eq!(out.status.code(), Some(2), "{args:?}");
        let err = stderr(&out);
        assert_eq!(err.trim_end().lines().count(), 1, "{args:?}: {err}");
        assert!(err.contains(says), "{args:?}: {err}");
    }
}
