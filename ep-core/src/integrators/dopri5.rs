//! Dormand–Prince 5(4), adaptive, as in Hairer's DOPRI5: 7 stages with FSAL (the last stage of
//! an accepted step is the first of the next, so a step costs 6 evaluations), local
//! extrapolation (the 5th-order solution is propagated, the embedded 4th-order one only
//! estimates the error), and the PI controller of [`controller`](super::controller).
//!
//! The run itself (the first step, landing on `t_end`, the step-size floor, rejections of
//! non-finite trial steps, recording) is the shared [`adaptive`](super::adaptive) driver's.
//!
//! The stage sums are written out over the tableau's nonzero entries, one pass over the
//! components each, and rounded exactly like the vector expressions of the tableau; the error
//! norm doubles as the finiteness check of the stages (what that saves a step:
//! docs/measurements.md, "Integrators").

use super::RunConfig;
use super::adaptive::{self, EmbeddedPair, Step};
use super::compensated::Compensated;
use super::controller::{self, Decision, PiController, Tolerances};
use super::observer::StepObserver;
use super::stages::{stage_input, weighted};
use crate::dense::StepPolynomial;
use crate::dim::{DefaultAllocator, Dim, DimAlloc, OVector, VectorFieldOf, zeros};
use crate::trajectory::TrajectoryOf;
use crate::{Error, Stats};

// Butcher tableau (Dormand & Prince 1980; Hairer, Nørsett & Wanner I, Table II.5.2).
pub(crate) const C2: f64 = 1.0 / 5.0;
pub(crate) const C3: f64 = 3.0 / 10.0;
pub(crate) const C4: f64 = 4.0 / 5.0;
pub(crate) const C5: f64 = 8.0 / 9.0;
pub(crate) const A21: f64 = 1.0 / 5.0;
pub(crate) const A31: f64 = 3.0 / 40.0;
pub(crate) const A32: f64 = 9.0 / 40.0;
pub(crate) const A41: f64 = 44.0 / 45.0;
pub(crate) const A42: f64 = -56.0 / 15.0;
pub(crate) const A43: f64 = 32.0 / 9.0;
pub(crate) const A51: f64 = 19372.0 / 6561.0;
pub(crate) const A52: f64 = -25360.0 / 2187.0;
pub(crate) const A53: f64 = 64448.0 / 6561.0;
pub(crate) const A54: f64 = -212.0 / 729.0;
pub(crate) const A61: f64 = 9017.0 / 3168.0;
pub(crate) const A62: f64 = -355.0 / 33.0;
pub(crate) const A63: f64 = 46732.0 / 5247.0;
pub(crate) const A64: f64 = 49.0 / 176.0;
pub(crate) const A65: f64 = -5103.0 / 18656.0;
// 5th-order weights (= the 7th stage's row, which makes FSAL work).
pub(crate) const B1: f64 = 35.0 / 384.0;
pub(crate) const B3: f64 = 500.0 / 1113.0;
pub(crate) const B4: f64 = 125.0 / 192.0;
pub(crate) const B5: f64 = -2187.0 / 6784.0;
pub(crate) const B6: f64 = 11.0 / 84.0;
// Error weights: 5th- minus 4th-order weights.
pub(crate) const E1: f64 = 71.0 / 57600.0;
pub(crate) const E3: f64 = -71.0 / 16695.0;
pub(crate) const E4: f64 = 71.0 / 1920.0;
pub(crate) const E5: f64 = -17253.0 / 339200.0;
pub(crate) const E6: f64 = 22.0 / 525.0;
pub(crate) const E7: f64 = -1.0 / 40.0;
// Dense output of order 4 (Shampine 1986, as in DOPRI5's CONTD5): `rcont5 = h sum_j d_j k_j`.
pub(crate) const D1: f64 = -12715105075.0 / 11282082432.0;
pub(crate) const D3: f64 = 87487479700.0 / 32700410799.0;
pub(crate) const D4: f64 = -10690763975.0 / 1880347072.0;
pub(crate) const D5: f64 = 701980252875.0 / 199316789632.0;
pub(crate) const D6: f64 = -1453857185.0 / 822651844.0;
pub(crate) const D7: f64 = 69997945.0 / 29380423.0;

/// Evaluations of a trial step: stages 2..=7 (the first is the previous step's last).
const TRIAL_EVALUATIONS: usize = 6;

