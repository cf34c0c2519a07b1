//! Host mirrors of the WGSL structs in `shaders/common.wgsl`: same field names, explicit
//! `_pad` fields, and a compile-time size check each.

use bytemuck::{Pod, Zeroable};

/// `STACK_SIZE`: entries of one invocation's traversal stack; the host refuses a BVH
/// deeper than this ([`crate::Scene`] checks it), so the shader never drops a node.
pub const STACK_SIZE: u32 = 32;
/// `TRIANGLE_CHUNK_BITS`: the shader's triangles come [`TRIANGLE_CHUNK`] at a time from
/// [`TRIANGLE_BINDINGS`] storage bindings (2^21 × 48 bytes = 96 MiB each, under
/// lavapipe's 128 MiB binding limit).
pub const TRIANGLE_CHUNK_BITS: u32 = 21;
/// `TRIANGLE_CHUNK`: triangles per binding.
pub const TRIANGLE_CHUNK: u32 = 1 << TRIANGLE_CHUNK_BITS;
/// The triangle bindings (`triangles`, `triangles_1` … `triangles_3`): a scene of up to
/// `TRIANGLE_BINDINGS × TRIANGLE_CHUNK` (8,388,608) triangles binds.
pub const TRIANGLE_BINDINGS: usize = 4;
/// `NODE_ROW_BITS`: the BVH nodes are an `Rgba32Uint` texture of rows of
/// 2^`NODE_ROW_BITS` texels, node i in texels 5i … 5i + 4 (texel k at
/// (k mod 2^bits, k >> bits)); the rows a texture may have (the adapter's
/// `max_texture_dimension_2d`, 16384 on lavapipe: 13.4 M nodes) bound the tree.
pub const NODE_ROW_BITS: u32 = 12;
/// Texels (16 bytes) a CWBVH node takes: 80 bytes.
pub const NODE_TEXELS: u32 = 5;
/// `MAX_WORKGROUP_INVOCATIONS`: the workgroup stack array holds this many traversal
/// stacks, so no kernel's workgroup may be larger.
pub const MAX_WORKGROUP_INVOCATIONS: u32 = 64;
/// `INFINITY` of the shaders: f32::MAX, written where there is no hit (WGSL has no ∞
/// literal); the host maps it back to `f32::INFINITY`.
pub const NO_HIT_DISTANCE: f32 = f32::MAX;

/// `SINGLE_SIDED_BIT`: set in [`Triangle::material`] for a triangle of a single-sided
/// material, which exists only seen from its front: where Möller–Trumbore's determinant
/// e1 · (d × e2) = −d · (e1 × e2) is positive, the ray running against e1 × e2 (glTF 2.0
/// §3.7.2.1's counter-clockwise front; the host stores the triangle so that this holds).
pub const SINGLE_SIDED_BIT: u32 = 0x8000_0000;
/// `MATERIAL_INDEX_MASK`: [`Triangle::material`] without [`SINGLE_SIDED_BIT`], the
/// material index.
pub const MATERIAL_INDEX_MASK: u32 = !SINGLE_SIDED_BIT;

/// `MISS`: a primitive id that means no hit.
pub const MISS: u32 = u32::MAX;
/// `LIGHT_HIT_BIT`: set in a primitive id when a camera ray saw area light `id & !LIGHT_HIT_BIT`.
pub const LIGHT_HIT_BIT: u32 = 0x8000_0000;

/// `FrameParams.mode` and the `RENDER_MODE` override: what the render kernel computes.
#[repr(u32)]
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub enum RenderMode {
    /// `MODE_SHADE`: direct lighting from the sun and the area lights.
    #[default]
    Shade = 0,
    /// `MODE_PRIMARY`: primary rays only (albedo × cos), for throughput measurements.
    Primary = 1,
}

/// `CameraParams.lookup` and the `CAMERA_LOOKUP` override: how a ray gets its camera.
#[repr(u32)]
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub enum CameraLookup {
    /// `LOOKUP_NEAREST`: the table entry nearest in time.
    #[default]
    Nearest = 0,
    /// `LOOKUP_LINEAR`: element-wise blend of two neighbouring table entries.
    Linear = 1,
    /// `EXACT_MATRIX_LERP`: matrix-lerp of the keys, in the shader.
    ExactMatrixLerp = 2,
    /// `EXACT_LOOKAT_LERP`: lookat-lerp of the keys, in the shader.
    ExactLookAtLerp = 3,
    /// `EXACT_TRS_SLERP`: trs-slerp of the keys, in the shader.
    ExactTrsSlerp = 4,
}

