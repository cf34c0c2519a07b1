//! Camera paths: keys at increasing times and a scheme that interpolates between them.

use std::sync::Arc;

use glam::{DMat3, DMat4, DVec3};

use crate::animated::AnimatedTransform;
use crate::cut::CutHold;

use crate::decompose::{check_linear, decompose, Trs};
use crate::error::PathError;
use crate::linalg::is_affine;
use crate::lookat::LookAt;
use crate::matrix_log::log;
use crate::scheme::Scheme;
use crate::scheme::{Alexa, AlexaLocal, Cubic, LookAtLerp, MatrixLerp, Screw, TrsSlerp};

/// A key's pose: LookAt form or a camera-to-world matrix.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Pose {
    /// eye, look, up.
    LookAt(LookAt),
    /// world_from_camera (affine: bottom row exactly (0, 0, 0, 1)).
    Matrix(DMat4),
}

/// One key of a camera path.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Key {
    /// Key time.
    pub time: f64,
    /// The pose at that time.
    pub pose: Pose,
    /// Vertical field of view, degrees, in (0, 180).
    pub fov_deg: f64,
}

impl Key {
    /// A LookAt key: the camera at `eye` looking at `look` with `up` roughly up
    /// ([`LookAt`]), vertical fov `fov_deg` degrees, at key time `time`. Nothing is
    /// checked here; [`CameraPath::new`] validates the key.
    pub fn look_at(time: f64, eye: DVec3, look: DVec3, up: DVec3, fov_deg: f64) -> Key {
        Key {
            time,
            pose: Pose::LookAt(LookAt { eye, look, up }),
            fov_deg,
        }
    }
}

/// The camera at one time: its camera-to-world matrix and vertical fov.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CameraSample {
    /// Camera-to-world matrix.
    pub world_from_camera: DMat4,
    /// Vertical field of view, degrees.
    pub fov_deg: f64,
}

/// world_from_camera without scale: each axis of the 3×3 part normalised (a camera has
/// no scale; glTF 2.0 §3.10 — a scaled node would skew the rays).
pub fn without_scale(m: DMat4) -> DMat4 {
    DMat4::from_cols(
        m.x_axis.truncate().normalize().extend(0.0),
        m.y_axis.truncate().normalize().extend(0.0),
        m.z_axis.truncate().normalize().extend(0.0),
        m.w_axis,
    )
}

/// The exact motion of a camera that no scheme reproduces from keys: a glTF camera
/// node's chain root → node ([`AnimatedTransform`]: `STEP`, `CUBICSPLINE`, animated
/// parents), evaluated at every t as [`without_scale`] of the product.
#[derive(Clone, Debug, PartialEq)]
pub struct CameraChain {
    /// The chain root → camera node.
    pub transform: AnimatedTransform,
    /// The camera as messages name it, e.g. `cameras[0] (node "Cam")`.
    pub name: String,
    /// Where a `STEP` sampler of the chain changes value, sorted: each time with the
    /// sampler that makes the jump (`animations[a].samplers[s]`).
    pub jumps: Vec<(f64, String)>,
}

impl CameraChain {
    /// world_from_camera at `t`: [`without_scale`] of the chain's product at t.
    pub fn world_from_camera(&self, t: f64) -> DMat4 {
        without_scale(self.transform.world_from_object(t))
    }
}

/// One segment's interpolator.
#[derive(Clone, Debug)]
enum Interp {
    MatrixLerp(MatrixLerp),
    LookAtLerp(LookAtLerp),
    TrsSlerp(TrsSlerp),
    Alexa(Alexa),
    AlexaLocal(AlexaLocal),
    Screw(Screw),
    Cubic(Cubic),
}

#[derive(Clone, Debug)]
struct Segment {
    interp: Interp,
    /// Both ends the same matrix and fov: the segment returns that key exactly.
    constant: bool,
}

