//! The Butcher tableau of DOP853 (Dormand & Prince 1980 / Hairer's `dop853.f`; Hairer, Nørsett &
//! Wanner I, sec. II.5 and II.10): 12 explicit stages of an 8th-order solution, with a 5th-order
//! and a 3rd-order embedded estimator. The 13th evaluation of a step, `f(t + h, x_{n+1})`, is the
//! first stage of the next one (FSAL); no estimator needs it.
//!
//! The digits are copied verbatim (30 significant digits) from the coefficient list of
//! `dop853.f`, as reproduced in SciPy's `_ivp/dop853_coefficients.py`, so they can be checked
//! against the source line by line; the compiler rounds each to the nearest `f64`. The tests
//! below check them independently: every order condition up to order 8 (all 200 rooted trees)
//! for the propagated weights, up to order 5 and 3 for the two estimators, and that order 9
//! fails (so the check can fail at all). The dense-output stages 14–16 are not included: ep
//! records at step ends only.

// The literals are kept at the source's 30 digits on purpose (see above).
#![allow(clippy::excessive_precision)]

/// Number of stages of a step.
pub(crate) const STAGES: usize = 12;

/// Nodes `c_i` (`c_1 = 0`; `c_12 = 1`).
pub(crate) const C: [f64; STAGES] = [
    0.0,
    0.526001519587677318785587544488e-01,
    0.789002279381515978178381316732e-01,
    0.118350341907227396726757197510,
    0.281649658092772603273242802490,
    0.333333333333333333333333333333,
    0.25,
    0.307692307692307692307692307692,
    0.651282051282051282051282051282,
    0.6,
    0.857142857142857142857142857142,
    1.0,
];

/// Stage matrix `a_ij`, row `i` (0-based) holding the weights of the stages before it.
pub(crate) const A: [[f64; STAGES]; STAGES] = [
    [0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0],
    [
        5.26001519587677318785587544488e-2,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
    ],
    [
        1.97250569845378994544595329183e-2,
        5.91751709536136983633785987549e-2,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
    ],
    [
        2.95875854768068491816892993775e-2,
        0.0,
        8.87627564304205475450678981324e-2,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
    ],
    [
        2.41365134159266685502369798665e-1,
        0.0,
        -8.84549479328286085344864962717e-1,
        9.24834003261792003115737966543e-1,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
    ],
    [
        3.7037037037037037037037037037e-2,
        0.0,
        0.0,
        1.70828608729473871279604482173e-1,
        1.25467687566822425016691814123e-1,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
    ],
    [
        3.7109375e-2,
        0.0,
        0.0,
        1.70252211019544039314978060272e-1,
        6.02165389804559606850219397283e-2,
        -1.7578125e-2,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
    ],
    [
        3.70920001185047927108779319836e-2,
        0.0,
        0.0,
        1.70383925712239993810214054705e-1,
        1.07262030446373284651809199168e-1,
        -1.53194377486244017527936158236e-2,
        8.27378916381402288758473766002e-3,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
    ],
    [
        6.24110958716075717114429577812e-1,
        0.0,
        0.0,
        -3.36089262944694129406857109825,
        -8.68219346841726006818189891453e-1,
        2.75920996994467083049415600797e1,
        2.01540675504778934086186788979e1,
        -4.34898841810699588477366255144e1,
        0.0,
        0.0,
        0.0,
        0.0,
    ],
    [
        4.77662536438264365890433908527e-1,
        0.0,
        0.0,
        -2.48811461997166764192642586468,
        -5.90290826836842996371446475743e-1,
        2.12300514481811942347288949897e1,
        1.52792336328824235832596922938e1,
        -3.32882109689848629194453265587e1,
        -2.03312017085086261358222928593e-2,
        0.0,
        0.0,
        0.0,
    ],
    [
        -9.3714243008598732571704021658e-1,
        0.0,
        0.0,
        5.18637242884406370830023853209,
        1.09143734899672957818500254654,
        -8.14978701074692612513997267357,
        -1.85200656599969598641566180701e1,
        2.27394870993505042818970056734e1,
        2.49360555267965238987089396762,
        -3.0467644718982195003823669022,
        0.0,
        0.0,
    ],
    [
        2.27331014751653820792359768449,
        0.0,
        0.0,
        -1.05344954667372501984066689879e1,
        -2.00087205822486249909675718444,
        -1.79589318631187989172765950534e1,
        2.79488845294199600508499808837e1,
        -2.85899827713502369474065508674,
        -8.87285693353062954433549289258,
        1.23605671757943030647266201528e1,
        6.43392746015763530355970484046e-1,
        0.0,
    ],
];

