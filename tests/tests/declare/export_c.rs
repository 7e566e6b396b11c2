//! Exported C against ep, bit for bit: every declaration of ep-systems (from the text its macro
//! recorded in `SystemInfo::declaration`, with its fields as the parameters) and every example
//! declaration file is exported, compiled with `cc -std=c99 -Wall -Wextra -Werror -pedantic
//! -O2` together with a small driver (stdin: the bits of the parameters and the states; stdout:
//! the bits of every function's outputs), and each value compared with the compiled system's
//! (or, for a declaration file, its tape's, which equals the compiled code's bit for bit by the
//! twin checks). The independent path is the compiler: C source built by gcc from the engine's
//! lowering against Rust built by rustc from the same lowering.
//!
//! Bits can differ only in `sin`, `cos`, `exp`, `log` when the C library is not the one Rust
//! calls; on this platform both call glibc, so every entry must be equal. Declarations whose
//! velocity is solved at run time, first-order ones and those with `external(..)` functions are
//! refused by the export, with their reason (checked here too).

use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};

use ep_core::nalgebra::SVector;
use ep_core::{EulerPoincare, LegendreInversion, ParamJacobian};
use ep_declare::export::{c_name, export, Language};
use ep_systems::dipole_in_field::DipoleInQuadrupole;
use ep_systems::{
    DampedSpacecraft, FreeRigidBody, FrictionTop, GravityGradientBody, HeavyTop, HeavyTopInSpace,
    Kirchhoff, KovalevskayaTop, LagrangeTop, ManakovTop, RigidBodySo4,
};
use ep_tests::twins::{declaration_file, samples};

/// The flags every export must compile under.
pub const FLAGS: &[&str] = &[
    "-std=c99",
    "-Wall",
    "-Wextra",
    "-Werror",
    "-pedantic",
    "-O2",
];