impl Interp {
    fn eval(&self, s: f64) -> DMat4 {
        match self {
            Interp::MatrixLerp(x) => x.eval(s),
            Interp::LookAtLerp(x) => x.eval(s),
            Interp::TrsSlerp(x) => x.eval(s),
            Interp::Alexa(x) => x.eval(s),
            Interp::AlexaLocal(x) => x.eval(s),
            Interp::Screw(x) => x.eval(s),
            Interp::Cubic(x) => x.eval(s),
        }
    }
}

/// A validated camera path: evaluation is infallible and never NaN.
///
/// Within [tᵢ, tᵢ₊₁] the local parameter is s = (t − tᵢ)/(tᵢ₊₁ − tᵢ); before t₀ and
/// after the last key the path holds the end key; fov is lerped in s. At a key time the
/// path returns that key's matrix exactly (for `lookat-lerp`: the LookAt matrix of the
/// key's LookAt form, which for a matrix key drops scale and shear). A segment between
/// identical keys returns that key exactly for every s.
///
/// A path made by [`CameraPath::from_animated`] carries its exact motion
/// ([`CameraChain`]): [`CameraPath::sample`] evaluates the chain (held before the first
/// and after the last key), while its keys are the chain at the key times, so
/// everything keyed (segments, key matrices, tables, bounds) stays consistent.
#[derive(Clone, Debug)]
pub struct CameraPath {
    scheme: Scheme,
    keys: Vec<Key>,
    matrices: Vec<DMat4>,
    /// What the path returns at each key time.
    at_keys: Vec<DMat4>,
    lookats: Vec<LookAt>,
    /// decompose(key matrix) of each key, for the schemes built on it; else empty.
    trs: Vec<Trs>,
    segments: Vec<Segment>,
    /// The exact motion, for a path of [`CameraPath::from_animated`].
    chain: Option<Arc<CameraChain>>,
    /// A frame's hold of the exact motion around the cuts at its shutter's edges
    /// ([`crate::scene::CameraDesc::frame_path`]); boxed, as most paths have none.
    hold: Option<Box<CutHold>>,
}

/// Two paths are equal when their schemes, keys, exact motions and holds are.
impl PartialEq for CameraPath {
    fn eq(&self, other: &Self) -> bool {
        self.scheme == other.scheme
            && self.keys == other.keys
            && self.chain == other.chain
            && self.hold == other.hold
    }
}

fn key_matrix(k: &Key, scheme: Scheme) -> Result<DMat4, PathError> {
    if !k.time.is_finite() {
        return Err(PathError::NonFinite { what: "key time" });
    }
    if !k.fov_deg.is_finite() {
        return Err(PathError::NonFinite { what: "fov" });
    }
    if !(k.fov_deg > 0.0 && k.fov_deg < 180.0) {
        return Err(PathError::FovOutOfRange { fov_deg: k.fov_deg });
    }
    let m = match k.pose {
        Pose::LookAt(l) => l.world_from_camera()?,
        Pose::Matrix(m) => {
            if !m.is_finite() {
                return Err(PathError::NonFinite { what: "key matrix" });
            }
            if !is_affine(&m) {
                return Err(PathError::NotAffine {
                    row: m.row(3).to_array(),
                });
            }
            m
        }
    };
    check_linear(&DMat3::from_mat4(m), scheme.is_rotation_based())?;
    Ok(m)
}

/// s = (t − t₀)/(t₁ − t₀) clamped to [0, 1], for t₀ ≤ t ≤ t₁ finite. When the span
/// overflows (keys near ±f64::MAX) all three are halved first (exact: no subnormals at
/// that size), so s stays the true ratio and never NaN.
pub(crate) fn local_parameter(t: f64, t0: f64, t1: f64) -> f64 {
    let span = t1 - t0;
    let s = if span.is_finite() {
        (t - t0) / span
    } else {
        (0.5 * t - 0.5 * t0) / (0.5 * t1 - 0.5 * t0)
    };
    if s >= 0.0 {
        s.min(1.0)
    } else {
        0.0
    }
}

