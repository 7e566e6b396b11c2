//! The built-in algebras and representations, as data.
//!
//! Each built-in algebra is given by its defining matrices, one per basis element, and its
//! structure constants are *computed* from them: `[A_i, A_j] = A_i A_j - A_j A_i` is expressed
//! back in the basis by an exact linear solve. Adding an algebra is a table entry in
//! [`BUILTINS`]; the unit tests compare the computed brackets with the ones docs/ARCHITECTURE.md states.
//! The families `so(N)` and `se(N)` ([`family()`], data in `family.rs`) write their structure
//! constants from a formula instead, checked against the matrices by the unit tests.
//!
//! | name | basis (pinned order) | defining matrices | `vector` representation |
//! |---|---|---|---|
//! | `so3` | e1 e2 e3 | 3×3 `hat(e_i)`, `(hat e_i)_jk = -eps_ijk` | the same, on R^3 |
//! | `se3` | e1 e2 e3 (rotations) e4 e5 e6 (translations) | 4×4 affine `[[hat w, v], [0, 0]]` | rotations by `hat`, translations by zero, on R^3 |
//! | `so31` | J1 J2 J3 K1 K2 K3 | 4×4 on (t, x, y, z), eta = diag(-1, 1, 1, 1): `(J_i)_jk = -eps_ijk` on the spatial block, `(K_i)_0i = (K_i)_i0 = 1` | the same, on R^{3,1} |
//! | `poincare` | J1 J2 J3 K1 K2 K3 P0 P1 P2 P3 | 5×5 affine `[[L, v], [0, 0]]` | the Lorentz part on R^{3,1}, translations by zero |
//! | `so(N)` | E12 E13 .. E1N E23 .. (`E1_2 ..` for N ≥ 10) | N×N `E_ij = e_i e_j^T - e_j e_i^T`, i < j | the same, on R^N |
//! | `se(N)` | those of `so(N)`, then T1 .. TN | (N+1)×(N+1) affine `[[E_ij, 0], [0, 0]]`, `[[0, e_k], [0, 0]]` | rotations by `E_ij`, translations by zero, on R^N |
//!
//! `so(3)` is `so3` in another basis: `E12 = -e3`, `E13 = e2`, `E23 = -e1` (as matrices,
//! `E_ab = -eps_abc hat(e_c)`), so a so3 vector `(x1, x2, x3)` has the `so(3)` coordinates
//! `(x12, x13, x23) = (-x3, x2, -x1)`, the upper triangle of `hat(x)`; `se(3)` is `se3` with the
//! same change on the rotations and the translations as they are.
//!
//! The `vector` representation of a semidirect product lets translations act by zero: a vector
//! advected by the group `G ⋉ V` is moved by the rotation (Lorentz) part only, as a direction
//! is. The `adjoint` representation exists for every algebra: `rho(e_i)_kj = c_ij^k`.

mod family;

use std::collections::HashMap;
use std::sync::{Mutex, OnceLock, PoisonError};

use proc_macro2::Span;

use crate::checked::{Algebra, AlgebraKind, Matrix};
use crate::limits;
use crate::linalg::{self, Solve};
use crate::rational::Rational;

/// A built-in algebra.
pub struct Builtin {
    /// The name used in `algebra = NAME`, and in `SystemInfo::algebra` (`so3`, `so(4)`).
    pub name: &'static str,
    /// Basis names, in the pinned order.
    pub basis: &'static [&'static str],
    /// Where its matrices and structure constants come from.
    source: Source,
    /// What `rep = vector` acts on, for messages.
    pub vector_space: &'static str,
}

/// The data behind a built-in: a table entry, or a member of a family.
enum Source {
    /// Fixed matrices; the structure constants are solved for from them.
    Table {
        /// The defining matrices, one per basis element.
        matrices: fn() -> Vec<Matrix>,
        /// rho(e_i) of the `vector` representation, one per basis element.
        vector: fn() -> Vec<Matrix>,
    },
    /// `so(N)`.
    So(usize),
    /// `se(N)`.
    Se(usize),
}

