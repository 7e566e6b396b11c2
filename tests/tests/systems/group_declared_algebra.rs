//! `group(names = [..], rep(..))` on declared algebras, against independent references:
//!
//! - so3 declared by its structure constants with the 3×3 hats as the group representation:
//!   the heavy top through R equals the built-in-so3 version (`ep_systems::HeavyTopInSpace`)
//!   pointwise (rhs and Jacobian) and along a Gauss6 trajectory;
//! - aff(1), the affine group of the line `g = [[s, t], [0, 1]]` (not built in): the right-hand
//!   side equals the equations derived by hand below, and free motion follows the closed form
//!   `u = -c tanh(c t + phi)`, `v = c sech(c t + phi)`, `s = s0 cosh(phi) / cosh(c t + phi)`,
//!   `t = t0 + s0 cosh(phi) (tanh(c t + phi) - tanh(phi))`.

use ep_core::groups::so3;
use ep_core::nalgebra::{SVector, Vector3};
use ep_core::prelude::*;
use ep_core::self_test::SplitMix;
use ep_systems::HeavyTopInSpace;
use ep_tests::at_size::at_size;

/// The heavy top of `HeavyTopInSpace`, with so3 declared: `[e1, e2] = e3` cyclically, and g
/// written in the hats `(hat e_i)_jk = -eps_ijk`.
#[euler_poincare(
    algebra(basis = [e1, e2, e3], brackets = [[e1, e2] = e3, [e2, e3] = e1, [e3, e1] = e2]),
    group(
        names = [r11, r12, r13, r21, r22, r23, r31, r32, r33],
        rep(
            e1 = [[0, 0, 0], [0, 0, -1], [0, 1, 0]],
            e2 = [[0, 0, 1], [0, 0, 0], [-1, 0, 0]],
            e3 = [[0, -1, 0], [1, 0, 0], [0, 0, 0]],
        ),
    ),
    velocity = [w1, w2, w3],
    momentum = [p1, p2, p3],
    lagrangian = 0.5 * (i1 * w1 * w1 + i2 * w2 * w2 + i3 * w3 * w3)
        - m * g * (chi1 * r31 + chi2 * r32 + chi3 * r33),
    conserved(vertical_spin = p1 * r31 + p2 * r32 + p3 * r33),
)]
struct DeclaredSo3Top {
    i1: f64,
    i2: f64,
    i3: f64,
    m: f64,
    g: f64,
    chi1: f64,
    chi2: f64,
    chi3: f64,
}

fn pair() -> (DeclaredSo3Top, HeavyTopInSpace) {
    let (i1, i2, i3, m, g, chi1, chi2, chi3) = (1.0, 1.7, 2.3, 0.8, 9.81, 0.1, -0.25, 0.6);
    (
        DeclaredSo3Top {
            i1,
            i2,
            i3,
            m,
            g,
            chi1,
            chi2,
            chi3,
        },
        HeavyTopInSpace {
            i1,
            i2,
            i3,
            m,
            g,
            chi1,
            chi2,
            chi3,
        },
    )
}

fn top_state(rng: &mut SplitMix) -> SVector<f64, 12> {
    let mut x = SVector::<f64, 12>::zeros();
    for k in 0..3 {
        x[k] = rng.uniform(-2.0, 2.0);
    }
    let r = so3::exp(&Vector3::from_fn(|_, _| rng.uniform(-3.0, 3.0)));
    for a in 0..3 {
        for b in 0..3 {
            x[3 + 3 * a + b] = r[(a, b)];
        }
    }
    x
}