impl CameraPath {
    /// Validate keys and build the path (all validation happens here).
    ///
    /// One key is a static camera. Keys need strictly increasing finite times, finite
    /// values, fov in (0°, 180°), valid LookAts (eye ≠ look, up not ∥ view), affine
    /// nonsingular matrices, and whatever the scheme needs: rotation-based schemes
    /// refuse reflections; `alexa` a key without a principal real log (e.g. 180°);
    /// `alexa-local` a segment whose local logs fail; `lookat-lerp` a segment whose
    /// lerped LookAt degenerates inside it.
    ///
    /// # Errors
    /// [`PathError::NoKeys`]; otherwise [`PathError::Key`] naming the 0-based key, or
    /// [`PathError::Segment`] naming the segment, around the problem:
    /// [`PathError::NonFinite`], [`PathError::FovOutOfRange`],
    /// [`PathError::TimeNotIncreasing`] (out of order or two keys at one time),
    /// [`PathError::EyeEqualsLook`], [`PathError::UpParallelToView`],
    /// [`PathError::NotAffine`], [`PathError::Singular`], [`PathError::Reflection`],
    /// [`PathError::NoPrincipalLog`], [`PathError::NotConverged`], [`PathError::Residual`].
    pub fn new(scheme: Scheme, keys: Vec<Key>) -> Result<Self, PathError> {
        if keys.is_empty() {
            return Err(PathError::NoKeys);
        }
        let mut matrices = Vec::with_capacity(keys.len());
        for (i, k) in keys.iter().enumerate() {
            matrices.push(key_matrix(k, scheme).map_err(|e| e.at_key(i))?);
            if i > 0 && !(k.time > keys[i - 1].time) {
                return Err(PathError::TimeNotIncreasing {
                    previous: keys[i - 1].time,
                    time: k.time,
                }
                .at_key(i));
            }
        }
        let look_distance = LookAt::look_distance_for(
            keys.iter()
                .zip(&matrices)
                .filter(|(k, _)| matches!(k.pose, Pose::Matrix(_)))
                .map(|(_, m)| m.w_axis.truncate()),
        );
        let lookats: Vec<LookAt> = keys
            .iter()
            .zip(&matrices)
            .map(|(k, m)| match k.pose {
                Pose::LookAt(l) => l,
                Pose::Matrix(_) => LookAt::from_world_from_camera_at(m, look_distance),
            })
            .collect();
        let mut at_keys = matrices.clone();
        if scheme == Scheme::LookAtLerp {
            for (i, l) in lookats.iter().enumerate() {
                at_keys[i] = l.world_from_camera().map_err(|e| e.at_key(i))?;
            }
        }
        let trs: Vec<Trs> = if matches!(
            scheme,
            Scheme::TrsSlerp | Scheme::AlexaLocal | Scheme::Screw | Scheme::Cubic
        ) {
            matrices
                .iter()
                .enumerate()
                .map(|(i, m)| decompose(m).map_err(|e| e.at_key(i)))
                .collect::<Result<_, _>>()?
        } else {
            Vec::new()
        };
        let logs: Vec<DMat4> = if scheme == Scheme::Alexa {
            matrices
                .iter()
                .enumerate()
                .map(|(i, m)| log(m).map_err(|e| e.at_key(i)))
                .collect::<Result<_, _>>()?
        } else {
            Vec::new()
        };
        let cubic = if scheme == Scheme::Cubic {
            let times: Vec<f64> = keys.iter().map(|k| k.time).collect();
            Cubic::segments(&times, &trs)?
        } else {
            Vec::new()
        };
        let mut segments = Vec::with_capacity(keys.len().saturating_sub(1));
        for i in 0..keys.len().saturating_sub(1) {
            let (a, b) = (&matrices[i], &matrices[i + 1]);
            let constant = at_keys[i] == at_keys[i + 1] && keys[i].fov_deg == keys[i + 1].fov_deg;
            let interp = match scheme {
                Scheme::MatrixLerp => Interp::MatrixLerp(MatrixLerp::new(a, b)),
                Scheme::LookAtLerp => Interp::LookAtLerp(
                    LookAtLerp::new(&lookats[i], &lookats[i + 1]).map_err(|e| e.at_segment(i))?,
                ),
                Scheme::TrsSlerp => Interp::TrsSlerp(TrsSlerp::from_trs(trs[i], trs[i + 1])),
                Scheme::Alexa => Interp::Alexa(Alexa::from_logs(logs[i], logs[i + 1])),
                Scheme::AlexaLocal => {
                    let t = TrsSlerp::from_trs(trs[i], trs[i + 1]);
                    Interp::AlexaLocal(
                        AlexaLocal::from_trs_slerp(&t, a, b).map_err(|e| e.at_segment(i))?,
                    )
                }
                Scheme::Screw => Interp::Screw(Screw::from_trs(&trs[i], &trs[i + 1])),
                Scheme::Cubic => Interp::Cubic(cubic[i]),
            };
            let seg = Segment { interp, constant };
            // Belt and braces: a segment must evaluate finite.
            for s in [0.25, 0.5, 0.75] {
                if !seg.interp.eval(s).is_finite() {
                    return Err(PathError::NonFinite {
                        what: "interpolated matrix",
                    }
                    .at_segment(i));
                }
            }
            segments.push(seg);
        }
        Ok(Self {
            scheme,
            keys,
            matrices,
            at_keys,
            lookats,
            trs,
            segments,
            chain: None,
            hold: None,
        })
    }

