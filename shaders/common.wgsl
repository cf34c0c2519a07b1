// Shutter: structs, constants and bindings shared by every kernel.
//
// Host mirrors: crates/render/src/layout.rs (same field names, `_pad` fields, and a
// size assertion each). The host concatenates common.wgsl, sampling.wgsl, camera.wgsl,
// traverse.wgsl, instances.wgsl, shade.wgsl and counters_off.wgsl, in that order, into
// one module (pipelines.rs SHADER_SOURCE); the benchmark's counting module takes
// counters.wgsl for the last.

// Workgroup size of the pixel kernel, set by the host (crates/render/src/gpu/pipelines.rs).
override WORKGROUP_X: u32 = 8u;
override WORKGROUP_Y: u32 = 8u;
// Workgroup size of the ray-list kernel.
override TRACE_WORKGROUP: u32 = 64u;
// The render kernel's mode (MODE_SHADE or MODE_PRIMARY) and camera lookup (LOOKUP_* or
// EXACT_*), set per pipeline by the host: as constants they let the compiler drop the
// shading and the other lookups' code (llvmpipe compiles every branch otherwise).
// The host keeps FrameParams.mode and CameraParams.lookup equal to them.
override RENDER_MODE: u32 = 0u;
override CAMERA_LOOKUP: u32 = 0u;
// 1: the table's entries differ in fov (camera_fovs); 0: every entry has camera.fov_deg.
override CAMERA_FOV_VARIES: u32 = 1u;
// Which lights the scene has, set per pipeline by the host: bit 0 area lights
// (FrameParams.light_count > 0), bit 1 the sun (FrameParams.sun_enabled ≠ 0).
override SCENE_LIGHTS: u32 = 3u;
// 1 when the scene has moving meshes (instances), 0 otherwise: a static scene's kernel
// folds the instance loop away and traverses its one tree exactly as before.
override SCENE_INSTANCES: u32 = 1u;
// 1 when some triangle is single-sided (SINGLE_SIDED_BIT), 0 otherwise: a scene of
// double-sided triangles folds the facing test of intersect_triangle away.
override SCENE_SINGLE_SIDED: u32 = 1u;

// Parts of the render kernel switched off to measure where its time goes (the benchmark's
// breakdown; 0 in every render): PROFILE_NO_SHADOW_TRACE takes every shadow ray as
// unoccluded without tracing it, PROFILE_NO_TRACE traces nothing (the camera ray's
// direction is accumulated).
override PROFILE: u32 = 0u;
// 1: the traversal stack is a private array instead of the workgroup's (a measured
// choice: the benchmark's breakdown times both; 0 in every render).
override PRIVATE_STACK: u32 = 0u;
const PROFILE_NO_SHADOW_TRACE: u32 = 1u;
const PROFILE_NO_TRACE: u32 = 2u;
// The divergence counters (counters.wgsl; the counting module only): the kernel writes
// the pixel's traversal steps, triangle tests or traversals instead of its radiance.
const PROFILE_COUNT_STEPS: u32 = 4u;
const PROFILE_COUNT_TESTS: u32 = 8u;
const PROFILE_COUNT_TRAVERSALS: u32 = 16u;
const PROFILE_COUNTS: u32 = 28u;

// 1 when the scene's triangles span more than one binding (TRIANGLE_CHUNK): the kernel
// then picks the chunk per triangle; 0 folds triangle_at to the first binding.
override SPLIT_TRIANGLES: u32 = 0u;
// Triangles per binding: 2^21 × 48 bytes = 96 MiB.
const TRIANGLE_CHUNK_BITS: u32 = 21u;
const TRIANGLE_CHUNK: u32 = 2097152u;
// Texels a row of the node texture: 2^NODE_ROW_BITS (layout.rs NODE_ROW_BITS).
const NODE_ROW_BITS: u32 = 12u;

// A primitive id that means "no hit".
const MISS: u32 = 0xffffffffu;
// Set in a primitive id when a camera ray hit area light number (id & ~LIGHT_HIT_BIT).
const LIGHT_HIT_BIT: u32 = 0x80000000u;
// Set in Triangle.material for a single-sided triangle: it exists only seen from its
// front, where Möller–Trumbore's det = −d · (e1 × e2) > 0. The material index is the
// word without it (MATERIAL_INDEX_MASK).
const SINGLE_SIDED_BIT: u32 = 0x80000000u;
const MATERIAL_INDEX_MASK: u32 = 0x7fffffffu;
// Depth of the traversal stack; obvhs's CwBvh::validate asserts the tree is shallower.
const STACK_SIZE: u32 = 32u;
// Most invocations in a workgroup (host: MAX_WORKGROUP_INVOCATIONS in layout.rs).
const MAX_WORKGROUP_INVOCATIONS: u32 = 64u;
const WORKGROUP_STACK_ENTRIES: u32 = MAX_WORKGROUP_INVOCATIONS * STACK_SIZE;
// obvhs's node test clamps the entry distance to this (cwbvh/node.rs EPSILON).
const BOX_EPSILON: f32 = 0.0001;
// |x| <= this is treated as zero when inverting a direction (obvhs ray.rs safe_inverse).
const INVERSE_EPSILON: f32 = 1.1920929e-7;
const PI: f32 = 3.14159265358979323846;
const NO_HIT_DISTANCE: f32 = 3.40282347e+38;