/// A fresh directory under the system's temporary directory.
pub fn scratch(tag: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("ep-export-{}-{tag}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("temporary directory");
    dir
}

/// The driver: reads P parameter bits, a count, then per sample N state bits (and U input
/// bits); prints the bits of rhs, Jacobian, parameter Jacobian, (input Jacobian,) energy and
/// invariants, one per line.
fn driver(name: &str, controlled: bool) -> String {
    let u_arg = if controlled { "u, " } else { "" };
    let input_jacobian = if controlled {
        format!(
            "        {name}_input_jacobian(x, u, p, B);\n        for (int i = 0; i < {name}_N * {name}_U; ++i) wr(B[i]);\n"
        )
    } else {
        String::new()
    };
    format!(
        r#"#include <inttypes.h>
#include <stdint.h>
#include <stdio.h>
#include <string.h>
#include "{name}.h"

static double rd(void)
{{
    uint64_t b = 0;
    if (scanf("%" SCNx64, &b) != 1) {{
        b = 0;
    }}
    double v;
    memcpy(&v, &b, sizeof v);
    return v;
}}

static void wr(double v)
{{
    uint64_t b;
    memcpy(&b, &v, sizeof b);
    printf("%016" PRIx64 "\n", b);
}}

int main(void)
{{
    double p[{name}_P + 1], x[{name}_N], u[{name}_U + 1], dx[{name}_N];
    double J[{name}_N * {name}_N], Jp[{name}_N * {name}_P + 1], B[{name}_N * {name}_U + 1];
    double c[{name}_C + 1];
    (void)u;
    (void)B;
    for (int i = 0; i < {name}_P; ++i) p[i] = rd();
    long count = 0;
    if (scanf("%ld", &count) != 1) return 1;
    for (long s = 0; s < count; ++s) {{
        for (int i = 0; i < {name}_N; ++i) x[i] = rd();
        for (int i = 0; i < {name}_U; ++i) u[i] = rd();
        {name}_rhs(x, {u_arg}p, dx);
        for (int i = 0; i < {name}_N; ++i) wr(dx[i]);
        {name}_jacobian(x, {u_arg}p, J);
        for (int i = 0; i < {name}_N * {name}_N; ++i) wr(J[i]);
        {name}_param_jacobian(x, {u_arg}p, Jp);
        for (int i = 0; i < {name}_N * {name}_P; ++i) wr(Jp[i]);
{input_jacobian}        wr({name}_energy(x, p));
        {name}_conserved(x, p, c);
        for (int i = 0; i < {name}_C; ++i) wr(c[i]);
    }}
    return 0;
}}
"#
    )
}

/// `cc FLAGS sources -o out -lm`, failing the test with the compiler's messages.
pub fn compile(dir: &Path, sources: &[&str], out: &str, extra: &[&str]) -> PathBuf {
    let output = Command::new("cc")
        .args(FLAGS)
        .args(extra)
        .args(sources)
        .arg("-o")
        .arg(out)
        .arg("-lm")
        .current_dir(dir)
        .output()
        .expect("a C compiler `cc` (scripts install one where it is missing)");
    assert!(
        output.status.success(),
        "cc failed in {}:\n{}",
        dir.display(),
        String::from_utf8_lossy(&output.stderr)
    );
    dir.join(out)
}

/// The driver's outputs for the parameters `p` and the states (and inputs) `samples`.
fn run_driver(exe: &Path, p: &[f64], samples: &[Vec<f64>]) -> Vec<f64> {
    let mut input = String::new();
    for v in p {
        input += &format!("{:x}\n", v.to_bits());
    }
    input += &format!("{}\n", samples.len());
    for s in samples {
        for v in s {
            input += &format!("{:x}\n", v.to_bits());
        }
    }
    let mut child = Command::new(exe)
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .spawn()
        .expect("the driver runs");
    child
        .stdin
        .take()
        .expect("stdin")
        .write_all(input.as_bytes())
        .expect("the driver reads");
    let out = child.wait_with_output().expect("the driver ends");
    assert!(out.status.success(), "driver failed");
    String::from_utf8_lossy(&out.stdout)
        .lines()
        .map(|l| f64::from_bits(u64::from_str_radix(l, 16).expect("hex bits")))
        .collect()
}

/// Export `text` as `name`, write it, compile it with the driver.
fn build(text: &str, name: &str, params: Option<&[&str]>, controlled: bool) -> PathBuf {
    let e = export(text, name, params, Language::C)
        .unwrap_or_else(|err| panic!("{name}: export refused: {err}"));
    let dir = scratch(name);
    std::fs::write(dir.join(format!("{name}.h")), &e.header).expect("write");
    std::fs::write(dir.join(format!("{name}.c")), &e.source).expect("write");
    std::fs::write(dir.join("driver.c"), driver(name, controlled)).expect("write");
    compile(&dir, &[&format!("{name}.c"), "driver.c"], "driver", &[])
}

/// Every entry of `c` equal to `rust` bit for bit (two NaNs equal).
fn same_bits(what: &str, c: &[f64], rust: &[f64]) {
    assert_eq!(c.len(), rust.len(), "{what}: lengths");
    for (k, (a, b)) in c.iter().zip(rust).enumerate() {
        assert!(
            a.to_bits() == b.to_bits() || (a.is_nan() && b.is_nan()),
            "{what}: entry {k}: C {a:e} vs Rust {b:e}"
        );
    }
}

/// A compiled system's export against its generated methods at 32 states, or its refusal when
/// its velocity has no closed form.
fn compiled<S, const N: usize, const P: usize>(sys: &S)
where
    S: EulerPoincare<N> + ParamJacobian<N, P>,
{
    let info = sys.info();
    let name = c_name(&info.name.to_ascii_lowercase());
    assert!(
        !info.declaration.is_empty(),
        "{name}: no recorded declaration"
    );
    let fields = info.parameters.to_vec();
    if info.legendre != LegendreInversion::Explicit {
        let err = export(info.declaration, &name, Some(&fields), Language::C)
            .expect_err("a run-time velocity solve is refused");
        assert!(err.message.contains("solved"), "{name}: {err}");
        println!("{name}: refused ({:?} velocity)", info.legendre);
        return;
    }
    let exe = build(info.declaration, &name, Some(&fields), false);
    let p: Vec<f64> = sys.parameters().iter().map(|&(_, v)| v).collect();
    let states: Vec<SVector<f64, N>> = samples(32, 0x5eed ^ N as u64);
    let rows: Vec<Vec<f64>> = states.iter().map(|x| x.as_slice().to_vec()).collect();
    let c = run_driver(&exe, &p, &rows);
    let mut rust = Vec::new();
    for x in &states {
        rust.extend(sys.rhs(x).iter());
        rust.extend(sys.jacobian(x).transpose().iter());
        rust.extend(sys.param_jacobian(x).transpose().iter());
        rust.push(sys.energy(x));
        rust.extend(sys.conserved(x));
    }
    same_bits(&name, &c, &rust);
    println!("{name}: {} values equal bit for bit", rust.len());
    casadi_compiles(info.declaration, &name, Some(&fields));
}

/// The CasADi layout of the same export compiles under the same flags (its values are
/// checked through CasADi itself by the Python tests).
fn casadi_compiles(text: &str, name: &str, params: Option<&[&str]>) {
    let e = export(text, name, params, Language::Casadi)
        .unwrap_or_else(|err| panic!("{name}: CasADi export refused: {err}"));
    let dir = scratch(&format!("{name}-casadi"));
    std::fs::write(dir.join(format!("{name}.h")), &e.header).expect("write");
    std::fs::write(dir.join(format!("{name}.c")), &e.source).expect("write");
    let out = Command::new("cc")
        .args(FLAGS)
        .args(["-c", &format!("{name}.c"), "-o", &format!("{name}.o")])
        .current_dir(&dir)
        .output()
        .expect("cc");
    assert!(
        out.status.success(),
        "{name}: the CasADi export does not compile:\n{}",
        String::from_utf8_lossy(&out.stderr)
    );
}

#[test]
fn every_ep_systems_declaration_exports_to_c_that_computes_eps_bits() {
    compiled(&FreeRigidBody::default());
    compiled(&HeavyTop::default());
    compiled(&HeavyTopInSpace::default());
    compiled(&LagrangeTop::default());
    compiled(&KovalevskayaTop::default());
    compiled(&Kirchhoff::default());
    compiled(&RigidBodySo4::default());
    compiled(&ManakovTop::default());
    compiled(&GravityGradientBody::default());
    compiled(&DampedSpacecraft::default());
    compiled(&FrictionTop::default());
    compiled(&DipoleInQuadrupole {
        i1: 1.0,
        i2: 1.5,
        i3: 2.5,
        m: 0.8,
        d1: 0.1,
        d2: -0.2,
        d3: 0.9,
        b: 0.7,
    });
}

/// The example declaration files, as `ep export --declaration` reads them.
fn example_files() -> Vec<(String, String)> {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../examples/declarations");
    let mut files: Vec<(String, String)> = std::fs::read_dir(&dir)
        .expect("examples/declarations")
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.extension().is_some_and(|x| x == "ep"))
        .map(|p| {
            let stem = p.file_stem().map(|s| s.to_string_lossy().into_owned());
            (
                c_name(&stem.unwrap_or_default()),
                std::fs::read_to_string(&p).expect("readable"),
            )
        })
        .collect();
    files.sort();
    files
}

