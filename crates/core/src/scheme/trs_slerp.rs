// trs-slerp: K. Shoemake, T. Duff, "Matrix animation and polar decomposition", Graphics
// Interface 1992, §3 (M = T·R·S; interpolate T and S linearly and R by slerp,
// Shoemake 1985 eq. (slerp)); pbrt-v4 `AnimatedTransform::Interpolate`.

//! `trs-slerp`: T lerped, R slerped on the shortest arc, S lerped (element-wise).

use glam::{DMat3, DMat4};

use crate::decompose::{decompose, Trs};
use crate::error::PathError;
use crate::slerp::slerp;

/// Translation–rotation–stretch interpolation of the polar decompositions of two keys.
///
/// The GPU's exact lookup mirrors this from [`decompose`] of each key: T lerp, the robust
/// shortest-arc [`slerp`] (B's quaternion negated iff qA·qB < 0; at exactly 0, a
/// 180° turn, B's canonical quaternion is kept, so the turn is in the positive sense about
/// the axis of qA*·qB), S lerp, M = [R(q)·S, T; 0 1].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TrsSlerp {
    /// Decomposition of key A.
    pub a: Trs,
    /// Decomposition of key B.
    pub b: Trs,
}

impl TrsSlerp {
    /// Decompose both keys.
    ///
    /// # Errors
    /// As [`decompose`] (not affine, singular, reflection, no convergence).
    pub fn new(a: &DMat4, b: &DMat4) -> Result<Self, PathError> {
        Ok(TrsSlerp {
            a: decompose(a)?,
            b: decompose(b)?,
        })
    }

    /// From decompositions already made.
    pub fn from_trs(a: Trs, b: Trs) -> Self {
        TrsSlerp { a, b }
    }

    /// The decomposed pose at s: T = T_A(1−s) + T_B·s, R = slerp(q_A, q_B, s),
    /// S = S_A(1−s) + S_B·s. s = 0 gives A's decomposition and s = 1 B's (the path
    /// returns the key matrices themselves there).
    pub fn eval_trs(&self, s: f64) -> Trs {
        Trs {
            translation: self.a.translation * (1.0 - s) + self.b.translation * s,
            rotation: slerp(self.a.rotation, self.b.rotation, s),
            stretch: self.a.stretch * (1.0 - s) + self.b.stretch * s,
        }
    }

    /// [R(s)·S(s), T(s); 0 1].
    pub fn eval(&self, s: f64) -> DMat4 {
        let t = self.eval_trs(s);
        DMat4::from_mat3_translation(DMat3::from_quat(t.rotation) * t.stretch, t.translation)
    }
}
