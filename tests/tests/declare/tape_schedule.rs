//! The run-time tapes against the compiled code, for every declaration in the workspace.
//!
//! The heavy top's operations run in a few runs of one kind (`ep-declare/src/schedule.rs`),
//! and every declaration's tapes do the generated code's arithmetic: each `#[euler_poincare]`
//! of ep-systems and every example declaration file is declared from its text and compared
//! with its compiled twin, bit for bit in every generated method and field by field in its
//! `SystemInfo` (`ep_tests::twins`). The test crate's own declarations are compared beside
//! their structs, in their binaries. [`every_declaration_in_the_workspace_has_a_twin`] scans the
//! sources and fails for a declaration without its twin check, so none can be forgotten.

use ep_tests::at_size::at_size;
use std::collections::{BTreeMap, BTreeSet};
use std::path::{Path, PathBuf};

use ep_core::nalgebra::SVector;
use ep_core::LiePoisson;
use ep_declare::declare;
use ep_systems::dipole_in_field::DipoleInQuadrupole;
use ep_systems::relativistic::ring::SeedParticleRing;
use ep_systems::relativistic::seed_particle::{
    SeedParticleGradient, SeedParticlePlaneWave, SeedParticleQuadrupole, SeedParticleUniform,
};
use ep_systems::{
    DampedSpacecraft, FreeRigidBody, FreeSpinningParticle, FrictionTop, GravityGradientBody,
    HeavyTop, HeavyTopInSpace, Kirchhoff, KovalevskayaTop, LagrangeTop, ManakovTop,
    ReducedChargedParticle, RigidBodySo4,
};
use ep_tests::lie_algebras::{Sl3Body, So4Body, So5Body};
use ep_tests::orthogonal::{KirchhoffSe3, ManakovSo4, ManakovSo5};
use ep_tests::twins::{
    declaration_file, declarations_in, declared_like, first_order_text_twin, first_order_twin,
    refused_twin, regular_text_twin, regular_twin, text_of, twin_calls_in, with_parameters,
};

const HEAVY: &str = include_str!("../../../ep-systems/src/tops/heavy.rs");
const SEED: &str = include_str!("../../../ep-systems/src/relativistic/seed_particle.rs");
const SPINNING: &str = include_str!("../../../ep-systems/src/relativistic/spinning.rs");

fn heavy_top() -> ep_declare::Declaration {
    declared_like(
        "HeavyTop",
        &text_of(HEAVY, "HeavyTop"),
        &HeavyTop::default(),
    )
}

#[test]
fn the_heavy_tops_tapes_run_in_few_dispatches() {
    let d = heavy_top();
    let (rhs_ops, jacobian_ops) = d.op_counts();
    let (rhs_runs, jacobian_runs) = d.run_counts();
    println!(
        "rhs {rhs_ops} ops in {rhs_runs} runs, Jacobian {jacobian_ops} ops in {jacobian_runs} runs"
    );
    assert!(
        rhs_runs * 2 <= rhs_ops,
        "rhs: {rhs_ops} ops in {rhs_runs} runs"
    );
    assert!(
        jacobian_runs * 4 <= jacobian_ops,
        "Jacobian: {jacobian_ops} ops in {jacobian_runs} runs"
    );
}

/// A struct literal and the same field values as `(name, value)` pairs (for the first-order
/// systems, whose trait has no `parameters()`).
macro_rules! with_values {
    ($ty:ident { $($field:ident: $value:expr),* $(,)? }) => {
        ($ty { $($field: $value),* }, [$((stringify!($field), $value)),*])
    };
}

