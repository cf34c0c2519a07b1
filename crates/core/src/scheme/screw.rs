// screw: L. Kavan, S. Collins, C. O'Sullivan, J. Žára, "Dual quaternions for rigid
// transformation blending", TCD-CS-2006-46, §3 eq. (ScLERP): q̂(s) = q̂_A (q̂_A* q̂_B)ˢ,
// = A·exp(s·log(A⁻¹B)) for rigid keys (a screw motion, Chasles); the stretch S of the
// polar decomposition (Shoemake & Duff 1992) is lerped.

//! `screw`: dual-quaternion ScLERP of the rigid part, lerp of the stretch.

use glam::{DMat3, DMat4};

use crate::decompose::{decompose, Trs};
use crate::dual_quat::{DualQuat, Twist};
use crate::error::PathError;

/// Screw interpolation of the rigid parts (R, T) of two keys, M = [R·S, T; 0 1].
///
/// Shortest arc as in trs-slerp (B negated iff qA·qB < 0, B's canonical sign kept at a
/// tie), so the rotation angle grows at constant speed and the translation follows the
/// screw about one fixed axis.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Screw {
    /// Rigid part of A.
    pub a: DualQuat,
    /// Twist of the relative motion A⁻¹B (rigid parts).
    pub twist: Twist,
    /// Stretch of A.
    pub stretch_a: DMat3,
    /// Stretch of B.
    pub stretch_b: DMat3,
}

impl Screw {
    /// Decompose both keys and take the relative twist.
    ///
    /// # Errors
    /// As [`decompose`].
    pub fn new(a: &DMat4, b: &DMat4) -> Result<Self, PathError> {
        Ok(Self::from_trs(&decompose(a)?, &decompose(b)?))
    }

    /// From decompositions already made.
    pub fn from_trs(a: &Trs, b: &Trs) -> Self {
        let qa = DualQuat::from_rotation_translation(a.rotation, a.translation);
        let mut qb = DualQuat::from_rotation_translation(b.rotation, b.translation);
        if qa.real.dot(qb.real) < 0.0 {
            qb = qb.negate();
        }
        let twist = (qa.conjugate() * qb).log();
        Screw {
            a: qa,
            twist,
            stretch_a: a.stretch,
            stretch_b: b.stretch,
        }
    }

    /// [R(s)·S(s), T(s); 0 1] with (R, T)(s) = A·exp(s·twist) and S lerped; s = 0 and 1
    /// give A and B to roundoff (the path returns the keys exactly).
    pub fn eval(&self, s: f64) -> DMat4 {
        let q = self.a
            * DualQuat::exp(Twist {
                omega: self.twist.omega * s,
                v: self.twist.v * s,
            });
        let stretch = self.stretch_a * (1.0 - s) + self.stretch_b * s;
        DMat4::from_mat3_translation(
            DMat3::from_quat(q.real.normalize()) * stretch,
            q.translation(),
        )
    }
}