/// The built-in algebras with a fixed name, in the order messages list them.
pub const BUILTINS: &[Builtin] = &[
    Builtin {
        name: "so3",
        basis: &["e1", "e2", "e3"],
        source: Source::Table {
            matrices: so3_matrices,
            vector: so3_matrices,
        },
        vector_space: "R^3",
    },
    Builtin {
        name: "se3",
        basis: &["e1", "e2", "e3", "e4", "e5", "e6"],
        source: Source::Table {
            matrices: se3_matrices,
            vector: se3_vector,
        },
        vector_space: "R^3 (translations act by zero)",
    },
    Builtin {
        name: "so31",
        basis: &["J1", "J2", "J3", "K1", "K2", "K3"],
        source: Source::Table {
            matrices: so31_matrices,
            vector: so31_matrices,
        },
        vector_space: "R^{3,1}",
    },
    Builtin {
        name: "poincare",
        basis: &["J1", "J2", "J3", "K1", "K2", "K3", "P0", "P1", "P2", "P3"],
        source: Source::Table {
            matrices: poincare_matrices,
            vector: poincare_vector,
        },
        vector_space: "R^{3,1} (translations act by zero)",
    },
];

/// The families written `NAME(N)`, for messages.
pub const FAMILIES: &[&str] = &["so(N)", "se(N)"];

/// The built-in called `name`.
pub fn lookup(name: &str) -> Option<&'static Builtin> {
    BUILTINS.iter().find(|b| b.name == name)
}

/// Names of all built-ins, the families included (`so(N)`).
pub fn names() -> Vec<&'static str> {
    BUILTINS
        .iter()
        .map(|b| b.name)
        .chain(FAMILIES.iter().copied())
        .collect()
}

/// Why `NAME(N)` names no built-in.
#[derive(Debug, PartialEq, Eq)]
pub enum FamilyError {
    /// `NAME` is not `so` or `se`.
    UnknownFamily,
    /// `N < 2`.
    TooSmall,
    /// `N > MAX_BUILTIN_N`.
    TooLarge,
}

/// `so(n)` or `se(n)` (`family` is `"so"` or `"se"`). Each member is made once per process
/// and kept: its names must be `'static` (they end up in `SystemInfo`), and there are at most
/// `2 (MAX_BUILTIN_N - 1)` members, so the memory this keeps is bounded.
pub fn family(family: &str, n: u64) -> Result<&'static Builtin, FamilyError> {
    let is_se = match family {
        "so" => false,
        "se" => true,
        _ => return Err(FamilyError::UnknownFamily),
    };
    if n < 2 {
        return Err(FamilyError::TooSmall);
    }
    if n > limits::MAX_BUILTIN_N as u64 {
        return Err(FamilyError::TooLarge);
    }
    let n = n as usize;
    static MADE: OnceLock<Mutex<HashMap<(bool, usize), &'static Builtin>>> = OnceLock::new();
    let made = MADE.get_or_init(|| Mutex::new(HashMap::new()));
    // Entries are inserted whole, so a lock poisoned by a panic elsewhere is still consistent.
    let mut made = made.lock().unwrap_or_else(PoisonError::into_inner);
    let entry = made.entry((is_se, n)).or_insert_with(|| {
        let leak = |s: String| -> &'static str { Box::leak(s.into_boxed_str()) };
        let basis = if is_se {
            family::se_basis(n)
        } else {
            family::so_basis(n)
        };
        let basis: Vec<&'static str> = basis.into_iter().map(leak).collect();
        Box::leak(Box::new(Builtin {
            name: leak(format!("{family}({n})")),
            basis: Box::leak(basis.into_boxed_slice()),
            source: if is_se { Source::Se(n) } else { Source::So(n) },
            vector_space: leak(if is_se {
                format!("R^{n} (translations act by zero)")
            } else {
                format!("R^{n}")
            }),
        }))
    });
    Ok(*entry)
}

