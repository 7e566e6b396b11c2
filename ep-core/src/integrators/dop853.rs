//! Dormand–Prince 8(5,3), adaptive, as in Hairer's DOP853: 12 stages of an 8th-order solution
//! (tableau in [`dop853_tableau`](super::dop853_tableau)), local extrapolation, and the error
//! estimate of `dop853.f`, which combines a 5th-order estimator `e5` and a 3rd-order one `e3`
//! (scaled componentwise by `sk = atol + rtol max(|x_n|, |x_{n+1}|)`) as
//!
//! `err = h |e5|^2 / sqrt(N (|e5|^2 + 0.01 |e3|^2))`,
//!
//! which for small steps scales like the propagated 8th-order solution's error, as the
//! controller's exponent 1/8 assumes (docs/derivations.md, "DOP853's error norm"). The step
//! size comes from [`Dop853Controller`].
//!
//! Cost: 11 evaluations per attempted step, plus one per accepted step for
//! `f(t_{n+1}, x_{n+1})`, which is the next step's first stage (FSAL). A rejected step never
//! evaluates it, since no estimator needs it.
//!
//! The run (the first step, landing on `t_end`, the step-size floor, the attempt limit,
//! recording) is the shared [`adaptive`](super::adaptive) driver's. A trial step whose stages,
//! new state or FSAL evaluation are not finite comes back with a NaN error, a rejection.
//! Finiteness is checked where it is cheap: the error norm (a NaN or infinity in any stage
//! reaches it through the stage sums), and, for a step that would be accepted, the new state
//! and its derivative once.
//!
//! The stage sums are written out with the tableau's nonzero entries only, each as one pass over
//! the components (no temporaries), and the state update is compensated (Kahan) like every other
//! method's (its cost: docs/measurements.md, "Integrators").

use super::RunConfig;
use super::adaptive::{self, EmbeddedPair, Step};
use super::compensated::Compensated;
use super::controller::{Decision, Dop853Controller, Tolerances};
use super::dop853_tableau::{A, A14, A15, A16, B, BHH, C, DENSE_C, DENSE_D, E5};
use super::finite::all_finite;
use super::observer::StepObserver;
use super::stages::{stage_input, weighted};
use crate::dense::StepPolynomial;
use crate::dim::{DefaultAllocator, Dim, DimAlloc, OVector, VectorFieldOf, zeros};
use crate::trajectory::TrajectoryOf;
use crate::{Error, Stats};

/// The order of the local error the initial-step heuristic assumes (`IORD = 8` in DOP853).
const ORDER: u32 = 8;

/// Evaluations of a trial step before the FSAL one (stages 2..=12).
const TRIAL_EVALUATIONS: usize = 11;

/// The 12 stages `k1..k12` of a step from `(t, x0)` with step `h` (`k1 = f(t, x0)` given),
/// written into `out` in place (the pair keeps them for the step's continuous extension, and
/// a copy of twelve vectors per attempt would cost about as much as the extension saves); `y`
/// is the stage input's buffer.
#[inline(always)]
fn stages<F: VectorFieldOf<D> + ?Sized, D: Dim>(
    field: &F,
    t: f64,
    h: f64,
    x0: &OVector<f64, D>,
    first: &OVector<f64, D>,
    out: &mut [OVector<f64, D>; 12],
    y: &mut OVector<f64, D>,
) where
    DefaultAllocator: DimAlloc<D>,
{
    let [k1, k2, k3, k4, k5, k6, k7, k8, k9, k10, k11, k12] = out;
    k1.copy_from(first);
    stage_input!(y; x0, h; A[1][0], k1);
    field.derivative_into(t + C[1] * h, y, k2);
    stage_input!(y; x0, h; A[2][0], k1; A[2][1], k2);
    field.derivative_into(t + C[2] * h, y, k3);
    stage_input!(y; x0, h; A[3][0], k1; A[3][2], k3);
    field.derivative_into(t + C[3] * h, y, k4);
    stage_input!(y; x0, h; A[4][0], k1; A[4][2], k3; A[4][3], k4);
    field.derivative_into(t + C[4] * h, y, k5);
    stage_input!(y; x0, h; A[5][0], k1; A[5][3], k4; A[5][4], k5);
    field.derivative_into(t + C[5] * h, y, k6);
    stage_input!(y; x0, h; A[6][0], k1; A[6][3], k4; A[6][4], k5; A[6][5], k6);
    field.derivative_into(t + C[6] * h, y, k7);
    stage_input!(y; x0, h; A[7][0], k1; A[7][3], k4; A[7][4], k5; A[7][5], k6; A[7][6], k7);
    field.derivative_into(t + C[7] * h, y, k8);
    stage_input!(y; x0, h; A[8][0], k1; A[8][3], k4; A[8][4], k5; A[8][5], k6; A[8][6], k7;
        A[8][7], k8);
    field.derivative_into(t + C[8] * h, y, k9);
    stage_input!(y; x0, h; A[9][0], k1; A[9][3], k4; A[9][4], k5; A[9][5], k6; A[9][6], k7;
        A[9][7], k8; A[9][8], k9);
    field.derivative_into(t + C[9] * h, y, k10);
    stage_input!(y; x0, h; A[10][0], k1; A[10][3], k4; A[10][4], k5; A[10][5], k6;
        A[10][6], k7; A[10][7], k8; A[10][8], k9; A[10][9], k10);
    field.derivative_into(t + C[10] * h, y, k11);
    stage_input!(y; x0, h; A[11][0], k1; A[11][3], k4; A[11][4], k5; A[11][5], k6;
        A[11][6], k7; A[11][7], k8; A[11][8], k9; A[11][9], k10; A[11][10], k11);
    field.derivative_into(t + C[11] * h, y, k12);
}