#[test]
fn declared_so3_top_equals_the_built_in_one_pointwise() {
    let (declared, builtin) = pair();
    let mut rng = SplitMix::new(11);
    for sample in 0..40 {
        let x = top_state(&mut rng);
        let df = (declared.rhs(&x) - builtin.rhs(&x)).amax();
        let dj = (declared.jacobian(&x) - builtin.jacobian(&x)).amax();
        let de = (declared.energy(&x) - builtin.energy(&x)).abs();
        assert!(df < 1e-13, "sample {sample}: rhs differs by {df:e}");
        assert!(dj < 1e-13, "sample {sample}: Jacobian differs by {dj:e}");
        assert!(de < 1e-13, "sample {sample}: energy differs by {de:e}");
        let dc = (declared.conserved(&x)[0] - builtin.conserved(&x)[0]).abs();
        assert!(
            dc < 1e-13,
            "sample {sample}: vertical spin differs by {dc:e}"
        );
    }
}

#[test]
fn declared_so3_top_equals_the_built_in_one_along_a_trajectory() {
    let (declared, builtin) = pair();
    let x0 = top_state(&mut SplitMix::new(3));
    let a = Simulation::new(&declared, x0)
        .method(Method::Gauss6)
        .dt(0.01)
        .t_end(10.0)
        .run()
        .unwrap();
    let b = Simulation::new(&builtin, x0)
        .method(Method::Gauss6)
        .dt(0.01)
        .t_end(10.0)
        .run()
        .unwrap();
    let worst = a
        .states()
        .iter()
        .zip(b.states())
        .map(|(x, y)| (x - y).amax())
        .fold(0.0, f64::max);
    println!("max |declared - built-in| over 1000 Gauss6 steps: {worst:.3e}");
    assert!(a.states().len() > 900);
    assert!(worst < 1e-11, "trajectories differ by {worst:e}");
}

/// aff(1): `[a, b] = b` (a scales, b translates), g = `[[s, t], [0, 1]]`, of which the state
/// holds the top row `(s, t)` (the matrices' last rows are zero: affine). A left-invariant kinetic
/// energy and a potential in the translation `t` and the scale `s`.
#[euler_poincare(
    algebra(basis = [a, b], brackets = [[a, b] = b]),
    group(names = [s, t], rep(a = [[1, 0], [0, 0]], b = [[0, 1], [0, 0]])),
    velocity = [u, v],
    momentum = [pu, pv],
    lagrangian = 0.5 * (u * u + v * v) - k * t * t / 2 - q * s,
)]
struct AffineLine {
    k: f64,
    q: f64,
}

/// The equations derived by hand: `d mu_i/dt = <mu, [xi, e_i]> + sum_ab (dL/dg_ab) (g e_i)_ab`
/// with `[xi, a] = -v b`, `[xi, b] = u b`, `g a = [[s, 0], [0, 0]]`, `g b = [[0, s], [0, 0]]`,
/// `dL/ds = -q`, `dL/dt = -k t`; and `dg/dt = g xi`: `ds/dt = s u`, `dt/dt = s v`.
fn affine_by_hand(sys: &AffineLine, x: &SVector<f64, 4>) -> SVector<f64, 4> {
    let (pu, pv, s, t) = (x[0], x[1], x[2], x[3]);
    let (u, v) = (pu, pv);
    SVector::<f64, 4>::new(-v * pv - sys.q * s, u * pv - sys.k * t * s, s * u, s * v)
}

#[test]
fn affine_line_rhs_equals_the_hand_derived_equations() {
    let sys = AffineLine { k: 0.7, q: -0.4 };
    let mut rng = SplitMix::new(5);
    for sample in 0..40 {
        let x = SVector::<f64, 4>::from_fn(|_, _| rng.uniform(-2.0, 2.0));
        let err = (sys.rhs(&x) - affine_by_hand(&sys, &x)).amax();
        assert!(err < 1e-14, "sample {sample}: rhs differs by {err:e}");
    }
    let info = sys.system_info().unwrap();
    assert_eq!(info.group_dim, 2);
    assert_eq!(
        info.matrices,
        &[&[1.0, 0.0, 0.0, 0.0][..], &[0.0, 1.0, 0.0, 0.0][..]]
    );
}

