//! Object tables: how far a table lookup puts a moving object from its exact path, in
//! world units and in pixels, and the smallest table meeting the camera's pixel budget.
//!
//! **World error.** For one time t the lookup L(t) and the exact M(t) are affine, so
//! |(L(t) − M(t))·p| is convex in p and its largest value over the object's box is at a
//! corner: e(t) = max over the 8 corners, exact. Over t the bound is sampled:
//! [`OBJECT_BOUND_SAMPLES`] points in each table cell plus every key time (where the
//! path kinks), and the largest sample is raised by the largest change between
//! neighbouring samples (a first-order margin for what lies between them) and by a
//! round-off floor of [`BOUND_ROUNDOFF_ULPS`]·u times the placed corners' magnitude.
//!
//! **Pixels.** A point moved by δ seen from at least distance d turns by at most
//! asin(δ/d). On the image plane z = −1 a direction θ off the axis sits at tan θ, which
//! moves by at most (1 + tan²θ)·Δθ; inside the frame tan²θ ≤ ρ²τ² (τ = tan(fov/2) at the
//! smallest fov of the path, ρ² = aspect² + 1), and a pixel is 2τ/H wide there. So
//! px ≤ asin(min(δ/d, 1))·(1 + ρ²τ²)·H/(2τ) ([`ObjectBudget::pixels`]); d is the
//! distance from the box of the camera's eyes over the shutter to the object's motion
//! bounds ([`crate::scene::CameraDesc::object_table`]).

use glam::{DMat4, DVec3};

use super::{CameraTable, Lookup};
use crate::motion::Aabb;
use crate::sampled::TimeSampled;
use crate::tolerance::{BOUND_ROUNDOFF_ULPS, UNIT_ROUNDOFF};

/// Samples per table cell of the object bound.
pub const OBJECT_BOUND_SAMPLES: usize = 16;

/// Largest object table [`CameraTable::auto_object`] picks: 4096 entries of 4×4 f32 is
/// 256 KiB an instance, so 100 moving instances stay within lavapipe's 128 MiB binding.
pub const OBJECT_TABLE_MAX: usize = 4096;

/// What an object table must meet, in the camera's terms.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ObjectBudget {
    /// Image height, pixels.
    pub height: u32,
    /// Image aspect, width / height.
    pub aspect: f64,
    /// Smallest vertical fov of the camera over the shutter, degrees.
    pub min_fov_deg: f64,
    /// Smallest distance from the camera's eye to the object over the shutter (≤ 0
    /// when they may touch: no table meets the budget then).
    pub min_distance: f64,
    /// Largest error allowed, pixels.
    pub max_error_px: f64,
}

impl ObjectBudget {
    /// The pixel error of a world error `delta` ([module docs](self)); +∞ when the
    /// object may reach the eye.
    pub fn pixels(&self, delta: f64) -> f64 {
        if delta == 0.0 {
            return 0.0;
        }
        if !(self.min_distance > 0.0) {
            return f64::INFINITY;
        }
        let tau = (self.min_fov_deg.to_radians() / 2.0).tan();
        let rho2 = self.aspect * self.aspect + 1.0;
        let angle = (delta / self.min_distance).min(1.0).asin();
        angle * (1.0 + rho2 * tau * tau) * self.height as f64 / (2.0 * tau)
    }
}

/// e(t): the largest distance over the box's corners between the lookup and the path.
fn error_at<P: TimeSampled + ?Sized>(
    table: &CameraTable,
    path: &P,
    lookup: Lookup,
    corners: &[DVec3],
    t: f64,
) -> f64 {
    let l = table.lookup(path, lookup, t).world_from_camera;
    let m = path.sample(t).world_from_camera;
    corners
        .iter()
        .map(|c| crate::linalg::length3(l.transform_point3(*c) - m.transform_point3(*c)))
        .fold(0.0, f64::max)
}

