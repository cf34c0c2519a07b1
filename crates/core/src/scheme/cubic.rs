// cubic: a C1 spline through every key of the polar decompositions M = T·R·S
// (K. Shoemake, T. Duff, "Matrix animation and polar decomposition", GI 1992).
// T and S: cubic Hermite segments (e.g. R. H. Bartels, J. C. Beatty, B. A. Barsky, "An
// Introduction to Splines for Use in Computer Graphics and Geometric Modeling", 1987,
// §3) with the non-uniform Catmull–Rom tangents of P. J. Barry, R. N. Goldman, "A
// recursive evaluation algorithm for a class of Catmull–Rom splines", SIGGRAPH 1988
// (knots at the key times: the tangent at an inner key is the derivative there of the
// parabola through it and its two neighbours), one-sided differences at the end keys.
// R: the cumulative cubic Bézier quaternion curve of M.-J. Kim, M.-S. Kim, S. Y. Shin,
// "A general construction scheme for unit quaternion curves with simple high order
// derivatives", SIGGRAPH 1995, §4 (eq. 8: q(s) = q₀·Π exp(ωⱼ·β̃ⱼ(s)), β̃ the cumulative
// cubic Bernstein basis), with Hermite control points from the same tangent rule applied
// to the angular velocities of the shortest arcs between keys.
// The explicit-tangent form is glTF 2.0's CUBICSPLINE sampler (Appendix C, "Spline
// Interpolation"): rotations interpolated per component and normalised.

//! `cubic`: a C1 scheme through every key (Hermite T and S, cumulative-Bézier R), and
//! the explicit-tangent Hermite form of glTF's CUBICSPLINE sampler ([`HermiteTrack`]).
//!
//! ## The tangent rule
//! With key times tᵢ, intervals hᵢ = tᵢ₊₁ − tᵢ and chord slopes Δᵢ = (pᵢ₊₁ − pᵢ)/hᵢ, the
//! tangent at an inner key is the Barry–Goldman non-uniform Catmull–Rom tangent
//! mᵢ = (hᵢ·Δᵢ₋₁ + hᵢ₋₁·Δᵢ)/(hᵢ₋₁ + hᵢ) (the slope at tᵢ of the parabola through keys
//! i − 1, i, i + 1: exact for quadratics, at any spacing). At the end keys it is the
//! one-sided difference: m₀ = Δ₀, mₙ₋₁ = Δₙ₋₂. So two keys give a straight line at
//! constant speed, and a path whose keys lie on a line at constant speed stays on it.
//!
//! ## Rotation
//! The key quaternions are first made a chain on the shortest arcs: q̂₀ = q₀, q̂ᵢ = ±qᵢ
//! with q̂ᵢ₋₁·q̂ᵢ ≥ 0 (at exactly 0, a 180° step, qᵢ is kept as given, as [`slerp`](crate::slerp::slerp) does),
//! so a key at 180° (whose canonical sign is a coin toss near w = 0) never flips the
//! path. The angular velocity of a segment, in the body frame, is vᵢ = log(q̂ᵢ*·q̂ᵢ₊₁)/hᵢ
//! (a rotation vector per unit time; the rotation's axis is the same in both keys'
//! frames), and the key's angular velocity wᵢ follows the tangent rule above on the vᵢ.
//! Segment i is the cumulative cubic Bézier curve q(s) = q̂ᵢ·exp(ω₁β̃₁(s))·exp(ω₂β̃₂(s))·
//! exp(ω₃β̃₃(s)), β̃₁ = 1 − (1 − s)³, β̃₂ = 3s² − 2s³, β̃₃ = s³, with ω₁ = hᵢwᵢ/3,
//! ω₃ = hᵢwᵢ₊₁/3 and ω₂ = log(exp(−ω₁)·q̂ᵢ*·q̂ᵢ₊₁·exp(−ω₃)) (shortest arc). Its body
//! angular velocity is 3ω₁/hᵢ = wᵢ at s = 0 and 3ω₃/hᵢ = wᵢ₊₁ at s = 1: continuous at
//! every key. On two keys ω₁ = ω₂ = ω₃ = log(q₀*q₁)/3 and Σβ̃ = 3s, so the curve is
//! slerp; a rotation about a fixed axis at constant speed is reproduced exactly.
//!
//! Scale and shear S are Hermite-interpolated element-wise (S stays symmetric; like any
//! Catmull–Rom spline it may overshoot between keys of uneven stretch). The fov is lerped
//! in s by the path, as for every scheme.

