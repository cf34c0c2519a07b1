//! LookAt: the camera pose from an eye, a point looked at and an up vector.

use glam::{DMat4, DVec3, DVec4};

use crate::error::PathError;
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
    /// [`UP_VIEW_MIN_SIN`].
    pub fn world_from_camera(&self) -> Result<DMat4, PathError> {
        if !(self.eye.is_finite() && self.look.is_finite() && self.up.is_finite()) {
            return Err(PathError::NonFinite {
                what: "LookAt eye, look or up",
            });
        }
        let d = self.look - self.eye;
        let dl = d.length();
        let scale = self.eye.length().max(self.look.length());
        if !(dl > EYE_LOOK_MIN_REL * scale) || dl == 0.0 {
            return Err(PathError::EyeEqualsLook);
        }
        let d = d / dl;
        let ul = self.up.length();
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
        let eye = m.w_axis.truncate();
        LookAt {
            eye,
            look: eye - m.z_axis.truncate(),
            up: m.y_axis.truncate(),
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
