//! Moving meshes as the tracers see them: an object-space CWBVH per mesh file (a BLAS,
//! shared when the same file moves twice) and an instance per moving mesh, with its
//! object table relative to the render origin and its motion-bounded box.
//!
//! A ray at warped shutter fraction x (the camera's own lookup fraction) entering an
//! instance takes world_from_object at x from the instance's table (`nearest`: entry
//! floor(x·(N−1) + ½); `linear`: the element-wise blend of the two neighbours, as
//! [`shutter_core::CameraTable::linear`] and the camera's lookup do), inverts it, maps
//! the ray's origin and direction into object space without renormalising (an affine map
//! keeps the ray parameter: M⁻¹(o + t·d) = M⁻¹o + t·L⁻¹d), traverses the BLAS, and
//! brings the distance back unchanged. The normal is (M·e₁) × (M·e₂), the cofactor
//! (det M·M⁻ᵀ) applied to e₁ × e₂: the inverse transpose up to a positive scale or a
//! sign, and shading faces it toward the ray anyway.
//!
//! Above the instances is the top level ([`crate::tlas`]): a binary tree over their
//! motion boxes; the static triangles stay in the scene's one world-space CWBVH, the top
//! level's first leaf, traversed first exactly as without instances.

use std::time::{Duration, Instant};

use glam::{DMat4, DVec3, Mat4, Vec3, Vec3A};
use obvhs::cwbvh::builder::build_cwbvh_from_tris;
use obvhs::cwbvh::CwBvh;
use obvhs::BvhBuildParams;
use shutter_core::scene::FrameTable;
use shutter_core::{Aabb, Lookup, MotionBounds};

use crate::error::RenderError;
use crate::layout::Triangle;

/// A CWBVH over triangles in leaf order, with each slot's input index.
#[derive(Clone, Debug, Default)]
pub(crate) struct Blas {
    /// The tree.
    pub bvh: CwBvh,
    /// Triangles in leaf order (`material` as given per input triangle).
    pub triangles: Vec<Triangle>,
    /// Input index of the triangle in each slot.
    pub original: Vec<u32>,
}

impl Blas {
    /// Build over f32 triangles (each with a material index), reorder into leaf order;
    /// returns the build's wall time too.
    ///
    /// # Errors
    /// `RenderError::BvhTooDeep` for a tree deeper than the shader's stack.
    pub fn build(
        tris: &[obvhs::triangle::Triangle],
        material: impl Fn(usize) -> u32,
        params: BvhBuildParams,
    ) -> Result<(Blas, Duration), RenderError> {
        let start = Instant::now();
        let bvh = if tris.is_empty() {
            CwBvh::default()
        } else {
            let mut core = Duration::ZERO;
            build_cwbvh_from_tris(tris, params, &mut core)
        };
        let build_time = start.elapsed();
        crate::scene::check_bvh_depth(&bvh)?;
        // Reorder once so leaves index the triangle buffer directly.
        let original = bvh.primitive_indices.clone();
        let triangles = original
            .iter()
            .map(|&i| {
                let t = &tris[i as usize];
                Triangle {
                    v0: t.v0.to_array(),
                    material: material(i as usize),
                    e1: (t.v1 - t.v0).to_array(),
                    _pad0: 0,
                    e2: (t.v2 - t.v0).to_array(),
                    _pad1: 0,
                }
            })
            .collect();
        Ok((
            Blas {
                bvh,
                triangles,
                original,
            },
            build_time,
        ))
    }
}