use glam::{DMat3, DMat4, DQuat, DVec3};
use std::ops::{Add, Mul};

use crate::decompose::Trs;
use crate::error::PathError;
use crate::slerp::sin_x_over_x;

/// The cubic Hermite segment from p₀ to p₁ over an interval of length h with tangents
/// (derivatives in time) m₀ and m₁, at s ∈ [0, 1]:
/// p(s) = (2s³ − 3s² + 1)·p₀ + h(s³ − 2s² + s)·m₀ + (−2s³ + 3s²)·p₁ + h(s³ − s²)·m₁
/// (glTF 2.0 Appendix C; Bartels–Beatty–Barsky §3).
pub fn hermite<V>(p0: V, m0: V, p1: V, m1: V, h: f64, s: f64) -> V
where
    V: Add<Output = V> + Mul<f64, Output = V>,
{
    let (s2, s3) = (s * s, s * s * s);
    p0 * (2.0 * s3 - 3.0 * s2 + 1.0)
        + m0 * (h * (s3 - 2.0 * s2 + s))
        + p1 * (3.0 * s2 - 2.0 * s3)
        + m1 * (h * (s3 - s2))
}

/// The tangent at key i of the values `p` at `times` by the rule of the module docs:
/// Barry–Goldman at inner keys, one-sided differences at the ends, 0 for one key.
fn tangent<V>(times: &[f64], p: &[V], i: usize) -> V
where
    V: Copy + Add<Output = V> + Mul<f64, Output = V> + std::ops::Sub<Output = V>,
{
    let n = p.len();
    let slope = |j: usize| (p[j + 1] - p[j]) * (1.0 / (times[j + 1] - times[j]));
    if n < 2 {
        return p[0] * 0.0;
    }
    if i == 0 {
        return slope(0);
    }
    if i == n - 1 {
        return slope(n - 2);
    }
    bessel(
        slope(i - 1),
        slope(i),
        times[i] - times[i - 1],
        times[i + 1] - times[i],
    )
}

/// (h₊·d₋ + h₋·d₊)/(h₋ + h₊): the slope at the middle key of the parabola whose chord
/// slopes are d₋ over h₋ and d₊ over h₊.
fn bessel<V>(d_minus: V, d_plus: V, h_minus: f64, h_plus: f64) -> V
where
    V: Add<Output = V> + Mul<f64, Output = V>,
{
    let sum = h_minus + h_plus;
    d_minus * (h_plus / sum) + d_plus * (h_minus / sum)
}

/// The rotation vector (axis × angle, angle ∈ [0, π]) of a unit quaternion with w ≥ 0:
/// 2·atan2(|v|, w)·v/|v|, accurate at 0 (the limit 2v/w) and at π.
pub fn quat_log(q: DQuat) -> DVec3 {
    let v = DVec3::new(q.x, q.y, q.z);
    let sin_half = v.length();
    if sin_half == 0.0 {
        return v * (2.0 / q.w);
    }
    v * (2.0 * sin_half.atan2(q.w) / sin_half)
}

/// The unit quaternion of rotation vector r: (cos(|r|/2), sinc(|r|/2)·r/2).
pub fn quat_exp(r: DVec3) -> DQuat {
    let half = r * 0.5;
    let phi = half.length();
    let v = half * sin_x_over_x(phi);
    DQuat::from_xyzw(v.x, v.y, v.z, phi.cos())
}

/// ±q with w ≥ 0 (the principal logarithm's half of the sphere).
fn upper(q: DQuat) -> DQuat {
    if q.w < 0.0 {
        -q
    } else {
        q
    }
}

