//! LookAt: the camera pose from an eye, a point looked at and an up vector.

use glam::{DMat4, DVec3, DVec4};

use crate::error::PathError;
use crate::linalg::length3;
use crate::tolerance::{EYE_LOOK_MIN_REL, UP_VIEW_MIN_SIN};

/// A camera pose given as eye, look (a point on the view axis) and up.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LookAt {
    /// The camera's position.
    pub eye: DVec3,
    /// A point the camera looks at.
    pub look: DVec3,
    /// The up direction (need not be orthogonal to the view).
    pub up: DVec3,
}

impl LookAt {
    /// world_from_camera: d = normalize(look − eye), r = normalize(d × up), u = r × d;
    /// columns r, u, −d, eye (pbrt's `LookAt`, inverted to camera-to-world).
    ///
    /// # Errors
    /// [`PathError::NonFinite`] for a non-finite field; [`PathError::EyeEqualsLook`] when
    /// |look − eye| ≤ [`EYE_LOOK_MIN_REL`]·max(|eye|, |look|) (so exactly equal, too);
    /// [`PathError::UpParallelToView`] when up is zero or sin∠(d, up) ≤
    /// [`UP_VIEW_MIN_SIN`]. Lengths are measured without over- or underflow
    /// ([`length3`]): up vectors of 1e-160 or 1e160 and eyes at 1e160 are valid.
    pub fn world_from_camera(&self) -> Result<DMat4, PathError> {
        if !(self.eye.is_finite() && self.look.is_finite() && self.up.is_finite()) {
            return Err(PathError::NonFinite {
                what: "LookAt eye, look or up",
            });
        }
        let d = self.look - self.eye;
        let d = if d.is_finite() {
            d
        } else {
            // eye and look near ±f64::MAX: the same direction, in halves.
            self.look * 0.5 - self.eye * 0.5
        };
        let dl = length3(d);
        let scale = length3(self.eye).max(length3(self.look));
        if !(dl > EYE_LOOK_MIN_REL * scale) || dl == 0.0 {
            return Err(PathError::EyeEqualsLook);
        }
        let d = d / dl;
        let ul = length3(self.up);
        if !(ul > 0.0) {
            return Err(PathError::UpParallelToView { sin_angle: 0.0 });
        }
        let c = d.cross(self.up / ul);
        let sin_angle = c.length();
        if !(sin_angle > UP_VIEW_MIN_SIN) {
            return Err(PathError::UpParallelToView { sin_angle });
        }
        let r = c / sin_angle;
        let u = r.cross(d);
        Ok(DMat4::from_cols(
            r.extend(0.0),
            u.extend(0.0),
            (-d).extend(0.0),
            DVec4::new(self.eye.x, self.eye.y, self.eye.z, 1.0),
        ))
    }

    /// The LookAt form of a matrix key: eye = translation, look = eye − third column,
    /// up = second column. For a rigid matrix, world_from_camera of the result gives it
    /// back (to roundoff); scale and shear are dropped.
    pub fn from_world_from_camera(m: &DMat4) -> LookAt {
        Self::from_world_from_camera_at(m, 1.0)
    }

    /// As [`LookAt::from_world_from_camera`], with the look point `distance` along the
    /// view: look = eye − distance·ẑ, ẑ = third column / its length ([`length3`]; the
    /// factor is exactly `distance` for a unit column). A camera 1e9 from the origin
    /// needs a look point about as far (e.g. the power of two ≥ |eye|), else rounding
    /// eye − ẑ turns the view by ~ε·|eye| and past 1e9 makes look = eye.
    pub fn from_world_from_camera_at(m: &DMat4, distance: f64) -> LookAt {
        let eye = m.w_axis.truncate();
        let z = m.z_axis.truncate();
        LookAt {
            eye,
            look: eye - z * (distance / length3(z)),
            up: m.y_axis.truncate(),
        }
    }

    /// The look distance for matrix keys at `eyes`: the smallest power of two ≥ every
    /// |eye| and ≥ 1, so that look − eye keeps the view to ~ε however far the keys
    /// are, and a lerp of two matrix keys at one distance turns as at distance 1
    /// (look(s) − eye(s) is the lerp of the two view vectors).
    pub fn look_distance_for(eyes: impl IntoIterator<Item = DVec3>) -> f64 {
        let far = eyes.into_iter().map(length3).fold(1.0, f64::max);
        if far.is_finite() && far > 1.0 {
            2f64.powi((far.log2().ceil() as i32).min(1023))
        } else {
            1.0
        }
    }

