//! Principal matrix logarithm by inverse scaling and squaring.
//!
//! C. S. Kenney, A. J. Laub, "Condition estimates for matrix functions", SIAM J. Matrix
//! Anal. Appl. 10, 1989; N. J. Higham, "Evaluating Padé approximants of the matrix
//! logarithm", SIAM J. Matrix Anal. Appl. 22(4), 2001: log A = 2ᵏ·log(A^(1/2ᵏ)), with
//! square roots (Denman–Beavers, [`crate::matrix_sqrt`]) until ‖A^(1/2ᵏ) − I‖ ≤
//! [`LOG_PADE_RADIUS`], then the [8/8] Padé approximant in partial fractions,
//! log(I + X) ≈ Σⱼ wⱼ X (I + xⱼ X)⁻¹ with the Gauss–Legendre nodes xⱼ and weights wⱼ
//! on [0, 1] (Higham 2001, eq. 4.3).

use glam::{DMat3, DMat4};

use crate::error::PathError;
use crate::linalg::{check_principal, is_affine, norm1, scaling_norm};
use crate::matrix_exp::exp_unchecked;
use crate::matrix_sqrt::sqrt;
use crate::rotation_stretch::RotationStretch;
use crate::tolerance::{LOG_MAX_SQRTS, LOG_PADE_RADIUS, LOG_RESIDUAL};

/// Number of Gauss–Legendre nodes of the Padé log ([m/m] with m = 8).
const PADE_M: usize = 8;

/// Gauss–Legendre nodes and weights on [0, 1], m points (Newton on Pₘ, Golub–Welsch-free).
fn gauss_legendre(m: usize) -> ([f64; PADE_M], [f64; PADE_M]) {
    let mut x = [0.0; PADE_M];
    let mut w = [0.0; PADE_M];
    for i in 0..m {
        // Initial guess (Tricomi), then Newton on the Legendre recurrence.
        let mut z = (std::f64::consts::PI * (i as f64 + 0.75) / (m as f64 + 0.5)).cos();
        let mut dp = 0.0;
        for _ in 0..100 {
            let (mut p0, mut p1) = (1.0, z);
            for k in 2..=m {
                let p2 = ((2 * k - 1) as f64 * z * p1 - (k - 1) as f64 * p0) / k as f64;
                p0 = p1;
                p1 = p2;
            }
            dp = m as f64 * (z * p1 - p0) / (z * z - 1.0);
            let dz = p1 / dp;
            z -= dz;
            if dz.abs() < 1e-16 {
                break;
            }
        }
        x[i] = (1.0 - z) / 2.0;
        w[i] = 1.0 / ((1.0 - z * z) * dp * dp);
    }
    (x, w)
}

/// log(I + X) by the [8/8] Padé approximant in partial fractions (valid for ‖X‖ ≤ ¼).
fn pade_log1p(x: &DMat4) -> DMat4 {
    let (nodes, weights) = gauss_legendre(PADE_M);
    let id = DMat4::IDENTITY;
    let mut sum = DMat4::ZERO;
    for j in 0..PADE_M {
        sum += (*x * (id + *x * nodes[j]).inverse()) * weights[j];
    }
    sum
}

/// The principal logarithm log A: the unique X with exp X = A whose eigenvalues have
/// imaginary parts in (−π, π).
///
/// log I = 0 exactly. For an affine A the 3×3 part's eigenvalues are checked first, so
/// a rotation within [`crate::tolerance::HALF_TURN_MARGIN`] of 180° (whose log is not
/// unique or not usable) is refused, and the result's bottom row is set to exactly
/// (0, 0, 0, 0). A rotation of at least [`crate::tolerance::CLOSED_FORM_MIN_ANGLE`]
/// times a stretch that commutes with it gets the closed form
/// ln c·nnᵀ + ln a·(I − nnᵀ) + θ·\[n\]× (`rotation_stretch.rs`), accurate to
/// ~1e-15 up to the margin; everything else inverse scaling and squaring. The result must satisfy ‖exp(X) − A‖₁ ≤ [`LOG_RESIDUAL`]·‖A‖₁.
///
/// # Errors
/// [`PathError::NonFinite`] for a non-finite A; [`PathError::NoPrincipalLog`] when A has
/// an eigenvalue on the closed negative real axis (reflection, 180° rotation, singular);
/// [`PathError::NotConverged`] / [`PathError::Residual`] when an iteration or the
/// residual check fails. Never a NaN.
pub fn log(a: &DMat4) -> Result<DMat4, PathError> {
    if !a.is_finite() {
        return Err(PathError::NonFinite {
            what: "logarithm argument",
        });
    }
    if *a == DMat4::IDENTITY {
        return Ok(DMat4::ZERO);
    }
    let affine = is_affine(a);
    if affine {
        check_principal(&DMat3::from_mat4(*a))?;
        if let Some(rs) = RotationStretch::of(a) {
            return checked(rs.log()?, a);
        }
    }
    let id = DMat4::IDENTITY;
    let mut x = *a;
    let mut k = 0;
    while scaling_norm(&(x - id)) > LOG_PADE_RADIUS {
        if k == LOG_MAX_SQRTS {
            return Err(PathError::NotConverged {
                what: "inverse scaling and squaring",
                iterations: LOG_MAX_SQRTS,
            });
        }
        x = sqrt(&x)?;
        k += 1;
    }
    let mut l = pade_log1p(&(x - id)) * 2f64.powi(k as i32);
    if affine {
        l.x_axis.w = 0.0;
        l.y_axis.w = 0.0;
        l.z_axis.w = 0.0;
        l.w_axis.w = 0.0;
    }
    checked(l, a)
}