/// `CameraParams.warp`: the time warp of the shutter fraction u.
#[repr(u32)]
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub enum WarpCode {
    /// `WARP_LINEAR`: u.
    #[default]
    Linear = 0,
    /// `WARP_EASE_IN`: u².
    EaseIn = 1,
    /// `WARP_EASE_OUT`: 1 − (1 − u)².
    EaseOut = 2,
    /// `WARP_SMOOTHSTEP`: 3u² − 2u³.
    Smoothstep = 3,
    /// `WARP_BIAS`: u^k, k = `CameraParams.warp_exponent`.
    Bias = 4,
}

/// The `SCENE_LIGHTS` override: which light code paths the render kernel keeps.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub struct LightSet {
    /// Bit 0: the scene has area lights.
    pub area: bool,
    /// Bit 1: the scene has a sun.
    pub sun: bool,
}

impl LightSet {
    /// Every light code path (the ray-list kernel, which does not shade).
    pub const ALL: LightSet = LightSet {
        area: true,
        sun: true,
    };

    /// The override's value: bit 0 area lights, bit 1 the sun.
    pub fn bits(self) -> u32 {
        u32::from(self.area) | (u32::from(self.sun) << 1)
    }
}

/// One render-space triangle: v0 and the edges e1 = v1 − v0, e2 = v2 − v0.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq, Pod, Zeroable)]
pub struct Triangle {
    /// First vertex.
    pub v0: [f32; 3],
    /// Material index ([`MATERIAL_INDEX_MASK`]; 0 in a moving mesh's tree, whose
    /// instance holds the index), | [`SINGLE_SIDED_BIT`] for a single-sided triangle.
    pub material: u32,
    /// v1 − v0.
    pub e1: [f32; 3],
    /// Padding.
    pub _pad0: u32,
    /// v2 − v0.
    pub e2: [f32; 3],
    /// Padding.
    pub _pad1: u32,
}
const _: () = assert!(size_of::<Triangle>() == 48);

/// One moving mesh as the shader reads it (`Instance` in common.wgsl): its render-space
/// motion-bounded box, its entries in `instance_entries`, its tree's first node and
/// triangle in the concatenated `nodes` and `triangles`, its first global slot, its
/// material, its lookup (`CameraLookup::Nearest` or `Linear`) and its window of the
/// shutter.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq, Pod, Zeroable)]
pub struct InstanceRecord {
    /// Smallest corner of the motion bounds (render space).
    pub bounds_min: [f32; 3],
    /// First entry in `instance_entries`.
    pub entry_base: u32,
    /// Largest corner of the motion bounds.
    pub bounds_max: [f32; 3],
    /// Number of entries (≥ 1).
    pub entry_count: u32,
    /// The tree's root in `nodes` (node index).
    pub node_base: u32,
    /// The tree's first triangle in `triangles`.
    pub triangle_base: u32,
    /// Global slot of the tree's triangle 0 (after the static triangles').
    pub slot_base: u32,
    /// Material index.
    pub material: u32,
    /// `CameraLookup` code: nearest or linear.
    pub lookup: u32,
    /// x0: the first warped shutter fraction of the instance's window (`Window` in
    /// instance.rs); a ray at fraction x sees the instance when
    /// `window_start ≤ x < window_end`.
    pub window_start: f32,
    /// x1, the window's end (the next window's x0), or `f32::MAX` for the last window.
    pub window_end: f32,
    /// 1/(x1 − x0): the table is indexed by the local fraction (x − x0)·`window_scale`.
    pub window_scale: f32,
}
const _: () = assert!(size_of::<InstanceRecord>() == 64);

/// `TlasNode::item` of an inner node of the top level (`TLAS_INNER` in common.wgsl).
pub const TLAS_INNER: u32 = MISS;
/// `TlasNode::item` of the leaf that stands for the static tree (`TLAS_STATIC`): it is
/// entered without a box test (the static CWBVH tests its own root).
pub const TLAS_STATIC: u32 = MISS - 1;

/// One node of the top level over the instances' motion boxes (`TlasNode` in
/// common.wgsl; built by `crate::tlas::Tlas`), stored depth-first with an escape index
/// (Smits 1998, "Efficiency issues for ray tracing"): a ray that meets an inner node's
/// box goes on to the next node (its first child), otherwise, and after a leaf, to
/// `skip`, the first node after the subtree. No traversal stack is needed.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq, Pod, Zeroable)]
pub struct TlasNode {
    /// Smallest corner of the box (render space): the union of the subtree's motion bounds.
    pub bounds_min: [f32; 3],
    /// The node after this subtree.
    pub skip: u32,
    /// Largest corner of the box.
    pub bounds_max: [f32; 3],
    /// An instance index (a leaf), [`TLAS_STATIC`] or [`TLAS_INNER`].
    pub item: u32,
}
const _: () = assert!(size_of::<TlasNode>() == 32);

