//! Frames and tensors of the relativistic states: checks that a state's frame is a Lorentz
//! transformation and its group element a Poincaré one, the default body frame, the names of a
//! group state, and the Minkowski products the invariants use.

use crate::errors::CliError;
use ep_core::nalgebra::{Matrix4, SMatrix, Vector3, Vector4};

use ep_systems::relativistic::tensor::four_velocity;

/// Check that `lambda` (4×4) is a proper orthochronous Lorentz transformation, `Λᵀ η Λ = η`
/// to `1e-9`, `Λ⁰₀ > 0`, `det Λ = +1`.
pub fn check_lorentz(lambda: &Matrix4<f64>) -> Result<(), CliError> {
    let eta = ep_systems::relativistic::spinning::metric();
    let defect = (lambda.transpose() * eta * lambda - eta).amax();
    let scale = lambda.amax().powi(2).max(1.0);
    if defect.is_nan() || defect > 1e-9 * scale {
        return Err(CliError::usage(format!(
            "the frame Λ in the state is not a Lorentz transformation (|ΛᵀηΛ − η| = {defect:.3e})"
        )));
    }
    if !(lambda[(0, 0)] > 0.0 && lambda.determinant() > 0.0) {
        return Err(CliError::usage(
            "the frame Λ must be proper and orthochronous (Λ⁰₀ > 0, det Λ = +1)".to_string(),
        ));
    }
    Ok(())
}

/// Check the bottom row of a Poincaré group element (5×5 affine matrix): `(0, 0, 0, 0, 1)`.
pub fn check_affine(g: &SMatrix<f64, 5, 5>) -> Result<(), CliError> {
    let row = [0.0, 0.0, 0.0, 0.0, 1.0];
    if (0..5).any(|c| (g[(4, c)] - row[c]).abs() > 1e-12) {
        return Err(CliError::usage(
            "the last row of the group element (g40..g44) must be 0, 0, 0, 0, 1".to_string(),
        ));
    }
    check_lorentz(&g.fixed_view::<4, 4>(0, 0).into_owned())
}

/// The names of a 5×5 Poincaré group element in row-major order: `Lmn = Λ^m_n` (the body
/// frame: column 0 is the 4-velocity, column 3 the spin axis), `zm` the event, `g4n` the
/// constant last row.
pub const GROUP_NAMES: [&str; 25] = [
    "L00", "L01", "L02", "L03", "z0", //
    "L10", "L11", "L12", "L13", "z1", //
    "L20", "L21", "L22", "L23", "z2", //
    "L30", "L31", "L32", "L33", "z3", //
    "g40", "g41", "g42", "g43", "g44",
];

/// The components of a group state the picture draws: `z1..z3`, the 4-velocity `Λe0` and the
/// spin axis `Λe3`, for a group element starting at state index `offset`.
pub fn group_plotted(offset: usize) -> Vec<usize> {
    let mut out: Vec<usize> = (1..4).map(|r| offset + 5 * r + 4).collect();
    out.extend((0..4).map(|r| offset + 5 * r));
    out.extend((0..4).map(|r| offset + 5 * r + 3));
    out
}

/// The group element of a body frame `lambda` at event `z`.
pub fn group_element(lambda: &Matrix4<f64>, z: &Vector4<f64>) -> SMatrix<f64, 5, 5> {
    let mut g = SMatrix::<f64, 5, 5>::identity();
    g.fixed_view_mut::<4, 4>(0, 0).copy_from(lambda);
    g.fixed_view_mut::<4, 1>(0, 4).copy_from(z);
    g
}

/// A body frame: the pure boost to proper velocity `proper_velocity` (`γβ`) after the rotation
/// that takes the body spin axis `e3` to `spin` and `e2` to the part of `up` orthogonal to it,
/// so that the rest-frame spin is `spin / |spin|`.
pub fn body_frame(
    proper_velocity: &Vector3<f64>,
    spin: &Vector3<f64>,
    up: &Vector3<f64>,
) -> Matrix4<f64> {
    let d = spin.try_normalize(1e-300).unwrap_or_else(Vector3::z);
    let b2 = (up - d * d.dot(up))
        .try_normalize(1e-12)
        .unwrap_or_else(|| transverse(&d));
    let b1 = b2.cross(&d);
    let mut rotation = Matrix4::identity();
    for r in 0..3 {
        rotation[(r + 1, 1)] = b1[r];
        rotation[(r + 1, 2)] = b2[r];
        rotation[(r + 1, 3)] = d[r];
    }
    ep_systems::relativistic::tensor::boost_to(&four_velocity(proper_velocity)) * rotation
}

/// Minkowski product.
pub fn mdot(a: &Vector4<f64>, b: &Vector4<f64>) -> f64 {
    -a[0] * b[0] + a[1] * b[1] + a[2] * b[2] + a[3] * b[3]
}

/// `|S^{μν} p_ν| / (|S| |p|)` (Euclidean norms of components), 0 when `S = 0`.
pub fn spin_orthogonality(s: &Matrix4<f64>, p: &Vector4<f64>) -> f64 {
    let p_lower = Vector4::new(-p[0], p[1], p[2], p[3]);
    let scale = s.norm() * p.norm();
    if scale > 0.0 {
        (s * p_lower).norm() / scale
    } else {
        0.0
    }
}

/// `1/2 S_{μν} S^{μν}` of a contravariant antisymmetric tensor.
pub fn half_square(s: &Matrix4<f64>) -> f64 {
    let eta = [-1.0, 1.0, 1.0, 1.0];
    let mut acc = 0.0;
    for a in 0..4 {
        for b in 0..4 {
            acc += eta[a] * eta[b] * s[(a, b)] * s[(a, b)];
        }
    }
    0.5 * acc
}

/// The lab-frame spatial position `x` of a state's event.
pub fn spatial(z: &Vector4<f64>) -> Vector3<f64> {
    Vector3::new(z[1], z[2], z[3])
}

/// A unit vector orthogonal to `b` (the default direction of motion, so that it is ⟂ B):
/// `x` made orthogonal to `b`, or `y` when `b` is along `x`; `x` when `b = 0`.
pub fn transverse(b: &Vector3<f64>) -> Vector3<f64> {
    let Some(n) = b.try_normalize(1e-300) else {
        return Vector3::x();
    };
    let trial = if n[0].abs() < 0.9 {
        Vector3::x()
    } else {
        Vector3::y()
    };
    (trial - n * n.dot(&trial)).normalize()
}