/// The stages `k2..k6`, the stage input and the sums of a step: buffers for the run, so a step
/// allocates nothing.
struct Buffers<D: Dim>
where
    DefaultAllocator: DimAlloc<D>,
{
    k: [OVector<f64, D>; 5],
    y: OVector<f64, D>,
    sum: OVector<f64, D>,
}

impl<D: Dim> Buffers<D>
where
    DefaultAllocator: DimAlloc<D>,
{
    fn new(d: D) -> Self {
        Buffers {
            k: std::array::from_fn(|_| zeros(d)),
            y: zeros(d),
            sum: zeros(d),
        }
    }

    /// One trial step from `(t, x)` with step `h` (`k1 = f(t, x)` given): the new state into
    /// `x1`, the last stage `f(t + h, x1)` into `k7`, and the error norm
    /// ([`controller::error_norm`] of the embedded error estimate; NaN or infinite when `k7`,
    /// the new state or the estimate is not finite). Each stage input, the 5th-order increment
    /// and the error estimate is one pass over the components through the tableau's nonzero
    /// entries (see [`stages`](super::stages)); every sum is evaluated in the order, and so
    /// with the rounding, of the vector expressions `x + (k1 a31 + k2 a32) h`,
    /// `(k1 b1 + k3 b3 + ...) h` and `(k1 e1 + ... + k7 e7) h` (tested), so a trial step is bit
    /// for bit what it was when written with those expressions.
    ///
    /// Finiteness is checked once, on the new state. A step is acceptable only if the new state,
    /// `k7` (the next step's first stage) and the norm are finite: `k7`, like `k1` and `k3..k6`,
    /// enters the error estimate with a nonzero weight, so a non-finite one makes the norm
    /// non-finite; the new state may overflow with finite stages, so it is checked itself.
    /// (`k2` has weight zero; it matters only through the stages it feeds.)
    #[allow(clippy::too_many_arguments)]
    #[inline(always)]
    fn trial<F: VectorFieldOf<D> + ?Sized>(
        &mut self,
        field: &F,
        t: f64,
        h: f64,
        x: &Compensated<D>,
        k1: &OVector<f64, D>,
        tol: Tolerances,
        x1: &mut Compensated<D>,
        k7: &mut OVector<f64, D>,
    ) -> f64 {
        let x0 = x.value();
        self.inner_stages(field, t, h, x0, k1);
        let [_, k3, k4, k5, k6] = &self.k;
        let n = x0.nrows();
        // b2 = e2 = 0: k2 enters neither the update nor the error estimate.
        for i in 0..n {
            self.sum[i] = h * weighted!(i; B1, k1; B3, k3; B4, k4; B5, k5; B6, k6);
        }
        x1.set_sum(x, &self.sum);
        field.derivative_into(t + h, x1.value(), k7);
        for i in 0..n {
            self.sum[i] = h * weighted!(i; E1, k1; E3, k3; E4, k4; E5, k5; E6, k6; E7, k7);
        }
        let norm = controller::error_norm(&self.sum, x0, x1.value(), tol.rtol, tol.atol);
        if x1.is_finite() { norm } else { f64::NAN }
    }

    /// Stages 2..=6 of a step from `(t, x0)` (`k1 = f(t, x0)` given), into `k[0..5]` (`k2`
    /// has weight zero in the update, the estimate and the dense output).
    #[inline(always)]
    fn inner_stages<F: VectorFieldOf<D> + ?Sized>(
        &mut self,
        field: &F,
        t: f64,
        h: f64,
        x0: &OVector<f64, D>,
        k1: &OVector<f64, D>,
    ) {
        let [k2, k3, k4, k5, k6] = &mut self.k;
        let y = &mut self.y;
        // One term: `h a21` folded into one coefficient, one multiplication per component.
        let h21 = h * A21;
        for i in 0..x0.nrows() {
            y[i] = x0[i] + k1[i] * h21;
        }
        field.derivative_into(t + C2 * h, y, k2);
        stage_input!(y; x0, h; A31, k1; A32, k2);
        field.derivative_into(t + C3 * h, y, k3);
        stage_input!(y; x0, h; A41, k1; A42, k2; A43, k3);
        field.derivative_into(t + C4 * h, y, k4);
        stage_input!(y; x0, h; A51, k1; A52, k2; A53, k3; A54, k4);
        field.derivative_into(t + C5 * h, y, k5);
        stage_input!(y; x0, h; A61, k1; A62, k2; A63, k3; A64, k4; A65, k5);
        field.derivative_into(t + h, y, k6);
    }
}