/// One entry of an instance's table (`InstanceEntry` in common.wgsl): world_from_object
/// relative to the render origin and its inverse, column-major.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq, Pod, Zeroable)]
pub struct InstanceEntry {
    /// world_from_object columns.
    pub world_from_object: [[f32; 4]; 4],
    /// object_from_world columns.
    pub object_from_world: [[f32; 4]; 4],
}
const _: () = assert!(size_of::<InstanceEntry>() == 128);

/// Diffuse albedo and emission (w unused).
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq, Pod, Zeroable)]
pub struct Material {
    /// Albedo, linear RGB.
    pub albedo: [f32; 4],
    /// Emitted radiance, linear RGB.
    pub emission: [f32; 4],
}
const _: () = assert!(size_of::<Material>() == 32);

/// A one-sided rectangular light in render space.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq, Pod, Zeroable)]
pub struct AreaLight {
    /// Corner.
    pub corner: [f32; 3],
    /// |edge_u × edge_v|.
    pub area: f32,
    /// First edge (w unused).
    pub edge_u: [f32; 4],
    /// Second edge (w unused).
    pub edge_v: [f32; 4],
    /// Unit emitting normal normalize(edge_u × edge_v) (w unused).
    pub normal: [f32; 4],
    /// Emitted radiance (w unused).
    pub emission: [f32; 4],
}
const _: () = assert!(size_of::<AreaLight>() == 80);

/// Per-frame constants.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq, Pod, Zeroable)]
pub struct FrameParams {
    /// Image width.
    pub width: u32,
    /// Image height.
    pub height: u32,
    /// Sampler seed.
    pub seed: u32,
    /// [`RenderMode`] as u32.
    pub mode: u32,
    /// BVH node count (informational).
    pub node_count: u32,
    /// Number of area lights.
    pub light_count: u32,
    /// 1 if the sun is on.
    pub sun_enabled: u32,
    /// Padding.
    pub _pad0: u32,
    /// Sky radiance.
    pub sky: [f32; 4],
    /// Unit direction toward the sun.
    pub sun_direction: [f32; 4],
    /// Sun irradiance.
    pub sun_irradiance: [f32; 4],
}
const _: () = assert!(size_of::<FrameParams>() == 80);

/// Lookup, shutter and warp.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq, Pod, Zeroable)]
pub struct CameraParams {
    /// [`CameraLookup`] as u32.
    pub lookup: u32,
    /// Table entries.
    pub entry_count: u32,
    /// Exact keys.
    pub key_count: u32,
    /// [`WarpCode`] as u32.
    pub warp: u32,
    /// Exponent of WARP_BIAS.
    pub warp_exponent: f32,
    /// Shutter open (key time).
    pub open: f32,
    /// Shutter close (key time).
    pub close: f32,
    /// width / height.
    pub aspect: f32,
    /// Rolling shutter: the shutter fraction by which each sensor row opens after the
    /// previous, readout / height (0 for a global shutter).
    pub row_delay: f32,
    /// Rolling shutter: the fraction of the shutter each row stays open, 1 − readout.
    pub exposure: f32,
    /// Rolling shutter: 1 when the bottom row opens first, else 0.
    pub rows_bottom_up: u32,
    /// The table's vertical fov in degrees when every entry has the same (the kernel
    /// reads `camera_fovs` only when they differ: `CAMERA_FOV_VARIES`).
    pub fov_deg: f32,
}
const _: () = assert!(size_of::<CameraParams>() == 48);

/// A table entry (render space): the camera-to-render matrix's columns 0–3, xyz only,
/// in three `vec4` (48 bytes, three reads a lookup where a whole `mat4x4` and the fov took
/// five). The matrix's last row is not stored: a ray uses `M · (d, 0)`'s xyz and column
/// 3's xyz, which no element of the last row enters; it reads back as (0, 0, 0, 1).
/// Packing, c_j the columns: `[c0.x c0.y c0.z c1.x] [c1.y c1.z c2.x c2.y] [c2.z c3.x c3.y c3.z]`.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq, Pod, Zeroable)]
pub struct CameraEntry {
    /// c0.x, c0.y, c0.z, c1.x.
    pub packed0: [f32; 4],
    /// c1.y, c1.z, c2.x, c2.y.
    pub packed1: [f32; 4],
    /// c2.z, c3.x, c3.y, c3.z.
    pub packed2: [f32; 4],
}
const _: () = assert!(size_of::<CameraEntry>() == 48);

impl CameraEntry {
    /// The entry of a column-major camera-to-render matrix (its last row dropped).
    pub fn from_matrix(m: &[[f32; 4]; 4]) -> CameraEntry {
        let [c0, c1, c2, c3] = m;
        CameraEntry {
            packed0: [c0[0], c0[1], c0[2], c1[0]],
            packed1: [c1[1], c1[2], c2[0], c2[1]],
            packed2: [c2[2], c3[0], c3[1], c3[2]],
        }
    }