/// The buffers of a step: the 12 stages, the stage input and the 8th-order slope.
struct Buffers<D: Dim>
where
    DefaultAllocator: DimAlloc<D>,
{
    all: [OVector<f64, D>; 12],
    y: OVector<f64, D>,
    slope: OVector<f64, D>,
}

impl<D: Dim> Buffers<D>
where
    DefaultAllocator: DimAlloc<D>,
{
    fn new(d: D) -> Self {
        Buffers {
            all: std::array::from_fn(|_| zeros(d)),
            y: zeros(d),
            slope: zeros(d),
        }
    }
}

/// The 12 stages from `(t, x)` with step `h` (`k1 = f(t, x)` given, the stages left in
/// `b.all`), the new state into `x1`, and the error norm of `dop853.f` (NaN or infinite when a
/// stage was).
#[allow(clippy::too_many_arguments)]
#[inline(always)]
fn trial<F: VectorFieldOf<D> + ?Sized, D: Dim>(
    field: &F,
    t: f64,
    h: f64,
    x: &Compensated<D>,
    k1: &OVector<f64, D>,
    tol: Tolerances,
    b: &mut Buffers<D>,
    x1: &mut Compensated<D>,
) -> f64
where
    DefaultAllocator: DimAlloc<D>,
{
    let x0 = x.value();
    let n = x0.nrows();
    stages(field, t, h, x0, k1, &mut b.all, &mut b.y);
    let [_, _, _, _, _, k6, k7, k8, k9, k10, k11, k12] = &b.all;
    let slope = &mut b.slope;
    // The 8th-order weights (b_2..b_5 = 0), shared by the update and the 3rd-order estimator.
    for i in 0..n {
        slope[i] = weighted!(i; B[0], k1; B[5], k6; B[6], k7; B[7], k8; B[8], k9; B[9], k10;
            B[10], k11; B[11], k12);
    }
    // The increment `slope * h`, in the stage input's buffer (free after the stages; the slope
    // itself is still needed by `e3`).
    let increment = &mut b.y;
    for i in 0..n {
        increment[i] = slope[i] * h;
    }
    x1.set_sum(x, increment);
    let x1v = x1.value();
    let mut sum5 = 0.0;
    let mut sum3 = 0.0;
    for i in 0..n {
        let e5 = weighted!(i; E5[0], k1; E5[5], k6; E5[6], k7; E5[7], k8; E5[8], k9; E5[9], k10;
            E5[10], k11; E5[11], k12);
        let e3 = slope[i] - weighted!(i; BHH[0], k1; BHH[8], k9; BHH[11], k12);
        let inv_sk = 1.0 / (tol.atol + tol.rtol * x0[i].abs().max(x1v[i].abs()));
        let q5 = e5 * inv_sk;
        let q3 = e3 * inv_sk;
        sum5 += q5 * q5;
        sum3 += q3 * q3;
    }
    let denominator = sum5 + 0.01 * sum3;
    // Both sums zero: a zero error (dop853.f sets the denominator to 1). A NaN sum is not
    // zero, so it reaches the controller as NaN, a rejection.
    if denominator == 0.0 {
        0.0
    } else {
        h * sum5 / (n as f64 * denominator).sqrt()
    }
}

