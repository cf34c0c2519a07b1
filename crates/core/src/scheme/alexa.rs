// alexa: M. Alexa, "Linear combination of transformations", ACM TOG 21(3) (SIGGRAPH
// 2002), §3, eq. (7): A ⊕ B = exp(log A + log B), so (1−s)⊙A ⊕ s⊙B =
// exp((1−s)·log A + s·log B); exp by scaling and squaring (Higham 2005), log by inverse
// scaling and squaring with Denman–Beavers square roots (Alexa's appendix, made robust).

//! `alexa`: exp((1 − s)·log A + s·log B) with principal logs.

use glam::{DMat4, DVec4};

use crate::error::PathError;
use crate::matrix_exp::exp_unchecked;
use crate::matrix_log::log;

/// Alexa's linear combination of two keys' principal logarithms.
///
/// Keys are refused when a log has no principal real value: a rotation of 180° (or
/// within [`crate::tolerance::HALF_TURN_MARGIN`]), a reflection, any eigenvalue on the
/// closed negative real axis. Principal logs also mean a segment from +120° to +240°
/// (= −120°) goes through 0°, not through 180°.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Alexa {
    /// log A.
    pub log_a: DMat4,
    /// log B.
    pub log_b: DMat4,
}

impl Alexa {
    /// Take both logs.
    ///
    /// # Errors
    /// As [`log`].
    pub fn new(a: &DMat4, b: &DMat4) -> Result<Self, PathError> {
        Ok(Alexa {
            log_a: log(a)?,
            log_b: log(b)?,
        })
    }

    /// From logs already taken.
    pub fn from_logs(log_a: DMat4, log_b: DMat4) -> Self {
        Alexa { log_a, log_b }
    }

    /// exp((1−s)·log A + s·log B), bottom row set to exactly (0, 0, 0, 1). s = 0 and
    /// s = 1 give exp(log A) ≈ A and exp(log B) ≈ B (the path returns the keys exactly).
    pub fn eval(&self, s: f64) -> DMat4 {
        let mut m = exp_unchecked(&(self.log_a * (1.0 - s) + self.log_b * s));
        set_affine_row(&mut m);
        m
    }
}

/// Force the bottom row of an affine result to exactly (0, 0, 0, 1).
pub(crate) fn set_affine_row(m: &mut DMat4) {
    m.x_axis.w = 0.0;
    m.y_axis.w = 0.0;
    m.z_axis.w = 0.0;
    m.w_axis.w = 1.0;
    debug_assert!(m.row(3) == DVec4::W);
}

#[cfg(test)]
mod tests {
    use glam::{DMat3, DVec3};

    use crate::path::{CameraPath, Key};
    use crate::scheme::Scheme;
    use crate::test_support::generic_axes;

    /// Issue 9, item 1: cameras facing world +z (a turn near 180°) with their eyes
    /// jittered by a few hundredths are accepted, and the `alexa` path between two of
    /// them is rigid (RᵀR = I) to ~1e-14 at every sample.
    #[test]
    fn cameras_facing_plus_z_are_accepted_and_rigid() {
        let jitter = generic_axes(40, 21);
        let mut worst: f64 = 0.0;
        for pair in jitter.chunks(2) {
            let key = |time: f64, j: DVec3| {
                let eye = DVec3::new(0.0, 0.5, -8.0) + j * 0.04;
                Key::look_at(time, eye, DVec3::ZERO, DVec3::Y, 40.0)
            };
            let path = CameraPath::new(Scheme::Alexa, vec![key(0.0, pair[0]), key(1.0, pair[1])])
                .unwrap_or_else(|e| panic!("{pair:?}: {e}"));
            for i in 1..64 {
                let r = DMat3::from_mat4(path.world_from_camera(i as f64 / 64.0));
                let d = r.transpose() * r - DMat3::IDENTITY;
                worst = worst.max(crate::linalg::frobenius3(&d));
            }
        }
        assert!(worst <= 1e-14, "‖RᵀR − I‖ up to {worst:e}");
    }
}
