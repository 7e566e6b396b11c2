//! State dimensions: what lets one integrator serve both a compiled system, whose state size is
//! a type-level constant (`Const<N>`, stack vectors `SVector<f64, N>`), and a system declared at
//! run time, whose size is a run-time number (`Dyn`, heap vectors allocated once per run).
//!
//! Everything that steps a state (the integrators, events, dense output, sensitivities) is
//! generic over a nalgebra dimension `D: Dim` and works on `OVector<f64, D>` and
//! `OMatrix<f64, D, D>`; the fixed-size names users write (`Trajectory<N>`, `Event<'_, N>`,
//! `Simulation<'_, F, N>`, ...) are aliases of the generic types at `Const<N>`, so a compiled
//! system runs exactly the code it ran before, with stack storage, while a declaration runs the
//! same code at `Dyn`. The fields the integrators take are [`VectorFieldOf<D>`]: every
//! [`VectorField<N>`] is one at `Const<N>` through a blanket impl, and a run-time system
//! implements it at `Dyn` by writing into the integrator's buffers (no allocation per stage).

use nalgebra::allocator::Allocator;
pub use nalgebra::{Const, DefaultAllocator, Dim, Dyn, OMatrix, OVector, U1, U8};

use crate::{SystemInfo, VectorField};

/// The storage a state dimension `D` needs: vectors, square matrices and the eight
/// coefficients of a step's interpolant. Every nalgebra dimension has it; the bound
/// `where DefaultAllocator: DimAlloc<D>` stands for the three allocator bounds at once.
pub trait DimAlloc<D: Dim>: Allocator<D> + Allocator<D, D> + Allocator<D, U8> {}

impl<D: Dim> DimAlloc<D> for DefaultAllocator where
    DefaultAllocator: Allocator<D> + Allocator<D, D> + Allocator<D, U8>
{
}

/// A vector field `dx/dt = f(t, x)` on `R^D` for any nalgebra dimension: what the integrators
/// call. Values are written into buffers the integrator owns, so a run-time (`Dyn`) field
/// allocates nothing per evaluation.
///
/// Every [`VectorField<N>`] (so every generated system) is a `VectorFieldOf<Const<N>>` through a
/// blanket impl; implement this trait directly only for a field whose size is known at run time
/// (`D = Dyn`), such as a run-time declaration.
pub trait VectorFieldOf<D: Dim>
where
    DefaultAllocator: DimAlloc<D>,
{
    /// Write `f(t, x)` into `out` (same size as `x`).
    fn derivative_into(&self, t: f64, x: &OVector<f64, D>, out: &mut OVector<f64, D>);

    /// Write the exact Jacobian `df/dx` at `(t, x)` into `out` and return `true`, or return
    /// `false` (leaving `out` unspecified) when the field has none; the implicit methods then
    /// use finite differences.
    fn exact_jacobian_into(
        &self,
        _t: f64,
        _x: &OVector<f64, D>,
        _out: &mut OMatrix<f64, D, D>,
    ) -> bool {
        false
    }

    /// The algebra this field is a Lie–Poisson flow on, if any (see
    /// [`VectorField::algebra_info`]).
    fn field_algebra_info(&self) -> Option<&'static SystemInfo> {
        None
    }

    /// The generating algebra element at `x`, if any (see
    /// [`VectorField::algebra_generator`]).
    fn field_algebra_generator(&self, _t: f64, _x: &OVector<f64, D>) -> Option<OVector<f64, D>> {
        None
    }
}

impl<S, const N: usize> VectorFieldOf<Const<N>> for S
where
    S: VectorField<N> + ?Sized,
{
    #[inline(always)]
    fn derivative_into(
        &self,
        t: f64,
        x: &OVector<f64, Const<N>>,
        out: &mut OVector<f64, Const<N>>,
    ) {
        *out = self.derivative(t, x);
    }

    #[inline(always)]
    fn exact_jacobian_into(
        &self,
        t: f64,
        x: &OVector<f64, Const<N>>,
        out: &mut OMatrix<f64, Const<N>, Const<N>>,
    ) -> bool {
        match self.exact_jacobian(t, x) {
            Some(j) => {
                *out = j;
                true
            }
            None => false,
        }
    }

    #[inline]
    fn field_algebra_info(&self) -> Option<&'static SystemInfo> {
        self.algebra_info()
    }

    #[inline]
    fn field_algebra_generator(
        &self,
        t: f64,
        x: &OVector<f64, Const<N>>,
    ) -> Option<OVector<f64, Const<N>>> {
        self.algebra_generator(t, x)
    }
}

/// A zero vector of the dimension `d` (`Const<N>` or `Dyn(n)`).
#[inline]
pub(crate) fn zeros<D: Dim>(d: D) -> OVector<f64, D>
where
    DefaultAllocator: DimAlloc<D>,
{
    OVector::<f64, D>::zeros_generic(d, U1)
}

/// A zero square matrix of the dimension `d`.
#[inline]
pub(crate) fn zeros_square<D: Dim>(d: D) -> OMatrix<f64, D, D>
where
    DefaultAllocator: DimAlloc<D>,
{
    OMatrix::<f64, D, D>::zeros_generic(d, d)
}

/// The dimension of a state vector.
#[inline]
pub(crate) fn dim_of<D: Dim>(x: &OVector<f64, D>) -> D
where
    DefaultAllocator: DimAlloc<D>,
{
    x.shape_generic().0
}

/// The matrix product `a b`, column by column (`gemv` on each column of `b`), in the same order
/// at every dimension.
///
/// nalgebra multiplies fixed-size matrices that way, but hands run-time (`Dyn`) matrices larger
/// than 5 × 5 to `matrixmultiply`, whose blocked kernels sum in another order (and use FMA
/// where the processor has it): a declaration run at `Dyn` would then differ from the same
/// system at `Const<N>` in the last bits. Every matrix product on the stepping side (the
/// tangent of the sensitivities, the matrix exponential) goes through here.
pub(crate) fn product<R: Dim, K: Dim, C: Dim>(
    a: &OMatrix<f64, R, K>,
    b: &OMatrix<f64, K, C>,
) -> OMatrix<f64, R, C>
where
    DefaultAllocator: Allocator<R, K> + Allocator<K, C> + Allocator<R, C>,
{
    let (rows, cols) = (a.shape_generic().0, b.shape_generic().1);
    let mut out = OMatrix::<f64, R, C>::zeros_generic(rows, cols);
    for j in 0..b.ncols() {
        out.column_mut(j).gemv(1.0, a, &b.column(j), 0.0);
    }
    out
}