/// DOP853 with its controller, for the shared [`adaptive`](super::adaptive) driver.
///
/// It keeps the stages of its latest attempt: the driver asks for the continuous extension
/// only of the step it has just accepted, so [`EmbeddedPair::dense`] reuses them and pays only
/// the three extra stages of CONTD8 instead of recomputing all twelve (the stages are the
/// step's own either way, bit for bit; the saving is 11 of 14 evaluations per dense step,
/// which is what the ring's sampled tracking spends most of its time on).
struct Dop853<D: Dim>
where
    DefaultAllocator: DimAlloc<D>,
{
    tol: Tolerances,
    controller: Dop853Controller,
    buffers: Buffers<D>,
    /// The step whose stages `buffers.all` holds.
    stages_of: Option<Step>,
}

impl<D: Dim> EmbeddedPair<D> for Dop853<D>
where
    DefaultAllocator: DimAlloc<D>,
{
    const ORDER: u32 = ORDER;

    #[inline(always)]
    fn attempt<F: VectorFieldOf<D> + ?Sized>(
        &mut self,
        field: &F,
        step: Step,
        x: &Compensated<D>,
        k1: &OVector<f64, D>,
        x1: &mut Compensated<D>,
        k_next: &mut OVector<f64, D>,
        stats: &mut Stats,
    ) -> f64 {
        let mut err = trial(
            field,
            step.t,
            step.h,
            x,
            k1,
            self.tol,
            &mut self.buffers,
            x1,
        );
        stats.evaluations += TRIAL_EVALUATIONS;
        self.stages_of = Some(step);
        if err <= 1.0 {
            // Acceptable (a NaN is not): the FSAL stage, and the one finiteness check of the
            // state and of its derivative.
            field.derivative_into(step.t_new, x1.value(), k_next);
            stats.evaluations += 1;
            if !(x1.is_finite() && all_finite(k_next)) {
                err = f64::NAN;
            }
        }
        err
    }

    #[inline(always)]
    fn decide(&mut self, h: f64, err: f64) -> Decision {
        self.controller.decide(h, err)
    }

    /// CONTD8: the order-7 continuous extension from the step's stages (those of the latest
    /// attempt when it is this step, as the driver guarantees; recomputed otherwise), the FSAL
    /// stage `k13 = f(t + h, x1)` and three more stages.
    fn dense<F: VectorFieldOf<D> + ?Sized>(
        &self,
        field: &F,
        step: Step,
        x0: &OVector<f64, D>,
        x1: &OVector<f64, D>,
        k1: &OVector<f64, D>,
        k13: &OVector<f64, D>,
        stats: &mut Stats,
    ) -> StepPolynomial<D> {
        let (t, h) = (step.t, step.h);
        let d0 = x0.shape_generic().0;
        let mut y = zeros(d0);
        let mut recomputed;
        let kept = if self.stages_of == Some(step) {
            &self.buffers.all
        } else {
            stats.evaluations += TRIAL_EVALUATIONS;
            recomputed = std::array::from_fn(|_| zeros(d0));
            stages(field, t, h, x0, k1, &mut recomputed, &mut y);
            &recomputed
        };
        let [k1, _, _, _, _, k6, k7, k8, k9, k10, k11, k12] = kept;
        let (mut k14, mut k15, mut k16) = (zeros(d0), zeros(d0), zeros(d0));
        let a = A14;
        stage_input!(&mut y; x0, h; a[0], k1; a[1], k7; a[2], k8; a[3], k9; a[4], k10; a[5], k11;
            a[6], k12; a[7], k13);
        field.derivative_into(t + DENSE_C[0] * h, &y, &mut k14);
        let a = A15;
        stage_input!(&mut y; x0, h; a[0], k1; a[1], k6; a[2], k7; a[3], k8; a[4], k11; a[5], k12;
            a[6], k13; a[7], k14);
        field.derivative_into(t + DENSE_C[1] * h, &y, &mut k15);
        let a = A16;
        stage_input!(&mut y; x0, h; a[0], k1; a[1], k6; a[2], k7; a[3], k8; a[4], k9; a[5], k13;
            a[6], k14; a[7], k15);
        field.derivative_into(t + DENSE_C[2] * h, &y, &mut k16);
        stats.evaluations += 3;
        let d = x1 - x0;
        let bspl = k1 * h - &d;
        let r4 = &d - k13 * h - &bspl;
        let r = |w: &[f64; 12]| {
            let mut out = zeros(d0);
            for i in 0..x0.nrows() {
                out[i] = h * weighted!(i; w[0], k1; w[1], k6; w[2], k7; w[3], k8; w[4], k9;
                    w[5], k10; w[6], k11; w[7], k12; w[8], k13; w[9], k14; w[10], k15;
                    w[11], k16);
            }
            out
        };
        let [d4, d5, d6, d7] = &DENSE_D;
        let (r5, r6, r7, r8) = (r(d4), r(d5), r(d6), r(d7));
        StepPolynomial::from_nested(t, h, &[x0, &d, &bspl, &r4, &r5, &r6, &r7, &r8])
    }
}

