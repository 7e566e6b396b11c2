//! The checks `#[euler_poincare]`'s generated self-test runs (`ep_core::self_test::check_generated`:
//! the Jacobian and the parameter Jacobian against central differences, the ad* identity, the
//! Legendre map, the energy identity, conservation along a short Gauss6 run), applied here to
//! the declarations of the tests crate's own library through the same function.
//!
//! The library's unit-test target is switched off (`tests/Cargo.toml`): compiling the whole
//! library a second time as a test harness only to run these cost the suite half a minute of
//! building. Same seeds and parameter draws as the generated test.

use ep_core::self_test::{check_generated, SplitMix};
use ep_tests::lie_algebras::{Sl3Body, So4Body, So5Body};
use ep_tests::orthogonal::{KirchhoffSe3, ManakovSo4, ManakovSo5};

/// One test per declaration: parameters drawn in `[0.5, 2)` in field order, as the macro does.
macro_rules! self_check {
    ($test:ident, $ty:ident, $n:literal, $p:literal, [$($field:ident),+]) => {
        #[test]
        fn $test() {
            let mut rng = SplitMix::new(0x5eed_0f_e9);
            let mut system = $ty { $($field: rng.uniform(0.5, 2.0)),+ };
            if let Err(why) = check_generated::<$ty, $n, $p>(&mut system) {
                panic!("{}: {why}", stringify!($ty));
            }
        }
    };
}

self_check!(so5_body, So5Body, 10, 5, [j1, j2, j3, j4, j5]);
self_check!(sl3_body, Sl3Body, 8, 8, [k1, k2, k3, k4, k5, k6, k7, k8]);
self_check!(so4_body, So4Body, 6, 4, [j1, j2, j3, j4]);
self_check!(manakov_so4, ManakovSo4, 6, 4, [j1, j2, j3, j4]);
self_check!(manakov_so5, ManakovSo5, 10, 5, [j1, j2, j3, j4, j5]);
self_check!(kirchhoff_se3, KirchhoffSe3, 6, 6, [i1, i2, i3, m1, m2, m3]);

/// The tests crate's hand-written oracles (`ep_tests::oracles`): their Jacobians against
/// central differences of their own right-hand sides.
#[test]
fn oracle_jacobians_match_central_differences() {
    use ep_core::nalgebra::{SMatrix, SVector};
    use ep_core::LiePoisson;
    use ep_tests::differences::central_jacobian;
    use ep_tests::oracles::{HeavyTop, RigidBody};
    fn compare<S: LiePoisson<N>, const N: usize>(name: &str, system: &S, x: SVector<f64, N>) {
        let exact: SMatrix<f64, N, N> = system.jacobian(&x);
        let differences = central_jacobian(system, &x, 1e-6);
        let worst = (exact - differences).amax();
        assert!(
            worst < 1e-8,
            "{name}: Jacobian against differences {worst:e}"
        );
    }
    let top = HeavyTop::reference();
    compare(
        "heavy top",
        &top,
        SVector::<f64, 6>::new(0.4, -0.3, 2.0, 0.1, 0.2, 0.97),
    );
    compare(
        "rigid body",
        &RigidBody::hlw(),
        RigidBody::hlw_initial_state(),
    );
}
