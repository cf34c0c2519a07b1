//! An animated hierarchy: a node's world transform as the exact product of its levels'
//! local transforms at t (pbrt-v4's `AnimatedTransform`, generalised to a chain).
//!
//! A level is a fixed matrix or a node's translation, rotation and scale channels, each
//! a constant or a glTF 2.0 sampler (§3.11, Appendix C): `STEP` holds each key's value
//! until the next key ([`Channel::Step`]), `LINEAR` lerps translation and scale and
//! slerps rotation on the shorter arc ([`Channel::Linear`]), `CUBICSPLINE` is the
//! Hermite curve through the file's tangents ([`Channel::Cubic`], a [`HermiteTrack`];
//! rotation per component, then normalised). The world transform of the chain's last
//! node is L₀(t)·L₁(t)···Lₙ(t), root first, each level's matrix T(t)·R(t)·S(t): no
//! scheme is keyed through it, so it is exact at every t.
//!
//! A `STEP` channel makes the product jump at its key times ([`AnimatedTransform::jump_times`]);
//! [`crate::TransformPath::from_chain`] cuts the chain there into continuous pieces, each
//! with its `STEP` channels frozen ([`AnimatedTransform::frozen_at`]), and keeps a piece
//! whose only moving level is the last, `LINEAR` under a similarity, as an exact
//! `trs-slerp` keyed path ([`AnimatedTransform::trs_slerp_keys`]).

use std::ops::{Add, Mul};

use glam::{DMat4, DQuat, DVec3};

use crate::error::PathError;
use crate::path::CameraSample;
use crate::sampled::TimeSampled;
use crate::scheme::cubic::HermiteTrack;
use crate::slerp::slerp;

/// T·R·S as one matrix: [R(q)·diag(s), t; 0 1] (glTF 2.0 §3.5.3).
pub fn trs_matrix(translation: DVec3, rotation: DQuat, scale: DVec3) -> DMat4 {
    DMat4::from_scale_rotation_translation(scale, rotation, translation)
}

/// Whether the 3×3 part of `m` is a similarity: orthogonal columns of one length, within
/// a relative 1e-6 (f32 data rounded to f64).
pub fn is_similarity(m: &DMat4) -> bool {
    let c = [
        m.x_axis.truncate(),
        m.y_axis.truncate(),
        m.z_axis.truncate(),
    ];
    let l = c.map(|v| v.length());
    let tol = 1e-6 * l[0];
    (l[1] - l[0]).abs() <= tol
        && (l[2] - l[0]).abs() <= tol
        && c[0].dot(c[1]).abs() <= tol * l[0]
        && c[1].dot(c[2]).abs() <= tol * l[0]
        && c[0].dot(c[2]).abs() <= tol * l[0]
}

/// A value a channel animates: how `LINEAR` mixes two keys and how `CUBICSPLINE`'s
/// Hermite sum becomes a value.
pub trait ChannelValue: Copy + PartialEq + Add<Output = Self> + Mul<f64, Output = Self> {
    /// The zero tangent.
    const ZERO: Self;
    /// `LINEAR` between a (s = 0) and b (s = 1).
    fn mix(a: Self, b: Self, s: f64) -> Self;
    /// `CUBICSPLINE` at t.
    fn cubic(track: &HermiteTrack<Self>, t: f64) -> Self;
}

impl ChannelValue for DVec3 {
    const ZERO: Self = DVec3::ZERO;
    /// lerp a·(1 − s) + b·s.
    fn mix(a: Self, b: Self, s: f64) -> Self {
        a * (1.0 - s) + b * s
    }
    fn cubic(track: &HermiteTrack<Self>, t: f64) -> Self {
        track.sample(t)
    }
}

impl ChannelValue for DQuat {
    const ZERO: Self = DQuat::from_xyzw(0.0, 0.0, 0.0, 0.0);
    /// [`slerp`] on the shorter arc.
    fn mix(a: Self, b: Self, s: f64) -> Self {
        slerp(a, b, s)
    }
    /// The Hermite sum per component, normalised (glTF 2.0 Appendix C); where the sum
    /// passes through 0 (tangents that cancel the values, which no exporter writes) the
    /// nearest earlier key's rotation, so evaluation never gives a NaN.
    fn cubic(track: &HermiteTrack<Self>, t: f64) -> Self {
        let q = track.sample(t);
        let l = q.length();
        if l.is_finite() && l > 0.0 {
            return q / l;
        }
        let k = track.keys();
        let i = k.partition_point(|x| x.time <= t).saturating_sub(1);
        k[i].value
    }
}