/// One segment of the `cubic` scheme between two keys (see the module docs).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Cubic {
    /// Segment length hᵢ in time.
    h: f64,
    /// Translations and their time tangents at both ends.
    t: [DVec3; 4],
    /// Stretches and their time tangents at both ends.
    s: [DMat3; 4],
    /// The chain quaternion q̂ᵢ of the first key.
    q0: DQuat,
    /// ω₁, ω₂, ω₃ of the cumulative Bézier form.
    omega: [DVec3; 3],
}

impl Cubic {
    /// The segments of the path through the decomposed keys `trs` at strictly increasing
    /// `times` (n keys give n − 1 segments; one key gives none).
    ///
    /// # Errors
    /// [`PathError::Segment`] around [`PathError::NonFinite`] if a tangent or control
    /// rotation of the segment is not finite (keys so close in time that a slope
    /// overflows).
    pub fn segments(times: &[f64], trs: &[Trs]) -> Result<Vec<Cubic>, PathError> {
        let n = trs.len();
        let ts: Vec<DVec3> = trs.iter().map(|k| k.translation).collect();
        let ss: Vec<DMat3> = trs.iter().map(|k| k.stretch).collect();
        let mut q: Vec<DQuat> = Vec::with_capacity(n);
        for (i, k) in trs.iter().enumerate() {
            let qi = if i > 0 && q[i - 1].dot(k.rotation) < 0.0 {
                -k.rotation
            } else {
                k.rotation
            };
            q.push(qi);
        }
        // Body angular velocity of each segment, and of each key by the tangent rule.
        let v: Vec<DVec3> = (0..n.saturating_sub(1))
            .map(|i| quat_log(upper(q[i].conjugate() * q[i + 1])) / (times[i + 1] - times[i]))
            .collect();
        let w: Vec<DVec3> = (0..n)
            .map(|i| match (i, n) {
                (_, 1) => DVec3::ZERO,
                (0, _) => v[0],
                (i, n) if i == n - 1 => v[n - 2],
                (i, _) => bessel(
                    v[i - 1],
                    v[i],
                    times[i] - times[i - 1],
                    times[i + 1] - times[i],
                ),
            })
            .collect();
        let mut out = Vec::with_capacity(n.saturating_sub(1));
        for i in 0..n.saturating_sub(1) {
            let h = times[i + 1] - times[i];
            let (w1, w3) = (w[i] * (h / 3.0), w[i + 1] * (h / 3.0));
            let middle = quat_exp(-w1) * q[i].conjugate() * q[i + 1] * quat_exp(-w3);
            let seg = Cubic {
                h,
                t: [
                    ts[i],
                    tangent(times, &ts, i),
                    ts[i + 1],
                    tangent(times, &ts, i + 1),
                ],
                s: [
                    ss[i],
                    tangent(times, &ss, i),
                    ss[i + 1],
                    tangent(times, &ss, i + 1),
                ],
                q0: q[i],
                omega: [w1, quat_log(upper(middle)), w3],
            };
            let finite = seg.t.iter().all(|x| x.is_finite())
                && seg.s.iter().all(|x| x.is_finite())
                && seg.omega.iter().all(|x| x.is_finite());
            if !finite {
                return Err(PathError::NonFinite {
                    what: "cubic tangent",
                }
                .at_segment(i));
            }
            out.push(seg);
        }
        Ok(out)
    }

    /// The decomposed pose at s ∈ [0, 1]: T and S by [`hermite`], R by the cumulative
    /// Bézier form (unit up to rounding, normalised).
    pub fn eval_trs(&self, s: f64) -> Trs {
        let [p0, m0, p1, m1] = self.t;
        let [s0, n0, s1, n1] = self.s;
        let u = 1.0 - s;
        let beta = [1.0 - u * u * u, s * s * (3.0 - 2.0 * s), s * s * s];
        let rotation = (self.q0
            * quat_exp(self.omega[0] * beta[0])
            * quat_exp(self.omega[1] * beta[1])
            * quat_exp(self.omega[2] * beta[2]))
        .normalize();
        Trs {
            translation: hermite(p0, m0, p1, m1, self.h, s),
            rotation,
            stretch: hermite(s0, n0, s1, n1, self.h, s),
        }
    }