    /// The column-major matrix, last row (0, 0, 0, 1) (camera.wgsl `entry_matrix`).
    pub fn matrix(&self) -> [[f32; 4]; 4] {
        let (p0, p1, p2) = (self.packed0, self.packed1, self.packed2);
        [
            [p0[0], p0[1], p0[2], 0.0],
            [p0[3], p1[0], p1[1], 0.0],
            [p1[2], p1[3], p2[0], 0.0],
            [p2[1], p2[2], p2[3], 1.0],
        ]
    }
}

/// A key of the exact evaluation (see `ExactKey` in common.wgsl for the encoding).
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq, Pod, Zeroable)]
pub struct ExactKey {
    /// Scheme-dependent columns.
    pub m: [[f32; 4]; 4],
    /// Rotation quaternion (x, y, z, w) of trs-slerp.
    pub rotation: [f32; 4],
    /// Key time.
    pub time: f32,
    /// Vertical fov, degrees.
    pub fov_deg: f32,
    /// Padding.
    pub _pad0: f32,
    /// Padding.
    pub _pad1: f32,
}
const _: () = assert!(size_of::<ExactKey>() == 96);

/// One dispatch: a tile and a run of consecutive samples.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq, Pod, Zeroable)]
pub struct PassParams {
    /// Tile's first column.
    pub tile_x: u32,
    /// Tile's first row.
    pub tile_y: u32,
    /// Tile width.
    pub tile_width: u32,
    /// Tile height.
    pub tile_height: u32,
    /// First sample index of this dispatch.
    pub sample_index: u32,
    /// Samples of this dispatch: `sample_index .. sample_index + sample_count`.
    pub sample_count: u32,
    /// Workgroup row r renders block row (r · row_stride) mod R of the tile's R block
    /// rows: coprime to R (`row_stride`), so a permutation.
    pub row_stride: u32,
    /// Padding.
    pub _pad2: u32,
}
const _: () = assert!(size_of::<PassParams>() == 32);

/// A ray of the ray-list kernel, in render space. It carries no time: moving meshes are
/// placed at the shutter's opening (fraction 0), on the GPU and in
/// [`crate::trace_rays_cpu`] alike; a time would grow the struct to 48 bytes and the
/// kernel's read, so it waits for a caller that needs it.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq, Pod, Zeroable)]
pub struct TraceRay {
    /// Origin.
    pub origin: [f32; 3],
    /// Largest distance.
    pub tmax: f32,
    /// Direction (unit length for distances in world units).
    pub direction: [f32; 3],
    /// Nonzero: any-hit query.
    pub any_hit: u32,
}
const _: () = assert!(size_of::<TraceRay>() == 32);

/// The result of a `TraceRay`.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq, Pod, Zeroable)]
pub struct TraceHit {
    /// Triangle slot hit, or MISS.
    pub primitive: u32,
    /// Distance (tmax on a miss).
    pub t: f32,
    /// Padding.
    pub _pad0: u32,
    /// Padding.
    pub _pad1: u32,
}
const _: () = assert!(size_of::<TraceHit>() == 16);

/// obvhs `CwBvhNode` is 80 bytes, align 4; the shader reads it as 5 `vec4<u32>`.
const _: () = assert!(size_of::<obvhs::cwbvh::node::CwBvhNode>() == 80);

#[cfg(test)]
mod tests {
    use super::CameraEntry;
    use glam::{Mat4, Quat, Vec3, Vec4};

    /// An affine matrix survives the packing: its last row is (0, 0, 0, 1), and each of
    /// the twelve floats lands where the doc (and camera.wgsl's `entry_matrix`) says.
    #[test]
    fn camera_entries_pack_twelve_floats() {
        let m = Mat4::from_scale_rotation_translation(
            Vec3::new(1.0, 2.0, 0.5),
            Quat::from_axis_angle(Vec3::new(1.0, 2.0, 3.0).normalize(), 0.7),
            Vec3::new(-3.0, 4.0, 1e5),
        );
        let e = CameraEntry::from_matrix(&m.to_cols_array_2d());
        assert_eq!(Mat4::from_cols_array_2d(&e.matrix()), m);
        let c = |j: usize| m.col(j);
        assert_eq!(
            Vec4::from_array(e.packed0),
            Vec4::new(c(0).x, c(0).y, c(0).z, c(1).x)
        );
        assert_eq!(
            Vec4::from_array(e.packed1),
            Vec4::new(c(1).y, c(1).z, c(2).x, c(2).y)
        );
        assert_eq!(
            Vec4::from_array(e.packed2),
            Vec4::new(c(2).z, c(3).x, c(3).y, c(3).z)
        );
    }
}
