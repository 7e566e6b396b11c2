//! The coadjoint action of a system's algebra, extended by its advected representations (and
//! by group entries of the state, for the tests of the action), as matrices `A(z)` acting on the
//! whole state vector: what the methods that step on the coadjoint orbit
//! ([`Method::Rkmk4`](crate::Method::Rkmk4), [`Method::LiePoissonVariational`](crate::Method::LiePoissonVariational))
//! need.
//!
//! With `z = (xi, b)`, `b = dl/da`, frozen, the Lie–Poisson equations are linear in the state,
//! `d/dt (mu, a) = A(z) (mu, a)` with `A(z) = [[ad*_xi, D(b)], [0, -rho(xi)]]` and
//! `D(b) a = b ◇ a`. The matrices `A(z)` close under the commutator ([`OrbitAlgebra::bracket`]),
//! so `exp(A(theta))` maps a state to one on the same coadjoint orbit of `g ⋉ V*`: every
//! Casimir is unchanged and `a` moves by `exp(-rho(theta))` exactly. The computation of the
//! bracket from the representation property is in docs/derivations.md, "The coadjoint action
//! on the whole state".

use nalgebra::Vector3;

use crate::dim::{DefaultAllocator, Dim, DimAlloc, OMatrix, OVector, zeros, zeros_square};

use crate::groups::so3;
use crate::groups::{expm, norm1};
use crate::{Error, SystemInfo};

/// Where the group entries `g` (row by row of the defining representation) sit in the state, and
/// the defining matrices they are multiplied by, so that the action moves `g` by
/// `g exp(rho_def(theta))`. The orbit methods pass `None`: a system with group entries has a
/// Lagrangian that may depend on g, whose torque moves the momentum off its orbit, and is
/// stepped on `R^m × G` by `integrators/group_product.rs` instead; a state with entries the
/// action does not account for is refused.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GroupBlock {
    /// Index of `g_11` in the state.
    pub offset: usize,
    /// One `dim × dim` row-major matrix per basis element.
    pub matrices: &'static [&'static [f64]],
    /// The size of the defining matrices.
    pub dim: usize,
}

/// How `exp(A(theta))` is computed.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Exponential {
    /// so(3) with `[e_i, e_j] = eps_ijk e_k` and nothing advected: `A(theta) = -hat(theta)`,
    /// Rodrigues' formula.
    Rodrigues,
    /// Scaling and squaring with Padé approximants ([`crate::groups::expm()`]).
    Pade,
}

/// The algebra of the matrices `A(z)` on an `N`-component state, precomputed once per run.
#[derive(Debug, Clone)]
pub struct OrbitAlgebra<D: Dim> {
    /// The state's dimension.
    state_dim: D,
    /// Dimension `n` of the declared algebra.
    algebra_dim: usize,
    /// The nonzero `(i, j, k, c_ij^k)`.
    structure: Vec<(usize, usize, usize, f64)>,
    /// Every advected representation's nonzero `(i, r, s, rho(e_i)_rs)`, with `r`, `s` counted
    /// over all advected components (0-based after the momenta).
    rep: Vec<(usize, usize, usize, f64)>,
    /// For each coordinate `p` of `z`, the nonzero entries `(row, column, value)` of `A(e_p)`.
    action: Vec<Vec<(usize, usize, f64)>>,
    exponential: Exponential,
}

/// The refusal of a state layout the algebra does not account for (by either orbit method:
/// rkmk4 and lie-poisson-variational both build their action here).
fn layout_error(reason: String) -> Error {
    Error::invalid("method", "a coadjoint-orbit method", reason)
}

