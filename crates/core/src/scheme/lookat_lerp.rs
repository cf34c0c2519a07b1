// lookat-lerp: the lab's own method (pbrt Exercise 6.1 write-up): lerp eye, look and up
// element-wise, then build the frame with LookAt (d = normalize(look − eye),
// r = normalize(d × up), u = r × d). No paper; the frame is orthonormal by construction
// but the view turns at a non-constant rate.

//! `lookat-lerp`: lerp eye, look and up, then LookAt.

use glam::DMat4;

use crate::error::PathError;
use crate::linalg::length3;
use crate::lookat::LookAt;

/// Samples of s at which a segment is checked for a degenerate LookAt before the
/// minimum is refined by golden-section search.
const CHECK_SAMPLES: usize = 64;

/// Lerp of the LookAt forms of two keys.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LookAtLerp {
    /// Key A's LookAt form.
    pub a: LookAt,
    /// Key B's LookAt form.
    pub b: LookAt,
}

fn sin_up_view(l: &LookAt) -> f64 {
    let d = l.look - l.eye;
    let (dl, ul) = (length3(d), length3(l.up));
    if dl > 0.0 && ul > 0.0 {
        (d / dl).cross(l.up / ul).length()
    } else {
        0.0
    }
}

/// Minimum of `f` on [lo, hi] by golden-section search (60 steps: the bracket shrinks
/// by 0.618⁶⁰ ≈ 3e-13 of its width).
fn golden_min(f: &impl Fn(f64) -> f64, mut lo: f64, mut hi: f64) -> f64 {
    let g = 0.5 * (5f64.sqrt() - 1.0);
    for _ in 0..60 {
        let m1 = hi - g * (hi - lo);
        let m2 = lo + g * (hi - lo);
        if f(m1) < f(m2) {
            hi = m2;
        } else {
            lo = m1;
        }
    }
    0.5 * (lo + hi)
}