impl Builtin {
    /// The defining matrices, one per basis element.
    pub fn matrices(&self) -> Vec<Matrix> {
        match self.source {
            Source::Table { matrices, .. } => matrices(),
            Source::So(n) => family::so_matrices(n),
            Source::Se(n) => family::se_matrices(n),
        }
    }

    /// rho(e_i) of the `vector` representation, one per basis element.
    pub fn vector(&self) -> Vec<Matrix> {
        match self.source {
            Source::Table { vector, .. } => vector(),
            Source::So(n) => family::so_matrices(n),
            Source::Se(n) => family::se_vector(n),
        }
    }

    /// The algebra, with basis idents made at `span` and structure constants computed from the
    /// defining matrices (for a family, from its formula, which the unit tests check against
    /// the matrices). `Err` only if the table itself is wrong (the unit tests rule it out).
    pub fn algebra(&self, span: Span) -> Result<Algebra, String> {
        let matrices = self.matrices();
        let structure = match self.source {
            Source::Table { .. } => structure_from_matrices(&matrices)
                .map_err(|e| format!("internal error in built-in `{}`: {e}", self.name))?,
            Source::So(n) => family::so_structure(n),
            Source::Se(n) => family::se_structure(n),
        };
        Ok(Algebra {
            kind: AlgebraKind::Builtin(self.name),
            span,
            basis: self
                .basis
                .iter()
                .map(|b| syn::Ident::new(b, span))
                .collect(),
            structure,
            matrices: Some(matrices),
        })
    }
}

/// `c[i][j][k]` with `[A_i, A_j] = sum_k c[i][j][k] A_k`, by an exact solve per pair.
pub fn structure_from_matrices(mats: &[Matrix]) -> Result<Vec<Vec<Vec<Rational>>>, String> {
    let n = mats.len();
    let mut c = vec![vec![vec![Rational::ZERO; n]; n]; n];
    for i in 0..n {
        for j in 0..n {
            let comm = linalg::commutator(&mats[i], &mats[j]).ok_or("overflow")?;
            match linalg::express_in_basis(mats, &comm) {
                Solve::Solution(x) => c[i][j] = x,
                Solve::NotInSpan => {
                    return Err(format!(
                        "the commutator of matrices {i} and {j} is not in the span"
                    ))
                }
                Solve::Overflow => return Err("overflow".into()),
            }
        }
    }
    Ok(c)
}

/// The adjoint representation: `rho(e_i)_kj = c_ij^k`, so `rho(e_i) e_j = [e_i, e_j]`.
pub fn adjoint_rep(structure: &[Vec<Vec<Rational>>]) -> Vec<Matrix> {
    let n = structure.len();
    (0..n)
        .map(|i| {
            (0..n)
                .map(|k| (0..n).map(|j| structure[i][j][k]).collect())
                .collect()
        })
        .collect()
}

/// The Levi-Civita symbol eps_ijk for indices 0..3.
fn eps(i: usize, j: usize, k: usize) -> i128 {
    match (i, j, k) {
        (0, 1, 2) | (1, 2, 0) | (2, 0, 1) => 1,
        (0, 2, 1) | (2, 1, 0) | (1, 0, 2) => -1,
        _ => 0,
    }
}

/// A `size × size` matrix with the `3 × 3` block `hat(e_i)` at `(offset, offset)`:
/// `(hat e_i)_jk = -eps_ijk`, so `hat(e_i) v = e_i × v`.
fn hat_block(i: usize, size: usize, offset: usize) -> Matrix {
    let mut m = linalg::zeros(size, size);
    for j in 0..3 {
        for k in 0..3 {
            m[offset + j][offset + k] = Rational::int(-eps(i, j, k));
        }
    }
    m
}