impl<D: Dim> OrbitAlgebra<D>
where
    DefaultAllocator: DimAlloc<D>,
{
    /// The action of `info`'s algebra and advected quantities (and `group`, if given) on an
    /// `N`-component state; [`Error::InvalidSetting`] if they do not account for exactly `N`
    /// components or an index is out of range.
    pub fn from_info(
        info: &SystemInfo,
        group: Option<GroupBlock>,
        state_dim: D,
    ) -> Result<Self, Error> {
        let big_n = state_dim.value();
        let n = info.basis.len();
        if group.is_none() && !info.group.is_empty() {
            // A Lagrangian that depends on g adds the torque T_e^*L_g(dl/dg): the momentum then
            // leaves its coadjoint orbit, so stepping by the coadjoint action would integrate
            // other equations.
            return Err(layout_error(format!(
                "{} carries its group element in the state (group = [..]) and its Lagrangian may \
                 depend on it, which moves the momentum off its coadjoint orbit, so the \
                 coadjoint action does not describe its motion: use rkmk4 (it steps such systems \
                 on R^m × G, g by exact exponentials) or gauss6 (g on the group to round-off)",
                info.name
            )));
        }
        let d: usize = info.advected.iter().map(|q| q.components.len()).sum();
        let g = group.map_or(0, |b| b.dim * b.dim);
        if n + d + g != big_n {
            return Err(layout_error(format!(
                "the state of {} has {big_n} components, but its algebra ({n}) and advected \
                 quantities ({d}) account for {}{}: the orbit methods step by the coadjoint \
                 action and do not know how the other components move",
                info.name,
                n + d + g,
                if group.is_some() {
                    " with the group entries"
                } else {
                    ""
                },
            )));
        }
        let mut rep = Vec::new();
        let mut offset = 0;
        for q in info.advected {
            rep.extend(
                q.rep
                    .iter()
                    .map(|&(i, r, s, v)| (i, offset + r, offset + s, v)),
            );
            offset += q.components.len();
        }
        let structure = info.structure_constants.to_vec();
        let in_range = structure
            .iter()
            .all(|&(i, j, k, _)| i < n && j < n && k < n)
            && rep.iter().all(|&(i, r, s, _)| i < n && r < d && s < d);
        if !in_range {
            return Err(layout_error(format!(
                "the structure constants or representations of {} index past the algebra's \
                 dimension {n} or the {d} advected components",
                info.name
            )));
        }
        let mut action = vec![Vec::new(); n + d];
        for &(i, j, k, c) in &structure {
            // (ad*_xi mu)_j = sum xi^i c_ij^k mu_k
            action[i].push((j, k, c));
        }
        for &(i, r, s, v) in &rep {
            // -rho(xi) a: row n + r, column n + s.
            action[i].push((n + r, n + s, -v));
            // (b ◇ a)_i = -sum_rs b_r rho(e_i)_rs a_s: coordinate n + r of z, row i, column n + s.
            action[n + r].push((i, n + s, -v));
        }
        if let Some(block) = group {
            add_group_action(&mut action, &block, n)?;
        }
        let exponential = if n == 3 && d == 0 && group.is_none() && is_so3(&structure) {
            Exponential::Rodrigues
        } else {
            Exponential::Pade
        };
        Ok(OrbitAlgebra {
            state_dim,
            algebra_dim: n,
            structure,
            rep,
            action,
            exponential,
        })
    }

    /// The matrix `A(z)` acting on the state.
    pub fn action_matrix(&self, z: &OVector<f64, D>) -> OMatrix<f64, D, D> {
        let mut a = zeros_square(self.state_dim);
        for (p, entries) in self.action.iter().enumerate() {
            let zp = z[p];
            if zp != 0.0 {
                for &(r, c, v) in entries {
                    a[(r, c)] += v * zp;
                }
            }
        }
        a
    }

    /// The coordinates of the commutator `[A(u), A(v)]` (see the module docs): `xi = [v_xi,
    /// u_xi]`, `b = rho(u_xi)^T v_b - rho(v_xi)^T u_b`, zero group part.
    pub fn bracket(&self, u: &OVector<f64, D>, v: &OVector<f64, D>) -> OVector<f64, D> {
        let n = self.algebra_dim;
        let mut out = zeros(self.state_dim);
        for &(i, j, k, c) in &self.structure {
            out[k] += c * v[i] * u[j];
        }
        for &(i, r, s, val) in &self.rep {
            out[n + s] += val * (u[i] * v[n + r] - v[i] * u[n + r]);
        }
        out
    }

    /// `dexp^{-1}_u (k)` truncated after the second commutator, `k - [u, k]/2 + [u, [u, k]]/12`:
    /// the next term is `[u, [u, [u, [u, k]]]]/720`, `O(h^5)` for `u, k = O(h)`, which is what an
    /// order-4 Runge–Kutta–Munthe-Kaas method needs (Munthe-Kaas 1998; Iserles, Munthe-Kaas,
    /// Nørsett, Zanna, "Lie-group methods", Acta Numerica 2000, §4).
    pub fn dexp_inv(&self, u: &OVector<f64, D>, k: &OVector<f64, D>) -> OVector<f64, D> {
        let uk = self.bracket(u, k);
        let uuk = self.bracket(u, &uk);
        k - uk * 0.5 + uuk * (1.0 / 12.0)
    }

    /// `exp(A(theta)) v` without forming the exponential: the Taylor series of `exp(A/2^s) v`
    /// to round-off, applied `2^s` times with `|A|_1 / 2^s <= 1/2` (the Padé exponential
    /// beyond `|A|_1 = 8`). About `N^2` work per term
    /// against the `N^3` of a Padé approximant; what the Runge–Kutta–Munthe-Kaas stages use
    /// (the update itself goes through [`exp_action`](Self::exp_action)).
    pub fn exp_times(
        &self,
        theta: &OVector<f64, D>,
        v: &OVector<f64, D>,
    ) -> Option<OVector<f64, D>> {
        if self.exponential == Exponential::Rodrigues {
            return self.exp_action(theta).map(|m| m * v);
        }
        let a = self.action_matrix(theta);
        let norm = norm1(&a);
        if norm.is_nan() || norm > MAX_SERIES_NORM {
            // Large (or non-finite) arguments: squaring matrices is cheaper than 2^s passes.
            return self.exp_action(theta).map(|m| m * v);
        }
        let squarings = (norm / 0.5).log2().ceil().max(0.0) as u32;
        let a = a * 0.5f64.powi(squarings as i32);
        let mut out = v.clone();
        for _ in 0..(1u64 << squarings) {
            out = taylor_action(&a, &out, 0)?;
        }
        Some(out)
    }

    /// `exp(A(theta))`, `None` if it is not finite.
    pub fn exp_action(&self, theta: &OVector<f64, D>) -> Option<OMatrix<f64, D, D>> {
        match self.exponential {
            Exponential::Rodrigues => {
                let r = so3::exp(&-Vector3::new(theta[0], theta[1], theta[2]));
                let mut m = zeros_square(self.state_dim);
                for (row, col) in (0..3).flat_map(|i| (0..3).map(move |j| (i, j))) {
                    m[(row, col)] = r[(row, col)];
                }
                m.iter().all(|v| v.is_finite()).then_some(m)
            }
            Exponential::Pade => expm(&self.action_matrix(theta)),
        }
    }
}