/// Key times and one value a key: a `STEP` or `LINEAR` sampler's data.
#[derive(Clone, Debug, PartialEq)]
pub struct Track<V> {
    times: Vec<f64>,
    values: Vec<V>,
}

impl<V: Copy> Track<V> {
    /// Check and hold the keys: at least one, finite strictly increasing times, one value
    /// a time.
    ///
    /// # Errors
    /// [`PathError::NoKeys`]; [`PathError::Invalid`] for a count mismatch;
    /// [`PathError::Key`] around [`PathError::NonFinite`] or
    /// [`PathError::TimeNotIncreasing`].
    pub fn new(times: Vec<f64>, values: Vec<V>) -> Result<Self, PathError> {
        if times.is_empty() {
            return Err(PathError::NoKeys);
        }
        if times.len() != values.len() {
            return Err(PathError::Invalid(format!(
                "{} values for {} key times",
                values.len(),
                times.len()
            )));
        }
        for (i, &t) in times.iter().enumerate() {
            if !t.is_finite() {
                return Err(PathError::NonFinite { what: "key time" }.at_key(i));
            }
            if i > 0 && !(t > times[i - 1]) {
                return Err(PathError::TimeNotIncreasing {
                    previous: times[i - 1],
                    time: t,
                }
                .at_key(i));
            }
        }
        Ok(Self { times, values })
    }

    /// The key times.
    pub fn times(&self) -> &[f64] {
        &self.times
    }

    /// The values, one a key.
    pub fn values(&self) -> &[V] {
        &self.values
    }

    /// The index of the last key at or before t (0 before the first key or for a NaN t).
    fn key_at(&self, t: f64) -> usize {
        self.times.partition_point(|&k| k <= t).saturating_sub(1)
    }
}

/// One animated property of a node.
#[derive(Clone, Debug, PartialEq)]
pub enum Channel<V> {
    /// Not animated: the node's own value.
    Constant(V),
    /// `STEP`: key k's value on [tₖ, tₖ₊₁), the first value before t₀, the last after.
    Step(Track<V>),
    /// `LINEAR`: [`ChannelValue::mix`] between neighbouring keys, end values held.
    Linear(Track<V>),
    /// `CUBICSPLINE`: [`ChannelValue::cubic`], end values held.
    Cubic(HermiteTrack<V>),
}

impl<V: ChannelValue> Channel<V> {
    /// The value at `t` (right-continuous at a `STEP` key: the later value holds).
    pub fn sample(&self, t: f64) -> V {
        match self {
            Channel::Constant(v) => *v,
            Channel::Step(k) => k.values[k.key_at(t)],
            Channel::Linear(k) => {
                let n = k.times.len();
                if !(t > k.times[0]) {
                    return k.values[0];
                }
                if t >= k.times[n - 1] {
                    return k.values[n - 1];
                }
                let i = k.key_at(t);
                if k.times[i] == t {
                    return k.values[i];
                }
                let s = (t - k.times[i]) / (k.times[i + 1] - k.times[i]);
                V::mix(k.values[i], k.values[i + 1], s)
            }
            Channel::Cubic(h) => V::cubic(h, t),
        }
    }

    /// The key times (none for a constant).
    pub fn key_times(&self) -> Vec<f64> {
        match self {
            Channel::Constant(_) => Vec::new(),
            Channel::Step(k) | Channel::Linear(k) => k.times.clone(),
            Channel::Cubic(h) => h.keys().iter().map(|k| k.time).collect(),
        }
    }

    /// The times where a `STEP` channel's value changes (none for the others).
    pub fn jump_times(&self) -> Vec<f64> {
        match self {
            Channel::Step(k) => (1..k.times.len())
                .filter(|&i| k.values[i] != k.values[i - 1])
                .map(|i| k.times[i])
                .collect(),
            _ => Vec::new(),
        }
    }

