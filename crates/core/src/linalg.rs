//! Small dense-matrix helpers shared by the matrix functions, the schemes and the bounds.

use glam::{DMat3, DMat4, DVec3, DVec4};

use crate::error::PathError;

/// |v| without overflow or underflow: v.length() whenever |v|² is a normal f64 (so bit
/// for bit glam's value there), else m·|v/m| with m the largest |component| (the
/// scaling of LAPACK's `dnrm2`). 1e-160 and 1e160 components keep their length.
pub fn length3(v: DVec3) -> f64 {
    let l2 = v.length_squared();
    if l2.is_finite() && l2 >= f64::MIN_POSITIVE {
        return l2.sqrt();
    }
    let m = v.abs().max_element();
    if !(m > 0.0 && m.is_finite()) {
        return m;
    }
    m * (v / m).length()
}

/// The power of two 2ᵏ that brings the largest |entry| of a 3×3 into [2⁻³⁰⁰, 2³⁰⁰]
/// (1 when it is there already, or zero or not finite): scaling by it is exact, so
/// determinants, inverses and the polar iteration of the scaled matrix are the
/// original's times known powers of two, bit for bit, without overflow (|det| of a
/// uniform scale 1e103 is 1e309) or underflow.
pub fn range_scale3(m: &DMat3) -> f64 {
    let mx = m.abs().to_cols_array().into_iter().fold(0.0, f64::max);
    if !(mx > 0.0 && mx.is_finite()) || (2f64.powi(-300)..=2f64.powi(300)).contains(&mx) {
        return 1.0;
    }
    2f64.powi((-mx.log2().round() as i32).clamp(-1000, 1000))
}

/// Matrix 1-norm of a 4×4 (largest column absolute sum).
pub fn norm1(m: &DMat4) -> f64 {
    (0..4)
        .map(|j| {
            let c = m.col(j);
            c.x.abs() + c.y.abs() + c.z.abs() + c.w.abs()
        })
        .fold(0.0, f64::max)
}

/// Matrix 1-norm of a 3×3.
pub fn norm1_3(m: &DMat3) -> f64 {
    (0..3)
        .map(|j| {
            let c = m.col(j);
            c.x.abs() + c.y.abs() + c.z.abs()
        })
        .fold(0.0, f64::max)
}

/// Frobenius norm of a 4×4.
pub fn frobenius(m: &DMat4) -> f64 {
    (0..4)
        .map(|j| m.col(j).length_squared())
        .sum::<f64>()
        .sqrt()
}

/// Frobenius norm of a 3×3.
pub fn frobenius3(m: &DMat3) -> f64 {
    (0..3)
        .map(|j| m.col(j).length_squared())
        .sum::<f64>()
        .sqrt()
}

/// True when the bottom row is exactly (0, 0, 0, 1).
pub fn is_affine(m: &DMat4) -> bool {
    m.row(3) == DVec4::W
}

/// The norm that decides scaling in exp / log: the 1-norm of the 3×3 block for an
/// affine-shaped matrix (bottom row (0,0,0,0) or (0,0,0,1)), else the full 1-norm.
///
/// For a block-triangular [N v; 0 c] every rational function r gives
/// [r(N), r\[N, c\]·v; 0, r(c)]: the translation column is carried by a divided difference
/// of r over the spectrum of N, so the Padé error does not depend on ‖v‖ and a camera
/// 1e7 units from the origin needs no extra squarings.
pub fn scaling_norm(m: &DMat4) -> f64 {
    let r = m.row(3);
    if r.x == 0.0 && r.y == 0.0 && r.z == 0.0 {
        norm1_3(&DMat3::from_mat4(*m)).max(r.w.abs())
    } else {
        norm1(m)
    }
}

/// Largest eigenvalue of a symmetric 3×3 (closed form, Smith 1961 / Kopp 2008).
pub fn sym_max_eigenvalue(a: &DMat3) -> f64 {
    let (a00, a11, a22) = (a.x_axis.x, a.y_axis.y, a.z_axis.z);
    let (a01, a02, a12) = (a.y_axis.x, a.z_axis.x, a.z_axis.y);
    let p1 = a01 * a01 + a02 * a02 + a12 * a12;
    let q = (a00 + a11 + a22) / 3.0;
    let p2 = (a00 - q).powi(2) + (a11 - q).powi(2) + (a22 - q).powi(2) + 2.0 * p1;
    let p = (p2 / 6.0).sqrt();
    if p == 0.0 || !p.is_finite() {
        return a00.max(a11).max(a22);
    }
    let b = (*a - DMat3::from_diagonal(DVec3::splat(q))) * (1.0 / p);
    let r = (b.determinant() / 2.0).clamp(-1.0, 1.0);
    let phi = r.acos() / 3.0;
    q + 2.0 * p * phi.cos()
}

