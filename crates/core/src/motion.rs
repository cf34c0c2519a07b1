//! Motion bounds: an axis-aligned box holding a moving object at every time of the
//! shutter, proved for what a renderer evaluates.
//!
//! The proofs rest on two facts. (1) The image of a box B under an affine map M is the
//! convex hull of the images of its 8 corners, so [`Aabb::transformed`] (the box of those
//! 8 points) contains M·B exactly. (2) A convex combination of points lies in the convex
//! hull of those points.
//!
//! * Table lookups ([`MotionBounds::from_table`]): `nearest` returns an entry M_i, so
//!   the object lies in box(M_i·B); `linear` returns (1 − w)·M_i + w·M_{i+1}, so every
//!   point is (1 − w)·M_i·p + w·M_{i+1}·p, inside the hull of box(M_i·B) ∪ box(M_{i+1}·B).
//!   The union of the entries' boxes holds the object at every time, for every scheme.
//! * The exact path ([`MotionBounds::exact`]), per segment [tᵢ, tᵢ₊₁] of the keys the
//!   shutter touches:
//!   - `matrix-lerp`: M(s) = (1 − s)·A + s·B, fact (2): the union of the key boxes.
//!   - `trs-slerp`: M(s)·p = T(s) + R(s)·S(s)·p with T and S lerped. T(s) lies in the box
//!     of T_A and T_B; |R(s)·S(s)·p| = |S(s)·p| ≤ max(|S_A·p|, |S_B·p|) (R is a rotation,
//!     the norm convex) ≤ the largest over the corners c of |S_A·c|, |S_B·c| (a convex
//!     function on a box peaks at a corner). So the segment lies in box(T_A, T_B) grown
//!     by that radius in every axis.
//!   - `lookat-lerp`: every sample is rigid with its eye lerped (the key matrices are
//!     LookAt matrices), so the same argument with S = I: box(eyes) grown by max |c|.
//!   - the other schemes have no proved exact bound here (`None`): no renderer evaluates
//!     them per ray for objects, only through a table.

use glam::{DMat3, DMat4, DVec3};

use crate::path::CameraPath;
use crate::scheme::Scheme;

/// An axis-aligned box, f64. `min > max` on some axis is the empty box.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Aabb {
    /// Smallest corner.
    pub min: DVec3,
    /// Largest corner.
    pub max: DVec3,
}

impl Aabb {
    /// The empty box (the identity of [`Aabb::union`]).
    pub const EMPTY: Aabb = Aabb {
        min: DVec3::splat(f64::INFINITY),
        max: DVec3::splat(f64::NEG_INFINITY),
    };

    /// The box of `points` ([`Aabb::EMPTY`] for none).
    pub fn of_points(points: impl IntoIterator<Item = DVec3>) -> Aabb {
        points.into_iter().fold(Aabb::EMPTY, |b, p| Aabb {
            min: b.min.min(p),
            max: b.max.max(p),
        })
    }

    /// The smallest box holding both.
    #[must_use]
    pub fn union(&self, o: &Aabb) -> Aabb {
        Aabb {
            min: self.min.min(o.min),
            max: self.max.max(o.max),
        }
    }

    /// The box grown by `r` on every side.
    #[must_use]
    pub fn grown(&self, r: f64) -> Aabb {
        Aabb {
            min: self.min - DVec3::splat(r),
            max: self.max + DVec3::splat(r),
        }
    }

    /// True when no point is inside.
    pub fn is_empty(&self) -> bool {
        self.min.cmpgt(self.max).any()
    }

    /// True when `p` lies inside (boundary included).
    pub fn contains(&self, p: DVec3) -> bool {
        p.cmpge(self.min).all() && p.cmple(self.max).all()
    }

