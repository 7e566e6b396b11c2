//! A field behind `dyn VectorFieldOf<D>`, which is what [`crate::SimulationOf::run`] hands the
//! integrators.
//!
//! `run` can execute any of the thirteen methods, so a run generic over the field's type
//! compiles all of them, with their event and dense-output variants, once for every field type
//! a program runs: a test crate with fifty systems compiled every integrator fifty times, and
//! that was most of the test suite's build. Behind the trait object each integrator is compiled
//! once per state dimension `D`. The price is one indirect call per evaluation of the field,
//! small beside the evaluation itself (the README's integrator benchmark measures it); the
//! arithmetic, and so every result, is the same bit for bit.

use crate::SystemInfo;
use crate::dim::{DefaultAllocator, Dim, DimAlloc, OMatrix, OVector, VectorFieldOf};

/// `&F` as a sized value, so that it coerces to `&dyn VectorFieldOf<D>` even when `F` itself is
/// a trait object (`dyn VectorField<N>`, as the command line's registry holds its systems).
pub(crate) struct ErasedField<'a, F: ?Sized>(pub(crate) &'a F);

impl<F, D> VectorFieldOf<D> for ErasedField<'_, F>
where
    F: VectorFieldOf<D> + ?Sized,
    D: Dim,
    DefaultAllocator: DimAlloc<D>,
{
    #[inline]
    fn derivative_into(&self, t: f64, x: &OVector<f64, D>, out: &mut OVector<f64, D>) {
        self.0.derivative_into(t, x, out)
    }

    #[inline]
    fn exact_jacobian_into(
        &self,
        t: f64,
        x: &OVector<f64, D>,
        out: &mut OMatrix<f64, D, D>,
    ) -> bool {
        self.0.exact_jacobian_into(t, x, out)
    }

    #[inline]
    fn field_algebra_info(&self) -> Option<&'static SystemInfo> {
        self.0.field_algebra_info()
    }

    #[inline]
    fn field_algebra_generator(&self, t: f64, x: &OVector<f64, D>) -> Option<OVector<f64, D>> {
        self.0.field_algebra_generator(t, x)
    }
}