    /// The path of a camera that moves by `chain`: keyed `trs-slerp` through `keys` (the
    /// chain's key times, each with the chain's matrix [`CameraChain::world_from_camera`]
    /// and the camera's fov), sampled through the chain itself.
    ///
    /// # Errors
    /// [`CameraPath::new`]'s for the keys; [`PathError::Key`] around
    /// [`PathError::Invalid`] for a key that is not the chain's matrix at its time.
    pub fn from_animated(keys: Vec<Key>, chain: CameraChain) -> Result<Self, PathError> {
        for (i, k) in keys.iter().enumerate() {
            if k.pose != Pose::Matrix(chain.world_from_camera(k.time)) {
                return Err(PathError::Invalid(format!(
                    "the key at t = {} is not the chain's matrix at that time",
                    k.time
                ))
                .at_key(i));
            }
        }
        let mut path = Self::new(Scheme::TrsSlerp, keys)?;
        path.chain = Some(Arc::new(chain));
        Ok(path)
    }

    /// The same keys under `scheme`: a path of [`CameraPath::from_animated`] keeps its
    /// exact motion under `trs-slerp` (its nominal scheme); any other scheme interpolates
    /// the keys alone ([`CameraPath::new`]).
    ///
    /// # Errors
    /// [`CameraPath::new`]'s for the keys under `scheme`.
    pub fn with_scheme(&self, scheme: Scheme) -> Result<Self, PathError> {
        match &self.chain {
            Some(_) if scheme == Scheme::TrsSlerp => Ok(self.clone()),
            _ => Self::new(scheme, self.keys.clone()),
        }
    }

    /// The exact motion, for a path of [`CameraPath::from_animated`].
    pub fn chain(&self) -> Option<&CameraChain> {
        self.chain.as_deref()
    }

    /// The same path with the exact motion held by `hold` (a frame's view of its cuts).
    pub(crate) fn held(&self, hold: CutHold) -> Self {
        Self {
            hold: Some(Box::new(hold)),
            ..self.clone()
        }
    }

    /// True when the exact motion, as held, is constant over [a, b]; `None` for a path
    /// without one.
    pub(crate) fn exact_static_within(&self, a: f64, b: f64) -> Option<bool> {
        let transform = &self.chain.as_ref()?.transform;
        Some(match &self.hold {
            Some(h) => h.is_static_within(transform, a, b),
            None => transform.is_static_within(a, b),
        })
    }