/// `l` if it is finite and ‖exp(l) − A‖₁ ≤ [`LOG_RESIDUAL`]·‖A‖₁.
fn checked(l: DMat4, a: &DMat4) -> Result<DMat4, PathError> {
    if !l.is_finite() {
        return Err(PathError::NonFinite {
            what: "matrix logarithm",
        });
    }
    let residual = norm1(&(exp_unchecked(&l) - *a)) / norm1(a);
    if !(residual <= LOG_RESIDUAL) {
        return Err(PathError::Residual {
            what: "matrix logarithm",
            residual,
            tolerance: LOG_RESIDUAL,
        });
    }
    Ok(l)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::linalg::frobenius;
    use crate::matrix_exp::exp;
    use crate::test_support::arb_affine;
    use glam::{DMat3, DVec3, DVec4};
    use proptest::prelude::*;

    fn skew(w: DVec3) -> DMat3 {
        DMat3::from_cols(
            DVec3::new(0.0, w.z, -w.y),
            DVec3::new(-w.z, 0.0, w.x),
            DVec3::new(w.y, -w.x, 0.0),
        )
    }

    #[test]
    fn gauss_legendre_integrates_polynomials() {
        let (x, w) = gauss_legendre(PADE_M);
        assert!((w.iter().sum::<f64>() - 1.0).abs() < 1e-15);
        // ∫₀¹ x¹⁵ dx = 1/16 exactly for 8 points.
        let i: f64 = x.iter().zip(&w).map(|(x, w)| w * x.powi(15)).sum();
        assert!((i - 1.0 / 16.0).abs() < 1e-15);
    }

    #[test]
    fn log_of_rotation_is_axis_angle_skew() {
        // Rotation built by Rodrigues' formula here, independently of glam.
        for &(theta, axis) in &[
            (1e-6, DVec3::new(0.0, 0.0, 1.0)),
            (0.7, DVec3::new(1.0, 2.0, 3.0)),
            (2.5, DVec3::new(-1.0, 0.5, 0.0)),
            (179.9f64.to_radians(), DVec3::new(0.0, 1.0, 0.0)),
        ] {
            let n = axis.normalize();
            let k = skew(n);
            let r = DMat3::IDENTITY + k * theta.sin() + k * k * (1.0 - theta.cos());
            let l = log(&DMat4::from_mat3(r)).unwrap();
            let mut want = DMat4::from_mat3(skew(n * theta));
            want.w_axis = DVec4::ZERO;
            let err = frobenius(&(l - want));
            let tol = if theta > 3.0 { 1e-9 } else { 1e-13 };
            assert!(err <= tol * theta.max(1e-300) + 1e-15, "θ={theta}: {err:e}");
        }
    }

    #[test]
    fn log_refuses_half_turn_reflection_singular() {
        // A camera looking down world +z: R = diag(−1, 1, −1), exactly 180° about y.
        let half = DMat4::from_mat3(DMat3::from_diagonal(DVec3::new(-1.0, 1.0, -1.0)));
        let e = log(&half).unwrap_err();
        assert!(matches!(e, PathError::NoPrincipalLog { .. }), "{e}");
        let mirror = DMat4::from_mat3(DMat3::from_diagonal(DVec3::new(1.0, 1.0, -1.0)));
        assert!(matches!(
            log(&mirror),
            Err(PathError::NoPrincipalLog { .. })
        ));
        let flat = DMat4::from_mat3(DMat3::from_diagonal(DVec3::new(1.0, 0.0, 1.0)));
        assert!(matches!(log(&flat), Err(PathError::NoPrincipalLog { .. })));
        let mut nan = DMat4::IDENTITY;
        nan.y_axis.y = f64::INFINITY;
        assert!(matches!(log(&nan), Err(PathError::NonFinite { .. })));
    }

    #[test]
    fn log_of_far_translation() {
        for &d in &[1e5, 1e7] {
            let m = DMat4::from_mat3_translation(
                DMat3::from_rotation_y(0.3),
                DVec3::new(d, -d, 0.5 * d),
            );
            let l = log(&m).unwrap();
            let back = exp(&l).unwrap();
            assert!(frobenius(&(back - m)) <= 1e-12 * frobenius(&m), "d={d}");
            // The rotation block is the axis–angle skew of 0.3 about y.
            let rot = DMat3::from_mat4(l);
            assert!(crate::linalg::frobenius3(&(rot - skew(DVec3::Y * 0.3))) < 1e-12);
            assert_eq!(l.row(3), DVec4::ZERO);
        }
    }

    /// Issue 9, item 1: rotations about generic axes from 178° to just outside the
    /// half-turn margin have the log θ·[n]× (closed form), to ~1e-15 relative.
    #[test]
    fn log_near_half_turn_on_generic_axes() {
        use crate::test_support::{generic_axes, near_half_turn_angles, rodrigues};
        let mut worst: f64 = 0.0;
        for n in generic_axes(64, 9) {
            for &theta in &near_half_turn_angles() {
                let t = DVec3::new(3.0, -1.0, 2.0);
                let a = DMat4::from_mat3_translation(rodrigues(n, theta), t);
                let l = log(&a).unwrap_or_else(|e| panic!("θ={theta} n={n}: {e}"));
                let rel =
                    crate::linalg::frobenius3(&(DMat3::from_mat4(l) - skew(n * theta))) / theta;
                worst = worst.max(rel);
                assert_eq!(l.row(3), DVec4::ZERO);
            }
        }
        assert!(worst <= 4e-15, "worst relative log error {worst:e}");
        // Within the margin: refused, naming the true reason.
        let n = generic_axes(1, 3)[0];
        let pi = std::f64::consts::PI;
        let e = log(&DMat4::from_mat3(rodrigues(n, pi - 0.5e-6))).unwrap_err();
        assert!(matches!(e, PathError::NoPrincipalLog { .. }), "{e}");
    }

    /// The translation column of the closed form: log [R t; 0 1] = [θK, V⁻¹t; 0 0] with
    /// V = I + (1 − cos θ)/θ²·Θ + (θ − sin θ)/θ³·Θ², Θ = θK (the SE(3) left Jacobian).
    #[test]
    fn log_translation_is_the_inverse_left_jacobian() {
        use crate::test_support::{generic_axes, rodrigues};
        let theta = 179.7f64.to_radians();
        let n = generic_axes(1, 5)[0];
        let th = skew(n * theta);
        let v = DMat3::IDENTITY
            + th * ((1.0 - theta.cos()) / (theta * theta))
            + th * th * ((theta - theta.sin()) / (theta * theta * theta));
        let w = DVec3::new(0.3, -2.0, 1.5);
        let a = DMat4::from_mat3_translation(rodrigues(n, theta), v * w);
        let l = log(&a).unwrap();
        assert!(
            (l.w_axis.truncate() - w).length() <= 1e-14 * w.length(),
            "{l:?}"
        );
    }

    /// Issue 9, item 4: diag(1e7, 1, 1) times a 170° rotation about x has eigenvalues
    /// 1e7 and e^{±i·170°}, so a principal log ln(1e7)·e₁e₁ᵀ + θ·[e₁]× (closed form);
    /// the same spectrum under a similarity V (no commuting stretch) has V·log(D)·V⁻¹.
    #[test]
    fn anisotropic_stretch_is_not_a_false_no_principal_log() {
        let theta = 170f64.to_radians();
        let d = DMat3::from_rotation_x(theta) * DMat3::from_diagonal(DVec3::new(1e7, 1.0, 1.0));
        let mut want = skew(DVec3::X * theta);
        want.x_axis.x = 1e7f64.ln();
        let l = log(&DMat4::from_mat3(d)).unwrap_or_else(|e| panic!("{e}"));
        let err = crate::linalg::frobenius3(&(DMat3::from_mat4(l) - want));
        assert!(err <= 1e-14 * crate::linalg::frobenius3(&want), "{err:e}");
        // A shear similarity with an exact inverse.
        let v = DMat3::from_cols(
            DVec3::X,
            DVec3::new(0.5, 1.0, 0.0),
            DVec3::new(0.25, 0.5, 1.0),
        );
        let vi = DMat3::from_cols(
            DVec3::X,
            DVec3::new(-0.5, 1.0, 0.0),
            DVec3::new(0.0, -0.5, 1.0),
        );
        assert_eq!(v * vi, DMat3::IDENTITY);
        let l = log(&DMat4::from_mat3(v * d * vi)).unwrap_or_else(|e| panic!("{e}"));
        let want = v * want * vi;
        let err = crate::linalg::frobenius3(&(DMat3::from_mat4(l) - want));
        assert!(err <= 1e-9 * crate::linalg::frobenius3(&want), "{err:e}");
    }

    proptest! {
        #![proptest_config(ProptestConfig { cases: 128, failure_persistence: None, rng_seed: proptest::test_runner::RngSeed::Fixed(1), ..ProptestConfig::default() })]
        #[test]
        fn exp_of_log_is_a(a in arb_affine()) {
            let l = log(&a).unwrap();
            let back = exp(&l).unwrap();
            let rel = frobenius(&(back - a)) / frobenius(&a);
            prop_assert!(rel <= 1e-12, "rel {rel:e} for {a:?}");
        }
    }
}