impl CameraTable {
    /// The world-space error bound of this table for an object with box `object` in
    /// object space, placed along `path` ([module docs](self)): 0 for `Exact`.
    pub fn object_error_bound<P: TimeSampled + ?Sized>(
        &self,
        path: &P,
        lookup: Lookup,
        object: &Aabb,
    ) -> f64 {
        if lookup == Lookup::Exact || object.is_empty() {
            return 0.0;
        }
        let corners = object.corners();
        let (open, close) = (self.open(), self.close());
        let cells = (self.len() - 1).max(1);
        let mut times: Vec<f64> = (0..=cells * OBJECT_BOUND_SAMPLES)
            .map(|j| {
                let x = j as f64 / (cells * OBJECT_BOUND_SAMPLES) as f64;
                open * (1.0 - x) + close * x
            })
            .chain(path.key_times_in(open, close))
            .collect();
        times.sort_by(f64::total_cmp);
        let errs: Vec<f64> = times
            .iter()
            .map(|&t| error_at(self, path, lookup, &corners, t))
            .collect();
        let peak = errs.iter().copied().fold(0.0, f64::max);
        let step = errs
            .windows(2)
            .map(|w| (w[1] - w[0]).abs())
            .fold(0.0, f64::max);
        peak + step + self.roundoff_floor(&corners)
    }

    /// The round-off floor of the object bound: [`BOUND_ROUNDOFF_ULPS`]·u times the
    /// largest |M|·|(c, 1)| over the entries M and corners c (the magnitude that rounding
    /// a placed corner scales with), so that a lookup that reproduces the path exactly
    /// (its error only the two f64 evaluations' round-off) stays within the bound.
    fn roundoff_floor(&self, corners: &[DVec3; 8]) -> f64 {
        let magnitude = |m: &DMat4, c: &DVec3| {
            let a = m.abs();
            let h = c.abs().extend(1.0);
            crate::linalg::length3((a * h).truncate())
        };
        let largest = self
            .entries()
            .iter()
            .flat_map(|e| corners.iter().map(|c| magnitude(&e.world_from_camera, c)))
            .fold(0.0, f64::max);
        BOUND_ROUNDOFF_ULPS * UNIT_ROUNDOFF * largest
    }