    /// The 8 corners (x fastest, then y, then z).
    pub fn corners(&self) -> [DVec3; 8] {
        std::array::from_fn(|i| {
            DVec3::new(
                if i & 1 == 0 { self.min.x } else { self.max.x },
                if i & 2 == 0 { self.min.y } else { self.max.y },
                if i & 4 == 0 { self.min.z } else { self.max.z },
            )
        })
    }

    /// The box of `m` applied to the 8 corners: it contains m·(this box) exactly (an
    /// affine image of a box is the hull of its corners' images).
    #[must_use]
    pub fn transformed(&self, m: &DMat4) -> Aabb {
        if self.is_empty() {
            return *self;
        }
        Aabb::of_points(self.corners().map(|c| m.transform_point3(c)))
    }

    /// The largest |L·c| over the corners c, for a linear map L: the largest |L·p| over
    /// the box (|L·p| is convex in p).
    pub fn max_norm_under(&self, l: &DMat3) -> f64 {
        self.corners()
            .iter()
            .map(|c| crate::linalg::length3(*l * *c))
            .fold(0.0, f64::max)
    }
}

/// Boxes holding a moving object over the shutter ([module docs](self) for the proofs).
pub struct MotionBounds;

impl MotionBounds {
    /// The union of box(Mᵢ·`object`) over the table entries `world_from_object`: holds
    /// the object placed by `nearest` or `linear` lookup of those entries at any time.
    pub fn from_table(world_from_object: &[DMat4], object: &Aabb) -> Aabb {
        world_from_object
            .iter()
            .fold(Aabb::EMPTY, |b, m| b.union(&object.transformed(m)))
    }

    /// A box holding `object` placed by the exact path at every time of [open, close],
    /// for `matrix-lerp`, `lookat-lerp` and `trs-slerp`; `None` for the other schemes and
    /// for a path with an exact motion ([`CameraPath::chain`]).
    pub fn exact(path: &CameraPath, open: f64, close: f64, object: &Aabb) -> Option<Aabb> {
        if path.chain().is_some() {
            return None;
        }
        let keys = path.keys();
        let n = keys.len();
        let (i0, _) = path.segment(open);
        let (i1, _) = path.segment(close);
        let m = path.key_matrices();
        if n == 1 {
            return Some(object.transformed(&path.world_from_camera(open)));
        }
        let mut out = Aabb::EMPTY;
        for i in i0..=i1.min(n - 2) {
            let seg = match path.scheme() {
                Scheme::MatrixLerp => object
                    .transformed(&m[i])
                    .union(&object.transformed(&m[i + 1])),
                Scheme::TrsSlerp => {
                    let trs = path.key_trs()?;
                    let (a, b) = (&trs[i], &trs[i + 1]);
                    let r = object
                        .max_norm_under(&a.stretch)
                        .max(object.max_norm_under(&b.stretch));
                    Aabb::of_points([a.translation, b.translation]).grown(r)
                }
                Scheme::LookAtLerp => {
                    let r = object.max_norm_under(&DMat3::IDENTITY);
                    let eyes = path.key_lookats()[i..=i + 1].iter().map(|l| l.eye);
                    Aabb::of_points(eyes).grown(r)
                }
                _ => return None,
            };
            out = out.union(&seg);
        }
        Some(out)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn transformed_box_is_the_hull_of_the_corners() {
        let b = Aabb {
            min: DVec3::new(-1.0, 0.0, 2.0),
            max: DVec3::new(1.0, 3.0, 4.0),
        };
        let m = DMat4::from_rotation_z(std::f64::consts::FRAC_PI_2);
        let t = b.transformed(&m);
        assert!((t.min - DVec3::new(-3.0, -1.0, 2.0)).length() < 1e-15);
        assert!((t.max - DVec3::new(0.0, 1.0, 4.0)).length() < 1e-15);
        assert!(Aabb::EMPTY.is_empty());
        assert!(Aabb::EMPTY.transformed(&m).is_empty());
        assert_eq!(Aabb::EMPTY.union(&b), b);
    }
}