    /// The first jump of the exact motion in (open, close], where the shutter
    /// [open, close] would see two poses.
    pub fn jump_in(&self, open: f64, close: f64) -> Option<&(f64, String)> {
        self.chain()?
            .jumps
            .iter()
            .find(|(t, _)| *t > open && *t <= close)
    }

    /// The scheme.
    pub fn scheme(&self) -> Scheme {
        self.scheme
    }

    /// The keys, as given.
    pub fn keys(&self) -> &[Key] {
        &self.keys
    }

    /// world_from_camera of each key as given (a LookAt key's LookAt matrix, a matrix
    /// key's matrix).
    pub fn key_matrices(&self) -> &[DMat4] {
        &self.matrices
    }

    /// The LookAt form each key is lerped in by `lookat-lerp`: LookAt keys as given
    /// (their look distance matters to the lerp), matrix keys by
    /// [`LookAt::from_world_from_camera_at`] with one look distance for the path,
    /// [`LookAt::look_distance_for`] their eyes (1 within unit distance of the
    /// origin). A renderer that mirrors exact `lookat-lerp`
    /// must lerp these, not the LookAt forms of [`CameraPath::key_matrices`].
    pub fn key_lookats(&self) -> &[LookAt] {
        &self.lookats
    }

    /// The polar decomposition T·R·S of each key's matrix ([`decompose`] of
    /// [`CameraPath::key_matrices`], bit for bit), as the path computed it: `Some` for
    /// the schemes built on it (`trs-slerp`, `alexa-local`, `screw`, `cubic`), `None` for the
    /// others. A renderer that mirrors `trs-slerp` can take these instead of
    /// decomposing the keys again.
    pub fn key_trs(&self) -> Option<&[Trs]> {
        (!self.trs.is_empty()).then_some(self.trs.as_slice())
    }

    /// Time of the first key.
    pub fn start_time(&self) -> f64 {
        self.keys[0].time
    }

    /// Time of the last key.
    pub fn end_time(&self) -> f64 {
        self.keys[self.keys.len() - 1].time
    }

    /// Index of the segment holding `t` and the local parameter s ∈ [0, 1].
    ///
    /// Before the first key (and for a NaN t) (0, 0); after the last key (n − 2, 1);
    /// a single key gives (0, 0). At an inner key time tᵢ the later segment: (i, 0).
    pub fn segment(&self, t: f64) -> (usize, f64) {
        let n = self.keys.len();
        if n == 1 || t.is_nan() || t <= self.keys[0].time {
            return (0, 0.0);
        }
        if t >= self.keys[n - 1].time {
            return (n - 2, 1.0);
        }
        let i = self.keys.partition_point(|k| k.time <= t) - 1;
        let (t0, t1) = (self.keys[i].time, self.keys[i + 1].time);
        (i, local_parameter(t, t0, t1))
    }

    /// The camera at time `t`: the scheme's matrix (the chain's, held outside the keys,
    /// for a path of [`CameraPath::from_animated`], and held around a frame's cuts by
    /// [`crate::scene::CameraDesc::frame_path`]) and fov lerped in s.
    pub fn sample(&self, t: f64) -> CameraSample {
        let Some(c) = &self.chain else {
            return self.keyed_sample(t);
        };
        if let Some((time, m)) = self.hold.as_ref().and_then(|h| h.at(t)) {
            return CameraSample {
                world_from_camera: m,
                fov_deg: self.keyed_sample(time).fov_deg,
            };
        }
        let held = if t.is_nan() {
            self.start_time()
        } else {
            t.clamp(self.start_time(), self.end_time())
        };
        CameraSample {
            world_from_camera: c.world_from_camera(held),
            fov_deg: self.keyed_sample(t).fov_deg,
        }
    }