/// A `size × size` matrix with a single 1 at `(row, col)`.
fn unit(size: usize, row: usize, col: usize) -> Matrix {
    let mut m = linalg::zeros(size, size);
    m[row][col] = Rational::ONE;
    m
}

fn so3_matrices() -> Vec<Matrix> {
    (0..3).map(|i| hat_block(i, 3, 0)).collect()
}

/// Rotations `[[hat e_i, 0], [0, 0]]`, then translations `[[0, e_i], [0, 0]]`.
fn se3_matrices() -> Vec<Matrix> {
    let rot = (0..3).map(|i| hat_block(i, 4, 0));
    let tr = (0..3).map(|i| unit(4, i, 3));
    rot.chain(tr).collect()
}

fn se3_vector() -> Vec<Matrix> {
    let rot = (0..3).map(|i| hat_block(i, 3, 0));
    let tr = (0..3).map(|_| linalg::zeros(3, 3));
    rot.chain(tr).collect()
}

/// The Lorentz generators embedded at the top left of a `size × size` matrix: J_i, then K_i.
fn lorentz(size: usize) -> Vec<Matrix> {
    let rot = (0..3).map(|i| hat_block(i, size, 1));
    let boost = (0..3).map(|i| {
        let mut m = unit(size, 0, i + 1);
        m[i + 1][0] = Rational::ONE;
        m
    });
    rot.chain(boost).collect()
}

fn so31_matrices() -> Vec<Matrix> {
    lorentz(4)
}

/// `[[L, 0], [0, 0]]` for the Lorentz generators, then translations `[[0, e_mu], [0, 0]]`.
fn poincare_matrices() -> Vec<Matrix> {
    let mut m = lorentz(5);
    m.extend((0..4).map(|mu| unit(5, mu, 4)));
    m
}