    /// The channel with a `STEP` replaced by its value at `t` (the others as they are).
    pub fn frozen_at(&self, t: f64) -> Self {
        match self {
            Channel::Step(_) => Channel::Constant(self.sample(t)),
            other => other.clone(),
        }
    }

    /// True when the channel is constant over [a, b]: a constant, or every key that
    /// shapes [a, b] with the same value (and, for `CUBICSPLINE`, zero tangents).
    pub fn is_constant_within(&self, a: f64, b: f64) -> bool {
        let range = |times: &[f64]| {
            let i0 = times.partition_point(|&k| k <= a).saturating_sub(1);
            let i1 = times.partition_point(|&k| k < b).min(times.len() - 1);
            i0..=i1.max(i0)
        };
        match self {
            Channel::Constant(_) => true,
            Channel::Step(k) => {
                let (i0, i1) = (k.key_at(a), k.key_at(b));
                k.values[i0..=i1.max(i0)].iter().all(|&v| v == k.values[i0])
            }
            Channel::Linear(k) => {
                let r = range(&k.times);
                let v0 = k.values[*r.start()];
                k.values[r].iter().all(|&v| v == v0)
            }
            Channel::Cubic(h) => {
                let times: Vec<f64> = h.keys().iter().map(|k| k.time).collect();
                let keys = &h.keys()[range(&times)];
                keys.iter().all(|k| {
                    k.value == keys[0].value && k.in_tangent == V::ZERO && k.out_tangent == V::ZERO
                })
            }
        }
    }

    /// True when the channel moves at all: anything but a constant or a one-value track.
    fn moves(&self) -> bool {
        !self.is_constant_within(f64::NEG_INFINITY, f64::INFINITY)
    }
}

/// A node's translation, rotation and scale channels: M(t) = T(t)·R(t)·S(t).
#[derive(Clone, Debug, PartialEq)]
pub struct TrsChannels {
    /// Translation.
    pub translation: Channel<DVec3>,
    /// Rotation (unit quaternions).
    pub rotation: Channel<DQuat>,
    /// Scale.
    pub scale: Channel<DVec3>,
}

impl TrsChannels {
    /// The local matrix at t.
    pub fn local_at(&self, t: f64) -> DMat4 {
        trs_matrix(
            self.translation.sample(t),
            self.rotation.sample(t),
            self.scale.sample(t),
        )
    }

    fn key_times(&self) -> Vec<f64> {
        let mut t = self.translation.key_times();
        t.extend(self.rotation.key_times());
        t.extend(self.scale.key_times());
        sorted_unique(t)
    }

    fn jump_times(&self) -> Vec<f64> {
        let mut t = self.translation.jump_times();
        t.extend(self.rotation.jump_times());
        t.extend(self.scale.jump_times());
        t
    }

    fn frozen_at(&self, t: f64) -> Self {
        Self {
            translation: self.translation.frozen_at(t),
            rotation: self.rotation.frozen_at(t),
            scale: self.scale.frozen_at(t),
        }
    }

    fn is_constant_within(&self, a: f64, b: f64) -> bool {
        self.translation.is_constant_within(a, b)
            && self.rotation.is_constant_within(a, b)
            && self.scale.is_constant_within(a, b)
    }

    fn moves(&self) -> bool {
        self.translation.moves() || self.rotation.moves() || self.scale.moves()
    }

    /// Only `LINEAR` and constant channels: what `trs-slerp` reproduces exactly.
    fn is_linear(&self) -> bool {
        !matches!(self.translation, Channel::Step(_) | Channel::Cubic(_))
            && !matches!(self.rotation, Channel::Step(_) | Channel::Cubic(_))
            && !matches!(self.scale, Channel::Step(_) | Channel::Cubic(_))
    }
}

/// One level of a chain: a fixed local matrix or an animated node.
#[derive(Clone, Debug, PartialEq)]
pub enum Level {
    /// A node that does not move: its local matrix.
    Static(DMat4),
    /// An animated node.
    Animated(TrsChannels),
}

impl Level {
    /// The local matrix at t.
    pub fn local_at(&self, t: f64) -> DMat4 {
        match self {
            Level::Static(m) => *m,
            Level::Animated(c) => c.local_at(t),
        }
    }
}

