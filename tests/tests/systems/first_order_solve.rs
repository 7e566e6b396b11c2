//! `first_order::solve_velocity` on small constraints whose answers are known by construction:
//! the velocity is chosen first and `b = K xi` computed from it, so a correct solver returns
//! that velocity; a gauge along the kernel, a missing gauge and a `b` outside the range of `K`
//! are each reported as their own error.

use ep_core::nalgebra::{SMatrix, SVector};
use ep_core::{first_order, Error, FirstOrder, SystemInfo};
use ep_systems::FreeSpinningParticle;

/// `K xi = b` with `K` of rank 2 and kernel `(0, 1, 1)` (the third column is the second), a
/// generic 3x3 example in the shape of a gauge-invariant constraint.
struct Mock {
    b: SVector<f64, 3>,
    gauge: &'static [(usize, f64)],
}

fn k() -> SMatrix<f64, 3, 3> {
    SMatrix::<f64, 3, 3>::from_row_slice(&[
        2.0, 1.0, -1.0, //
        -1.0, 3.0, -3.0, //
        4.0, 0.5, -0.5,
    ])
}

impl FirstOrder<0, 3> for Mock {
    fn constraint(&self, _a: &SVector<f64, 0>) -> (SMatrix<f64, 3, 3>, SVector<f64, 3>) {
        (k(), self.b)
    }
    fn momentum(&self, _a: &SVector<f64, 0>) -> SVector<f64, 3> {
        SVector::zeros()
    }
    fn advection(&self, _a: &SVector<f64, 0>, _xi: &SVector<f64, 3>) -> SVector<f64, 0> {
        SVector::zeros()
    }
    fn gauge(&self) -> &'static [(usize, f64)] {
        self.gauge
    }
    fn info(&self) -> &'static SystemInfo {
        // Any declaration's metadata: the solver does not read it.
        FreeSpinningParticle::default().info()
    }
    fn equations_latex(&self) -> &'static str {
        ""
    }
}

/// No advected quantities.
fn a0() -> SVector<f64, 0> {
    SVector::zeros()
}

#[test]
fn a_gauge_across_the_kernel_gives_back_the_chosen_velocity() {
    let xi = SVector::<f64, 3>::new(0.7, -1.3, 0.25);
    let mock = Mock {
        b: k() * xi,
        gauge: &[(2, 0.25)],
    };
    let solved = first_order::solve_velocity(&mock, &a0()).expect("solvable");
    assert!((solved - xi).amax() < 1e-14, "{solved}");
    assert_eq!(first_order::kernel_dimension(&mock, &a0()), 1);
}

#[test]
fn a_gauge_along_a_fixed_direction_or_no_gauge_leaves_the_velocity_free() {
    let b = k() * SVector::<f64, 3>::new(0.7, -1.3, 0.25);
    // xi_0 is already fixed by K: fixing it again leaves the kernel direction free.
    let along = Mock {
        b,
        gauge: &[(0, 0.7)],
    };
    assert!(matches!(
        first_order::solve_velocity(&along, &a0()),
        Err(Error::GaugeDoesNotFixVelocity { free_directions: 1 })
    ));
    let none = Mock { b, gauge: &[] };
    assert!(matches!(
        first_order::solve_velocity(&none, &a0()),
        Err(Error::GaugeDoesNotFixVelocity { free_directions: 1 })
    ));
}

#[test]
fn a_right_hand_side_outside_the_range_has_no_velocity() {
    // The range of K is spanned by its first two columns; (1, 1, 1) is not in it: the
    // determinant of [c1 c2 (1, 1, 1)] is not zero.
    let outside = SVector::<f64, 3>::new(1.0, 1.0, 1.0);
    let m = SMatrix::<f64, 3, 3>::from_columns(&[k().column(0), k().column(1), outside.as_view()]);
    assert!(m.determinant().abs() > 1.0);
    let mock = Mock {
        b: outside,
        gauge: &[(2, 0.0)],
    };
    match first_order::solve_velocity(&mock, &a0()) {
        Err(Error::InconsistentConstraint { residual }) => assert!(residual > 1e-3),
        other => panic!("expected InconsistentConstraint, got {other:?}"),
    }
}