/// Above this `|A|_1`, [`OrbitAlgebra::exp_times`] forms the exponential instead.
const MAX_SERIES_NORM: f64 = 8.0;

/// Most terms of a [`taylor_action`] series: enough for `|a|_1` up to about 10 (a scaled
/// exponential needs about 20 at `|a|_1 = 1/2`).
const MAX_SERIES_TERMS: usize = 80;

/// `sum_{j >= 0} a^j v / ((j + shift)! / shift!)` to round-off: `exp(a) v` for `shift = 0`,
/// `(e^a - 1)/a v` for `shift = 1`. `None` if it does not settle within 80 terms
/// or is not finite.
pub fn taylor_action<D: Dim>(
    a: &OMatrix<f64, D, D>,
    v: &OVector<f64, D>,
    shift: usize,
) -> Option<OVector<f64, D>>
where
    DefaultAllocator: DimAlloc<D>,
{
    let mut term = v.clone();
    let mut sum = v.clone();
    for j in 1..MAX_SERIES_TERMS {
        term = a * term / (j + shift) as f64;
        sum += &term;
        if term.amax() <= 0.25 * f64::EPSILON * sum.amax() {
            return sum.iter().all(|c| c.is_finite()).then_some(sum);
        }
    }
    None
}

/// `g -> g rho_def(xi)` on the row-major entries: `(g E_i)_ab = sum_c g_ac (E_i)_cb`.
fn add_group_action(
    action: &mut [Vec<(usize, usize, f64)>],
    block: &GroupBlock,
    n: usize,
) -> Result<(), Error> {
    let dim = block.dim;
    if block.matrices.len() != n || block.matrices.iter().any(|m| m.len() != dim * dim) {
        return Err(layout_error(format!(
            "the group block needs {n} defining matrices of {dim}x{dim} entries"
        )));
    }
    for (i, e) in block.matrices.iter().enumerate() {
        for a in 0..dim {
            for c in 0..dim {
                for b in 0..dim {
                    let v = e[c * dim + b];
                    if v != 0.0 {
                        let row = block.offset + a * dim + b;
                        let col = block.offset + a * dim + c;
                        action[i].push((row, col, v));
                    }
                }
            }
        }
    }
    Ok(())
}

