//! The Poincaré group as 5x5 affine matrices: the basis realises so(3,1) ⋉ R^{3,1} with the
//! vector representation, and `exp` of an algebra element is an affine matrix whose Lorentz
//! block is the Lorentz exponential.

use ep_core::groups::{commutator, expm, lorentz, poincare};
use ep_core::nalgebra::{Matrix5, SVector, Vector4};

#[test]
fn brackets_are_the_semidirect_product_with_the_vector_representation() {
    let e = poincare::basis();
    let l = lorentz::basis();
    // Lorentz part: the same brackets as so31's 4x4 matrices.
    for i in 0..6 {
        for j in 0..6 {
            let c4 = commutator(&l[i], &l[j]);
            let c5 = commutator(&e[i], &e[j]);
            assert_eq!(c5.fixed_view::<4, 4>(0, 0).into_owned(), c4);
            assert_eq!(
                c5.column(4).into_owned(),
                Matrix5::zeros().column(4).into_owned()
            );
        }
    }
    // [X_i, P_mu] = sum_nu (X_i)_{nu mu} P_nu, and translations commute.
    for i in 0..6 {
        for mu in 0..4 {
            let expect = (0..4).fold(Matrix5::zeros(), |acc, nu| acc + e[6 + nu] * l[i][(nu, mu)]);
            assert_eq!(commutator(&e[i], &e[6 + mu]), expect, "[X{i}, P{mu}]");
        }
    }
    for mu in 0..4 {
        for nu in 0..4 {
            assert_eq!(commutator(&e[6 + mu], &e[6 + nu]), Matrix5::zeros());
        }
    }
}

#[test]
fn exponential_is_affine_with_a_lorentz_block() {
    let xi = SVector::<f64, 10>::from_column_slice(&[
        0.3, -0.2, 0.5, 0.4, 0.1, -0.6, 1.0, 0.2, -0.3, 0.1,
    ]);
    let g = expm(&poincare::hat(&xi)).unwrap();
    let w = SVector::<f64, 6>::from_fn(|i, _| xi[i]);
    let lam = lorentz::exp(&w).unwrap();
    assert!((poincare::lorentz_part(&g) - lam).amax() < 1e-14);
    assert!(lorentz::defect(&poincare::lorentz_part(&g)) < 1e-13);
    assert_eq!(
        g.row(4).into_owned(),
        Matrix5::identity().row(4).into_owned()
    );
    // Pure translation moves the event by v.
    let v = Vector4::new(1.0, 0.5, -0.25, 2.0);
    let t = SVector::<f64, 10>::from_fn(|i, _| if i >= 6 { v[i - 6] } else { 0.0 });
    assert!((poincare::translation(&expm(&poincare::hat(&t)).unwrap()) - v).amax() < 1e-15);
    let c = poincare::compose(&lam, &v);
    assert_eq!(poincare::lorentz_part(&c), lam);
    assert_eq!(poincare::translation(&c), v);
}
