//! Matrix exponential by scaling and squaring with a [13/13] Padé approximant.
//!
//! N. J. Higham, "The scaling and squaring method for the matrix exponential
//! revisited", SIAM J. Matrix Anal. Appl. 26(4), 2005, Algorithm 2.3 (the m = 13 branch,
//! used for every norm: smaller norms only make it more accurate).

use glam::DMat4;

use crate::error::PathError;
use crate::linalg::scaling_norm;

/// Padé [13/13] coefficients b₀ … b₁₃ (Higham 2005, Table 2.3 / eq. 2.4).
const B13: [f64; 14] = [
    64764752532480000.0,
    32382376266240000.0,
    7771770303897600.0,
    1187353796428800.0,
    129060195264000.0,
    10559470521600.0,
    670442572800.0,
    33522128640.0,
    1323241920.0,
    40840800.0,
    960960.0,
    16380.0,
    182.0,
    1.0,
];

/// θ₁₃ = 5.371920351148152: the largest ‖A‖₁ for which r₁₃(A) has backward error ≤ u.
const THETA13: f64 = 5.371920351148152;

/// exp(A) for a finite 4×4, never NaN for finite input (it may overflow to ±∞ for
/// norms beyond ~700, which [`exp`] reports).
///
/// A is scaled by 2⁻ˢ with s = max(0, ⌈log₂(‖A‖/θ₁₃)⌉) (norm of [`scaling_norm`]), the
/// Padé approximant r₁₃ = (V − U)⁻¹(V + U) is formed, and squared s times.
pub fn exp_unchecked(a: &DMat4) -> DMat4 {
    if *a == DMat4::ZERO {
        return DMat4::IDENTITY;
    }
    let norm = scaling_norm(a);
    let s = if norm > THETA13 {
        (norm / THETA13).log2().ceil().max(0.0) as i32
    } else {
        0
    };
    let a = *a * 2f64.powi(-s);
    let b = &B13;
    let id = DMat4::IDENTITY;
    let a2 = a * a;
    let a4 = a2 * a2;
    let a6 = a4 * a2;
    let u = a
        * (a6 * (a6 * b[13] + a4 * b[11] + a2 * b[9])
            + a6 * b[7]
            + a4 * b[5]
            + a2 * b[3]
            + id * b[1]);
    let v =
        a6 * (a6 * b[12] + a4 * b[10] + a2 * b[8]) + a6 * b[6] + a4 * b[4] + a2 * b[2] + id * b[0];
    let mut r = (v - u).inverse() * (v + u);
    for _ in 0..s {
        r = r * r;
    }
    r
}

/// The matrix exponential exp(A) = Σ Aᵏ/k! (Higham 2005 scaling and squaring, Padé 13).
///
/// exp(0) = I exactly.
///
/// # Errors
/// [`PathError::NonFinite`] when A is not finite or exp(A) overflows.
pub fn exp(a: &DMat4) -> Result<DMat4, PathError> {
    if !a.is_finite() {
        return Err(PathError::NonFinite {
            what: "matrix exponent",
        });
    }
    let r = exp_unchecked(a);
    if !r.is_finite() {
        return Err(PathError::NonFinite {
            what: "matrix exponential (overflow)",
        });
    }
    Ok(r)
}

#[cfg(test)]
mod tests {
    use super::*;
    use glam::{DMat3, DVec3};

    #[test]
    fn exp_of_zero_is_identity() {
        assert_eq!(exp(&DMat4::ZERO).unwrap(), DMat4::IDENTITY);
    }

    #[test]
    fn exp_of_skew_is_rodrigues() {
        // exp([ω]×) = I + sinθ/θ [ω]× + (1 − cosθ)/θ² [ω]×², written out here.
        for &theta in &[1e-6, 0.3, 2.0, 3.1] {
            let n = DVec3::new(1.0, -2.0, 0.5).normalize();
            let w = n * theta;
            let k = DMat3::from_cols(
                DVec3::new(0.0, w.z, -w.y),
                DVec3::new(-w.z, 0.0, w.x),
                DVec3::new(w.y, -w.x, 0.0),
            );
            let expected = DMat3::IDENTITY
                + k * (theta.sin() / theta)
                + k * k * ((1.0 - theta.cos()) / (theta * theta));
            let mut gen = DMat4::from_mat3(k);
            gen.w_axis = glam::DVec4::ZERO;
            let got = exp(&gen).unwrap();
            let got3 = DMat3::from_mat4(got);
            assert!(
                (got3 - expected)
                    .abs()
                    .to_cols_array()
                    .iter()
                    .all(|&e| e < 1e-14),
                "θ={theta}"
            );
            assert!((got.w_axis - glam::DVec4::W).length() < 1e-15);
        }
    }

    #[test]
    fn exp_of_diagonal_and_nilpotent() {
        let d = DMat4::from_diagonal(glam::DVec4::new(1.0, -2.0, 10.0, 0.0));
        let e = exp(&d).unwrap();
        for (i, x) in [1.0f64, -2.0, 10.0, 0.0].iter().enumerate() {
            let want = x.exp();
            assert!((e.col(i)[i] - want).abs() <= 1e-14 * want, "{i}");
        }
        // A pure translation generator: exp = I + A exactly (A² = 0).
        let mut t = DMat4::ZERO;
        t.w_axis = glam::DVec4::new(1e7, -3.0, 2.0, 0.0);
        let e = exp(&t).unwrap();
        assert!(
            (e.w_axis - glam::DVec4::new(1e7, -3.0, 2.0, 1.0))
                .abs()
                .max_element()
                <= 1e-8
        );
    }

    #[test]
    fn non_finite_is_an_error() {
        let mut a = DMat4::ZERO;
        a.x_axis.x = f64::NAN;
        assert!(matches!(exp(&a), Err(PathError::NonFinite { .. })));
        let big = DMat4::from_diagonal(glam::DVec4::splat(1e4));
        assert!(matches!(exp(&big), Err(PathError::NonFinite { .. })));
    }
}
