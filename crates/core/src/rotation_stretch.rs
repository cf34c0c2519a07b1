//! Closed-form principal logarithm and square root of an affine map whose 3×3 part is
//! a rotation times a stretch that commutes with it.
//!
//! If M₃ = R(n, θ)·S with S symmetric positive definite and R·S = S·R, then (θ ∉ {0, π})
//! S = a·(I − nnᵀ) + c·nnᵀ: M₃ acts as c on the axis n and as the complex number
//! z = a·e^{iθ} on the plane ⊥ n, where multiplication by i is x ↦ n × x. Every
//! matrix function is then f(c) on the axis and f(z) on the plane, so
//! log M₃ = ln c·nnᵀ + ln a·(I − nnᵀ) + θ·\[n\]× and M₃^½ = R(n, θ/2)·S^½ exactly
//! (Higham, *Functions of Matrices*, SIAM 2008, §1.2: f(A) through the eigenvalues).
//! The translation column follows from the block-triangular form
//! [A t; 0 1]: exp([L w; 0 0]) = [e^L, φ(L)·w; 0 1] with φ(x) = (eˣ − 1)/x, so
//! w = L·(e^L − I)⁻¹·t; and [B t′; 0 1]² = [B², (B + I)·t′; 0 1], so t′ = (B + I)⁻¹·t.
//!
//! θ, n come from the polar factor's quaternion q = (sin(θ/2)·n, cos(θ/2)), which
//! determines both to roundoff even at a half turn, where the Denman–Beavers iterate of
//! [`crate::matrix_sqrt`] is ill-conditioned (its error grows like 1/(π − θ)²).

use glam::{DMat3, DMat4, DVec3};

use crate::decompose::decompose;
use crate::error::PathError;
use crate::linalg::{frobenius3, range_scale3};
use crate::tolerance::{CLOSED_FORM_MIN_ANGLE, HALF_TURN_MARGIN, STRETCH_COMMUTE_REL};

/// A complex number re + i·im acting on the plane ⊥ n as x ↦ re·x + im·(n × x).
#[derive(Clone, Copy, Debug, PartialEq)]
struct Planar {
    re: f64,
    im: f64,
}

impl Planar {
    fn mul(self, o: Planar) -> Planar {
        Planar {
            re: self.re * o.re - self.im * o.im,
            im: self.re * o.im + self.im * o.re,
        }
    }

    /// 1 / self (Smith's scaling, no overflow for large parts).
    fn recip(self) -> Planar {
        if self.re.abs() >= self.im.abs() {
            let r = self.im / self.re;
            let d = self.re + self.im * r;
            Planar {
                re: 1.0 / d,
                im: -r / d,
            }
        } else {
            let r = self.re / self.im;
            let d = self.re * r + self.im;
            Planar {
                re: r / d,
                im: -1.0 / d,
            }
        }
    }

    /// z / (e^z − 1), = 1 at z = 0; e^z − 1 = (expm1(x)·cos y − 2 sin²(y/2)) +
    /// i·eˣ sin y keeps its relative accuracy for small z.
    fn over_expm1(self) -> Planar {
        if self.re == 0.0 && self.im == 0.0 {
            return Planar { re: 1.0, im: 0.0 };
        }
        let (x, y) = (self.re, self.im);
        let half = (y / 2.0).sin();
        let den = Planar {
            re: x.exp_m1() * y.cos() - 2.0 * half * half,
            im: x.exp() * y.sin(),
        };
        self.mul(den.recip())
    }
}

/// x / (eˣ − 1), = 1 at x = 0.
fn over_expm1(x: f64) -> f64 {
    if x == 0.0 {
        1.0
    } else {
        x / x.exp_m1()
    }
}

/// A linear map that is `axis` on n and `plane` on the plane ⊥ n.
#[derive(Clone, Copy, Debug)]
struct AxialMap {
    n: DVec3,
    axis: f64,
    plane: Planar,
}

impl AxialMap {
    /// axis·nnᵀ + re·(I − nnᵀ) + im·\[n\]×.
    fn matrix(&self) -> DMat3 {
        let n = self.n;
        let k = self.axis - self.plane.re;
        let im = self.plane.im;
        let col = |e: DVec3, ne: f64| e * self.plane.re + n * (k * ne) + n.cross(e) * im;
        DMat3::from_cols(col(DVec3::X, n.x), col(DVec3::Y, n.y), col(DVec3::Z, n.z))
    }

    fn apply(&self, t: DVec3) -> DVec3 {
        let along = self.n * self.n.dot(t);
        let across = t - along;
        along * self.axis + across * self.plane.re + self.n.cross(across) * self.plane.im
    }
}

/// An affine [R(n, θ)·S, t; 0 1] with S = a·(I − nnᵀ) + c·nnᵀ (a, c > 0) and
/// θ ∈ [0, π]: the matrices whose log and square root have the closed forms of the
/// module docs.
#[derive(Clone, Copy, Debug)]
pub(crate) struct RotationStretch {
    n: DVec3,
    theta: f64,
    /// Stretch on the plane ⊥ n.
    a: f64,
    /// Stretch along n.
    c: f64,
    t: DVec3,
}

