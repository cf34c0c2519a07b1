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

/// One moving mesh: which BLAS, its slots, its material, its table and its box.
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
    /// [`FrameTable::Table`]; `Exact` is refused by the caller), relative to `origin`.
    pub fn new(
        blas: usize,
        slot_base: u32,
        material: u32,
        table: &FrameTable,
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
            world_from_object: world.iter().map(|m| relative(m).as_mat4()).collect(),
            object_from_world: world
                .iter()
                .map(|m| relative(m).inverse().as_mat4())
                .collect(),
            bounds_min: (min - DVec3::splat(pad)).as_vec3(),
            bounds_max: (max + DVec3::splat(pad)).as_vec3(),
        })
    }

    /// (world_from_object, object_from_world) at warped shutter fraction `x`.
    pub fn at(&self, x: f32) -> (Mat4, Mat4) {
        let n = self.world_from_object.len();
        if n == 1 {
            return (self.world_from_object[0], self.object_from_world[0]);
        }
        let x = x.clamp(0.0, 1.0);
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
                ..Default::default()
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
        Instance::new(0, 0, 0, &table, &object, DVec3::new(0.0, 0.0, 5.0)).unwrap()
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
