//! Object paths: an object's world-from-object transform through keys, interpolated by
//! the camera's schemes, or through an animated hierarchy; continuous or with jumps.
//!
//! A [`TransformPath`] is a sequence of continuous *pieces*, piece i covering
//! [startᵢ, startᵢ₊₁) (right-continuous: at a jump time the later piece holds; the first
//! piece reaches back to −∞, the last on to +∞). A piece ([`MotionPiece`]) is a keyed
//! [`CameraPath`] whose keys all carry one fixed field of view ([`TransformPath::FOV_DEG`])
//! or an [`AnimatedTransform`] (a glTF chain of animated levels, evaluated exactly). The
//! camera is a keyed path plus a fov, so the schemes, their validation, the tables
//! ([`crate::CameraTable::uniform`], over any [`TimeSampled`] piece) and the warps serve
//! objects without a second copy. A table samples one piece over one window
//! ([`TransformPath::windows`]), so it never blends across a jump.
//!
//! In a scene file two consecutive object keys at the same time are a jump: the first
//! ends the piece before it, the second starts the next ([`TransformPath::new`]).

use glam::DMat4;

use crate::animated::AnimatedTransform;
use crate::error::PathError;
use crate::path::{CameraPath, CameraSample, Key, Pose};
use crate::sampled::TimeSampled;
use crate::scheme::Scheme;

/// One key of an object path: the object-to-world matrix at a time.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TransformKey {
    /// Key time, on the camera's time axis.
    pub time: f64,
    /// world_from_object (affine: bottom row exactly (0, 0, 0, 1)).
    pub world_from_object: DMat4,
}

/// One continuous piece of an object path.
#[derive(Clone, Debug)]
pub enum MotionPiece {
    /// Keys interpolated by a scheme: a camera path of constant fov.
    Keyed(CameraPath),
    /// The exact product of an animated hierarchy (no `STEP` channel inside a piece).
    Chain(AnimatedTransform),
}

impl PartialEq for MotionPiece {
    /// Keyed pieces are equal when their scheme and keys are; chains when their levels are.
    fn eq(&self, other: &Self) -> bool {
        match (self, other) {
            (MotionPiece::Keyed(a), MotionPiece::Keyed(b)) => {
                a.scheme() == b.scheme() && a.keys() == b.keys()
            }
            (MotionPiece::Chain(a), MotionPiece::Chain(b)) => a == b,
            _ => false,
        }
    }
}

impl MotionPiece {
    /// True when the piece is constant at all times.
    pub fn is_static(&self) -> bool {
        match self {
            MotionPiece::Keyed(p) => p.is_static(),
            MotionPiece::Chain(c) => c.is_static_within(f64::NEG_INFINITY, f64::INFINITY),
        }
    }

    /// Its key times, increasing.
    fn key_times(&self) -> Vec<f64> {
        match self {
            MotionPiece::Keyed(p) => p.keys().iter().map(|k| k.time).collect(),
            MotionPiece::Chain(c) => c.key_times(),
        }
    }
}

impl TimeSampled for MotionPiece {
    fn sample(&self, t: f64) -> CameraSample {
        match self {
            MotionPiece::Keyed(p) => p.sample(t),
            MotionPiece::Chain(c) => c.sample(t),
        }
    }

    fn key_times_in(&self, a: f64, b: f64) -> Vec<f64> {
        match self {
            MotionPiece::Keyed(p) => TimeSampled::key_times_in(p, a, b),
            MotionPiece::Chain(c) => c.key_times_in(a, b),
        }
    }

    fn is_static_within(&self, a: f64, b: f64) -> bool {
        match self {
            MotionPiece::Keyed(p) => TimeSampled::is_static_within(p, a, b),
            MotionPiece::Chain(c) => c.is_static_within(a, b),
        }
    }
}

/// A validated object path: evaluation is infallible and never NaN.
///
/// A keyed piece interpolates exactly as [`CameraPath`] does for matrix keys (same
/// scheme, same local parameter, same refusals: a reflection under a rotation-based
/// scheme, `alexa` on a half turn, …).
#[derive(Clone, Debug, PartialEq)]
pub struct TransformPath {
    scheme: Scheme,
    /// (start, piece): the first start is −∞, the others strictly increase.
    pieces: Vec<(f64, MotionPiece)>,
}

/// Move a key or segment index of a run's error to the index in the whole key list.
fn offset_error(e: PathError, offset: usize) -> PathError {
    match e {
        PathError::Key { key, problem } => PathError::Key {
            key: key + offset,
            problem,
        },
        PathError::Segment { segment, problem } => PathError::Segment {
            segment: segment + offset,
            problem,
        },
        other => other,
    }
}