/// Run DOP853 over `[t0, t_end]`, watched by `observer`.
pub(crate) fn run<F: VectorFieldOf<D> + ?Sized, O: StepObserver<D>, D: Dim>(
    field: &F,
    cfg: &RunConfig<D>,
    stats: &mut Stats,
    observer: &mut O,
) -> Result<TrajectoryOf<D>, Error>
where
    DefaultAllocator: DimAlloc<D>,
{
    let pair = Dop853 {
        tol: adaptive::tolerances(cfg),
        controller: Dop853Controller::new(),
        buffers: Buffers::new(cfg.x0.shape_generic().0),
        stages_of: None,
    };
    adaptive::run(pair, field, cfg, stats, observer)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::integrators::dop853_tableau::STAGES;
    use crate::{FnField, VectorField};
    use nalgebra::SVector;

    /// The same step written generically from the full tableau (every `a_ij`, zeros included,
    /// plain sums): a check that the hand-written stage sums use the right entries and stages.
    fn reference_step<F: VectorField<3>>(
        field: &F,
        t: f64,
        h: f64,
        x: &SVector<f64, 3>,
    ) -> SVector<f64, 3> {
        let mut k = [SVector::<f64, 3>::zeros(); STAGES];
        for s in 0..STAGES {
            let mut y = *x;
            for (j, kj) in k.iter().enumerate().take(s) {
                y += kj * (h * A[s][j]);
            }
            k[s] = field.derivative(t + C[s] * h, &y);
        }
        let mut x1 = *x;
        for (j, kj) in k.iter().enumerate() {
            x1 += kj * (h * B[j]);
        }
        x1
    }

    /// A nonlinear, non-autonomous field, so that every stage input and time matters.
    fn field() -> impl VectorField<3> {
        FnField::new(|t: f64, x: &SVector<f64, 3>| {
            SVector::<f64, 3>::new(
                x[1] * x[2] + t.sin(),
                -x[0] * x[2] + 0.3 * x[1] * x[1],
                (x[0] - x[1]).cos() - 0.5 * t * x[2],
            )
        })
    }

    #[test]
    fn step_matches_the_generic_tableau_step() {
        let f = field();
        let x = SVector::<f64, 3>::new(0.7, -0.4, 1.1);
        let (t, h) = (0.3, 0.25);
        let k1 = f.derivative(t, &x);
        let tol = Tolerances {
            rtol: 1e-8,
            atol: 1e-10,
        };
        let mut x1 = Compensated::new(x);
        let err = trial(
            &f,
            t,
            h,
            &Compensated::new(x),
            &k1,
            tol,
            &mut Buffers::new(nalgebra::Const::<3>),
            &mut x1,
        );
        let expected = reference_step(&f, t, h, &x);
        let diff = (x1.value() - expected).amax();
        assert!(diff < 1e-15, "difference {diff:e}");
        assert!(err.is_finite() && err > 0.0);
    }

    /// For small steps the combined norm is `O(h^8)` (`e5 = O(h^5)`, `e3 = O(h^3)` before the
    /// factor `h`, see the module docs), so doubling `h` multiplies it by about `2^8 = 256`.
    #[test]
    fn error_estimate_scales_like_h_to_the_8th() {
        let f = field();
        let x = SVector::<f64, 3>::new(0.7, -0.4, 1.1);
        let k1 = f.derivative(0.0, &x);
        let tol = Tolerances {
            rtol: 1e-10,
            atol: 1e-10,
        };
        let e = |h: f64| {
            trial(
                &f,
                0.0,
                h,
                &Compensated::new(x),
                &k1,
                tol,
                &mut Buffers::new(nalgebra::Const::<3>),
                &mut Compensated::new(x),
            )
        };
        let ratio = e(0.02) / e(0.01);
        println!("err(0.02) / err(0.01) = {ratio}");
        assert!((200.0..320.0).contains(&ratio), "ratio {ratio}");
    }
}