#[test]
fn every_regular_library_declaration_is_its_declared_twin_bit_for_bit() {
    regular_twin(HEAVY, "HeavyTop", &HeavyTop::default());
    regular_twin(
        include_str!("../../../ep-systems/src/tops/heavy_in_space.rs"),
        "HeavyTopInSpace",
        &HeavyTopInSpace::default(),
    );
    regular_twin(
        include_str!("../../../ep-systems/src/tops/kovalevskaya.rs"),
        "KovalevskayaTop",
        &KovalevskayaTop::default(),
    );
    regular_twin(
        include_str!("../../../ep-systems/src/tops/lagrange.rs"),
        "LagrangeTop",
        &LagrangeTop::default(),
    );
    regular_twin(
        include_str!("../../../ep-systems/src/rigid_body.rs"),
        "FreeRigidBody",
        &FreeRigidBody::default(),
    );
    regular_twin(
        include_str!("../../../ep-systems/src/kirchhoff.rs"),
        "Kirchhoff",
        &Kirchhoff::default(),
    );
    let so4 = include_str!("../../../ep-systems/src/so4.rs");
    regular_twin(so4, "RigidBodySo4", &RigidBodySo4::default());
    regular_twin(so4, "ManakovTop", &ManakovTop::default());
    let forced = include_str!("../../../ep-systems/src/forced.rs");
    regular_twin(forced, "DampedSpacecraft", &DampedSpacecraft::default());
    regular_twin(forced, "FrictionTop", &FrictionTop::default());
    regular_twin(
        include_str!("../../../ep-systems/src/gravity_gradient.rs"),
        "GravityGradientBody",
        &GravityGradientBody::default(),
    );
    let dipole = include_str!("../../../ep-systems/src/dipole_in_field.rs");
    regular_twin(
        dipole,
        "DipoleInQuadrupole",
        &DipoleInQuadrupole {
            i1: 1.0,
            i2: 1.5,
            i3: 2.5,
            m: 0.8,
            d1: 0.1,
            d2: -0.2,
            d3: 0.9,
            b: 0.7,
        },
    );
    // Its field is a struct's run-time data (`external(..)`), which text cannot supply.
    refused_twin(dipole, "DipoleInFieldMap", "`external(..)` functions");
    let algebras = include_str!("../../src/lie_algebras.rs");
    regular_twin(algebras, "So5Body", &So5Body::default());
    regular_twin(algebras, "Sl3Body", &Sl3Body::default());
    let orthogonal = include_str!("../../src/orthogonal.rs");
    regular_twin(orthogonal, "ManakovSo4", &ManakovSo4::default());
    regular_twin(orthogonal, "ManakovSo5", &ManakovSo5::default());
    regular_twin(orthogonal, "KirchhoffSe3", &KirchhoffSe3::default());
    regular_twin(algebras, "So4Body", &So4Body::default());
}

#[test]
fn every_first_order_ep_systems_declaration_is_its_declared_twin_bit_for_bit() {
    let (free, params) = with_values!(FreeSpinningParticle {
        m: 1.0,
        lambda: 0.5
    });
    first_order_twin::<_, 0, 10>(SPINNING, "FreeSpinningParticle", &params, &free);
    let (reduced, params) = with_values!(ReducedChargedParticle {
        m: 1.0,
        lambda: 0.5,
        e: 1.0,
        g_factor: 2.4,
    });
    first_order_twin::<_, 10, 10>(SPINNING, "ReducedChargedParticle", &params, &reduced);
    let (uniform, params) = with_values!(SeedParticleUniform {
        m: 1.0,
        lambda: 0.5,
        e: 1.0,
        g_factor: 2.4,
        ex: 0.1,
        ey: -0.2,
        ez: 0.3,
        bx: 0.2,
        by: 0.1,
        bz: 1.0,
    });
    first_order_twin::<_, 20, 10>(SEED, "SeedParticleUniform", &params, &uniform);
    let (quadrupole, params) = with_values!(SeedParticleQuadrupole {
        m: 1.0,
        lambda: 0.5,
        e: 1.0,
        g_factor: 2.4,
        b0x: 0.1,
        b0y: 0.2,
        b0z: 1.0,
        grad: 0.3,
    });
    first_order_twin::<_, 20, 10>(SEED, "SeedParticleQuadrupole", &params, &quadrupole);
    let (gradient, params) = with_values!(SeedParticleGradient {
        m: 1.0,
        lambda: 0.5,
        e: 1.0,
        g_factor: 2.4,
        b0: 1.0,
        b1: 0.2,
    });
    first_order_twin::<_, 20, 10>(SEED, "SeedParticleGradient", &params, &gradient);
    let (wave, params) = with_values!(SeedParticlePlaneWave {
        m: 1.0,
        lambda: 0.5,
        e: 1.0,
        g_factor: 2.4,
        amplitude: 0.3,
        omega: 1.7,
        dir1: 0.0,
        dir2: 0.6,
        dir3: 0.8,
        pol1: 1.0,
        pol2: 0.0,
        pol3: 0.0,
        phase0: 0.25,
    });
    first_order_twin::<_, 20, 10>(SEED, "SeedParticlePlaneWave", &params, &wave);
    let (ring, params) = with_values!(SeedParticleRing {
        m: 1.0,
        lambda: 0.5,
        e: 1.0,
        g_factor: 2.4,
        b0: 1.0,
        kappa: 0.1,
        r0: 3.0,
        eta: 0.3,
    });
    first_order_twin::<_, 20, 10>(
        include_str!("../../../ep-systems/src/relativistic/ring/seed_particle.rs"),
        "SeedParticleRing",
        &params,
        &ring,
    );
}