/// An instance's window of warped shutter fraction x (the camera's lookup fraction,
/// x = (t − open)/(close − open) for scene time t): a ray sees the instance when
/// `start ≤ x < end`, and the instance's table is indexed by the local fraction
/// (x − x0)·`scale`, the same f32 operations as `table_position` of instances.wgsl.
///
/// x lies in [0, 1]: the time sample u is in [0, 1 − 2⁻²⁴], the warps map [0, 1] into
/// itself but round to 1 near it (ease-out's 1 − (1 − u)² is 1 in f32 for the last
/// samples), and the rolling shutter's k·delay + exposure·w can round to 1 or an ulp past
/// it. So the last window's `end` is `f32::MAX` (it includes x = 1 and any round-off past
/// it), and the first window's x0 is 0. The scale is 1/(x1 − x0), taken on the host in
/// f64: a multiplication is correctly rounded on every Vulkan device, a division only to
/// 2.5 ulp, so the product is what keeps the GPU and the CPU equal bit for bit. A
/// continuous path is one window: x0 = 0, scale 1, and (x − 0)·1 = x exactly, so its
/// lookups are today's.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Window {
    /// x0, the window's first fraction.
    pub start: f32,
    /// x1, the next window's x0, or `f32::MAX` for the last window.
    pub end: f32,
    /// 1/(x1 − x0) (1 for an empty shutter).
    pub scale: f32,
}

impl Window {
    /// The whole shutter: [0, 1] and beyond, scale 1.
    pub const WHOLE: Window = Window {
        start: 0.0,
        end: f32::MAX,
        scale: 1.0,
    };

    /// Window `k` of `count` over scene times [`open`, `close`] of a shutter
    /// [`shutter_open`, `shutter_close`]: x0 = (open − shutter_open)/(shutter_close −
    /// shutter_open) in f64, rounded to f32 (0 for the first window), x1 likewise (1 for
    /// the last). An empty shutter (a still frame) is [`Window::WHOLE`].
    pub fn new(k: usize, count: usize, (open, close): (f64, f64), shutter: (f64, f64)) -> Window {
        let span = shutter.1 - shutter.0;
        if span <= 0.0 {
            return Window::WHOLE;
        }
        let fraction = |t: f64| ((t - shutter.0) / span) as f32;
        let x0 = if k == 0 { 0.0 } else { fraction(open) };
        let x1 = if k + 1 == count { 1.0 } else { fraction(close) };
        let width = f64::from(x1) - f64::from(x0);
        Window {
            start: x0,
            end: if k + 1 == count { f32::MAX } else { x1 },
            scale: if width > 0.0 {
                (1.0 / width) as f32
            } else {
                1.0
            },
        }
    }

    /// True when a ray at warped fraction `x` sees the window's instance.
    #[inline(always)]
    pub fn contains(&self, x: f32) -> bool {
        self.start <= x && x < self.end
    }

    /// The local fraction (x − x0)·scale that indexes the window's table.
    #[inline(always)]
    pub fn local(&self, x: f32) -> f32 {
        (x - self.start) * self.scale
    }
}

/// One moving mesh in one window of its shutter: which BLAS, its slots, its material,
/// its window, its table and its box.
#[derive(Clone, Debug)]
pub(crate) struct Instance {
    /// Index into the scene's BLAS list.
    pub blas: usize,
    /// Global slot of the BLAS's slot 0 (slots after the static triangles').
    pub slot_base: u32,
    /// Index into the scene's materials.
    pub material: u32,
    /// `Nearest` or `Linear`.
    pub lookup: Lookup,
    /// The fractions x at which rays see this instance, and its table's local fraction.
    pub window: Window,
    /// world_from_object per entry, relative to the render origin (f64 subtraction, then
    /// f32).
    pub world_from_object: Vec<Mat4>,
    /// The inverse of each entry (inverted in f64, then f32).
    pub object_from_world: Vec<Mat4>,
    /// The motion bounds in render space, rounded outward.
    pub bounds_min: Vec3,
    /// See `bounds_min`.
    pub bounds_max: Vec3,
}