    /// The scheme's sample at `t` through the keys.
    fn keyed_sample(&self, t: f64) -> CameraSample {
        let (i, s) = self.segment(t);
        if self.keys.len() == 1 || s == 0.0 {
            return CameraSample {
                world_from_camera: self.at_keys[i],
                fov_deg: self.keys[i].fov_deg,
            };
        }
        if s == 1.0 {
            return CameraSample {
                world_from_camera: self.at_keys[i + 1],
                fov_deg: self.keys[i + 1].fov_deg,
            };
        }
        let seg = &self.segments[i];
        let m = if seg.constant {
            self.at_keys[i]
        } else {
            seg.interp.eval(s)
        };
        CameraSample {
            world_from_camera: m,
            fov_deg: self.keys[i].fov_deg * (1.0 - s) + self.keys[i + 1].fov_deg * s,
        }
    }

    /// camera-to-world at `t`.
    pub fn world_from_camera(&self, t: f64) -> DMat4 {
        self.sample(t).world_from_camera
    }

    /// True when every key gives the same matrix and fov and the exact motion, if any,
    /// does not move (the path is constant).
    pub fn is_static(&self) -> bool {
        self.at_keys.windows(2).all(|w| w[0] == w[1])
            && self.keys.windows(2).all(|w| w[0].fov_deg == w[1].fov_deg)
            && self.chain.as_ref().is_none_or(|c| {
                c.transform
                    .is_static_within(f64::NEG_INFINITY, f64::INFINITY)
            })
    }

    /// Key times strictly inside (a, b).
    pub fn key_times_in(&self, a: f64, b: f64) -> impl Iterator<Item = f64> + '_ {
        self.keys
            .iter()
            .map(|k| k.time)
            .filter(move |&t| t > a && t < b)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use glam::DVec3;

    /// Issue 9, item 3: keys at ±1e308 (span 2e308 overflows) and at ±f64::MAX: the
    /// local parameter is (t − t₀)/(t₁ − t₀) (closed form, in halves), never NaN, and
    /// a matrix-lerp between translations 0 and 8 is at 8·s.
    #[test]
    fn key_times_near_the_f64_limits() {
        for (t0, t1) in [(-1e308, 1e308), (-f64::MAX, f64::MAX), (1e308, f64::MAX)] {
            let key = |time: f64, x: f64| Key {
                time,
                pose: Pose::Matrix(DMat4::from_translation(DVec3::new(x, 0.0, 0.0))),
                fov_deg: 40.0,
            };
            let path =
                CameraPath::new(Scheme::MatrixLerp, vec![key(t0, 0.0), key(t1, 8.0)]).unwrap();
            for w in [0.0, 0.125, 0.25, 0.5, 0.75, 1.0] {
                let t = t0 * (1.0 - w) + t1 * w;
                let (_, s) = path.segment(t);
                assert!((s - w).abs() <= 1e-15, "[{t0:e}, {t1:e}] w={w}: s={s}");
                let m = path.world_from_camera(t);
                assert!(m.is_finite(), "{m:?}");
                assert!((m.w_axis.x - 8.0 * w).abs() <= 1e-14, "w={w}: {m:?}");
                let table = crate::CameraTable::uniform(&path, t0, t1, 5);
                assert!((table.fraction(t) - w).abs() <= 1e-15, "table w={w}");
            }
        }
    }

    /// Issue 9, item 5: keys with a uniform scale of 1e±103 (|det| 1e±309 over- or
    /// underflows) are valid under every scheme that keeps scale, and the path samples
    /// finitely with the scale kept: at the keys the 3×3 part is k·R (by hand).
    #[test]
    fn uniform_scales_near_the_f64_limits() {
        for k in [1e103, 1e-103, 1e150, 1e-150] {
            let key = |time: f64, angle: f64, x: f64| Key {
                time,
                pose: Pose::Matrix(DMat4::from_mat3_translation(
                    DMat3::from_rotation_y(angle) * k,
                    DVec3::new(x, 1.0, 2.0),
                )),
                fov_deg: 40.0,
            };
            for scheme in Scheme::ALL {
                let path = CameraPath::new(scheme, vec![key(0.0, 0.3, 0.0), key(1.0, 0.9, 4.0)])
                    .unwrap_or_else(|e| panic!("scale {k:e}, {scheme}: {e}"));
                for i in 0..=16 {
                    let m = path.world_from_camera(i as f64 / 16.0);
                    assert!(m.is_finite(), "scale {k:e}, {scheme}: {m:?}");
                }
                if scheme != Scheme::LookAtLerp {
                    let m = DMat3::from_mat4(path.world_from_camera(1.0)) * (1.0 / k);
                    let want = DMat3::from_rotation_y(0.9);
                    assert!(crate::linalg::frobenius3(&(m - want)) < 1e-12, "{scheme}");
                }
            }
        }
    }