/// Spectral norm ‖E‖₂ of a 3×3, = √λmax(EᵀE), rounded up by a few ulps so it can serve
/// in an upper bound. Never NaN: a non-finite input gives +∞.
pub fn spectral_norm3(e: &DMat3) -> f64 {
    if !e.is_finite() {
        return f64::INFINITY;
    }
    let f = frobenius3(e);
    if f == 0.0 {
        return 0.0;
    }
    // Scale to avoid over/underflow in EᵀE.
    let es = *e * (1.0 / f);
    let l = sym_max_eigenvalue(&(es.transpose() * es)).max(0.0);
    // The closed form is accurate to ~1e-15 relative; never exceed the Frobenius norm.
    (l.sqrt() * (1.0 + 1e-12) * f).min(f)
}

/// An eigenvalue (re, im) of a real 3×3.
pub type Eigen = (f64, f64);

/// Eigenvalues of a real 3×3 from its characteristic cubic (Cardano / Viète), real
/// roots with im = 0 and a complex pair as (re, ±im).
pub fn eigenvalues3(m: &DMat3) -> [Eigen; 3] {
    // λ³ + a λ² + b λ + c with a = −tr, b = sum of principal 2×2 minors, c = −det.
    let (m00, m01, m02) = (m.x_axis.x, m.y_axis.x, m.z_axis.x);
    let (m10, m11, m12) = (m.x_axis.y, m.y_axis.y, m.z_axis.y);
    let (m20, m21, m22) = (m.x_axis.z, m.y_axis.z, m.z_axis.z);
    let a = -(m00 + m11 + m22);
    let b = m00 * m11 - m01 * m10 + m00 * m22 - m02 * m20 + m11 * m22 - m12 * m21;
    let c = -m.determinant();
    let p = b - a * a / 3.0;
    let q = 2.0 * a * a * a / 27.0 - a * b / 3.0 + c;
    let shift = -a / 3.0;
    let disc = (q / 2.0).powi(2) + (p / 3.0).powi(3);
    if disc > 0.0 {
        let sd = disc.sqrt();
        let u = (-q / 2.0 + sd).cbrt();
        let v = (-q / 2.0 - sd).cbrt();
        let y1 = u + v;
        let re = -y1 / 2.0 + shift;
        let im = (3.0f64).sqrt() / 2.0 * (u - v);
        [(y1 + shift, 0.0), (re, im), (re, -im)]
    } else if p == 0.0 {
        [(shift, 0.0); 3]
    } else {
        let r = (-p / 3.0).sqrt();
        let arg = (-q / (2.0 * r * r * r)).clamp(-1.0, 1.0);
        let phi = arg.acos() / 3.0;
        let k = 2.0 * std::f64::consts::PI / 3.0;
        [
            (2.0 * r * phi.cos() + shift, 0.0),
            (2.0 * r * (phi - k).cos() + shift, 0.0),
            (2.0 * r * (phi + k).cos() + shift, 0.0),
        ]
    }
}

/// Check that an affine matrix's 3×3 part has no eigenvalue on the closed negative real
/// axis nor within [`crate::tolerance::HALF_TURN_MARGIN`] of it in argument: the
/// condition for a usable real principal log or square root.
///
/// # Errors
/// [`PathError::NoPrincipalLog`] naming the eigenvalue.
pub fn check_principal(m: &DMat3) -> Result<(), PathError> {
    use crate::tolerance::{EIGEN_IMAG_REL, HALF_TURN_MARGIN};
    // Eigenvalues scale with m and their arguments do not: an exact power-of-two
    // scaling keeps the cubic's coefficients finite.
    let m = &(*m * range_scale3(m));
    let scale = norm1_3(m).max(f64::MIN_POSITIVE);
    for (re, im) in eigenvalues3(m) {
        let modulus = re.hypot(im);
        if im.abs() <= EIGEN_IMAG_REL * modulus && re <= 0.0 {
            return Err(PathError::NoPrincipalLog {
                reason: format!("eigenvalue {re:.6} on the closed negative real axis (a rotation of 180° or a reflection)"),
            });
        }
        if modulus <= f64::EPSILON * scale {
            return Err(PathError::NoPrincipalLog {
                reason: "eigenvalue 0 (singular matrix)".into(),
            });
        }
        let arg = im.atan2(re).abs();
        if arg > std::f64::consts::PI - HALF_TURN_MARGIN {
            return Err(PathError::NoPrincipalLog {
                reason: format!(
                    "eigenvalue pair {re:.6} ± {:.3e}i turns {:.9}°, within {HALF_TURN_MARGIN:e} rad of 180°",
                    im.abs(),
                    arg.to_degrees()
                ),
            });
        }
    }
    Ok(())
}