// FrameParams.mode
const MODE_SHADE: u32 = 0u;
const MODE_PRIMARY: u32 = 1u;

// CameraParams.lookup
const LOOKUP_NEAREST: u32 = 0u;
const LOOKUP_LINEAR: u32 = 1u;
const EXACT_MATRIX_LERP: u32 = 2u;
const EXACT_LOOKAT_LERP: u32 = 3u;
const EXACT_TRS_SLERP: u32 = 4u;

// CameraParams.warp
const WARP_LINEAR: u32 = 0u;
const WARP_EASE_IN: u32 = 1u;
const WARP_EASE_OUT: u32 = 2u;
const WARP_SMOOTHSTEP: u32 = 3u;
const WARP_BIAS: u32 = 4u;

// One triangle in render space (camera-world: world minus the camera's mid-shutter eye),
// stored as v0 and the edges e1 = v1 − v0, e2 = v2 − v0, in BVH leaf order.
struct Triangle {
    v0: vec3<f32>,
    // Material index | SINGLE_SIDED_BIT (the index is 0 in a moving mesh's tree).
    material: u32,
    e1: vec3<f32>,
    _pad0: u32,
    e2: vec3<f32>,
    _pad1: u32,
}

// Diffuse albedo and emitted radiance, linear RGB (w unused).
struct Material {
    albedo: vec4<f32>,
    emission: vec4<f32>,
}

// A one-sided rectangle corner + a·edge_u + b·edge_v emitting toward `normal`.
struct AreaLight {
    corner: vec3<f32>,
    area: f32,
    edge_u: vec4<f32>,
    edge_v: vec4<f32>,
    normal: vec4<f32>,
    emission: vec4<f32>,
}

// Per-frame constants.
struct FrameParams {
    width: u32,
    height: u32,
    seed: u32,
    mode: u32,
    node_count: u32,
    light_count: u32,
    sun_enabled: u32,
    _pad0: u32,
    sky: vec4<f32>,
    // Unit direction toward the sun.
    sun_direction: vec4<f32>,
    sun_irradiance: vec4<f32>,
}

// How a ray gets its camera: the lookup, the shutter and its warp.
struct CameraParams {
    lookup: u32,
    entry_count: u32,
    key_count: u32,
    warp: u32,
    // Exponent of the bias warp: u^warp_exponent.
    warp_exponent: f32,
    open: f32,
    close: f32,
    aspect: f32,
    // Rolling shutter: sensor row k sees shutter fraction k·row_delay + exposure·w
    // (row_delay = readout / height, exposure = 1 − readout; 0 and 1 for a global shutter).
    row_delay: f32,
    exposure: f32,
    // 1: the bottom image row is sensor row 0.
    rows_bottom_up: u32,
    // The table's fov (degrees) when every entry has it (CAMERA_FOV_VARIES = 0).
    fov_deg: f32,
}

// Table entry i at x_i = i / (N − 1) of the shutter: the camera-to-world's columns c0..c3,
// xyz only (its last row enters nothing a ray uses): [c0.xyz c1.x] [c1.yz c2.xy] [c2.z c3.xyz]
// (layout.rs CameraEntry; camera.wgsl entry_matrix).
struct CameraEntry {
    packed0: vec4<f32>,
    packed1: vec4<f32>,
    packed2: vec4<f32>,
}

// A key of the exact in-shader evaluation. `m` holds, by scheme:
// matrix-lerp: world_from_camera; lookat-lerp: columns eye, look, up (w unused);
// trs-slerp: columns 0..2 the stretch S, column 3 the translation T, and `rotation` R
// as a quaternion (x, y, z, w) with signs flipped so consecutive keys have dot ≥ 0.
struct ExactKey {
    m: mat4x4<f32>,
    rotation: vec4<f32>,
    time: f32,
    fov_deg: f32,
    _pad0: f32,
    _pad1: f32,
}

// One dispatch: a tile of the image and its samples sample_index .. + sample_count.
struct PassParams {
    tile_x: u32,
    tile_y: u32,
    tile_width: u32,
    tile_height: u32,
    sample_index: u32,
    sample_count: u32,
    row_stride: u32,
    _pad2: u32,
}

// A ray of the ray-list kernel (render space). any_hit ≠ 0: shadow-ray query.
struct TraceRay {
    origin: vec3<f32>,
    tmax: f32,
    direction: vec3<f32>,
    any_hit: u32,
}