fn poincare_vector() -> Vec<Matrix> {
    let mut m = lorentz(4);
    m.extend((0..4).map(|_| linalg::zeros(4, 4)));
    m
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::check::algebra::{jacobi_failure, rep_failure};

    /// `[e_i, e_j]` as stated in docs/ARCHITECTURE.md, as a sparse list `(i, j, k, coefficient)`.
    fn structure_of(n: usize, brackets: &[(usize, usize, usize, i128)]) -> Vec<Vec<Vec<Rational>>> {
        let mut c = vec![vec![vec![Rational::ZERO; n]; n]; n];
        for &(i, j, k, v) in brackets {
            c[i][j][k] = Rational::int(v);
            c[j][i][k] = Rational::int(-v);
        }
        c
    }

    /// eps_ijk brackets between blocks starting at `a`, `b`, landing in the block at `out`.
    fn eps_block(a: usize, b: usize, out: usize, sign: i128) -> Vec<(usize, usize, usize, i128)> {
        let mut v = Vec::new();
        for i in 0..3 {
            for j in 0..3 {
                for k in 0..3 {
                    let e = eps(i, j, k);
                    if e != 0 && (a != b || i < j) {
                        v.push((a + i, b + j, out + k, sign * e));
                    }
                }
            }
        }
        v
    }

    fn computed(name: &str) -> Vec<Vec<Vec<Rational>>> {
        lookup(name)
            .unwrap()
            .algebra(Span::call_site())
            .unwrap()
            .structure
    }

    #[test]
    fn so3_brackets_match_design() {
        // docs/ARCHITECTURE.md: [e_i, e_j] = eps_ijk e_k.
        assert_eq!(computed("so3"), structure_of(3, &eps_block(0, 0, 0, 1)));
    }

    #[test]
    fn se3_brackets_match_design() {
        // docs/ARCHITECTURE.md: [R_i, R_j] = eps_ijk R_k, [R_i, T_j] = eps_ijk T_k, [T_i, T_j] = 0.
        let mut b = eps_block(0, 0, 0, 1);
        b.extend(eps_block(0, 3, 3, 1));
        assert_eq!(computed("se3"), structure_of(6, &b));
    }

    #[test]
    fn so31_brackets_match_design() {
        // docs/ARCHITECTURE.md: [J_i, J_j] = eps_ijk J_k, [J_i, K_j] = eps_ijk K_k, [K_i, K_j] = -eps_ijk J_k.
        let mut b = eps_block(0, 0, 0, 1);
        b.extend(eps_block(0, 3, 3, 1));
        b.extend(eps_block(3, 3, 0, -1));
        assert_eq!(computed("so31"), structure_of(6, &b));
    }

    #[test]
    fn poincare_brackets_match_the_semidirect_product() {
        // so31 ⋉ R^{3,1}: the Lorentz brackets as above, [X, P_mu] = (X e_mu) in the P block
        // for the 4×4 generator X, and [P_mu, P_nu] = 0. Written out:
        // [J_i, P_0] = 0, [J_i, P_j] = eps_ijk P_k, [K_i, P_0] = P_i, [K_i, P_j] = delta_ij P_0.
        let mut b = eps_block(0, 0, 0, 1);
        b.extend(eps_block(0, 3, 3, 1));
        b.extend(eps_block(3, 3, 0, -1));
        b.extend(eps_block(0, 7, 7, 1));
        for i in 0..3 {
            b.push((3 + i, 6, 7 + i, 1));
            b.push((3 + i, 7 + i, 6, 1));
        }
        assert_eq!(computed("poincare"), structure_of(10, &b));
    }

    #[test]
    fn built_ins_satisfy_jacobi() {
        for b in BUILTINS {
            let alg = b.algebra(Span::call_site()).unwrap();
            assert_eq!(jacobi_failure(&alg.structure), Ok(None), "{}", b.name);
        }
    }

    #[test]
    fn vector_and_adjoint_reps_are_representations() {
        for b in BUILTINS {
            let alg = b.algebra(Span::call_site()).unwrap();
            let vector = b.vector();
            assert_eq!(vector.len(), alg.dim());
            assert_eq!(
                rep_failure(&alg.structure, &vector),
                Ok(None),
                "{} vector",
                b.name
            );
            let adjoint = adjoint_rep(&alg.structure);
            assert_eq!(
                rep_failure(&alg.structure, &adjoint),
                Ok(None),
                "{} adjoint",
                b.name
            );
            // The defining matrices are a representation too (a faithful one).
            let defining = b.matrices();
            assert_eq!(
                rep_failure(&alg.structure, &defining),
                Ok(None),
                "{} defining",
                b.name
            );
        }
    }

    /// The members of the families the tests check, beside the fixed table.
    fn some_family_members() -> Vec<&'static Builtin> {
        (2..=6)
            .flat_map(|n| [family("so", n).unwrap(), family("se", n).unwrap()])
            .collect()
    }

    #[test]
    fn family_members_satisfy_jacobi_and_their_reps_are_representations() {
        for b in some_family_members() {
            let alg = b.algebra(Span::call_site()).unwrap();
            assert_eq!(jacobi_failure(&alg.structure), Ok(None), "{}", b.name);
            for (what, rho) in [("vector", b.vector()), ("defining", b.matrices())] {
                assert_eq!(rho.len(), alg.dim());
                assert_eq!(
                    rep_failure(&alg.structure, &rho),
                    Ok(None),
                    "{} {what}",
                    b.name
                );
            }
        }
    }

    #[test]
    fn so_of_3_is_so3_with_e12_e13_e23_equal_to_minus_e3_e2_minus_e1() {
        // The matrices themselves: E12 = -hat(e3), E13 = hat(e2), E23 = -hat(e1).
        let so3 = so3_matrices();
        let so_3 = family("so", 3).unwrap().matrices();
        let neg = |m: &Matrix| {
            linalg::combination(&[Rational::int(-1)], std::slice::from_ref(m), 3).unwrap()
        };
        assert_eq!(so_3, vec![neg(&so3[2]), so3[1].clone(), neg(&so3[0])]);
        // Hence the brackets, e.g. [E12, E13] = [-e3, e2] = e1 = -E23.
        let c = family("so", 3)
            .unwrap()
            .algebra(Span::call_site())
            .unwrap()
            .structure;
        assert_eq!(c[0][1], [Rational::ZERO, Rational::ZERO, Rational::int(-1)]);
        assert_eq!(c[0][2], [Rational::ZERO, Rational::ONE, Rational::ZERO]);
        assert_eq!(c[1][2], [Rational::int(-1), Rational::ZERO, Rational::ZERO]);
        // se(3): the same rotations, and the translations of se3 unchanged.
        let se3 = se3_matrices();
        let se_3 = family("se", 3).unwrap().matrices();
        let neg4 = |m: &Matrix| {
            linalg::combination(&[Rational::int(-1)], std::slice::from_ref(m), 4).unwrap()
        };
        assert_eq!(se_3[..3], [neg4(&se3[2]), se3[1].clone(), neg4(&se3[0])]);
        assert_eq!(se_3[3..], se3[3..]);
    }

    #[test]
    fn family_members_are_made_once_with_pinned_names() {
        let a = family("so", 4).unwrap();
        assert!(std::ptr::eq(a, family("so", 4).unwrap()));
        assert_eq!(a.name, "so(4)");
        assert_eq!(a.basis, ["E12", "E13", "E14", "E23", "E24", "E34"]);
        let se = family("se", 2).unwrap();
        assert_eq!((se.name, se.basis), ("se(2)", &["E12", "T1", "T2"][..]));
        assert_eq!(se.matrices()[0].len(), 3);
        assert_eq!(family("so", 1).err(), Some(FamilyError::TooSmall));
        let past = limits::MAX_BUILTIN_N as u64 + 1;
        assert_eq!(family("se", past).err(), Some(FamilyError::TooLarge));
        assert_eq!(family("su", 3).err(), Some(FamilyError::UnknownFamily));
        assert_eq!(
            family("so", limits::MAX_BUILTIN_N as u64)
                .unwrap()
                .basis
                .len(),
            190
        );
    }

    #[test]
    fn a_non_representation_is_caught() {
        // hat(e_i) with one sign flipped: rho(e1) -> -hat(e1) breaks [rho(e1), rho(e2)] = rho(e3).
        let alg = lookup("so3").unwrap().algebra(Span::call_site()).unwrap();
        let mut bad = so3_matrices();
        bad[0] = linalg::combination(&[Rational::int(-1)], &bad[..1], 3).unwrap();
        let failure = rep_failure(&alg.structure, &bad).unwrap().unwrap();
        assert_eq!((failure.i, failure.j), (0, 1));
        assert!(!linalg::is_zero(&failure.difference));
    }

    #[test]
    fn adjoint_rep_acts_by_brackets() {
        // rho(e1) e2 = [e1, e2] = e3 for so3.
        let alg = lookup("so3").unwrap().algebra(Span::call_site()).unwrap();
        let ad = adjoint_rep(&alg.structure);
        let col: Vec<Rational> = (0..3).map(|k| ad[0][k][1]).collect();
        assert_eq!(col, [Rational::ZERO, Rational::ZERO, Rational::ONE]);
    }

    #[test]
    fn basis_names_are_pinned() {
        assert_eq!(
            lookup("so31").unwrap().basis,
            ["J1", "J2", "J3", "K1", "K2", "K3"]
        );
        assert_eq!(lookup("poincare").unwrap().basis.len(), 10);
        assert_eq!(lookup("se3").unwrap().basis[3], "e4");
        assert!(lookup("so4").is_none());
    }
}