/// Sorted, each value once.
fn sorted_unique(mut t: Vec<f64>) -> Vec<f64> {
    t.sort_by(f64::total_cmp);
    t.dedup();
    t
}

/// A chain of levels, root first: world_from_object(t) = L₀(t)·L₁(t)···Lₙ(t).
#[derive(Clone, Debug, PartialEq)]
pub struct AnimatedTransform {
    levels: Vec<Level>,
}

impl AnimatedTransform {
    /// The chain of `levels`, root first (empty: the identity).
    pub fn new(levels: Vec<Level>) -> Self {
        Self { levels }
    }

    /// The levels, root first.
    pub fn levels(&self) -> &[Level] {
        &self.levels
    }

    /// world_from_object at t: the product root → node, left to right, of each level's
    /// local matrix at t (the same order of products as a static hierarchy's
    /// parent_world · local).
    pub fn world_from_object(&self, t: f64) -> DMat4 {
        self.levels
            .iter()
            .fold(DMat4::IDENTITY, |acc, l| acc * l.local_at(t))
    }

    /// Every key time of every level, sorted, each once: where the product may kink.
    pub fn key_times(&self) -> Vec<f64> {
        sorted_unique(
            self.levels
                .iter()
                .flat_map(|l| match l {
                    Level::Static(_) => Vec::new(),
                    Level::Animated(c) => c.key_times(),
                })
                .collect(),
        )
    }

    /// The times where a `STEP` channel of some level changes value, sorted, each once:
    /// where the product jumps.
    pub fn jump_times(&self) -> Vec<f64> {
        sorted_unique(
            self.levels
                .iter()
                .flat_map(|l| match l {
                    Level::Static(_) => Vec::new(),
                    Level::Animated(c) => c.jump_times(),
                })
                .collect(),
        )
    }

    /// The chain with every `STEP` channel frozen at its value at `t`: on the piece
    /// between two jump times that contains t it equals the chain, and it is continuous.
    pub fn frozen_at(&self, t: f64) -> Self {
        Self {
            levels: self
                .levels
                .iter()
                .map(|l| match l {
                    Level::Static(m) => Level::Static(*m),
                    Level::Animated(c) => Level::Animated(c.frozen_at(t)),
                })
                .collect(),
        }
    }

    /// True when no level moves over [a, b].
    pub fn is_static_within(&self, a: f64, b: f64) -> bool {
        self.levels.iter().all(|l| match l {
            Level::Static(_) => true,
            Level::Animated(c) => c.is_constant_within(a, b),
        })
    }

    /// The keys of an exact `trs-slerp` path equal to the chain on [start, end], when
    /// there is one: the last level is the only one that moves, its channels are
    /// `LINEAR` or constant, and the product of the levels above it is a similarity
    /// (P·T·R·S has translation P(T), rotation R_P·R and stretch c·S, and lerp and slerp
    /// restricted to a sub-interval are the same curves, so trs-slerp through the last
    /// level's key times in [start, end] and the finite ends is the chain). `None`
    /// otherwise.
    pub fn trs_slerp_keys(&self, start: f64, end: f64) -> Option<Vec<(f64, DMat4)>> {
        let (last, above) = self.levels.split_last()?;
        let Level::Animated(node) = last else {
            return None;
        };
        let moving_above = above.iter().any(|l| match l {
            Level::Static(_) => false,
            Level::Animated(c) => c.moves(),
        });
        if moving_above || !node.is_linear() {
            return None;
        }
        let parent = above
            .iter()
            .fold(DMat4::IDENTITY, |acc, l| acc * l.local_at(start));
        if !is_similarity(&parent) {
            return None;
        }
        let mut times: Vec<f64> = node
            .key_times()
            .into_iter()
            .filter(|&t| t > start && t < end)
            .collect();
        times.extend([start, end].into_iter().filter(|t| t.is_finite()));
        let mut times = sorted_unique(times);
        if times.is_empty() {
            times.push(0.0);
        }
        Some(
            times
                .iter()
                .map(|&t| (t, parent * node.local_at(t)))
                .collect(),
        )
    }
}