/// Each example declaration file against the compiled system it is a copy of, at the file's
/// parameter values (the so(3) declared by its brackets has its compiled twin in
/// `tests/tests/systems/group_declared_algebra.rs`).
#[test]
fn every_example_declaration_file_is_its_compiled_twin_bit_for_bit() {
    let (text, params, _) =
        declaration_file(include_str!("../../../examples/declarations/heavy-top.ep"));
    let top = with_parameters(HeavyTop::default(), &params);
    regular_text_twin(&text, "heavy-top.ep", &top);
    let (text, params, _) = declaration_file(include_str!(
        "../../../examples/declarations/reduced-charged-particle.ep"
    ));
    let particle = ReducedChargedParticle {
        m: params["m"],
        lambda: params["lambda"],
        e: params["e"],
        g_factor: params["g_factor"],
    };
    first_order_text_twin::<_, 10, 10>(&text, "reduced-charged-particle.ep", &params, &particle);
    // A copy of ep_tests::orthogonal::ManakovSo5 (the test crate's built-in so(5) body).
    let (text, params, _) = declaration_file(include_str!(
        "../../../examples/declarations/manakov-so5.ep"
    ));
    let body = with_parameters(ManakovSo5::default(), &params);
    regular_text_twin(&text, "manakov-so5.ep", &body);
}

/// The workspace's root.
fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .parent()
        .expect("the tests crate sits in the workspace")
        .to_path_buf()
}

fn files(dir: &Path, extension: &str, out: &mut Vec<PathBuf>) {
    for entry in std::fs::read_dir(dir).expect("a source directory") {
        let path = entry.expect("a directory entry").path();
        if path.is_dir() {
            files(&path, extension, out);
        } else if path.extension().is_some_and(|e| e == extension) {
            out.push(path);
        }
    }
}

/// `path` relative to the workspace's root, with `/`.
fn relative(path: &Path) -> String {
    let rel = path.strip_prefix(root()).expect("inside the workspace");
    rel.components()
        .map(|c| c.as_os_str().to_string_lossy().into_owned())
        .collect::<Vec<_>>()
        .join("/")
}

