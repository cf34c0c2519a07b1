// lookat-lerp: the lab's own method (pbrt Exercise 6.1 write-up): lerp eye, look and up
// element-wise, then build the frame with LookAt (d = normalize(look − eye),
// r = normalize(d × up), u = r × d). No paper; the frame is orthonormal by construction
// but the view turns at a non-constant rate.

//! `lookat-lerp`: lerp eye, look and up, then LookAt.

use glam::DMat4;

use crate::error::PathError;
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
    let den = d.length() * l.up.length();
    if den > 0.0 {
        d.cross(l.up).length() / den
    } else {
        0.0
    }
}

impl LookAtLerp {
    /// The segment from A to B, checked so that every s ∈ [0, 1] gives a valid LookAt.
    ///
    /// |look − eye| is linear in s, so its minimum is found in closed form; sin∠(d, up)
    /// is sampled at 65 values of s and its smallest sample refined by golden-section
    /// search on the neighbouring interval.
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
        let mut best = (f(0.0), 0usize);
        for j in 0..=CHECK_SAMPLES {
            let s = j as f64 / CHECK_SAMPLES as f64;
            check(s)?;
            let v = f(s);
            if v < best.0 {
                best = (v, j);
            }
        }
        let h = 1.0 / CHECK_SAMPLES as f64;
        let (mut lo, mut hi) = (
            ((best.1 as f64) - 1.0).max(0.0) * h,
            ((best.1 as f64) + 1.0).min(CHECK_SAMPLES as f64) * h,
        );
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
        check(0.5 * (lo + hi))?;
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