/// The local minima in (0, 1) of q(s) = |c(s)|², c(s) = d(s) × up(s) = A + B·s + C·s²
/// (d and up lerp linearly): q′(s)/2 = c·c′ is the cubic
/// A·B + (B·B + 2A·C)·s + 3B·C·s² + 2C·C·s³. Its turning points (the roots of the
/// quadratic q″) split [0, 1] into pieces where q′ is monotone; a piece where q′ goes
/// from − to + holds one minimum, found by bisection.
fn cross_minima(a: &LookAt, b: &LookAt) -> Vec<f64> {
    let (d0, d1) = (a.look - a.eye, b.look - b.eye);
    let (dd, du) = (d1 - d0, b.up - a.up);
    let ca = d0.cross(a.up);
    let cb = d0.cross(du) + dd.cross(a.up);
    let cc = dd.cross(du);
    let k = [
        ca.dot(cb),
        cb.dot(cb) + 2.0 * ca.dot(cc),
        3.0 * cb.dot(cc),
        2.0 * cc.dot(cc),
    ];
    let dq = |s: f64| k[0] + s * (k[1] + s * (k[2] + s * k[3]));
    // q″/2 = k1 + 2·k2·s + 3·k3·s².
    let (qa, qb, qc) = (3.0 * k[3], 2.0 * k[2], k[1]);
    let mut cuts = vec![0.0, 1.0];
    let disc = qb * qb - 4.0 * qa * qc;
    if qa != 0.0 && disc >= 0.0 {
        let r = disc.sqrt();
        cuts.extend([(-qb - r) / (2.0 * qa), (-qb + r) / (2.0 * qa)]);
    } else if qa == 0.0 && qb != 0.0 {
        cuts.push(-qc / qb);
    }
    cuts.retain(|s| s.is_finite() && (0.0..=1.0).contains(s));
    cuts.sort_by(f64::total_cmp);
    let mut minima = Vec::new();
    for w in cuts.windows(2) {
        let (mut lo, mut hi) = (w[0], w[1]);
        if !(dq(lo) < 0.0 && dq(hi) > 0.0) {
            continue;
        }
        for _ in 0..80 {
            let mid = 0.5 * (lo + hi);
            if dq(mid) < 0.0 {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        minima.push(0.5 * (lo + hi));
    }
    minima
}

impl LookAtLerp {
    /// The segment from A to B, checked so that every s ∈ [0, 1] gives a valid LookAt.
    ///
    /// |look − eye| is linear in s, so its minimum is found in closed form; sin∠(d, up)
    /// is sampled at 65 values of s, and every local minimum of the samples and every
    /// local minimum of |d × up|² (a quartic in s, from its cubic derivative) is refined
    /// by golden-section search: a degeneracy between samples is refused too.
    ///
    /// # Errors
    /// [`PathError::EyeEqualsLook`] when eye(s) meets look(s) inside the segment;
    /// [`PathError::UpParallelToView`] when up(s) turns parallel to the view (or zero).
    pub fn new(a: &LookAt, b: &LookAt) -> Result<Self, PathError> {
        let seg = LookAtLerp { a: *a, b: *b };
        let check = |s: f64| LookAt::lerp(a, b, s).world_from_camera().map(|_| ());
        check(0.0)?;
        check(1.0)?;
        // Closest approach of eye and look, and smallest up: both quadratic in s.
        for (p0, p1) in [(a.look - a.eye, b.look - b.eye), (a.up, b.up)] {
            let dd = p1 - p0;
            let l2 = dd.length_squared();
            if l2 > 0.0 {
                check((-p0.dot(dd) / l2).clamp(0.0, 1.0))?;
            }
        }
        let f = |s: f64| sin_up_view(&LookAt::lerp(a, b, s));
        let samples: Vec<f64> = (0..=CHECK_SAMPLES)
            .map(|j| {
                let s = j as f64 / CHECK_SAMPLES as f64;
                check(s).map(|_| f(s))
            })
            .collect::<Result<_, _>>()?;
        let h = 1.0 / CHECK_SAMPLES as f64;
        // Every local minimum of the samples, refined on its two neighbouring intervals,
        // and every local minimum of |d × up|² (closed form: a quartic in s), refined
        // on the interval around it: a degeneracy between samples is one of these.
        let mut brackets: Vec<(f64, f64)> = (0..=CHECK_SAMPLES)
            .filter(|&j| {
                (j == 0 || samples[j] <= samples[j - 1])
                    && (j == CHECK_SAMPLES || samples[j] <= samples[j + 1])
            })
            .map(|j| ((j as f64 - 1.0).max(0.0) * h, ((j + 1) as f64 * h).min(1.0)))
            .collect();
        for s in cross_minima(a, b) {
            check(s)?;
            brackets.push(((s - h).max(0.0), (s + h).min(1.0)));
        }
        for (lo, hi) in brackets {
            check(golden_min(&f, lo, hi))?;
        }
        Ok(seg)
    }

    /// The lerped LookAt at s (s = 0 gives A, s = 1 gives B exactly).
    pub fn lookat(&self, s: f64) -> LookAt {
        LookAt::lerp(&self.a, &self.b, s)
    }

    /// world_from_camera of the lerped LookAt. s = 0 and s = 1 give the keys' LookAt
    /// matrices exactly. Infallible for a segment that [`LookAtLerp::new`] accepted; if
    /// rounding still made it degenerate, the nearer key's matrix is returned.
    pub fn eval(&self, s: f64) -> DMat4 {
        match self.lookat(s).world_from_camera() {
            Ok(m) => m,
            Err(_) => {
                debug_assert!(false, "lookat-lerp segment degenerate at s = {s}");
                let k = if s < 0.5 { &self.a } else { &self.b };
                k.world_from_camera().unwrap_or(DMat4::IDENTITY)
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use glam::DVec3;

    use super::*;

    /// A segment with d(s) = d₀ + s·Δd, up(s) = k·d(s) + (s − s₁)·x (both lerps), so
    /// d × up = (s − s₁)·(d × x) vanishes at s₁ only, where d(s₁) ⊥ x turns up fast
    /// (slope ~1/s₁); at s = 0, d₀ ≈ x makes the sampled sine tiny (≈ 5e-4), the
    /// smallest of the check samples, far from s₁.
    fn segment_parallel_at(s1: f64) -> (LookAt, LookAt) {
        let eps = 1e-3;
        let d0 = DVec3::new(1.0, eps, 0.0);
        let dd = DVec3::new(-1.0 / s1, 0.0, 1.0 / s1);
        let k = -s1;
        let eye = DVec3::new(1.0, 2.0, 3.0);
        let key = |s: f64| {
            let d = d0 + dd * s;
            LookAt {
                eye,
                look: eye + d,
                up: d * k + DVec3::X * (s - s1),
            }
        };
        (key(0.0), key(1.0))
    }

    /// Issue 9, item 2: up(s) ∥ d(s) between two of the 65 check samples (s₁ = 10.5/64,
    /// and a generic 37.3/64), with the smallest sampled angle at s = 0: refused.
    #[test]
    fn degeneracy_between_check_samples_is_refused() {
        for s1 in [10.5 / 64.0, 37.3 / 64.0] {
            let (a, b) = segment_parallel_at(s1);
            assert!(a.world_from_camera().is_ok() && b.world_from_camera().is_ok());
            // By hand: at s₁ the lerped up is parallel to the lerped view.
            let mid = LookAt::lerp(&a, &b, s1);
            let d = mid.look - mid.eye;
            let sin = d.cross(mid.up).length() / (d.length() * mid.up.length());
            assert!(sin <= 1e-12, "s₁={s1}: {sin:e}");
            let r = LookAtLerp::new(&a, &b);
            assert!(
                matches!(r, Err(PathError::UpParallelToView { .. })),
                "s₁={s1}: {r:?}"
            );
        }
    }
}