    /// Element-wise lerp of eye, look and up, a·(1−s) + b·s: s = 0 gives `a`, s = 1 gives
    /// `b`, exactly.
    pub fn lerp(a: &LookAt, b: &LookAt, s: f64) -> LookAt {
        LookAt {
            eye: a.eye * (1.0 - s) + b.eye * s,
            look: a.look * (1.0 - s) + b.look * s,
            up: a.up * (1.0 - s) + b.up * s,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn conventions() {
        let l = LookAt {
            eye: DVec3::new(0.0, 0.0, 5.0),
            look: DVec3::ZERO,
            up: DVec3::Y,
        };
        let m = l.world_from_camera().unwrap();
        assert_eq!(m, DMat4::from_translation(DVec3::new(0.0, 0.0, 5.0)));
        let back = LookAt::from_world_from_camera(&m);
        assert_eq!(back.world_from_camera().unwrap(), m);
    }

    #[test]
    fn degenerate_lookats_are_errors() {
        let e = DVec3::new(1.0, 2.0, 3.0);
        assert_eq!(
            LookAt {
                eye: e,
                look: e,
                up: DVec3::Y
            }
            .world_from_camera(),
            Err(PathError::EyeEqualsLook)
        );
        let r = LookAt {
            eye: e,
            look: e + DVec3::Y,
            up: DVec3::Y * 3.0,
        }
        .world_from_camera();
        assert!(
            matches!(r, Err(PathError::UpParallelToView { .. })),
            "{r:?}"
        );
        let r = LookAt {
            eye: e,
            look: e + DVec3::Y,
            up: DVec3::ZERO,
        }
        .world_from_camera();
        assert!(matches!(r, Err(PathError::UpParallelToView { .. })));
        let r = LookAt {
            eye: e,
            look: e + DVec3::X,
            up: DVec3::new(f64::NAN, 0.0, 0.0),
        }
        .world_from_camera();
        assert!(matches!(r, Err(PathError::NonFinite { .. })));
    }

    /// Issue 9, item 5: up vectors of 1e-160 and 1e160 give the frame of up = y
    /// exactly (same direction), and an eye at ~1e160 looking back toward the origin
    /// gets d = −eye/|eye| (by hand: eye = 1e160·(1, 2, −2), |eye| = 3e160).
    #[test]
    fn lengths_at_the_edges_of_f64() {
        let eye = DVec3::new(0.0, 0.0, 5.0);
        let want = LookAt {
            eye,
            look: DVec3::ZERO,
            up: DVec3::Y,
        }
        .world_from_camera()
        .unwrap();
        for k in [1e-160, 1e-300, 1e160, 1e300] {
            let m = LookAt {
                eye,
                look: DVec3::ZERO,
                up: DVec3::Y * k,
            }
            .world_from_camera()
            .unwrap_or_else(|e| panic!("up ×{k:e}: {e}"));
            assert_eq!(m, want, "up ×{k:e}");
        }
        let eye = DVec3::new(1e160, 2e160, -2e160);
        let m = LookAt {
            eye,
            look: eye * 0.5,
            up: DVec3::Z,
        }
        .world_from_camera()
        .unwrap();
        let d = -m.z_axis.truncate();
        let want_d = DVec3::new(-1.0, -2.0, 2.0) / 3.0;
        assert!((d - want_d).length() <= 4e-16, "{d}");
        let m = LookAt {
            eye: DVec3::splat(-1e308),
            look: DVec3::splat(1e308),
            up: DVec3::Z,
        }
        .world_from_camera()
        .unwrap();
        assert!((-m.z_axis.truncate() - DVec3::ONE / 3f64.sqrt()).length() <= 4e-16);
    }

    #[test]
    fn far_eyes() {
        for d in [1e5, 1e7] {
            let eye = DVec3::new(d, 0.5 * d, -d);
            let l = LookAt {
                eye,
                look: eye + DVec3::new(0.0, 0.0, -1.0),
                up: DVec3::Y,
            };
            let m = l.world_from_camera().unwrap();
            assert!((m.z_axis.truncate() - DVec3::Z).length() < 1e-9);
            assert_eq!(m.w_axis.truncate(), eye);
        }
    }
}
