//! Polar decomposition of an affine transform into translation, rotation and stretch.
//!
//! K. Shoemake, T. Duff, "Matrix animation and polar decomposition", Graphics Interface
//! 1992 (M = T·R·S), as in pbrt's `AnimatedTransform::Decompose`; the orthogonal factor
//! by N. J. Higham's scaled Newton iteration, "Computing the polar decomposition — with
//! applications", SIAM J. Sci. Stat. Comput. 7(4), 1986:
//! Xₖ₊₁ = ½(γₖXₖ + γₖ⁻¹Xₖ⁻ᵀ), γₖ = (‖Xₖ⁻¹‖_F / ‖Xₖ‖_F)^½, X₀ = M.

use glam::{DMat3, DMat4, DQuat, DVec3};

use crate::error::PathError;
use crate::linalg::{frobenius3, is_affine, range_scale3};
use crate::slerp::canonical;
use crate::tolerance::{POLAR_CONVERGENCE, POLAR_MAX_ITERATIONS, POLAR_RESIDUAL, SINGULAR_REL_DET};

/// An affine transform as translation · rotation · stretch: M = [R·S, T; 0 1].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Trs {
    /// T, the last column.
    pub translation: DVec3,
    /// R as a unit quaternion of canonical sign ([`crate::slerp::canonical`]: w > 0, or
    /// for w = 0 the first nonzero of x, y, z positive).
    pub rotation: DQuat,
    /// S, symmetric positive definite (exactly symmetric).
    pub stretch: DMat3,
}

impl Trs {
    /// The matrix [R·S, T; 0 1].
    pub fn to_matrix(&self) -> DMat4 {
        DMat4::from_mat3_translation(
            DMat3::from_quat(self.rotation) * self.stretch,
            self.translation,
        )
    }
}

/// Check a key's 3×3 part: finite, nonsingular, and (when `rotation` is asked for) not
/// a reflection.
///
/// # Errors
/// [`PathError::Singular`] when |det| ≤ [`SINGULAR_REL_DET`]·|c₀||c₁||c₂| (Hadamard);
/// [`PathError::Reflection`] for det < 0 when `need_rotation`.
///
/// The test is scale-free and runs on m·2ᵏ ([`range_scale3`]), so uniform scales of
/// 1e±103 (whose det over- or underflows) are measured exactly; the det reported is
/// the original's (it may be ±∞ or 0 then).
pub fn check_linear(m: &DMat3, need_rotation: bool) -> Result<f64, PathError> {
    let k = range_scale3(m);
    let ms = *m * k;
    let det_s = ms.determinant();
    let det = det_s / (k * k * k);
    let hadamard = ms.x_axis.length() * ms.y_axis.length() * ms.z_axis.length();
    if !(det_s.abs() > SINGULAR_REL_DET * hadamard) {
        return Err(PathError::Singular { det });
    }
    if need_rotation && det_s < 0.0 {
        return Err(PathError::Reflection { det });
    }
    Ok(det)
}

/// The orthogonal polar factor R of a 3×3 with det > 0 (Higham's scaled Newton).
///
/// # Errors
/// [`PathError::Singular`] / [`PathError::Reflection`] from [`check_linear`],
/// [`PathError::NotConverged`] past [`POLAR_MAX_ITERATIONS`].
pub fn polar_rotation(m: &DMat3) -> Result<DMat3, PathError> {
    check_linear(m, true)?;
    // R is scale-invariant: iterate on m·2ᵏ, in range (exact; 2ᵏ = 1 for most keys).
    let mut x = *m * range_scale3(m);
    let mut scaled = true;
    for _ in 0..POLAR_MAX_ITERATIONS {
        let inv_t = x.inverse().transpose();
        let gamma = if scaled {
            (frobenius3(&inv_t) / frobenius3(&x)).sqrt()
        } else {
            1.0
        };
        let next = (x * gamma + inv_t * (1.0 / gamma)) * 0.5;
        let step = frobenius3(&(next - x)) / frobenius3(&next);
        x = next;
        if step <= 1e-3 {
            scaled = false;
        }
        if step <= POLAR_CONVERGENCE {
            // One more unscaled step: quadratic convergence puts it at roundoff.
            let inv_t = x.inverse().transpose();
            x = (x + inv_t) * 0.5;
            return Ok(x);
        }
    }
    Err(PathError::NotConverged {
        what: "polar decomposition (scaled Newton)",
        iterations: POLAR_MAX_ITERATIONS,
    })
}

/// Quaternion of a rotation matrix (Shepperd 1978: the largest of 1 + tr, 1 + 2Rᵢᵢ − tr
/// chooses the stable formula), in canonical sign.
pub fn quat_from_rotation(r: &DMat3) -> DQuat {
    let (m00, m01, m02) = (r.x_axis.x, r.y_axis.x, r.z_axis.x);
    let (m10, m11, m12) = (r.x_axis.y, r.y_axis.y, r.z_axis.y);
    let (m20, m21, m22) = (r.x_axis.z, r.y_axis.z, r.z_axis.z);
    let tr = m00 + m11 + m22;
    let q = if tr >= m00.max(m11).max(m22) {
        let s = (1.0 + tr).sqrt() * 2.0;
        DQuat::from_xyzw((m21 - m12) / s, (m02 - m20) / s, (m10 - m01) / s, s / 4.0)
    } else if m00 >= m11 && m00 >= m22 {
        let s = (1.0 + m00 - m11 - m22).sqrt() * 2.0;
        DQuat::from_xyzw(s / 4.0, (m01 + m10) / s, (m02 + m20) / s, (m21 - m12) / s)
    } else if m11 >= m22 {
        let s = (1.0 + m11 - m00 - m22).sqrt() * 2.0;
        DQuat::from_xyzw((m01 + m10) / s, s / 4.0, (m12 + m21) / s, (m02 - m20) / s)
    } else {
        let s = (1.0 + m22 - m00 - m11).sqrt() * 2.0;
        DQuat::from_xyzw((m02 + m20) / s, (m12 + m21) / s, s / 4.0, (m10 - m01) / s)
    };
    canonical(q.normalize())
}