impl TimeSampled for AnimatedTransform {
    fn sample(&self, t: f64) -> CameraSample {
        CameraSample {
            world_from_camera: self.world_from_object(t),
            fov_deg: crate::TransformPath::FOV_DEG,
        }
    }

    fn key_times_in(&self, a: f64, b: f64) -> Vec<f64> {
        self.key_times()
            .into_iter()
            .filter(|&t| t > a && t < b)
            .collect()
    }

    fn is_static_within(&self, a: f64, b: f64) -> bool {
        AnimatedTransform::is_static_within(self, a, b)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn track(times: &[f64], xs: &[f64]) -> Track<DVec3> {
        Track::new(
            times.to_vec(),
            xs.iter().map(|&x| DVec3::new(x, 0.0, 0.0)).collect(),
        )
        .unwrap()
    }

    /// STEP is right-continuous and holds the ends; a key repeating its value is no jump.
    #[test]
    fn step_holds_each_value_until_the_next_key() {
        let c = Channel::Step(track(&[0.0, 1.0, 2.0, 3.0], &[4.0, 5.0, 5.0, 7.0]));
        for (t, x) in [
            (-1.0, 4.0),
            (0.0, 4.0),
            (0.99, 4.0),
            (1.0, 5.0),
            (2.5, 5.0),
            (3.0, 7.0),
            (9.0, 7.0),
            (f64::NAN, 4.0),
        ] {
            assert_eq!(c.sample(t).x, x, "t = {t}");
        }
        assert_eq!(c.jump_times(), vec![1.0, 3.0]);
        assert_eq!(
            c.frozen_at(1.5),
            Channel::Constant(DVec3::new(5.0, 0.0, 0.0))
        );
        assert!(c.is_constant_within(1.0, 2.9) && c.is_constant_within(1.2, 2.8));
        assert!(!c.is_constant_within(1.0, 3.0));
        assert!(!c.is_constant_within(0.5, 1.5));
    }

    /// LINEAR is constant on [a, b] exactly when the keys shaping it agree.
    #[test]
    fn linear_constancy_reads_the_keys_that_shape_the_interval() {
        let c = Channel::Linear(track(&[0.0, 1.0, 2.0], &[1.0, 1.0, 3.0]));
        assert_eq!(c.sample(1.5).x, 2.0);
        assert!(c.is_constant_within(-5.0, 1.0) && c.is_constant_within(0.2, 0.8));
        assert!(!c.is_constant_within(0.5, 1.5));
        assert!(c.is_constant_within(2.0, 4.0) && c.is_constant_within(3.0, 4.0));
        assert!(c.moves());
        assert!(!Channel::Linear(track(&[0.0, 1.0], &[2.0, 2.0])).moves());
    }

    /// Tracks refuse what glTF forbids: counts that differ, times that do not increase.
    #[test]
    fn tracks_are_checked() {
        let v = vec![DVec3::ZERO; 2];
        assert!(Track::new(vec![0.0], v.clone()).is_err());
        assert!(Track::new(vec![1.0, 1.0], v.clone()).is_err());
        assert!(Track::new(vec![0.0, f64::NAN], v).is_err());
        assert_eq!(Track::<DVec3>::new(vec![], vec![]), Err(PathError::NoKeys));
    }

    /// A Hermite rotation whose sum passes through 0 falls back to the key before, never
    /// NaN.
    #[test]
    fn a_degenerate_cubic_rotation_is_never_nan() {
        use crate::scheme::cubic::HermiteKey;
        let key = |time: f64, value: DQuat, tangent: DQuat| HermiteKey {
            time,
            in_tangent: tangent,
            value,
            out_tangent: tangent,
        };
        // q(½) = ½·q₀ + ½·q₁ + ⅛·(b₀ − a₁) = 0 for q₁ = −q₀ and zero tangents.
        let q0 = DQuat::IDENTITY;
        let h =
            HermiteTrack::new(vec![key(0.0, q0, DQuat::ZERO), key(1.0, -q0, DQuat::ZERO)]).unwrap();
        let c = Channel::Cubic(h);
        assert_eq!(c.sample(0.5), q0);
        assert!(c.sample(0.25).is_finite());
    }
}