/// Weights of the propagated 8th-order solution.
pub(crate) const B: [f64; STAGES] = [
    5.42937341165687622380535766363e-2,
    0.0,
    0.0,
    0.0,
    0.0,
    4.45031289275240888144113950566,
    1.89151789931450038304281599044,
    -5.8012039600105847814672114227,
    3.1116436695781989440891606237e-1,
    -1.52160949662516078556178806805e-1,
    2.01365400804030348374776537501e-1,
    4.47106157277725905176885569043e-2,
];

/// Weights of the embedded 3rd-order solution (`bhh1..3` of dop853.f).
pub(crate) const BHH: [f64; STAGES] = [
    0.244094488188976377952755905512,
    0.0,
    0.0,
    0.0,
    0.0,
    0.0,
    0.0,
    0.0,
    0.733846688281611857341361741547,
    0.0,
    0.0,
    0.220588235294117647058823529412e-1,
];

/// The 5th-order error estimator: 8th-order weights minus those of an embedded 5th-order
/// solution (`er1..er12` of dop853.f).
pub(crate) const E5: [f64; STAGES] = [
    0.1312004499419488073250102996e-1,
    0.0,
    0.0,
    0.0,
    0.0,
    -0.1225156446376204440720569753e1,
    -0.4957589496572501915214079952,
    0.1664377182454986536961530415e1,
    -0.3503288487499736816886487290,
    0.3341791187130174790297318841,
    0.8192320648511571246570742613e-1,
    -0.2235530786388629525884427845e-1,
];

// Dense output (DOP853's CONTD8, Hairer & Wanner; the coefficients of `dop853.f`): three more
// stages at c = 0.1, 0.2, 7/9 after the FSAL stage 13, and the rows of `rcont5..rcont8`.