#[test]
fn free_affine_motion_follows_the_closed_form() {
    let sys = AffineLine { k: 0.0, q: 0.0 };
    let (c, phi, s0, t0) = (1.3_f64, -0.4_f64, 0.8_f64, 0.25_f64);
    let exact = |time: f64| {
        let z = c * time + phi;
        SVector::<f64, 4>::new(
            -c * z.tanh(),
            c / z.cosh(),
            s0 * phi.cosh() / z.cosh(),
            t0 + s0 * phi.cosh() * (z.tanh() - phi.tanh()),
        )
    };
    let traj = Simulation::new(&sys, exact(0.0))
        .method(Method::Dop853)
        .tolerance(1e-12, 1e-14)
        .t_end(4.0)
        .record_every(usize::MAX)
        .run()
        .unwrap();
    let err = (traj.last() - exact(4.0)).amax();
    println!("free aff(1) motion at t = 4: error {err:.3e}");
    assert!(err < 1e-10, "error {err:e}");
}

/// Each declaration above, declared at run time from its own text, computes what its generated
/// code computes, bit for bit, with the same metadata (`ep_tests::twins`; the twin check of
/// every declaration in the workspace, `declare/tape_schedule.rs`, finds this one).
#[test]
fn the_declarations_here_are_their_declared_twins() {
    let source = include_str!("group_declared_algebra.rs");
    ep_tests::twins::regular_twin(source, "DeclaredSo3Top", &pair().0);
    let line = AffineLine { k: 0.7, q: -0.4 };
    ep_tests::twins::regular_twin(source, "AffineLine", &line);
}

const EXAMPLE: &str = include_str!("../../../examples/declarations/heavy-top-so3-by-brackets.ep");

/// The example declaration file of this top is `DeclaredSo3Top` at the file's parameters,
/// bit for bit, its `SystemInfo` carrying the matrices of `group(names, rep)`.
#[test]
fn the_example_file_is_the_compiled_top() {
    let (text, params, _) = ep_tests::twins::declaration_file(EXAMPLE);
    let top = ep_tests::twins::with_parameters(pair().0, &params);
    ep_tests::twins::regular_text_twin(&text, "heavy-top-so3-by-brackets.ep", &top);
}

/// `rkmk4` steps the group element by the matrices of `group(names = [..], rep(..))`: the
/// example file declared at run time runs with it (what `ep simulate --declaration FILE
/// --method rkmk4` does), along the compiled top's trajectory bit for bit, keeping R a rotation.
#[test]
fn the_example_file_runs_with_rkmk4_at_run_time_as_compiled() {
    let (text, params, state) = ep_tests::twins::declaration_file(EXAMPLE);
    let declaration = ep_declare::declare(&text, &params).expect("the example declares");
    let declared = at_size::<12>(&declaration).expect("twelve components");
    let info = declared.system_info().expect("metadata");
    assert_eq!((info.group_dim, info.matrices.len()), (3, 3));
    let compiled = ep_tests::twins::with_parameters(pair().0, &params);
    let x0 = SVector::<f64, 12>::from_column_slice(&state.expect("the file gives a state"));
    let declared_run = Simulation::new(&declared, x0)
        .method(Method::Rkmk4)
        .dt(0.01)
        .t_end(5.0)
        .run()
        .expect("rkmk4 runs the declaration");
    let compiled_run = Simulation::new(&compiled, x0)
        .method(Method::Rkmk4)
        .dt(0.01)
        .t_end(5.0)
        .run()
        .expect("rkmk4 runs the compiled top");
    assert_eq!(declared_run.states().len(), compiled_run.states().len());
    for (a, b) in declared_run.states().iter().zip(compiled_run.states()) {
        ep_tests::twins::same_bits("rkmk4 state", a.as_slice(), b.as_slice());
    }
    let r = ep_core::nalgebra::Matrix3::from_row_slice(&declared_run.last().as_slice()[3..]);
    let drift = (r.transpose() * r - ep_core::nalgebra::Matrix3::identity()).amax();
    println!("rkmk4, 500 steps: |R^T R - 1| = {drift:.2e}");
    assert!(drift < 1e-12, "R left SO(3) by {drift:e}");
}