    /// Issue 9, item 6: matrix keys 1e7 to 1e12 from the origin under `lookat-lerp`
    /// keep their orientation (at the keys: the key's rotation; between them: the
    /// LookAt of the lerped view −((1−s)·z₀ + s·z₁) and up (1−s)·y₀ + s·y₁, by hand) to
    /// ~1e-15, however far.
    #[test]
    fn far_matrix_keys_under_lookat_lerp() {
        let (r0, r1) = (DMat3::from_rotation_y(0.4), DMat3::from_rotation_x(-0.3));
        for far in [1e7, 1e9, 1e10, 1e12] {
            let t = DVec3::new(1.0, -0.5, 0.3) * far;
            let key = |time: f64, r: DMat3, dt: DVec3| Key {
                time,
                pose: Pose::Matrix(DMat4::from_mat3_translation(r, t + dt)),
                fov_deg: 40.0,
            };
            let path = CameraPath::new(
                Scheme::LookAtLerp,
                vec![
                    key(0.0, r0, DVec3::ZERO),
                    key(1.0, r1, DVec3::new(2.0, 0.0, 1.0)),
                ],
            )
            .unwrap_or_else(|e| panic!("{far:e}: {e}"));
            for (time, r) in [(0.0, r0), (1.0, r1)] {
                let got = DMat3::from_mat4(path.world_from_camera(time));
                assert!(crate::linalg::frobenius3(&(got - r)) <= 2e-15, "{far:e}");
            }
            for s in [0.25, 0.5, 0.75] {
                let d = -(r0.z_axis * (1.0 - s) + r1.z_axis * s).normalize();
                let up = r0.y_axis * (1.0 - s) + r1.y_axis * s;
                let right = d.cross(up).normalize();
                let want = DMat3::from_cols(right, right.cross(d), -d);
                let got = DMat3::from_mat4(path.world_from_camera(s));
                let err = crate::linalg::frobenius3(&(got - want));
                assert!(err <= 4e-15, "{far:e} s={s}: {err:e}");
            }
        }
    }

    #[test]
    fn key_trs_is_decompose_of_the_key_matrices() {
        let keys = vec![
            Key::look_at(0.0, DVec3::new(1.0, 1.0, 8.0), DVec3::ZERO, DVec3::Y, 40.0),
            Key {
                time: 1.0,
                pose: Pose::Matrix(DMat4::from_scale_rotation_translation(
                    DVec3::new(1.0, 1.5, 0.5),
                    glam::DQuat::from_rotation_y(0.7),
                    DVec3::new(-2.0, 0.5, 6.0),
                )),
                fov_deg: 35.0,
            },
        ];
        for scheme in Scheme::ALL {
            let path = CameraPath::new(scheme, keys.clone()).unwrap();
            let built_on_trs = matches!(
                scheme,
                Scheme::TrsSlerp | Scheme::AlexaLocal | Scheme::Screw | Scheme::Cubic
            );
            match path.key_trs() {
                Some(trs) => {
                    assert!(built_on_trs, "{scheme}");
                    let want: Vec<Trs> = path
                        .key_matrices()
                        .iter()
                        .map(|m| decompose(m).unwrap())
                        .collect();
                    assert_eq!(trs, want.as_slice(), "{scheme}");
                }
                None => assert!(!built_on_trs, "{scheme}"),
            }
        }
    }
}
