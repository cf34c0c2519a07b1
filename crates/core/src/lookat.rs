//! LookAt: the camera pose from an eye, a point looked at and an up vector.

use glam::{DMat4, DVec3, DVec4};

use crate::PathError;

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
    /// columns r, u, −d, eye.
    ///
    /// # Errors
    /// When eye = look or up ∥ d.
    pub fn world_from_camera(&self) -> Result<DMat4, PathError> {
        let d = (self.look - self.eye)
            .try_normalize()
            .ok_or_else(|| PathError::Invalid("eye equals look".into()))?;
        let r = d
            .cross(self.up)
            .try_normalize()
            .ok_or_else(|| PathError::Invalid("up is parallel to the view direction".into()))?;
        let u = r.cross(d);
        Ok(DMat4::from_cols(
            r.extend(0.0),
            u.extend(0.0),
            (-d).extend(0.0),
            DVec4::new(self.eye.x, self.eye.y, self.eye.z, 1.0),
        ))
    }

    /// The LookAt form of a matrix key: eye = translation, look = eye − third column,
    /// up = second column.
    pub fn from_world_from_camera(m: &DMat4) -> LookAt {
        let eye = m.w_axis.truncate();
        LookAt {
            eye,
            look: eye - m.z_axis.truncate(),
            up: m.y_axis.truncate(),
        }
    }
}