    /// [R(s)·S(s), T(s); 0 1].
    pub fn eval(&self, s: f64) -> DMat4 {
        self.eval_trs(s).to_matrix()
    }
}

/// One key of a Hermite track with explicit tangents, as glTF's CUBICSPLINE sampler
/// stores it: the in-tangent, the value and the out-tangent (derivatives in time).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct HermiteKey<V> {
    /// Key time.
    pub time: f64,
    /// The derivative arriving at the key (glTF's aₖ; unused on the first key).
    pub in_tangent: V,
    /// The value at the key (glTF's vₖ).
    pub value: V,
    /// The derivative leaving the key (glTF's bₖ; unused on the last key).
    pub out_tangent: V,
}

/// A validated Hermite track with explicit tangents (glTF 2.0 CUBICSPLINE, Appendix C):
/// between keys k and k + 1, with h = tₖ₊₁ − tₖ and s = (t − tₖ)/h,
/// p(t) = [`hermite`](vₖ, bₖ, vₖ₊₁, aₖ₊₁, h, s); before the first key and after the last
/// the end value is held. For translation and scale take `V` = [`DVec3`]; for rotation
/// `V` = [`DQuat`] and [`HermiteTrack::rotation`], which interpolates per component and
/// normalises, as glTF requires.
#[derive(Clone, Debug, PartialEq)]
pub struct HermiteTrack<V> {
    keys: Vec<HermiteKey<V>>,
}

impl<V> HermiteTrack<V>
where
    V: Copy + Add<Output = V> + Mul<f64, Output = V>,
{
    /// Check the keys: at least one, finite strictly increasing times.
    ///
    /// # Errors
    /// [`PathError::NoKeys`]; [`PathError::Key`] around [`PathError::NonFinite`] (a
    /// time) or [`PathError::TimeNotIncreasing`].
    pub fn new(keys: Vec<HermiteKey<V>>) -> Result<Self, PathError> {
        if keys.is_empty() {
            return Err(PathError::NoKeys);
        }
        for (i, k) in keys.iter().enumerate() {
            if !k.time.is_finite() {
                return Err(PathError::NonFinite { what: "key time" }.at_key(i));
            }
            if i > 0 && !(k.time > keys[i - 1].time) {
                return Err(PathError::TimeNotIncreasing {
                    previous: keys[i - 1].time,
                    time: k.time,
                }
                .at_key(i));
            }
        }
        Ok(HermiteTrack { keys })
    }

    /// The keys, as given.
    pub fn keys(&self) -> &[HermiteKey<V>] {
        &self.keys
    }

    /// The track at time t (the key value exactly at a key time; end values held outside;
    /// a NaN t gives the first value).
    pub fn sample(&self, t: f64) -> V {
        let k = &self.keys;
        let n = k.len();
        if n == 1 || t.is_nan() || t <= k[0].time {
            return k[0].value;
        }
        if t >= k[n - 1].time {
            return k[n - 1].value;
        }
        let i = k.partition_point(|x| x.time <= t) - 1;
        if t == k[i].time {
            return k[i].value;
        }
        let h = k[i + 1].time - k[i].time;
        let s = ((t - k[i].time) / h).clamp(0.0, 1.0);
        hermite(
            k[i].value,
            k[i].out_tangent,
            k[i + 1].value,
            k[i + 1].in_tangent,
            h,
            s,
        )
    }
}