/// Every declaration in ep-systems and the test crate (its sources and its tests; the
/// trybuild cases are not compiled into a system) and every example declaration file has a
/// `*_twin(..)` check: a declaration of a test binary in its own file (its struct is private
/// there), one of a library or an example file in a test that reads that file.
/// A `macro_rules!` template (struct `$name`) counts through its uses: each `both!(TEXT, Name
/// {..}, ..)` of `tests/tests/declare/agreement.rs` is a declaration named `Name`.
#[test]
fn every_declaration_in_the_workspace_has_a_twin() {
    let root = root();
    let mut sources = Vec::new();
    for dir in ["ep-systems/src", "tests/src", "tests/tests"] {
        files(&root.join(dir), "rs", &mut sources);
    }
    let mut declared: BTreeSet<(String, String)> = BTreeSet::new();
    let mut calls: Vec<(String, Vec<String>)> = Vec::new();
    for path in &sources {
        let text = std::fs::read_to_string(path).expect("a source file");
        let file = relative(path);
        for found in declarations_in(&text) {
            if !found.name.starts_with('$') {
                declared.insert((file.clone(), found.name));
            }
        }
        for use_ in text.split("\nboth!(").skip(1) {
            let name = use_
                .split(',')
                .nth(1)
                .and_then(|s| s.split_whitespace().next());
            declared.insert((
                file.clone(),
                name.expect("both!(TEXT, Name {..}").to_string(),
            ));
        }
        if file.starts_with("tests/") {
            calls.extend(twin_calls_in(&text).into_iter().map(|c| (file.clone(), c)));
        }
    }
    let mut examples = Vec::new();
    files(&root.join("examples/declarations"), "ep", &mut examples);
    for path in &examples {
        let file = relative(path);
        let name = path
            .file_name()
            .expect("a file")
            .to_string_lossy()
            .into_owned();
        declared.insert((file, name));
    }
    let covered = |(file, name): &(String, String)| {
        calls.iter().any(|(at, literals)| {
            literals.contains(name)
                && (at == file || (!file.starts_with("tests/tests/") && is_read_from(at, file)))
        })
    };
    let missing: Vec<String> = declared
        .iter()
        .filter(|d| !covered(d))
        .map(|(file, name)| format!("{file}: {name}"))
        .collect();
    println!("{} declarations, each with its twin check", declared.len());
    assert!(
        declared.len() >= 60,
        "only {} declarations found",
        declared.len()
    );
    assert!(
        missing.is_empty(),
        "declarations without a twin check (ep_tests::twins):\n{}",
        missing.join("\n")
    );
}

/// Whether the test file `at` reads `file` (an `include_str!` of it; both relative to the
/// workspace's root).
fn is_read_from(at: &str, file: &str) -> bool {
    let source = std::fs::read_to_string(root().join(at)).expect("a test file");
    let dir = Path::new(at).parent().expect("a file in a folder");
    source.split("include_str!(").skip(1).any(|rest| {
        let included = rest.trim_start().split('"').nth(1).unwrap_or("");
        let mut parts: Vec<String> = Vec::new();
        for part in dir.join(included).components() {
            match part.as_os_str().to_string_lossy().as_ref() {
                ".." => {
                    parts.pop();
                }
                "." => {}
                other => parts.push(other.to_string()),
            }
        }
        parts.join("/") == file
    })
}

/// The `'static` metadata is interned: declaring the same text again, with other parameter
/// values, gives the very same `SystemInfo` and LaTeX (nothing more is leaked), while a
/// different declaration gets its own.
#[test]
fn declaring_the_same_text_again_shares_its_static_metadata() {
    let first = heavy_top();
    let text = text_of(HEAVY, "HeavyTop");
    let mut params: BTreeMap<String, f64> = first
        .parameter_names()
        .iter()
        .cloned()
        .zip(first.parameter_values().iter().copied())
        .collect();
    params.insert("m".to_string(), 7.0);
    let again = declare(&text, &params).expect("declares");
    assert!(std::ptr::eq(first.system_info(), again.system_info()));
    let (a, b) = (at_size::<6>(&first).unwrap(), at_size::<6>(&again).unwrap());
    assert!(std::ptr::eq(a.equations_latex(), b.equations_latex()));
    assert_ne!(
        a.rhs(&SVector::from([0.1, 0.2, 0.3, 0.0, 0.6, 0.8])),
        b.rhs(&SVector::from([0.1, 0.2, 0.3, 0.0, 0.6, 0.8]))
    );
    let other = declared_like(
        "FreeRigidBody",
        &text_of(
            include_str!("../../../ep-systems/src/rigid_body.rs"),
            "FreeRigidBody",
        ),
        &FreeRigidBody::default(),
    );
    assert!(!std::ptr::eq(first.system_info(), other.system_info()));
}