/// One trial step into new vectors (for the tests): the new state, `k7` and the error norm.
#[cfg(test)]
struct Trial<D: Dim>
where
    DefaultAllocator: DimAlloc<D>,
{
    x1: Compensated<D>,
    k7: OVector<f64, D>,
    err: f64,
}

#[cfg(test)]
fn trial<F: VectorFieldOf<D> + ?Sized, D: Dim>(
    field: &F,
    t: f64,
    h: f64,
    x: &Compensated<D>,
    k1: &OVector<f64, D>,
    tol: Tolerances,
) -> Trial<D>
where
    DefaultAllocator: DimAlloc<D>,
{
    let mut buffers = Buffers::new(k1.shape_generic().0);
    let (mut x1, mut k7) = (x.clone(), k1.clone());
    let err = buffers.trial(field, t, h, x, k1, tol, &mut x1, &mut k7);
    Trial { x1, k7, err }
}

/// Dopri5 with its PI controller, for the shared [`adaptive`](super::adaptive) driver.
struct Dopri5<D: Dim>
where
    DefaultAllocator: DimAlloc<D>,
{
    tol: Tolerances,
    controller: PiController,
    buffers: Buffers<D>,
}

impl<D: Dim> EmbeddedPair<D> for Dopri5<D>
where
    DefaultAllocator: DimAlloc<D>,
{
    /// `IORD = 5` in DOPRI5: the error estimator's order plus one.
    const ORDER: u32 = 5;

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
        let err = self
            .buffers
            .trial(field, step.t, step.h, x, k1, self.tol, x1, k_next);
        stats.evaluations += TRIAL_EVALUATIONS;
        err
    }

    #[inline(always)]
    fn decide(&mut self, h: f64, err: f64) -> Decision {
        // A non-finite error norm (see `trial`) is a rejection with the largest reduction.
        self.controller.decide(h, err)
    }

    /// CONTD5: the order-4 continuous extension from the stages (recomputed, 5 evaluations)
    /// and the FSAL stage `k7`.
    fn dense<F: VectorFieldOf<D> + ?Sized>(
        &self,
        field: &F,
        step: Step,
        x0: &OVector<f64, D>,
        x1: &OVector<f64, D>,
        k1: &OVector<f64, D>,
        k7: &OVector<f64, D>,
        stats: &mut Stats,
    ) -> StepPolynomial<D> {
        let (t, h) = (step.t, step.h);
        let mut b = Buffers::new(x0.shape_generic().0);
        b.inner_stages(field, t, h, x0, k1);
        stats.evaluations += TRIAL_EVALUATIONS - 1;
        let [_, k3, k4, k5, k6] = &b.k;
        let d = x1 - x0;
        let bspl = k1 * h - &d;
        let r4 = &d - k7 * h - &bspl;
        let mut r5 = d.clone();
        for i in 0..x0.nrows() {
            r5[i] = h * weighted!(i; D1, k1; D3, k3; D4, k4; D5, k5; D6, k6; D7, k7);
        }
        StepPolynomial::from_nested(t, h, &[x0, &d, &bspl, &r4, &r5])
    }
}

/// Run Dopri5 over `[t0, t_end]`, watched by `observer`.
pub(crate) fn run<F: VectorFieldOf<D> + ?Sized, O: StepObserver<D>, D: Dim>(
    field: &F,
    cfg: &RunConfig<D>,
    stats: &mut Stats,
    observer: &mut O,
) -> Result<TrajectoryOf<D>, Error>
where
    DefaultAllocator: DimAlloc<D>,
{
    let pair = Dopri5 {
        tol: adaptive::tolerances(cfg),
        controller: PiController::new(),
        buffers: Buffers::new(cfg.x0.shape_generic().0),
    };
    adaptive::run(pair, field, cfg, stats, observer)
}

#[cfg(test)]
mod tests {
    use std::cell::Cell;

    use super::*;
    use crate::FnField;
    use crate::VectorField;
    use crate::integrators::finite::all_finite;
    use nalgebra::SVector;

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