impl HermiteTrack<DQuat> {
    /// The rotation at time t: [`HermiteTrack::sample`] per component, normalised (glTF).
    pub fn rotation(&self, t: f64) -> DQuat {
        self.sample(t).normalize()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn log_and_exp_are_inverse_and_accurate_at_both_ends() {
        for (axis, angle) in [
            (DVec3::X, 1e-9),
            (DVec3::new(1.0, 2.0, -1.0).normalize(), 1.0),
            (DVec3::Y, std::f64::consts::PI),
        ] {
            let q = DQuat::from_axis_angle(axis, angle);
            let r = quat_log(q);
            assert!(
                (r - axis * angle).length() <= 1e-15 * angle.max(1.0),
                "{angle}"
            );
            assert!((quat_exp(r) - q).length() < 1e-15, "{angle}");
        }
        assert_eq!(quat_log(DQuat::IDENTITY), DVec3::ZERO);
    }

    #[test]
    fn hermite_reproduces_a_cubic_from_its_derivatives() {
        // p(t) = 1 − 2t + 3t² − t³ on [0.5, 2]: value and derivative at both ends.
        let p = |t: f64| 1.0 - 2.0 * t + 3.0 * t * t - t * t * t;
        let dp = |t: f64| -2.0 + 6.0 * t - 3.0 * t * t;
        let (a, b) = (0.5, 2.0);
        for i in 0..=10 {
            let s = i as f64 / 10.0;
            let got = hermite(p(a), dp(a), p(b), dp(b), b - a, s);
            assert!((got - p(a + s * (b - a))).abs() < 1e-14, "s={s}");
        }
    }

    #[test]
    fn tangent_rule_is_exact_for_a_parabola_at_inner_keys() {
        let times = [0.0, 0.3, 1.0, 1.2];
        let f = |t: f64| 2.0 - t + 4.0 * t * t;
        let p: Vec<DVec3> = times.iter().map(|&t| DVec3::splat(f(t))).collect();
        for i in 1..3 {
            let want = -1.0 + 8.0 * times[i];
            assert!((tangent(&times, &p, i).x - want).abs() < 1e-13, "key {i}");
        }
        // One-sided at the ends.
        assert!((tangent(&times, &p, 0).x - (f(0.3) - f(0.0)) / 0.3).abs() < 1e-13);
    }

    /// A glTF CUBICSPLINE track: values at keys, the closed-form cubic between, end values
    /// held, and rotations normalised per glTF.
    #[test]
    fn hermite_track_follows_gltf() {
        let key = |time: f64, value: f64, slope: f64| HermiteKey {
            time,
            in_tangent: DVec3::splat(slope),
            value: DVec3::splat(value),
            out_tangent: DVec3::splat(slope),
        };
        // p(t) = t³ through t = 0, 1, 3 with exact derivatives 3t².
        let track = HermiteTrack::new(vec![
            key(0.0, 0.0, 0.0),
            key(1.0, 1.0, 3.0),
            key(3.0, 27.0, 27.0),
        ])
        .unwrap();
        for t in [0.0, 0.25, 1.0, 1.7, 2.9, 3.0] {
            assert!((track.sample(t).x - t * t * t).abs() < 1e-12, "t={t}");
        }
        assert_eq!(track.sample(-1.0).x, 0.0);
        assert_eq!(track.sample(9.0).x, 27.0);
        assert_eq!(track.keys().len(), 3);
        let qk = |time: f64, q: DQuat| HermiteKey {
            time,
            in_tangent: DQuat::from_xyzw(0.0, 0.0, 0.0, 0.0),
            value: q,
            out_tangent: DQuat::from_xyzw(0.0, 0.0, 0.0, 0.0),
        };
        let (a, b) = (DQuat::IDENTITY, DQuat::from_rotation_z(1.0));
        let rot = HermiteTrack::new(vec![qk(0.0, a), qk(1.0, b)]).unwrap();
        let mid = rot.rotation(0.5);
        assert!((mid.length() - 1.0).abs() < 1e-15);
        // Zero tangents: the midpoint is (a + b)/2 normalised, i.e. the 0.5 rad rotation.
        assert!((mid - DQuat::from_rotation_z(0.5)).length() < 1e-15);
        let bad = HermiteTrack::new(vec![qk(1.0, a), qk(1.0, b)]).unwrap_err();
        assert_eq!(bad.key(), Some(1));
        assert_eq!(
            HermiteTrack::<DVec3>::new(vec![]).unwrap_err(),
            PathError::NoKeys
        );
    }
}
