//! Principal matrix square root by the Denman–Beavers iteration in product form.
//!
//! E. D. Denman, A. N. Beavers, "The matrix sign function and computations in
//! systems", Appl. Math. Comput. 2, 1976; product form with determinant scaling as in
//! N. J. Higham, *Functions of Matrices*, SIAM 2008, eqs. (6.17) and (6.28):
//! Mₖ₊₁ = ½(I + (μ²Mₖ + μ⁻²Mₖ⁻¹)/2), Yₖ₊₁ = ½ μ Yₖ (I + μ⁻²Mₖ⁻¹), M₀ = Y₀ = A,
//! μₖ = |det Mₖ|^(−1/(2n)); Yₖ → A^½, Mₖ → I.

use glam::{DMat3, DMat4};

use crate::error::PathError;
use crate::linalg::{check_principal, is_affine, norm1};
use crate::rotation_stretch::RotationStretch;
use crate::tolerance::{SQRT_CONVERGENCE, SQRT_MAX_ITERATIONS, SQRT_RESIDUAL};

/// The principal square root A^½ (the one whose eigenvalues have positive real part).
///
/// For an affine A (bottom row (0,0,0,1)) the 3×3 part's eigenvalues are checked first
/// ([`crate::linalg::check_principal`]); the iteration is capped at
/// [`SQRT_MAX_ITERATIONS`], refuses a singular iterate, and the result must satisfy
/// ‖Y² − A‖₁ ≤ [`SQRT_RESIDUAL`]·‖A‖₁. sqrt(I) = I exactly. A rotation of at least
/// [`crate::tolerance::CLOSED_FORM_MIN_ANGLE`] times a stretch that commutes with it
/// gets the closed form R(n, θ/2)·S^½ (`rotation_stretch.rs`) instead.
///
/// # Errors
/// [`PathError::NonFinite`] for a non-finite A; [`PathError::NoPrincipalLog`] when A has
/// an eigenvalue on the closed negative real axis (no real principal root: e.g. a
/// rotation of 180°) or an iterate turns singular; [`PathError::NotConverged`] and
/// [`PathError::Residual`] when the iteration fails its tests. Never a NaN.
pub fn sqrt(a: &DMat4) -> Result<DMat4, PathError> {
    if !a.is_finite() {
        return Err(PathError::NonFinite {
            what: "square-root argument",
        });
    }
    if *a == DMat4::IDENTITY {
        return Ok(DMat4::IDENTITY);
    }
    if is_affine(a) {
        check_principal(&DMat3::from_mat4(*a))?;
        if let Some(rs) = RotationStretch::of(a) {
            return checked(rs.sqrt()?, a);
        }
    }
    let id = DMat4::IDENTITY;
    let mut m = *a;
    let mut y = *a;
    let mut scaling = true;
    let mut converged = false;
    for _ in 0..SQRT_MAX_ITERATIONS {
        let det = m.determinant();
        if !(det.abs() > f64::MIN_POSITIVE) || !det.is_finite() {
            return Err(PathError::NoPrincipalLog {
                reason: "singular Denman–Beavers iterate: an eigenvalue on the negative real axis"
                    .into(),
            });
        }
        let mu = if scaling {
            det.abs().powf(-1.0 / 8.0)
        } else {
            1.0
        };
        let minv = m.inverse();
        let mu2 = mu * mu;
        let y_next = y * (id + minv * (1.0 / mu2)) * (0.5 * mu);
        let m_next = (id + (m * mu2 + minv * (1.0 / mu2)) * 0.5) * 0.5;
        if !y_next.is_finite() || !m_next.is_finite() {
            return Err(PathError::NoPrincipalLog {
                reason: "Denman–Beavers iterate overflowed".into(),
            });
        }
        let step = norm1(&(y_next - y)) / norm1(&y_next);
        y = y_next;
        m = m_next;
        if norm1(&(m - id)) < 1e-2 {
            scaling = false;
        }
        if step <= SQRT_CONVERGENCE {
            converged = true;
            break;
        }
    }
    if !converged {
        return Err(PathError::NotConverged {
            what: "Denman–Beavers square root",
            iterations: SQRT_MAX_ITERATIONS,
        });
    }
    if is_affine(a) {
        y.x_axis.w = 0.0;
        y.y_axis.w = 0.0;
        y.z_axis.w = 0.0;
        y.w_axis.w = 1.0;
    }
    checked(y, a)
}