impl Instance {
    /// The instance of a BLAS whose object-space box is `object`, placed by `table` (a
    /// [`FrameTable::Table`]; `Exact` is refused by the caller) over `window`, relative
    /// to `origin`. The motion bounds are the table's: a window's box covers only its
    /// own entries.
    pub fn new(
        blas: usize,
        slot_base: u32,
        material: u32,
        (table, window): (&FrameTable, Window),
        object: &Aabb,
        origin: DVec3,
    ) -> Option<Instance> {
        let FrameTable::Table { table, lookup, .. } = table else {
            return None;
        };
        let world: Vec<DMat4> = table
            .entries()
            .iter()
            .map(|e| e.world_from_camera)
            .collect();
        let bounds = MotionBounds::from_table(&world, object);
        let relative = |m: &DMat4| {
            let mut r = *m;
            r.w_axis -= origin.extend(0.0);
            r
        };
        // Round the box outward by more than the f32 error of placing a vertex.
        let min = bounds.min - origin;
        let max = bounds.max - origin;
        let pad = 1e-5 * (1.0 + min.abs().max(max.abs()).max_element());
        Some(Instance {
            blas,
            slot_base,
            material,
            lookup: *lookup,
            window,
            world_from_object: world.iter().map(|m| relative(m).as_mat4()).collect(),
            object_from_world: world
                .iter()
                .map(|m| relative(m).inverse().as_mat4())
                .collect(),
            bounds_min: (min - DVec3::splat(pad)).as_vec3(),
            bounds_max: (max + DVec3::splat(pad)).as_vec3(),
        })
    }

    /// (world_from_object, object_from_world) at warped shutter fraction `x` (in the
    /// instance's window: the table is indexed by [`Window::local`]).
    pub fn at(&self, x: f32) -> (Mat4, Mat4) {
        let n = self.world_from_object.len();
        if n == 1 {
            return (self.world_from_object[0], self.object_from_world[0]);
        }
        let x = self.window.local(x).clamp(0.0, 1.0);
        let scaled = x * (n - 1) as f32;
        match self.lookup {
            Lookup::Linear => {
                let i0 = (scaled.floor() as usize).min(n - 2);
                let w = scaled - i0 as f32;
                let m = self.world_from_object[i0] * (1.0 - w) + self.world_from_object[i0 + 1] * w;
                (m, affine_inverse(&m))
            }
            _ => {
                let i = ((scaled + 0.5).floor() as usize).min(n - 1);
                (self.world_from_object[i], self.object_from_world[i])
            }
        }
    }
}

/// The inverse of an affine matrix by cofactors, as `affine_inverse` of instances.wgsl
/// computes it: rows (c₁ × c₂, c₂ × c₀, c₀ × c₁)/det of the linear part's columns cᵢ, and
/// the translation −L⁻¹·t.
pub(crate) fn affine_inverse(m: &Mat4) -> Mat4 {
    let (c0, c1, c2) = (
        m.x_axis.truncate(),
        m.y_axis.truncate(),
        m.z_axis.truncate(),
    );
    let r0 = c1.cross(c2);
    let r1 = c2.cross(c0);
    let r2 = c0.cross(c1);
    let inv_det = 1.0 / c0.dot(r0);
    let (r0, r1, r2) = (r0 * inv_det, r1 * inv_det, r2 * inv_det);
    let l = glam::Mat3::from_cols(r0, r1, r2).transpose();
    let t = -(l * m.w_axis.truncate());
    Mat4::from_cols(
        l.x_axis.extend(0.0),
        l.y_axis.extend(0.0),
        l.z_axis.extend(0.0),
        t.extend(1.0),
    )
}

/// The shader's view of the instances: concatenated nodes and triangles (the static
/// tree's first, then each BLAS's) and the records and entries of `common.wgsl`. A scene
/// without instances gets one placeholder record whose box is empty.
pub(crate) struct GpuInstances {
    /// Every tree's nodes, the static tree's first.
    pub nodes: Vec<obvhs::cwbvh::node::CwBvhNode>,
    /// Every tree's triangles, the static triangles first.
    pub triangles: Vec<Triangle>,
    /// One record per instance (or the placeholder).
    pub records: Vec<crate::layout::InstanceRecord>,
    /// Every instance's entries.
    pub entries: Vec<crate::layout::InstanceEntry>,
    /// The top level's nodes (a placeholder with an empty box when it has none).
    pub tlas: Vec<crate::layout::TlasNode>,
}