// Its result: the hit triangle's slot (MISS if none) and distance.
struct TraceHit {
    primitive: u32,
    t: f32,
    _pad0: u32,
    _pad1: u32,
}

// One moving mesh (crates/render/src/instance.rs): its render-space motion-bounded box,
// its entries, its tree's root node and first triangle in `nodes` and `triangles`, the
// global slot of its triangle 0, its material and its lookup (LOOKUP_NEAREST or
// LOOKUP_LINEAR). A scene without instances has one placeholder with an empty box.
struct InstanceRecord {
    bounds_min: vec3<f32>,
    entry_base: u32,
    bounds_max: vec3<f32>,
    entry_count: u32,
    node_base: u32,
    triangle_base: u32,
    slot_base: u32,
    material: u32,
    lookup: u32,
    // The instance's window of warped shutter fraction x (layout.rs InstanceRecord): seen
    // when window_start <= x < window_end (f32 max for the last window), its table
    // indexed by (x - window_start) * window_scale.
    window_start: f32,
    window_end: f32,
    window_scale: f32,
}

// One table entry of an instance: world_from_object relative to the render origin and
// its inverse (taken in f64 on the host).
struct InstanceEntry {
    world_from_object: mat4x4<f32>,
    object_from_world: mat4x4<f32>,
}

// One node of the top level over the instances' motion boxes (layout.rs TlasNode):
// depth-first, `skip` the node after its subtree; `item` an instance index, TLAS_STATIC
// (the static tree, entered without a box test) or TLAS_INNER.
struct TlasNode {
    bounds_min: vec3<f32>,
    skip: u32,
    bounds_max: vec3<f32>,
    item: u32,
}
const TLAS_INNER: u32 = 0xffffffffu;
const TLAS_STATIC: u32 = 0xfffffffeu;

// Scene: one update per scene.
// The BVH nodes (CWBVH, 80 bytes = 5 texels each) in an Rgba32Uint texture of rows of
// 2^NODE_ROW_BITS texels: texel k at (k mod 2^bits, k >> bits) (traverse.wgsl node_texel).
// A texture rather than a storage buffer: on llvmpipe its texel fetch is cheaper than a
// storage read (0–11% less CPU time on primary rays by run, docs/bench/lit-kernel.md), on GPUs
// it is the classic path for BVH nodes (Aila and Laine 2009), and its size is bounded by
// the texture's rows rather than by the storage binding (128 MiB on lavapipe).
@group(0) @binding(0) var nodes: texture_2d<u32>;
// Triangles TRIANGLE_CHUNK at a time across four bindings (a storage binding holds at
// most 128 MiB on lavapipe): global triangle i is chunk i / TRIANGLE_CHUNK, element
// i % TRIANGLE_CHUNK (triangle_at in traverse.wgsl). Unused chunks hold one dummy.
@group(0) @binding(1) var<storage, read> triangles: array<Triangle>;
@group(0) @binding(6) var<storage, read> triangles_1: array<Triangle>;
@group(0) @binding(7) var<storage, read> triangles_2: array<Triangle>;
@group(0) @binding(8) var<storage, read> triangles_3: array<Triangle>;
@group(0) @binding(2) var<storage, read> materials: array<Material>;
@group(0) @binding(3) var<storage, read> lights: array<AreaLight>;
@group(0) @binding(4) var<storage, read> instances: array<InstanceRecord>;
@group(0) @binding(5) var<storage, read> instance_entries: array<InstanceEntry>;
@group(0) @binding(9) var<storage, read> tlas: array<TlasNode>;
// Frame: camera and settings.
@group(1) @binding(0) var<uniform> frame: FrameParams;
@group(1) @binding(1) var<uniform> camera: CameraParams;
@group(1) @binding(2) var<storage, read> camera_entries: array<CameraEntry>;
@group(1) @binding(3) var<storage, read> camera_keys: array<ExactKey>;
// Entry i's fov (degrees), read only when CAMERA_FOV_VARIES.
@group(1) @binding(4) var<storage, read> camera_fovs: array<f32>;
// Pass: one dispatch (dynamic offset into the pass table) and the tile's accumulators.
@group(2) @binding(0) var<uniform> pass_params: PassParams;
// rgb: sum of samples; w: distance of sample 0's hit (NO_HIT_DISTANCE on a miss).
@group(2) @binding(1) var<storage, read_write> accum: array<vec4<f32>>;
// Primitive slot hit by sample 0 (MISS, or LIGHT_HIT_BIT | light).
@group(2) @binding(2) var<storage, read_write> first_hit: array<u32>;
// Ray list (tests and benchmarks).
@group(3) @binding(0) var<storage, read> trace_rays_in: array<TraceRay>;
@group(3) @binding(1) var<storage, read_write> trace_hits_out: array<TraceHit>;