/// `y` if ‖Y² − A‖₁ ≤ [`SQRT_RESIDUAL`]·‖A‖₁.
fn checked(y: DMat4, a: &DMat4) -> Result<DMat4, PathError> {
    let residual = norm1(&(y * y - *a)) / norm1(a);
    if !(residual <= SQRT_RESIDUAL) {
        return Err(PathError::Residual {
            what: "matrix square root",
            residual,
            tolerance: SQRT_RESIDUAL,
        });
    }
    Ok(y)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::test_support::arb_affine;
    use glam::{DMat3, DVec3, DVec4};
    use proptest::prelude::*;

    #[test]
    fn sqrt_of_diagonal() {
        let a = DMat4::from_diagonal(DVec4::new(4.0, 9.0, 0.25, 1.0));
        let r = sqrt(&a).unwrap();
        let want = DMat4::from_diagonal(DVec4::new(2.0, 3.0, 0.5, 1.0));
        assert!(norm1(&(r - want)) < 1e-14);
    }

    #[test]
    fn sqrt_of_rotation_halves_the_angle() {
        for &theta in &[1e-6, 1.0, 3.0, 179.9f64.to_radians()] {
            let r = DMat4::from_rotation_z(theta);
            let h = sqrt(&r).unwrap();
            // DB loses ~1/(π − θ)² near a half turn: 1e-10 at 179.9°.
            let tol = if theta > 3.0 { 1e-10 } else { 1e-14 };
            assert!(
                norm1(&(h - DMat4::from_rotation_z(theta / 2.0))) < tol,
                "θ={theta}"
            );
        }
    }

    #[test]
    fn half_turn_and_reflection_have_no_real_root() {
        let half = DMat4::from_mat3(DMat3::from_diagonal(DVec3::new(-1.0, 1.0, -1.0)));
        let e = sqrt(&half).unwrap_err();
        assert!(matches!(e, PathError::NoPrincipalLog { .. }), "{e}");
        let mirror = DMat4::from_mat3(DMat3::from_diagonal(DVec3::new(-1.0, 1.0, 1.0)));
        assert!(matches!(
            sqrt(&mirror),
            Err(PathError::NoPrincipalLog { .. })
        ));
        // A non-affine matrix with a negative eigenvalue: the iteration itself refuses.
        let neg = DMat4::from_diagonal(DVec4::new(1.0, 1.0, 1.0, -1.0));
        assert!(sqrt(&neg).is_err());
        let mut nan = DMat4::IDENTITY;
        nan.w_axis.x = f64::NAN;
        assert!(matches!(sqrt(&nan), Err(PathError::NonFinite { .. })));
    }

    /// Issue 9, item 1: the square root of R(n, θ) is R(n, θ/2) (closed form) for
    /// generic axes from 178° to just outside the half-turn margin.
    #[test]
    fn sqrt_near_half_turn_on_generic_axes() {
        use crate::test_support::{generic_axes, near_half_turn_angles, rodrigues};
        let mut worst: f64 = 0.0;
        for n in generic_axes(64, 11) {
            for &theta in &near_half_turn_angles() {
                let t = DVec3::new(-1.0, 4.0, 0.5);
                let a = DMat4::from_mat3_translation(rodrigues(n, theta), t);
                let h = sqrt(&a).unwrap_or_else(|e| panic!("θ={theta} n={n}: {e}"));
                let r = DMat3::from_mat4(h);
                worst = worst.max(crate::linalg::frobenius3(&(r - rodrigues(n, theta / 2.0))));
                // [B t′; 0 1]² = [B², (B + I)t′; 0 1]: the translation solves (B + I)t′ = t.
                let back = (r + DMat3::IDENTITY) * h.w_axis.truncate();
                assert!((back - t).length() <= 1e-14 * t.length(), "θ={theta}");
                assert_eq!(h.row(3), DVec4::W);
            }
        }
        assert!(worst <= 4e-15, "worst sqrt error {worst:e}");
    }

    proptest! {
        #![proptest_config(ProptestConfig { cases: 128, failure_persistence: None, rng_seed: proptest::test_runner::RngSeed::Fixed(2), ..ProptestConfig::default() })]
        #[test]
        fn sqrt_squared_is_a(a in arb_affine()) {
            let r = sqrt(&a).unwrap();
            let rel = crate::linalg::frobenius(&(r * r - a)) / crate::linalg::frobenius(&a);
            prop_assert!(rel <= 1e-12, "rel {rel:e} for {a:?}");
        }
    }
}