/// Polar decomposition M = [R·S, T; 0 1] of an affine transform (Shoemake & Duff 1992).
///
/// T is the last column; R the orthogonal polar factor of the 3×3 part (the rotation
/// nearest to it in Frobenius norm); S = Rᵀ·M₃, symmetrised. A rigid M gives S = I up
/// to roundoff; a shear gives R and an SPD S with R·S = M (not the shear's own factors).
///
/// # Errors
/// [`PathError::NonFinite`], [`PathError::NotAffine`] (bottom row ≠ (0,0,0,1)),
/// [`PathError::Singular`], [`PathError::Reflection`] (det ≤ 0: no rotation),
/// [`PathError::NotConverged`], and [`PathError::Residual`] when
/// ‖R·S − M₃‖_F / ‖M₃‖_F or ‖RᵀR − I‖_F exceeds [`POLAR_RESIDUAL`].
pub fn decompose(m: &DMat4) -> Result<Trs, PathError> {
    if !m.is_finite() {
        return Err(PathError::NonFinite { what: "matrix" });
    }
    if !is_affine(m) {
        return Err(PathError::NotAffine {
            row: m.row(3).to_array(),
        });
    }
    let m3 = DMat3::from_mat4(*m);
    let r = polar_rotation(&m3)?;
    let s = r.transpose() * m3;
    let s = (s + s.transpose()) * 0.5;
    let orth = frobenius3(&(r.transpose() * r - DMat3::IDENTITY));
    let res = frobenius3(&(r * s - m3)) / frobenius3(&m3);
    let worst = orth.max(res);
    if !(worst <= POLAR_RESIDUAL) {
        return Err(PathError::Residual {
            what: "polar decomposition",
            residual: worst,
            tolerance: POLAR_RESIDUAL,
        });
    }
    Ok(Trs {
        translation: m.w_axis.truncate(),
        rotation: quat_from_rotation(&r),
        stretch: s,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn close3(a: &DMat3, b: &DMat3, tol: f64) -> bool {
        frobenius3(&(*a - *b)) <= tol
    }

    #[test]
    fn recovers_rotation_and_nonuniform_scale() {
        let r = DMat3::from_axis_angle(DVec3::new(1.0, 2.0, 2.0).normalize(), 1.2);
        let s = DMat3::from_diagonal(DVec3::new(0.5, 2.0, 3.0));
        let t = DVec3::new(1.0, -2.0, 3.0);
        let trs = decompose(&DMat4::from_mat3_translation(r * s, t)).unwrap();
        assert_eq!(trs.translation, t);
        assert!(close3(&DMat3::from_quat(trs.rotation), &r, 1e-14));
        assert!(close3(&trs.stretch, &s, 1e-14));
    }

    #[test]
    fn shear_gives_rotation_and_spd_stretch() {
        let sh = DMat3::from_cols(
            DVec3::X,
            DVec3::new(0.8, 1.0, 0.0),
            DVec3::new(0.0, 0.3, 1.0),
        );
        let m = DMat3::from_rotation_z(0.4) * sh;
        let trs = decompose(&DMat4::from_mat3_translation(m, DVec3::ZERO)).unwrap();
        let r = DMat3::from_quat(trs.rotation);
        assert!(close3(&(r.transpose() * r), &DMat3::IDENTITY, 1e-14));
        assert!((r.determinant() - 1.0).abs() < 1e-14);
        assert_eq!(trs.stretch, trs.stretch.transpose());
        // SPD: every eigenvalue positive (Sylvester: leading minors).
        let s = trs.stretch;
        assert!(
            s.x_axis.x > 0.0
                && s.x_axis.x * s.y_axis.y - s.y_axis.x * s.x_axis.y > 0.0
                && s.determinant() > 0.0
        );
        assert!(close3(&(r * s), &m, 1e-13));
    }

    #[test]
    fn refuses_reflection_singular_projective() {
        let mirror = DMat4::from_mat3_translation(
            DMat3::from_diagonal(DVec3::new(1.0, -1.0, 1.0)),
            DVec3::ZERO,
        );
        assert!(matches!(
            decompose(&mirror),
            Err(PathError::Reflection { .. })
        ));
        let flat = DMat4::from_mat3_translation(
            DMat3::from_diagonal(DVec3::new(1.0, 0.0, 1.0)),
            DVec3::ZERO,
        );
        assert!(matches!(decompose(&flat), Err(PathError::Singular { .. })));
        let mut proj = DMat4::IDENTITY;
        proj.z_axis.w = -1.0;
        assert!(matches!(decompose(&proj), Err(PathError::NotAffine { .. })));
    }

    #[test]
    fn quaternion_sign_is_canonical_at_half_turn() {
        let half = DMat3::from_diagonal(DVec3::new(-1.0, 1.0, -1.0));
        let q = quat_from_rotation(&half);
        assert_eq!(q, DQuat::from_xyzw(0.0, 1.0, 0.0, 0.0));
        let q = quat_from_rotation(&DMat3::from_rotation_z(-3.0));
        assert!(q.w > 0.0);
    }
}