    /// The smallest uniform table (N doubled from 2, then bisected) whose object bound
    /// meets `budget`, up to [`OBJECT_TABLE_MAX`] entries, and its bound in pixels: 1
    /// entry for an object static over the shutter, 2 for `Exact`. When no table up to
    /// the cap meets the budget the cap is returned with its bound (an object that
    /// passes the lens is not an error; its bound says how far it is off).
    pub fn auto_object<P: TimeSampled + ?Sized>(
        path: &P,
        open: f64,
        close: f64,
        lookup: Lookup,
        object: &Aabb,
        budget: ObjectBudget,
    ) -> (CameraTable, f64) {
        if open == close || path.is_static_within(open, close) {
            return (Self::uniform(path, open, close, 1), 0.0);
        }
        if lookup == Lookup::Exact {
            return (Self::uniform(path, open, close, 2), 0.0);
        }
        let bound_of = |n: usize| {
            let t = Self::uniform(path, open, close, n);
            let px = budget.pixels(t.object_error_bound(path, lookup, object));
            (t, px)
        };
        let mut lo = 1;
        let mut n = 2;
        let (mut best, mut best_px) = bound_of(n);
        while best_px > budget.max_error_px && n < OBJECT_TABLE_MAX {
            lo = n;
            n = (2 * n - 1).min(OBJECT_TABLE_MAX);
            (best, best_px) = bound_of(n);
        }
        if best_px > budget.max_error_px {
            return (best, best_px);
        }
        let mut hi = n;
        while hi - lo > 1 {
            let mid = lo + (hi - lo) / 2;
            let (t, px) = bound_of(mid);
            if px <= budget.max_error_px {
                (hi, best, best_px) = (mid, t, px);
            } else {
                lo = mid;
            }
        }
        (best, best_px)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scheme::Scheme;
    use crate::transform_path::{TransformKey, TransformPath};
    use glam::{DMat4, DQuat};

    fn spin(scheme: Scheme) -> TransformPath {
        let keys: Vec<TransformKey> = (0..5)
            .map(|i| TransformKey {
                time: i as f64 * 0.25,
                world_from_object: DMat4::from_rotation_translation(
                    DQuat::from_rotation_y(i as f64 * std::f64::consts::FRAC_PI_2),
                    DVec3::new(i as f64, 0.0, -10.0),
                ),
            })
            .collect();
        TransformPath::new(scheme, &keys).unwrap()
    }

    fn unit_box() -> Aabb {
        Aabb {
            min: DVec3::splat(-1.0),
            max: DVec3::splat(1.0),
        }
    }

    fn budget(d: f64) -> ObjectBudget {
        ObjectBudget {
            height: 480,
            aspect: 4.0 / 3.0,
            min_fov_deg: 40.0,
            min_distance: d,
            max_error_px: 0.05,
        }
    }

    /// The auto table meets its budget, more entries for a nearer object, and the
    /// bound is at least every measured corner error (dense times, off the samples).
    #[test]
    fn auto_object_meets_the_budget_and_bounds_the_measured_error() {
        let path = spin(Scheme::TrsSlerp);
        let p = path.as_camera_path();
        for lookup in [Lookup::Nearest, Lookup::Linear] {
            let (near, near_px) =
                CameraTable::auto_object(p, 0.0, 1.0, lookup, &unit_box(), budget(50.0));
            let (far, far_px) =
                CameraTable::auto_object(p, 0.0, 1.0, lookup, &unit_box(), budget(500.0));
            assert!(
                near_px <= 0.05 && far_px <= 0.05,
                "{lookup}: {near_px} {far_px}"
            );
            assert!(
                near.len() > far.len(),
                "{lookup}: {} {}",
                near.len(),
                far.len()
            );
            let bound = near.object_error_bound(p, lookup, &unit_box());
            let corners = unit_box().corners();
            for j in 0..=10_007 {
                let t = j as f64 / 10_007.0;
                assert!(
                    error_at(&near, p, lookup, &corners, t) <= bound,
                    "{lookup} t={t}"
                );
            }
        }
    }

    /// Where linear lookup reproduces the path (a translation), the error is the two f64
    /// evaluations' round-off only; the bound's floor covers it at dense times.
    #[test]
    fn the_bound_covers_round_off_where_the_lookup_is_exact() {
        let key = |time: f64, x: f64| TransformKey {
            time,
            world_from_object: DMat4::from_scale_rotation_translation(
                DVec3::splat(0.1),
                DQuat::IDENTITY,
                DVec3::new(x, -0.5, -6.0),
            ),
        };
        let object = Aabb {
            min: DVec3::new(-4.96, -0.003, -3.73),
            max: DVec3::new(4.95, 9.65, 3.81),
        };
        let corners = object.corners();
        for scheme in [Scheme::MatrixLerp, Scheme::TrsSlerp, Scheme::Screw] {
            let path = TransformPath::new(scheme, &[key(0.0, -0.5), key(1.0, 0.5)]).unwrap();
            let p = path.as_camera_path();
            for n in [2, 4, 8, 16, 64] {
                let table = CameraTable::uniform(p, 0.0, 1.0, n);
                let bound = table.object_error_bound(p, Lookup::Linear, &object);
                assert!(bound > 0.0 && bound < 1e-12, "{scheme} {n}: {bound}");
                for j in 0..=4098 {
                    let t = j as f64 / 4098.0;
                    let e = error_at(&table, p, Lookup::Linear, &corners, t);
                    assert!(e <= bound, "{scheme} N = {n} t = {t}: {e} > {bound}");
                }
            }
        }
    }

    #[test]
    fn static_exact_and_touching_objects() {
        let still = TransformPath::new(
            Scheme::TrsSlerp,
            &[TransformKey {
                time: 0.0,
                world_from_object: DMat4::IDENTITY,
            }],
        )
        .unwrap();
        let (t, px) = CameraTable::auto_object(
            still.as_camera_path(),
            0.0,
            1.0,
            Lookup::Linear,
            &unit_box(),
            budget(5.0),
        );
        assert_eq!((t.len(), px), (1, 0.0));
        let p = spin(Scheme::TrsSlerp);
        let (t, px) = CameraTable::auto_object(
            p.as_camera_path(),
            0.0,
            1.0,
            Lookup::Exact,
            &unit_box(),
            budget(5.0),
        );
        assert_eq!((t.len(), px), (2, 0.0));
        let (t, px) = CameraTable::auto_object(
            p.as_camera_path(),
            0.0,
            1.0,
            Lookup::Linear,
            &unit_box(),
            budget(0.0),
        );
        assert_eq!(t.len(), OBJECT_TABLE_MAX);
        assert!(px.is_infinite());
    }
}