/// Nodes of the dense-output stages 14, 15, 16.
pub(crate) const DENSE_C: [f64; 3] = [0.1e+00, 0.2e+00, 0.777777777777777777777777777778e+00];
/// Stage 14: weights of stages 1, 7, 8, 9, 10, 11, 12, 13.
pub(crate) const A14: [f64; 8] = [
    5.61675022830479523392909219681e-2,
    2.53500210216624811088794765333e-1,
    -2.46239037470802489917441475441e-1,
    -1.24191423263816360469010140626e-1,
    1.5329179827876569731206322685e-1,
    8.20105229563468988491666602057e-3,
    7.56789766054569976138603589584e-3,
    -8.298e-3,
];
/// Stage 15: weights of stages 1, 6, 7, 8, 11, 12, 13, 14.
pub(crate) const A15: [f64; 8] = [
    3.18346481635021405060768473261e-2,
    2.83009096723667755288322961402e-2,
    5.35419883074385676223797384372e-2,
    -5.49237485713909884646569340306e-2,
    -1.08347328697249322858509316994e-4,
    3.82571090835658412954920192323e-4,
    -3.40465008687404560802977114492e-4,
    1.41312443674632500278074618366e-1,
];
/// Stage 16: weights of stages 1, 6, 7, 8, 9, 13, 14, 15.
pub(crate) const A16: [f64; 8] = [
    -4.28896301583791923408573538692e-1,
    -4.69762141536116384314449447206e0,
    7.68342119606259904184240953878e0,
    4.06898981839711007970213554331e0,
    3.56727187455281109270669543021e-1,
    -1.39902416515901462129418009734e-3,
    2.9475147891527723389556272149e0,
    -9.15095847217987001081870187138e0,
];
/// `rcont5..rcont8 = h sum_j D[r][j] k_j` over stages 1, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15, 16.
pub(crate) const DENSE_D: [[f64; 12]; 4] = [
    [
        -0.84289382761090128651353491142e+01,
        0.56671495351937776962531783590e+00,
        -0.30689499459498916912797304727e+01,
        0.23846676565120698287728149680e+01,
        0.21170345824450282767155149946e+01,
        -0.87139158377797299206789907490e+00,
        0.22404374302607882758541771650e+01,
        0.63157877876946881815570249290e+00,
        -0.88990336451333310820698117400e-01,
        0.18148505520854727256656404962e+02,
        -0.91946323924783554000451984436e+01,
        -0.44360363875948939664310572000e+01,
    ],
    [
        0.10427508642579134603413151009e+02,
        0.24228349177525818288430175319e+03,
        0.16520045171727028198505394887e+03,
        -0.37454675472269020279518312152e+03,
        -0.22113666853125306036270938578e+02,
        0.77334326684722638389603898808e+01,
        -0.30674084731089398182061213626e+02,
        -0.93321305264302278729567221706e+01,
        0.15697238121770843886131091075e+02,
        -0.31139403219565177677282850411e+02,
        -0.93529243588444783865713862664e+01,
        0.35816841486394083752465898540e+02,
    ],
    [
        0.19985053242002433820987653617e+02,
        -0.38703730874935176555105901742e+03,
        -0.18917813819516756882830838328e+03,
        0.52780815920542364900561016686e+03,
        -0.11573902539959630126141871134e+02,
        0.68812326946963000169666922661e+01,
        -0.10006050966910838403183860980e+01,
        0.77771377980534432092869265740e+00,
        -0.27782057523535084065932004339e+01,
        -0.60196695231264120758267380846e+02,
        0.84320405506677161018159903784e+02,
        0.11992291136182789328035130030e+02,
    ],
    [
        -0.25693933462703749003312586129e+02,
        -0.15418974869023643374053993627e+03,
        -0.23152937917604549567536039109e+03,
        0.35763911791061412378285349910e+03,
        0.93405324183624310003907691704e+02,
        -0.37458323136451633156875139351e+02,
        0.10409964950896230045147246184e+03,
        0.29840293426660503123344363579e+02,
        -0.43533456590011143754432175058e+02,
        0.96324553959188282948394950600e+02,
        -0.39177261675615439165231486172e+02,
        -0.14972683625798562581422125276e+03,
    ],
];

#[cfg(test)]
mod tests {
    use super::*;

    /// A rooted tree: its order `|t|`, its density `gamma(t)` and its elementary weights
    /// `Phi_i(t)`, so that the order condition of `t` reads `b . Phi(t) = 1 / gamma(t)`
    /// (Butcher; Hairer, Nørsett & Wanner I, sec. II.2).
    struct Tree {
        order: usize,
        gamma: f64,
        phi: [f64; STAGES],
    }

    /// Every rooted tree of order `1..=max`, each once. A tree is the multiset of the subtrees
    /// of its root, enumerated as a non-decreasing sequence of indices into the smaller trees;
    /// `Phi_i([t_1, .., t_m]) = prod_k sum_j a_ij Phi_j(t_k)` and
    /// `gamma = |t| prod_k gamma(t_k)`.
    fn trees(max: usize) -> Vec<Tree> {
        let mut all = vec![Tree {
            order: 1,
            gamma: 1.0,
            phi: [1.0; STAGES],
        }];
        for n in 2..=max {
            let mut new = Vec::new();
            subtrees(&all, n - 1, 0, &mut Vec::new(), &mut new);
            all.extend(new);
        }
        all
    }

    fn subtrees(
        known: &[Tree],
        remaining: usize,
        first: usize,
        children: &mut Vec<usize>,
        out: &mut Vec<Tree>,
    ) {
        if remaining == 0 {
            let mut order = 1;
            let mut density = 1.0;
            let mut phi = [1.0; STAGES];
            for &c in children.iter() {
                let child = &known[c];
                order += child.order;
                density *= child.gamma;
                for (i, p) in phi.iter_mut().enumerate() {
                    *p *= (0..STAGES).map(|j| A[i][j] * child.phi[j]).sum::<f64>();
                }
            }
            out.push(Tree {
                order,
                gamma: order as f64 * density,
                phi,
            });
            return;
        }
        for (idx, tree) in known.iter().enumerate().skip(first) {
            if tree.order <= remaining {
                children.push(idx);
                subtrees(known, remaining - tree.order, idx, children, out);
                children.pop();
            }
        }
    }

