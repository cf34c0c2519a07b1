//! What a table samples: a motion evaluated at any time, with the times where it kinks.
//!
//! [`crate::CameraTable`]'s construction, lookups, object bound and object sizing take
//! any [`TimeSampled`] motion: a keyed [`CameraPath`] (the camera, and every object path
//! of keys) or an [`crate::animated::AnimatedTransform`] (a glTF node's exact product of
//! animated levels). The camera's own sizing ([`crate::CameraTable::auto`]) reads a
//! [`CameraPath`]'s keys and stays specific to it.

use crate::path::{CameraPath, CameraSample};

/// A motion that can be sampled at any time: what the tables need of a path.
pub trait TimeSampled {
    /// The sample at `t` (world_from_camera or world_from_object, and a fov).
    fn sample(&self, t: f64) -> CameraSample;

    /// The times strictly inside (a, b) where the motion may kink (its key times), in
    /// increasing order: the object bound samples them besides its uniform times.
    fn key_times_in(&self, a: f64, b: f64) -> Vec<f64>;

    /// True when the motion is constant over [a, b] (a false `false` only costs table
    /// entries; a `true` must be exact).
    fn is_static_within(&self, a: f64, b: f64) -> bool;
}

impl TimeSampled for CameraPath {
    fn sample(&self, t: f64) -> CameraSample {
        CameraPath::sample(self, t)
    }

    fn key_times_in(&self, a: f64, b: f64) -> Vec<f64> {
        CameraPath::key_times_in(self, a, b).collect()
    }

    fn is_static_within(&self, a: f64, b: f64) -> bool {
        crate::table::auto::static_within(self, a, b)
    }
}