/// Whether the structure constants are exactly `[e_i, e_j] = eps_ijk e_k`.
fn is_so3(structure: &[(usize, usize, usize, f64)]) -> bool {
    let mut c = [[[0.0; 3]; 3]; 3];
    for &(i, j, k, v) in structure {
        c[i][j][k] += v;
    }
    let eps = |i: usize, j: usize, k: usize| -> f64 {
        match (i, j, k) {
            (0, 1, 2) | (1, 2, 0) | (2, 0, 1) => 1.0,
            (0, 2, 1) | (2, 1, 0) | (1, 0, 2) => -1.0,
            _ => 0.0,
        }
    };
    (0..27).all(|t| c[t / 9][t / 3 % 3][t % 3] == eps(t / 9, t / 3 % 3, t % 3))
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;
    use crate::AdvectedInfo;
    use nalgebra::{SMatrix, SVector};

    /// `[e_i, e_j] = eps_ijk e_k`, for the tests here and in `integrators::rkmk`.
    pub(crate) const EPS: [(usize, usize, usize, f64); 6] = [
        (0, 1, 2, 1.0),
        (1, 2, 0, 1.0),
        (2, 0, 1, 1.0),
        (1, 0, 2, -1.0),
        (2, 1, 0, -1.0),
        (0, 2, 1, -1.0),
    ];
    /// hat(e_i) as (i, r, s, v): the vector representation of so(3).
    const HAT: [(usize, usize, usize, f64); 6] = [
        (0, 2, 1, 1.0),
        (0, 1, 2, -1.0),
        (1, 0, 2, 1.0),
        (1, 2, 0, -1.0),
        (2, 1, 0, 1.0),
        (2, 0, 1, -1.0),
    ];

    /// so(3) with nothing advected, for the tests here and in `integrators::rkmk`.
    pub(crate) const SO3_INFO: SystemInfo = SystemInfo {
        name: "test",
        algebra: "so3",
        basis: &["e1", "e2", "e3"],
        structure_constants: &EPS,
        velocity: &["w1", "w2", "w3"],
        momentum: &["m1", "m2", "m3"],
        advected: &[],
        parameters: &[],
        state: &[],
        conserved: &[],
        legendre: crate::LegendreInversion::Explicit,
        equations_unicode: "",
        lagrangian_unicode: "",
        matrices: &[],
        group_dim: 0,
        group: &[],
        declaration: "",
    };

    fn info(advected: &'static [AdvectedInfo]) -> SystemInfo {
        SystemInfo {
            advected,
            ..SO3_INFO
        }
    }

    static GAMMA: [AdvectedInfo; 1] = [AdvectedInfo {
        name: "gamma",
        components: &["g1", "g2", "g3"],
        rep_name: "vector",
        rep: &HAT,
    }];

    fn pseudo_random<const N: usize>(seed: u64) -> SVector<f64, N> {
        let mut s = seed;
        SVector::<f64, N>::from_fn(|_, _| {
            s = s
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            (s >> 11) as f64 / (1u64 << 53) as f64 - 0.5
        })
    }

    /// The heavy top's action is the one the conventions give: `Pi' = Pi × Omega + b × Gamma`,
    /// `Gamma' = Gamma × Omega` (docs/ARCHITECTURE.md, "The check every derivation must pass").
    #[test]
    fn heavy_top_action_is_the_documented_rhs() {
        let alg = OrbitAlgebra::from_info(&info(&GAMMA), None, nalgebra::Const::<6>).unwrap();
        let (z, x) = (pseudo_random::<6>(1), pseudo_random::<6>(2));
        let (w, b) = (z.fixed_rows::<3>(0), z.fixed_rows::<3>(3));
        let (pi, gamma) = (x.fixed_rows::<3>(0), x.fixed_rows::<3>(3));
        let ax = alg.action_matrix(&z) * x;
        let dpi = pi.cross(&w) + b.cross(&gamma);
        let dgamma = gamma.cross(&w);
        assert!((ax.fixed_rows::<3>(0) - dpi).norm() < 1e-15);
        assert!((ax.fixed_rows::<3>(3) - dgamma).norm() < 1e-15);
    }

    /// The coordinate bracket is the matrix commutator, for the heavy top's semidirect product
    /// and for so(3) with a group block (the rotation matrix of a rigid body).
    #[test]
    fn bracket_is_the_commutator_of_the_action() {
        let alg = OrbitAlgebra::from_info(&info(&GAMMA), None, nalgebra::Const::<6>).unwrap();
        for seed in 0..5 {
            let (u, v) = (
                pseudo_random::<6>(2 * seed),
                pseudo_random::<6>(2 * seed + 1),
            );
            let (au, av) = (alg.action_matrix(&u), alg.action_matrix(&v));
            let commutator = au * av - av * au;
            assert!(
                (alg.action_matrix(&alg.bracket(&u, &v)) - commutator)
                    .abs()
                    .max()
                    < 1e-15
            );
        }
        let alg =
            OrbitAlgebra::from_info(&info(&[]), Some(so3_block()), nalgebra::Const::<12>).unwrap();
        let mut u = pseudo_random::<12>(7);
        let mut v = pseudo_random::<12>(8);
        for k in 3..12 {
            u[k] = 0.0;
            v[k] = 0.0;
        }
        let (au, av) = (alg.action_matrix(&u), alg.action_matrix(&v));
        let commutator = au * av - av * au;
        assert!(
            (alg.action_matrix(&alg.bracket(&u, &v)) - commutator)
                .abs()
                .max()
                < 1e-15
        );
    }

    /// `hat(e_i)` row-major, the defining matrices of so(3).
    pub(crate) static SO3_MATRICES: [&[f64]; 3] = [
        &[0.0, 0.0, 0.0, 0.0, 0.0, -1.0, 0.0, 1.0, 0.0],
        &[0.0, 0.0, 1.0, 0.0, 0.0, 0.0, -1.0, 0.0, 0.0],
        &[0.0, -1.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0, 0.0],
    ];

    fn so3_block() -> GroupBlock {
        GroupBlock {
            offset: 3,
            matrices: &SO3_MATRICES,
            dim: 3,
        }
    }

    /// The group block moves `g` to `g exp(hat theta)` (Rodrigues, independently), and the
    /// momentum to `exp(-hat theta) mu` by the closed form, which the Padé path reproduces.
    #[test]
    fn exponential_moves_momentum_and_group_as_documented() {
        let theta = Vector3::new(0.3, -0.7, 0.45);
        let g0 = so3::exp(&Vector3::new(-0.2, 0.1, 0.9));
        let mu = Vector3::new(1.0, 2.0, -0.5);
        let alg =
            OrbitAlgebra::from_info(&info(&[]), Some(so3_block()), nalgebra::Const::<12>).unwrap();
        let mut z = SVector::<f64, 12>::zeros();
        let mut x = SVector::<f64, 12>::zeros();
        for i in 0..3 {
            z[i] = theta[i];
            x[i] = mu[i];
            for j in 0..3 {
                x[3 + 3 * i + j] = g0[(i, j)];
            }
        }
        let x1 = alg.exp_action(&z).unwrap() * x;
        let g1 = g0 * so3::exp(&theta);
        let mu1 = so3::exp(&-theta) * mu;
        for i in 0..3 {
            assert!((x1[i] - mu1[i]).abs() < 1e-15);
            for j in 0..3 {
                assert!((x1[3 + 3 * i + j] - g1[(i, j)]).abs() < 1e-15);
            }
        }
        let closed = OrbitAlgebra::from_info(&info(&[]), None, nalgebra::Const::<3>).unwrap();
        assert_eq!(closed.exponential, Exponential::Rodrigues);
        let z3 = SVector::<f64, 3>::from_fn(|i, _| theta[i]);
        let m3 = SVector::<f64, 3>::from_fn(|i, _| mu[i]);
        assert!((closed.exp_action(&z3).unwrap() * m3 - mu1).norm() < 1e-15);
    }

    /// The series paths agree with the Padé exponential, scaled or not, and `psi` with its
    /// definition `(e^a - 1)/a` on an invertible `a`.
    #[test]
    fn series_actions_agree_with_the_pade_exponential() {
        let alg = OrbitAlgebra::from_info(&info(&GAMMA), None, nalgebra::Const::<6>).unwrap();
        let v = pseudo_random::<6>(11);
        for scale in [0.05, 1.0, 6.0] {
            let theta = pseudo_random::<6>(12) * scale;
            let pade = alg.exp_action(&theta).unwrap() * v;
            let series = alg.exp_times(&theta, &v).unwrap();
            assert!(
                (pade - series).amax() < 1e-14 * pade.amax().max(1.0),
                "{scale}"
            );
        }
        let a = SMatrix::<f64, 3, 3>::new(0.3, -0.2, 0.1, 0.4, 0.5, -0.3, 0.0, 0.2, -0.6);
        let w = SVector::<f64, 3>::new(1.0, -2.0, 0.5);
        let psi = taylor_action(&a, &w, 1).unwrap();
        let direct = a
            .lu()
            .solve(&((expm(&a).unwrap() - SMatrix::identity()) * w))
            .unwrap();
        assert!((psi - direct).amax() < 1e-14);
    }

    #[test]
    fn a_state_the_algebra_does_not_account_for_is_refused() {
        let err = OrbitAlgebra::from_info(&info(&GAMMA), None, nalgebra::Const::<9>).unwrap_err();
        assert!(matches!(err, Error::InvalidSetting { name: "method", .. }));
        assert!(err.to_string().contains("9 components"), "{err}");
    }
}
