//! Object paths: an object's world-from-object transform through keys, interpolated by
//! the camera's schemes.
//!
//! A [`TransformPath`] is a [`CameraPath`] whose keys all carry one fixed field of view
//! ([`TransformPath::FOV_DEG`]): the camera is a transform path plus a fov, so the
//! schemes, their validation, the tables ([`crate::CameraTable::uniform`]) and the warps
//! serve objects without a second copy. (Generalising `CameraPath` itself would have
//! moved every caller of it; the wrapper changes none, and its fov is constant, so
//! nothing fov-related ever differs between two of its samples.)

use glam::DMat4;

use crate::error::PathError;
use crate::path::{CameraPath, Key, Pose};
use crate::scheme::Scheme;

/// One key of an object path: the object-to-world matrix at a time.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TransformKey {
    /// Key time, on the camera's time axis.
    pub time: f64,
    /// world_from_object (affine: bottom row exactly (0, 0, 0, 1)).
    pub world_from_object: DMat4,
}

/// A validated object path: evaluation is infallible and never NaN.
///
/// The interpolation is exactly [`CameraPath`]'s for matrix keys (same scheme, same
/// local parameter, same refusals: a reflection under a rotation-based scheme, `alexa`
/// on a half turn, …).
#[derive(Clone, Debug)]
pub struct TransformPath {
    path: CameraPath,
}

impl PartialEq for TransformPath {
    /// Two paths are equal when their scheme and keys are: the path is a function of them.
    fn eq(&self, other: &Self) -> bool {
        self.path.scheme() == other.path.scheme() && self.path.keys() == other.path.keys()
    }
}

impl TransformPath {
    /// The fov every inner camera key carries (any value in (0°, 180°) would do; it
    /// never reaches a ray).
    pub const FOV_DEG: f64 = 90.0;

    /// Validate keys and build the path ([`CameraPath::new`] on matrix keys).
    ///
    /// # Errors
    /// As [`CameraPath::new`]: [`PathError::NoKeys`], or a problem wrapped in
    /// [`PathError::Key`] / [`PathError::Segment`].
    pub fn new(scheme: Scheme, keys: &[TransformKey]) -> Result<Self, PathError> {
        let keys = keys
            .iter()
            .map(|k| Key {
                time: k.time,
                pose: Pose::Matrix(k.world_from_object),
                fov_deg: Self::FOV_DEG,
            })
            .collect();
        Ok(Self {
            path: CameraPath::new(scheme, keys)?,
        })
    }

    /// The scheme.
    pub fn scheme(&self) -> Scheme {
        self.path.scheme()
    }

    /// The path as a camera path of constant fov: what tables and bounds take.
    pub fn as_camera_path(&self) -> &CameraPath {
        &self.path
    }

    /// world_from_object of each key, as given.
    pub fn key_matrices(&self) -> &[DMat4] {
        self.path.key_matrices()
    }

    /// Key times, increasing.
    pub fn key_times(&self) -> impl Iterator<Item = f64> + '_ {
        self.path.keys().iter().map(|k| k.time)
    }

    /// world_from_object at `t` (the end keys held outside the keys' span).
    pub fn world_from_object(&self, t: f64) -> DMat4 {
        self.path.world_from_camera(t)
    }

    /// True when every key gives the same matrix.
    pub fn is_static(&self) -> bool {
        self.path.is_static()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use glam::{DQuat, DVec3};

    fn key(time: f64, angle: f64, x: f64) -> TransformKey {
        TransformKey {
            time,
            world_from_object: DMat4::from_scale_rotation_translation(
                DVec3::splat(1.0 + time),
                DQuat::from_rotation_y(angle),
                DVec3::new(x, 0.0, 0.0),
            ),
        }
    }

    /// The object path is the camera path of the same matrices, bit for bit, for every
    /// scheme.
    #[test]
    fn object_path_is_the_camera_path_of_its_matrices() {
        let keys = [key(0.0, 0.0, 0.0), key(1.0, 1.0, 2.0), key(2.0, 2.5, 3.0)];
        for scheme in Scheme::ALL {
            let p = TransformPath::new(scheme, &keys).unwrap();
            let c = CameraPath::new(
                scheme,
                keys.iter()
                    .map(|k| Key {
                        time: k.time,
                        pose: Pose::Matrix(k.world_from_object),
                        fov_deg: 30.0,
                    })
                    .collect(),
            )
            .unwrap();
            for i in 0..=20 {
                let t = i as f64 / 10.0;
                assert_eq!(p.world_from_object(t), c.world_from_camera(t), "{scheme}");
            }
            assert!(!p.is_static());
        }
    }

    #[test]
    fn refusals_are_the_camera_path_refusals() {
        let bad = [key(1.0, 0.0, 0.0), key(0.5, 0.0, 1.0)];
        let e = TransformPath::new(Scheme::TrsSlerp, &bad).unwrap_err();
        assert!(matches!(e, PathError::Key { key: 1, .. }), "{e}");
        let half_turn = [key(0.0, 0.0, 0.0), key(1.0, std::f64::consts::PI, 0.0)];
        assert!(TransformPath::new(Scheme::Alexa, &half_turn).is_err());
        assert!(TransformPath::new(Scheme::TrsSlerp, &half_turn).is_ok());
        assert_eq!(
            TransformPath::new(Scheme::TrsSlerp, &[]),
            Err(PathError::NoKeys)
        );
    }
}