impl TransformPath {
    /// The fov every inner camera key carries (any value in (0°, 180°) would do; it
    /// never reaches a ray).
    pub const FOV_DEG: f64 = 90.0;

    /// Validate keys and build the path: each run of keys between two keys at one time
    /// is a piece ([`CameraPath::new`] on its matrix keys), so two consecutive keys at
    /// the same time are a jump there (the earlier ends the piece before, the later
    /// starts the next; a piece of zero length, from three keys at one time, is checked
    /// and then dropped).
    ///
    /// # Errors
    /// As [`CameraPath::new`], with key and segment indices into `keys`:
    /// [`PathError::NoKeys`], or a problem wrapped in [`PathError::Key`] /
    /// [`PathError::Segment`] (keys out of order among them).
    pub fn new(scheme: Scheme, keys: &[TransformKey]) -> Result<Self, PathError> {
        if keys.is_empty() {
            return Err(PathError::NoKeys);
        }
        let mut pieces: Vec<(f64, MotionPiece)> = Vec::new();
        let mut first = 0;
        for end in 1..=keys.len() {
            if end < keys.len() && keys[end].time != keys[end - 1].time {
                continue;
            }
            let run: Vec<Key> = keys[first..end]
                .iter()
                .map(|k| Key {
                    time: k.time,
                    pose: Pose::Matrix(k.world_from_object),
                    fov_deg: Self::FOV_DEG,
                })
                .collect();
            let path = CameraPath::new(scheme, run).map_err(|e| offset_error(e, first))?;
            let start = if first == 0 {
                f64::NEG_INFINITY
            } else {
                keys[first].time
            };
            if pieces.last().is_some_and(|(s, _)| *s == start) {
                pieces.pop();
            }
            pieces.push((start, MotionPiece::Keyed(path)));
            first = end;
        }
        Ok(Self { scheme, pieces })
    }

    /// The path of an animated hierarchy: cut at its jump times
    /// ([`AnimatedTransform::jump_times`]) into pieces, each the chain with its `STEP`
    /// channels frozen on the piece; a piece that `trs-slerp` reproduces exactly
    /// ([`AnimatedTransform::trs_slerp_keys`]) is that keyed path, any other the chain
    /// itself (exact product at every t).
    ///
    /// # Errors
    /// [`CameraPath::new`]'s for the keys of a `trs-slerp` piece (e.g. a reflection).
    pub fn from_chain(chain: &AnimatedTransform) -> Result<Self, PathError> {
        let jumps = chain.jump_times();
        let starts: Vec<f64> = std::iter::once(f64::NEG_INFINITY)
            .chain(jumps.iter().copied())
            .collect();
        let mut pieces = Vec::with_capacity(starts.len());
        for (i, &start) in starts.iter().enumerate() {
            let end = starts.get(i + 1).copied().unwrap_or(f64::INFINITY);
            let frozen = chain.frozen_at(start);
            let piece = match frozen.trs_slerp_keys(start, end) {
                Some(keys) => {
                    let keys = keys
                        .into_iter()
                        .map(|(time, m)| Key {
                            time,
                            pose: Pose::Matrix(m),
                            fov_deg: Self::FOV_DEG,
                        })
                        .collect();
                    MotionPiece::Keyed(CameraPath::new(Scheme::TrsSlerp, keys)?)
                }
                None => MotionPiece::Chain(frozen),
            };
            pieces.push((start, piece));
        }
        Ok(Self {
            scheme: Scheme::TrsSlerp,
            pieces,
        })
    }

    /// The scheme of the keyed pieces (`trs-slerp` for a path read from a chain).
    pub fn scheme(&self) -> Scheme {
        self.scheme
    }