impl GpuInstances {
    /// Pack `scene`'s trees and instances.
    pub fn new(scene: &crate::scene::Scene) -> GpuInstances {
        let mut nodes = scene.bvh.nodes.clone();
        if nodes.is_empty() {
            // No static triangles: the static tree is one all-zero node, which no ray
            // enters (as the one-element buffer of an empty scene is).
            nodes.push(obvhs::cwbvh::node::CwBvhNode::default());
        }
        let mut triangles = scene.triangles.clone();
        let mut bases = Vec::new();
        for blas in &scene.blases {
            bases.push((nodes.len() as u32, triangles.len() as u32));
            nodes.extend_from_slice(&blas.bvh.nodes);
            triangles.extend_from_slice(&blas.triangles);
        }
        let mut records = Vec::new();
        let mut entries = Vec::new();
        for inst in &scene.instances {
            let (node_base, triangle_base) = bases[inst.blas];
            records.push(crate::layout::InstanceRecord {
                bounds_min: inst.bounds_min.to_array(),
                entry_base: entries.len() as u32,
                bounds_max: inst.bounds_max.to_array(),
                entry_count: inst.world_from_object.len() as u32,
                node_base,
                triangle_base,
                slot_base: inst.slot_base,
                material: inst.material,
                lookup: match inst.lookup {
                    Lookup::Linear => crate::layout::CameraLookup::Linear as u32,
                    _ => crate::layout::CameraLookup::Nearest as u32,
                },
                window_start: inst.window.start,
                window_end: inst.window.end,
                window_scale: inst.window.scale,
            });
            entries.extend(
                inst.world_from_object
                    .iter()
                    .zip(&inst.object_from_world)
                    .map(|(w, o)| crate::layout::InstanceEntry {
                        world_from_object: w.to_cols_array_2d(),
                        object_from_world: o.to_cols_array_2d(),
                    }),
            );
        }
        if records.is_empty() {
            records.push(crate::layout::InstanceRecord {
                bounds_min: [f32::MAX; 3],
                bounds_max: [f32::MIN; 3],
                entry_count: 1,
                slot_base: crate::layout::MISS,
                ..Default::default()
            });
        }
        let mut tlas = scene.tlas.nodes.clone();
        if tlas.is_empty() {
            // No triangles at all: a node no ray meets (the walk then goes to node 1, the end).
            tlas.push(crate::layout::TlasNode {
                bounds_min: [f32::MAX; 3],
                skip: 1,
                bounds_max: [f32::MIN; 3],
                item: crate::layout::TLAS_INNER,
            });
        }
        GpuInstances {
            nodes,
            triangles,
            records,
            entries,
            tlas,
        }
    }
}