    const TOL: Tolerances = Tolerances {
        rtol: 1e-8,
        atol: 1e-10,
    };

    /// The step written with nalgebra vector expressions (the form of the Butcher tableau, and
    /// of this file before the stage sums were written out): the written-out sums must round
    /// identically.
    #[test]
    fn trial_rounds_like_the_vector_expressions() {
        let f = field();
        let x0 = SVector::<f64, 3>::new(0.7, -0.4, 1.1);
        let x = Compensated::new(x0);
        for (t, h) in [(0.3, 0.25), (1.7, 1e-3), (-2.0, 0.9)] {
            let k1 = f.derivative(t, &x0);
            let k2 = f.derivative(t + C2 * h, &(x0 + k1 * (h * A21)));
            let k3 = f.derivative(t + C3 * h, &(x0 + (k1 * A31 + k2 * A32) * h));
            let k4 = f.derivative(t + C4 * h, &(x0 + (k1 * A41 + k2 * A42 + k3 * A43) * h));
            let k5 = f.derivative(
                t + C5 * h,
                &(x0 + (k1 * A51 + k2 * A52 + k3 * A53 + k4 * A54) * h),
            );
            let k6 = f.derivative(
                t + h,
                &(x0 + (k1 * A61 + k2 * A62 + k3 * A63 + k4 * A64 + k5 * A65) * h),
            );
            let mut x1 = x;
            x1.add(&((k1 * B1 + k3 * B3 + k4 * B4 + k5 * B5 + k6 * B6) * h));
            let k7 = f.derivative(t + h, x1.value());
            let estimate = (k1 * E1 + k3 * E3 + k4 * E4 + k5 * E5 + k6 * E6 + k7 * E7) * h;
            let err = controller::error_norm(&estimate, &x0, x1.value(), TOL.rtol, TOL.atol);

            let tr = trial(&f, t, h, &x, &k1, TOL);
            assert_eq!(tr.x1, x1, "t = {t}, h = {h}");
            assert_eq!(tr.k7, k7, "t = {t}, h = {h}");
            assert_eq!(tr.err.to_bits(), err.to_bits(), "t = {t}, h = {h}");
        }
    }

    /// Stages of 1e308 overflow the increment (the new state is infinite) while the error
    /// estimate stays finite (the error weights sum to zero) and the infinite state only
    /// enlarges the scales: the norm alone would accept this step, the state check rejects it.
    #[test]
    fn an_overflowing_state_is_not_finite_even_with_finite_stages() {
        let f = FnField::new(|_t: f64, _x: &SVector<f64, 2>| SVector::<f64, 2>::repeat(1e308));
        let x = Compensated::new(SVector::<f64, 2>::repeat(1.0));
        let k1 = f.derivative(0.0, x.value());
        let h = 10.0;
        let tr = trial(&f, 0.0, h, &x, &k1, TOL);
        // Every stage is k1.
        let estimate = k1 * ((E1 + E3 + E4 + E5 + E6 + E7) * h);
        let norm_alone = controller::error_norm(&estimate, x.value(), tr.x1.value(), 1e-8, 1e-10);
        assert!(norm_alone <= 1.0, "{norm_alone}");
        assert!(all_finite(&tr.k7));
        assert!(!tr.x1.is_finite());
        assert!(tr.err.is_nan(), "{}", tr.err);
    }

    /// A last stage that is not finite (here on the field's 6th call in the trial step, which is
    /// `k7`) reaches the norm through its weight `e7`.
    #[test]
    fn a_non_finite_last_stage_makes_the_norm_non_finite() {
        let calls = Cell::new(0);
        let f = FnField::new(|_t: f64, x: &SVector<f64, 2>| {
            calls.set(calls.get() + 1);
            if calls.get() == 7 {
                SVector::<f64, 2>::new(f64::INFINITY, 0.0)
            } else {
                SVector::<f64, 2>::new(x[1], -x[0])
            }
        });
        let x = Compensated::new(SVector::<f64, 2>::new(1.0, 0.0));
        let k1 = f.derivative(0.0, x.value());
        let tr = trial(&f, 0.0, 0.1, &x, &k1, TOL);
        assert_eq!(calls.get(), 7);
        assert!(tr.x1.is_finite());
        assert!(!tr.err.is_finite(), "{}", tr.err);
    }
}