    /// The pieces in time order, each with the time it starts (−∞ for the first).
    pub fn pieces(&self) -> impl Iterator<Item = (f64, &MotionPiece)> + '_ {
        self.pieces.iter().map(|(s, p)| (*s, p))
    }

    /// The times where the path jumps, increasing (empty for a continuous path).
    pub fn jump_times(&self) -> impl Iterator<Item = f64> + '_ {
        self.pieces.iter().skip(1).map(|(s, _)| *s)
    }

    /// The piece that holds at `t` (the later one at a jump time; the first for a NaN t).
    pub fn piece_at(&self, t: f64) -> &MotionPiece {
        let i = self.pieces.partition_point(|(s, _)| *s <= t);
        &self.pieces[i.saturating_sub(1)].1
    }

    /// [open, close] split at the jump times strictly inside it, in order: one window
    /// `(open, close)` for a path continuous there (or an empty or reversed shutter).
    /// On window w the path is the piece [`TransformPath::piece_at`]`(open_w)`, which a
    /// table samples up to and including close_w (its left limit at a jump).
    pub fn windows(&self, open: f64, close: f64) -> Vec<(f64, f64)> {
        let mut out = Vec::new();
        let mut a = open;
        for j in self.jump_times().filter(|&j| j > open && j < close) {
            out.push((a, j));
            a = j;
        }
        out.push((a, close));
        out
    }

    /// The path as a camera path of constant fov, when it is one keyed piece (what
    /// [`TransformPath::new`] makes of keys at distinct times); `None` for a path with a
    /// jump or a chain piece.
    pub fn try_as_camera_path(&self) -> Option<&CameraPath> {
        match self.pieces.as_slice() {
            [(_, MotionPiece::Keyed(p))] => Some(p),
            _ => None,
        }
    }

    /// The path as a camera path of constant fov: what tables and bounds take.
    ///
    /// # Panics
    /// When the path is not one keyed piece ([`TransformPath::try_as_camera_path`] is
    /// `None`: a jump, or a chain read from glTF); sample such a path by
    /// [`TransformPath::windows`] and [`TransformPath::piece_at`].
    pub fn as_camera_path(&self) -> &CameraPath {
        self.try_as_camera_path()
            .expect("as_camera_path: the path is not one keyed piece (use windows and piece_at)")
    }

    /// world_from_object of each key, as given.
    ///
    /// # Panics
    /// As [`TransformPath::as_camera_path`].
    pub fn key_matrices(&self) -> &[DMat4] {
        self.as_camera_path().key_matrices()
    }

    /// Key times of every piece, increasing (a jump time twice: the end of one piece and
    /// the start of the next, when both have a key there).
    pub fn key_times(&self) -> impl Iterator<Item = f64> + '_ {
        self.pieces.iter().flat_map(|(_, p)| p.key_times())
    }

    /// world_from_object at `t` (the piece that holds at t; end keys held outside the
    /// keys' span).
    pub fn world_from_object(&self, t: f64) -> DMat4 {
        self.piece_at(t).sample(t).world_from_camera
    }

    /// True when the path is the same matrix at all times.
    pub fn is_static(&self) -> bool {
        let first = self.world_from_object(f64::NEG_INFINITY);
        self.pieces
            .iter()
            .all(|(s, p)| p.is_static() && p.sample(*s).world_from_camera == first)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sampled::TimeSampled;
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

    fn at(time: f64, x: f64) -> TransformKey {
        TransformKey {
            time,
            world_from_object: DMat4::from_translation(DVec3::new(x, 0.0, 0.0)),
        }
    }

    /// Keys at one time cut the path: right-continuous pieces, windows split at the jumps
    /// strictly inside the shutter, a zero-length piece (three keys at 0.5) dropped.
    #[test]
    fn equal_times_are_jumps_and_windows_split_there() {
        let keys = [
            at(0.0, 0.0),
            at(0.5, 1.0),
            at(0.5, 9.0),
            at(0.5, 4.0),
            at(1.0, 5.0),
        ];
        let p = TransformPath::new(Scheme::TrsSlerp, &keys).unwrap();
        assert_eq!(p.jump_times().collect::<Vec<_>>(), vec![0.5]);
        assert_eq!(p.pieces().count(), 2);
        assert_eq!(p.world_from_object(0.25).w_axis.x, 0.5);
        assert_eq!(p.world_from_object(0.5).w_axis.x, 4.0);
        assert_eq!(p.world_from_object(0.75).w_axis.x, 4.5);
        assert_eq!(p.piece_at(0.25).sample(0.5).world_from_camera.w_axis.x, 1.0);
        assert_eq!(p.windows(0.0, 1.0), vec![(0.0, 0.5), (0.5, 1.0)]);
        assert_eq!(p.windows(0.5, 1.0), vec![(0.5, 1.0)]);
        assert_eq!(p.windows(0.0, 0.5), vec![(0.0, 0.5)]);
        assert_eq!(p.windows(0.7, 0.7), vec![(0.7, 0.7)]);
        assert!(p.try_as_camera_path().is_none() && !p.is_static());
        assert!(p.world_from_object(f64::NAN).is_finite());
        let still = TransformPath::new(Scheme::TrsSlerp, &[at(0.0, 2.0), at(0.0, 2.0)]).unwrap();
        assert!(still.is_static());
        let jump = TransformPath::new(Scheme::TrsSlerp, &[at(0.0, 2.0), at(0.0, 3.0)]).unwrap();
        assert!(!jump.is_static());
        assert_eq!(jump.world_from_object(-1.0).w_axis.x, 2.0);
        // A refusal after a jump names its key in the whole list.
        let bad = [at(0.0, 0.0), at(1.0, 1.0), at(1.0, 2.0), at(0.5, 3.0)];
        let e = TransformPath::new(Scheme::TrsSlerp, &bad).unwrap_err();
        assert!(matches!(e, PathError::Key { key: 3, .. }), "{e}");
    }
}