/// Object-space f64 triangles as obvhs's f32 triangles.
pub(crate) fn to_f32(tris: &[[DVec3; 3]]) -> Vec<obvhs::triangle::Triangle> {
    tris.iter()
        .map(|t| obvhs::triangle::Triangle {
            v0: Vec3A::from(t[0].as_vec3()),
            v1: Vec3A::from(t[1].as_vec3()),
            v2: Vec3A::from(t[2].as_vec3()),
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use shutter_core::{CameraTable, TransformKey, TransformPath};

    fn instance(lookup: Lookup) -> Instance {
        let keys = [0.0, 1.0].map(|t| TransformKey {
            time: t,
            world_from_object: DMat4::from_translation(DVec3::new(10.0 * t, 0.0, 0.0)),
        });
        let path = TransformPath::new(shutter_core::Scheme::MatrixLerp, &keys).unwrap();
        let table = FrameTable::Table {
            table: CameraTable::uniform(path.as_camera_path(), 0.0, 1.0, 3),
            lookup,
            bound_px: None,
        };
        let object = Aabb {
            min: DVec3::splat(-1.0),
            max: DVec3::splat(1.0),
        };
        Instance::new(
            0,
            0,
            0,
            (&table, Window::WHOLE),
            &object,
            DVec3::new(0.0, 0.0, 5.0),
        )
        .unwrap()
    }

    /// Windows against their closed forms: a shutter [2, 4] cut at 3 and 3.5 gives
    /// x0 = 0, ½, ¾ and scales 2, 4, 4; a ray at a boundary sees the later window only;
    /// the last window takes x = 1 and past it; one window is x itself, bit for bit.
    #[test]
    fn windows_tile_the_fractions() {
        let shutter = (2.0, 4.0);
        let w: Vec<Window> = [(2.0, 3.0), (3.0, 3.5), (3.5, 4.0)]
            .iter()
            .enumerate()
            .map(|(k, &span)| Window::new(k, 3, span, shutter))
            .collect();
        let starts: Vec<f32> = w.iter().map(|w| w.start).collect();
        let scales: Vec<f32> = w.iter().map(|w| w.scale).collect();
        assert_eq!(starts, [0.0, 0.5, 0.75]);
        assert_eq!(scales, [2.0, 4.0, 4.0]);
        assert_eq!((w[0].end, w[1].end, w[2].end), (0.5, 0.75, f32::MAX));
        let seen = |x: f32| -> Vec<usize> { (0..3).filter(|&k| w[k].contains(x)).collect() };
        for (x, k) in [(0.0, 0), (0.4999, 0), (0.5, 1), (0.75, 2), (1.0, 2)] {
            assert_eq!(seen(x), [k], "x = {x}");
        }
        assert_eq!(seen(1.0 + f32::EPSILON), [2]);
        assert_eq!((w[1].local(0.5), w[1].local(0.625)), (0.0, 0.5));
        // A still frame's shutter is one point: the whole window.
        assert_eq!(Window::new(0, 1, (1.0, 1.0), (1.0, 1.0)), Window::WHOLE);
        let whole = Window::new(0, 1, (0.0, 1.0), (0.0, 1.0));
        assert_eq!(whole, Window::WHOLE);
        for bits in (0..=1.0f32.to_bits()).step_by(9973) {
            let x = f32::from_bits(bits);
            assert_eq!(whole.local(x).to_bits(), x.to_bits());
        }
    }

    /// An instance in the second half of the shutter indexes its table by the local
    /// fraction: its entries 0 and 2 at x = ½ and x = 1, the blend between them at ¾.
    #[test]
    fn a_window_indexes_its_table_by_the_local_fraction() {
        let mut i = instance(Lookup::Linear);
        i.window = Window::new(1, 2, (0.5, 1.0), (0.0, 1.0));
        let x_of = |x: f32| i.at(x).0.w_axis.x;
        assert_eq!((x_of(0.5), x_of(1.0)), (0.0, 10.0));
        assert!((x_of(0.75) - 5.0).abs() < 1e-6, "{}", x_of(0.75));
    }

    #[test]
    fn lookups_and_box() {
        let i = instance(Lookup::Linear);
        let (m, inv) = i.at(0.25);
        assert!((m.w_axis.truncate() - Vec3::new(2.5, 0.0, -5.0)).length() < 1e-6);
        assert!((m * inv - Mat4::IDENTITY).abs_diff_eq(Mat4::ZERO, 1e-6));
        let r = Mat4::from_scale_rotation_translation(
            Vec3::new(2.0, 0.5, 3.0),
            glam::Quat::from_rotation_y(0.7),
            Vec3::new(1.0, -2.0, 3.0),
        );
        let err = affine_inverse(&r) * r - Mat4::IDENTITY;
        assert!(err.abs_diff_eq(Mat4::ZERO, 1e-6), "{err}");
        let n = instance(Lookup::Nearest);
        assert_eq!(n.at(0.3).0.w_axis.x, 5.0);
        assert!(i.bounds_min.x <= -1.0 && i.bounds_max.x >= 11.0);
        // A ray down −z at x = 8 meets the box; one at x = 12 misses it.
        let hit_by =
            |o, tmax| crate::tlas::box_hit_by(i.bounds_min, i.bounds_max, o, -Vec3::Z, tmax);
        assert!(hit_by(Vec3::new(8.0, 0.0, 0.0), f32::INFINITY));
        assert!(!hit_by(Vec3::new(12.0, 0.0, 0.0), f32::INFINITY));
        assert!(!hit_by(Vec3::new(8.0, 0.0, 0.0), 1.0));
    }
}
