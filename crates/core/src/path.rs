//! Camera paths: keys at increasing times and a scheme that interpolates between them.

use glam::DMat4;

use crate::{LookAt, PathError, Scheme};

/// A key's pose: LookAt form or a camera-to-world matrix.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Pose {
    /// eye, look, up.
    LookAt(LookAt),
    /// world_from_camera.
    Matrix(DMat4),
}

/// One key of a camera path.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Key {
    /// Key time.
    pub time: f64,
    /// The pose at that time.
    pub pose: Pose,
    /// Vertical field of view, degrees.
    pub fov_deg: f64,
}

/// The camera at one time: its camera-to-world matrix and vertical fov.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CameraSample {
    /// Camera-to-world matrix.
    pub world_from_camera: DMat4,
    /// Vertical field of view, degrees.
    pub fov_deg: f64,
}

/// A validated camera path (skeleton: matrix-lerp only until the schemes land).
#[derive(Clone, Debug)]
pub struct CameraPath {
    scheme: Scheme,
    keys: Vec<Key>,
    matrices: Vec<DMat4>,
}

impl CameraPath {
    /// Validate keys and build the path.
    ///
    /// # Errors
    /// Bad keys or a scheme that cannot take them.
    pub fn new(scheme: Scheme, keys: Vec<Key>) -> Result<Self, PathError> {
        let matrices = keys
            .iter()
            .map(|k| match k.pose {
                Pose::LookAt(l) => l.world_from_camera(),
                Pose::Matrix(m) => Ok(m),
            })
            .collect::<Result<Vec<_>, _>>()?;
        Ok(Self { scheme, keys, matrices })
    }
    /// The scheme.
    pub fn scheme(&self) -> Scheme {
        self.scheme
    }
    /// The keys.
    pub fn keys(&self) -> &[Key] {
        &self.keys
    }
    /// world_from_camera of each key.
    pub fn key_matrices(&self) -> &[DMat4] {
        &self.matrices
    }
    /// Index of the segment holding `t` and the local parameter s ∈ [0, 1].
    pub fn segment(&self, t: f64) -> (usize, f64) {
        let n = self.keys.len();
        if n == 1 || t <= self.keys[0].time {
            return (0, 0.0);
        }
        if t >= self.keys[n - 1].time {
            return (n.saturating_sub(2), if n == 1 { 0.0 } else { 1.0 });
        }
        let i = self.keys.partition_point(|k| k.time <= t) - 1;
        let (t0, t1) = (self.keys[i].time, self.keys[i + 1].time);
        (i, (t - t0) / (t1 - t0))
    }
    /// The camera at time `t`.
    pub fn sample(&self, t: f64) -> CameraSample {
        let (i, s) = self.segment(t);
        if self.keys.len() == 1 {
            return CameraSample { world_from_camera: self.matrices[0], fov_deg: self.keys[0].fov_deg };
        }
        let a = self.matrices[i];
        let b = self.matrices[i + 1];
        CameraSample {
            world_from_camera: a * (1.0 - s) + b * s,
            fov_deg: self.keys[i].fov_deg * (1.0 - s) + self.keys[i + 1].fov_deg * s,
        }
    }
    /// camera-to-world at `t`.
    pub fn world_from_camera(&self, t: f64) -> DMat4 {
        self.sample(t).world_from_camera
    }
    /// True when every key has the same matrix and fov.
    pub fn is_static(&self) -> bool {
        self.matrices.windows(2).all(|w| w[0] == w[1])
            && self.keys.windows(2).all(|w| w[0].fov_deg == w[1].fov_deg)
    }
}