impl RotationStretch {
    /// The closed-form parameters of an affine `m`, when its stretch commutes with its
    /// rotation to [`STRETCH_COMMUTE_REL`] and its rotation turns at least
    /// [`CLOSED_FORM_MIN_ANGLE`] (below it Denman–Beavers is at its ~5e-15 floor, and
    /// paths of smaller turns keep the iteration's bits) or its entries are outside
    /// [2⁻³⁰⁰, 2³⁰⁰] (where the iteration's determinants overflow); `None` otherwise
    /// (the caller iterates). The caller checks that `m` is affine and finite.
    pub(crate) fn of(m: &DMat4) -> Option<Self> {
        let trs = decompose(m).ok()?;
        let q = trs.rotation;
        let v = DVec3::new(q.x, q.y, q.z);
        let sv = v.length();
        let theta = 2.0 * sv.atan2(q.w);
        // Far outside f64's comfortable range the iteration's determinants overflow:
        // the closed form then serves every angle (the fit below needs an isotropic
        // stretch when there is no axis).
        let far = range_scale3(&DMat3::from_mat4(*m)) != 1.0;
        if !(theta >= CLOSED_FORM_MIN_ANGLE || far) {
            return None;
        }
        let n = if sv > 0.0 { v / sv } else { DVec3::X };
        let s = trs.stretch;
        let c = n.dot(s * n);
        let a = 0.5 * (s.x_axis.x + s.y_axis.y + s.z_axis.z - c);
        if !(a > 0.0 && c > 0.0) {
            return None;
        }
        let fit = AxialMap {
            n,
            axis: c,
            plane: Planar { re: a, im: 0.0 },
        }
        .matrix();
        if !(frobenius3(&(s - fit)) <= STRETCH_COMMUTE_REL * frobenius3(&s)) {
            return None;
        }
        Some(RotationStretch {
            n,
            theta,
            a,
            c,
            t: m.w_axis.truncate(),
        })
    }

    fn check_half_turn(&self) -> Result<(), PathError> {
        if self.theta > std::f64::consts::PI - HALF_TURN_MARGIN {
            return Err(PathError::NoPrincipalLog {
                reason: format!(
                    "rotation of {:.9}° about ({:.6}, {:.6}, {:.6}), within {HALF_TURN_MARGIN:e} rad of 180°",
                    self.theta.to_degrees(),
                    self.n.x,
                    self.n.y,
                    self.n.z
                ),
            });
        }
        Ok(())
    }

    /// The principal log [ln c·nnᵀ + ln a·(I − nnᵀ) + θ·\[n\]×, w; 0 0],
    /// w = L·(e^L − I)⁻¹·t.
    ///
    /// # Errors
    /// [`PathError::NoPrincipalLog`] within [`HALF_TURN_MARGIN`] of a half turn.
    pub(crate) fn log(&self) -> Result<DMat4, PathError> {
        self.check_half_turn()?;
        let plane = Planar {
            re: self.a.ln(),
            im: self.theta,
        };
        let l = AxialMap {
            n: self.n,
            axis: self.c.ln(),
            plane,
        };
        let v_inv = AxialMap {
            n: self.n,
            axis: over_expm1(l.axis),
            plane: plane.over_expm1(),
        };
        let l3 = l.matrix();
        Ok(DMat4::from_cols(
            l3.x_axis.extend(0.0),
            l3.y_axis.extend(0.0),
            l3.z_axis.extend(0.0),
            v_inv.apply(self.t).extend(0.0),
        ))
    }

    /// The principal square root [R(n, θ/2)·S^½, (B + I)⁻¹·t; 0 1].
    ///
    /// # Errors
    /// [`PathError::NoPrincipalLog`] within [`HALF_TURN_MARGIN`] of a half turn.
    pub(crate) fn sqrt(&self) -> Result<DMat4, PathError> {
        self.check_half_turn()?;
        let half = 0.5 * self.theta;
        let ra = self.a.sqrt();
        let b = AxialMap {
            n: self.n,
            axis: self.c.sqrt(),
            plane: Planar {
                re: ra * half.cos(),
                im: ra * half.sin(),
            },
        };
        let b_plus_i_inv = AxialMap {
            n: self.n,
            axis: 1.0 / (b.axis + 1.0),
            plane: Planar {
                re: b.plane.re + 1.0,
                im: b.plane.im,
            }
            .recip(),
        };
        let b3 = b.matrix();
        Ok(DMat4::from_mat3_translation(b3, b_plus_i_inv.apply(self.t)))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn planar_algebra() {
        let z = Planar { re: 3.0, im: -4.0 };
        let one = z.mul(z.recip());
        assert!((one.re - 1.0).abs() < 1e-15 && one.im.abs() < 1e-15);
        // z/(e^z − 1) at z = iπ/2: (iπ/2)/(i − 1) = π/4·(1 − i).
        let w = Planar {
            re: 0.0,
            im: std::f64::consts::FRAC_PI_2,
        }
        .over_expm1();
        let q = std::f64::consts::FRAC_PI_4;
        assert!(
            (w.re - q).abs() < 1e-15 && (w.im + q).abs() < 1e-15,
            "{w:?}"
        );
        // Small z: 1 − z/2 + z²/12.
        let z = Planar { re: 1e-5, im: 2e-5 };
        let w = z.over_expm1();
        let want_re = 1.0 - 0.5e-5 + (1e-10 - 4e-10) / 12.0;
        let want_im = -1e-5 + 4e-10 / 12.0;
        assert!(
            (w.re - want_re).abs() < 4e-16 && (w.im - want_im).abs() < 4e-16,
            "{w:?} vs {want_re} {want_im}"
        );
    }
}