    fn dot(w: &[f64; STAGES], phi: &[f64; STAGES]) -> f64 {
        w.iter().zip(phi).map(|(a, b)| a * b).sum()
    }

    /// The largest `|w . Phi(t) - target(t)|` over the trees of order `n`.
    fn residual(all: &[Tree], n: usize, w: &[f64; STAGES], target: impl Fn(&Tree) -> f64) -> f64 {
        all.iter()
            .filter(|t| t.order == n)
            .map(|t| (dot(w, &t.phi) - target(t)).abs())
            .fold(0.0, f64::max)
    }

    #[test]
    fn tree_counts_are_the_known_ones() {
        // OEIS A000081: 1, 1, 2, 4, 9, 20, 48, 115, 286 rooted trees of order 1..9.
        let all = trees(9);
        let counts: Vec<usize> = (1..=9)
            .map(|n| all.iter().filter(|t| t.order == n).count())
            .collect();
        assert_eq!(counts, [1, 1, 2, 4, 9, 20, 48, 115, 286]);
    }

    #[test]
    fn explicit_with_nodes_as_row_sums() {
        for i in 0..STAGES {
            assert!(A[i][i..].iter().all(|&a| a == 0.0), "row {i} not explicit");
            let sum: f64 = A[i].iter().sum();
            // Rounding of the sum: a few ulps of the sum of magnitudes (up to ~100 in rows 8-11).
            let scale: f64 = A[i].iter().map(|a| a.abs()).sum();
            assert!(
                (sum - C[i]).abs() <= 4.0 * f64::EPSILON * scale.max(1.0),
                "row {i}: {sum} vs c = {}",
                C[i]
            );
        }
    }

    /// The bushy trees `b . c^k = 1/(k+1)`, spelled out (also among the trees below).
    #[test]
    fn weights_integrate_polynomials_of_degree_7() {
        for k in 0..8 {
            let q: f64 = (0..STAGES).map(|j| B[j] * C[j].powi(k)).sum();
            assert!((q - 1.0 / (k + 1) as f64).abs() < 1e-14, "k = {k}: {q}");
        }
        let q: f64 = (0..STAGES).map(|j| B[j] * C[j].powi(8)).sum();
        assert!(
            (q - 1.0 / 9.0).abs() > 1e-7,
            "degree 8 integrated exactly: {q}"
        );
    }

    #[test]
    fn propagated_solution_has_order_8_exactly() {
        let all = trees(9);
        for n in 1..=8 {
            let r = residual(&all, n, &B, |t| 1.0 / t.gamma);
            assert!(r < 1e-13, "order {n}: residual {r:e}");
        }
        // The order-9 conditions fail (mpmath, 40 digits: max residual 2.7e-5).
        let r = residual(&all, 9, &B, |t| 1.0 / t.gamma);
        assert!(r > 1e-6, "order 9: residual {r:e}");
    }

    /// The estimators are differences of two solutions, so `w . Phi(t) = 0` up to the order of
    /// the lower one: 5 for `E5`, 3 for `B - BHH`, and not beyond.
    #[test]
    fn estimators_have_orders_5_and_3() {
        let all = trees(6);
        let mut e3 = B;
        for (e, bhh) in e3.iter_mut().zip(BHH) {
            *e -= bhh;
        }
        for n in 1..=5 {
            let r = residual(&all, n, &E5, |_| 0.0);
            assert!(r < 1e-13, "E5, order {n}: {r:e}");
        }
        assert!(residual(&all, 6, &E5, |_| 0.0) > 1e-5);
        for n in 1..=3 {
            let r = residual(&all, n, &e3, |_| 0.0);
            assert!(r < 1e-13, "E3, order {n}: {r:e}");
        }
        assert!(residual(&all, 4, &e3, |_| 0.0) > 1e-3);
    }

    /// The dense-output stages are consistent: each row of weights sums to its node (to the
    /// rounding of the 30-digit coefficients).
    #[test]
    fn dense_stage_rows_sum_to_their_nodes() {
        for (row, c) in [A14, A15, A16].iter().zip(DENSE_C) {
            let sum: f64 = row.iter().sum();
            assert!((sum - c).abs() < 1e-14, "{sum} vs {c}");
        }
    }
}
