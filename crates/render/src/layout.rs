//! Host mirrors of the WGSL structs in `shaders/common.wgsl`: same field names, explicit
//! `_pad` fields, and a compile-time size check each.

use bytemuck::{Pod, Zeroable};

/// `MISS`: a primitive id that means no hit.
pub const MISS: u32 = u32::MAX;
/// `LIGHT_HIT_BIT`: set in a primitive id when a camera ray saw area light `id & !LIGHT_HIT_BIT`.
pub const LIGHT_HIT_BIT: u32 = 0x8000_0000;

/// `FrameParams.mode`: full direct lighting.
pub const MODE_SHADE: u32 = 0;
/// `FrameParams.mode`: primary rays only (albedo × cos), for throughput measurements.
pub const MODE_PRIMARY: u32 = 1;

/// `CameraParams.lookup` values.
pub const LOOKUP_NEAREST: u32 = 0;
/// Linear blend of two table entries.
pub const LOOKUP_LINEAR: u32 = 1;
/// Exact matrix-lerp in the shader.
pub const EXACT_MATRIX_LERP: u32 = 2;
/// Exact lookat-lerp in the shader.
pub const EXACT_LOOKAT_LERP: u32 = 3;
/// Exact trs-slerp in the shader.
pub const EXACT_TRS_SLERP: u32 = 4;

/// `CameraParams.warp` values.
pub const WARP_LINEAR: u32 = 0;
/// u².
pub const WARP_EASE_IN: u32 = 1;
/// 1 − (1 − u)².
pub const WARP_EASE_OUT: u32 = 2;
/// 3u² − 2u³.
pub const WARP_SMOOTHSTEP: u32 = 3;
/// u^k.
pub const WARP_BIAS: u32 = 4;

/// One render-space triangle: v0 and the edges e1 = v1 − v0, e2 = v2 − v0.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq, Pod, Zeroable)]
pub struct Triangle {
    /// First vertex.
    pub v0: [f32; 3],
    /// Material index.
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
    /// MODE_SHADE or MODE_PRIMARY.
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
    /// LOOKUP_* or EXACT_*.
    pub lookup: u32,
    /// Table entries.
    pub entry_count: u32,
    /// Exact keys.
    pub key_count: u32,
    /// WARP_*.
    pub warp: u32,
    /// Exponent of WARP_BIAS.
    pub warp_exponent: f32,
    /// Shutter open (key time).
    pub open: f32,
    /// Shutter close (key time).
    pub close: f32,
    /// width / height.
    pub aspect: f32,
}
const _: () = assert!(size_of::<CameraParams>() == 32);

/// A table entry (render space).
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq, Pod, Zeroable)]
pub struct CameraEntry {
    /// Column-major camera-to-render matrix.
    pub world_from_camera: [[f32; 4]; 4],
    /// Vertical fov, degrees.
    pub fov_deg: f32,
    /// Padding.
    pub _pad0: f32,
    /// Padding.
    pub _pad1: f32,
    /// Padding.
    pub _pad2: f32,
}
const _: () = assert!(size_of::<CameraEntry>() == 80);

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

/// One dispatch: a tile and a sample index.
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
    /// Sample index of this dispatch.
    pub sample_index: u32,
    /// Padding.
    pub _pad0: u32,
    /// Padding.
    pub _pad1: u32,
    /// Padding.
    pub _pad2: u32,
}
const _: () = assert!(size_of::<PassParams>() == 32);

/// A ray of the ray-list kernel, in render space.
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