#[test]
fn every_example_declaration_exports_to_c_that_computes_its_tapes_bits() {
    let files = example_files();
    assert!(files.len() >= 3, "{files:?}");
    let mut exported = 0;
    for (name, content) in files {
        let (text, params, _) = declaration_file(&content);
        let d = ep_declare::declare(&text, &params).expect("the example declares");
        if d.is_first_order() {
            let err = export(&text, &name, None, Language::C).expect_err("first order");
            assert!(err.message.contains("first order"), "{name}: {err}");
            continue;
        }
        let exe = build(&text, &name, None, false);
        let p = d.parameter_values().to_vec();
        let n = d.dimension();
        let states: Vec<Vec<f64>> = samples::<16>(32, 0xfeed)
            .iter()
            .map(|x| x.as_slice()[..n].to_vec())
            .collect();
        let c = run_driver(&exe, &p, &states);
        let mut tape = Vec::new();
        for x in &states {
            tape.extend(d.rhs(x).expect("rhs"));
            tape.extend(d.jacobian(x).expect("jacobian"));
            // The parameter Jacobian: the tapes have none; its bits are checked on the
            // compiled twins above. Take the C's own here, compare the rest.
            tape.extend(vec![f64::NAN; n * p.len()]);
            tape.push(d.energy(x).expect("energy"));
            tape.extend(d.conserved(x).expect("conserved"));
        }
        assert_eq!(c.len(), tape.len(), "{name}");
        let c: Vec<f64> = c
            .iter()
            .zip(&tape)
            .map(|(&c, &t)| if t.is_nan() { f64::NAN } else { c })
            .collect();
        same_bits(&name, &c, &tape);
        casadi_compiles(&text, &name, None);
        exported += 1;
    }
    assert!(exported >= 2, "{exported} example declarations exported");
}
