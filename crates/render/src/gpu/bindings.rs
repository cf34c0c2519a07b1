//! One host type per WGSL bind group (`@group(n)` in `shaders/common.wgsl`): each holds
//! its buffers, makes its layout and binds them, with every binding number written once
//! (`BINDINGS`, which the naga test checks against the shader's globals by name).

use std::num::NonZeroU64;

use obvhs::cwbvh::node::CwBvhNode;
use wgpu::util::DeviceExt;

use crate::error::RenderError;
use crate::instance::GpuInstances;
use crate::layout::{
    self, CameraEntry, CameraParams, ExactKey, FrameParams, PassParams, TraceHit, TraceRay,
    Triangle,
};
use crate::layout::{InstanceEntry, InstanceRecord, TlasNode, TRIANGLE_BINDINGS, TRIANGLE_CHUNK};
use crate::layout::{NODE_ROW_BITS, NODE_TEXELS};
use crate::scene::Scene;
use crate::twin::CameraTwin;

fn size_of_u64<T>() -> u64 {
    size_of::<T>() as u64
}

fn storage_entry(binding: u32, read_only: bool, min: u64) -> wgpu::BindGroupLayoutEntry {
    wgpu::BindGroupLayoutEntry {
        binding,
        visibility: wgpu::ShaderStages::COMPUTE,
        ty: wgpu::BindingType::Buffer {
            ty: wgpu::BufferBindingType::Storage { read_only },
            has_dynamic_offset: false,
            min_binding_size: NonZeroU64::new(min),
        },
        count: None,
    }
}

fn uniform_entry(binding: u32, dynamic: bool, size: u64) -> wgpu::BindGroupLayoutEntry {
    wgpu::BindGroupLayoutEntry {
        binding,
        visibility: wgpu::ShaderStages::COMPUTE,
        ty: wgpu::BindingType::Buffer {
            ty: wgpu::BufferBindingType::Uniform,
            has_dynamic_offset: dynamic,
            min_binding_size: NonZeroU64::new(size),
        },
        count: None,
    }
}

fn layout(
    device: &wgpu::Device,
    label: &str,
    entries: &[wgpu::BindGroupLayoutEntry],
) -> wgpu::BindGroupLayout {
    device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
        label: Some(label),
        entries,
    })
}

fn bind(
    device: &wgpu::Device,
    label: &str,
    layout: &wgpu::BindGroupLayout,
    resources: &[(u32, wgpu::BindingResource<'_>)],
) -> wgpu::BindGroup {
    let entries: Vec<wgpu::BindGroupEntry> = resources
        .iter()
        .map(|(binding, resource)| wgpu::BindGroupEntry {
            binding: *binding,
            resource: resource.clone(),
        })
        .collect();
    device.create_bind_group(&wgpu::BindGroupDescriptor {
        label: Some(label),
        layout,
        entries: &entries,
    })
}

/// A storage buffer with at least one element (bindings cannot be empty).
fn storage_buffer<T: bytemuck::Pod + Default>(
    device: &wgpu::Device,
    label: &str,
    data: &[T],
) -> wgpu::Buffer {
    let dummy = [T::default()];
    let data = if data.is_empty() { &dummy[..] } else { data };
    device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
        label: Some(label),
        contents: bytemuck::cast_slice(data),
        usage: wgpu::BufferUsages::STORAGE,
    })
}

fn uniform_buffer(device: &wgpu::Device, label: &str, bytes: &[u8]) -> wgpu::Buffer {
    device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
        label: Some(label),
        contents: bytes,
        usage: wgpu::BufferUsages::UNIFORM,
    })
}

/// A binding of a group: (WGSL name, `@binding(n)`).
pub(crate) type Binding = (&'static str, u32);

/// `@group(0)`: the scene (BVH nodes, triangles in leaf order, materials, area lights,
/// and the moving meshes: every object-space tree's nodes and triangles follow the
/// static tree's in `nodes` and `triangles`, with the instance records and their table
/// entries, `crate::instance`).
pub(crate) struct SceneGroup {
    nodes: wgpu::Texture,
    /// The triangles in chunks of `TRIANGLE_CHUNK` (a dummy where a chunk is unused).
    triangles: [wgpu::Buffer; TRIANGLE_BINDINGS],
    materials: wgpu::Buffer,
    lights: wgpu::Buffer,
    instances: wgpu::Buffer,
    instance_entries: wgpu::Buffer,
    tlas: wgpu::Buffer,
}

impl SceneGroup {
    /// `@group(0)`.
    pub const GROUP: u32 = 0;
    /// (WGSL name, binding).
    pub const BINDINGS: [Binding; 10] = [
        ("nodes", 0),
        ("triangles", 1),
        ("materials", 2),
        ("lights", 3),
        ("instances", 4),
        ("instance_entries", 5),
        ("triangles_1", 6),
        ("triangles_2", 7),
        ("triangles_3", 8),
        ("tlas", 9),
    ];

    pub fn layout(device: &wgpu::Device) -> wgpu::BindGroupLayout {
        let b = Self::BINDINGS;
        layout(
            device,
            "scene",
            &[
                texture_entry(b[0].1),
                storage_entry(b[1].1, true, size_of_u64::<Triangle>()),
                storage_entry(b[2].1, true, size_of_u64::<layout::Material>()),
                storage_entry(b[3].1, true, size_of_u64::<layout::AreaLight>()),
                storage_entry(b[4].1, true, size_of_u64::<InstanceRecord>()),
                storage_entry(b[5].1, true, size_of_u64::<InstanceEntry>()),
                storage_entry(b[6].1, true, size_of_u64::<Triangle>()),
                storage_entry(b[7].1, true, size_of_u64::<Triangle>()),
                storage_entry(b[8].1, true, size_of_u64::<Triangle>()),
                storage_entry(b[9].1, true, size_of_u64::<TlasNode>()),
            ],
        )
    }

    /// Upload a scene's buffers; also says whether its triangles span more than one
    /// binding (the `SPLIT_TRIANGLES` override).
    ///
    /// # Errors
    /// `RenderError::Gpu` when the triangles exceed the bindings ([`check_triangle_count`])
    /// or the nodes the node texture ([`check_node_count`]).
    pub fn upload(
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        scene: &Scene,
    ) -> Result<(SceneGroup, bool), RenderError> {
        let packed = GpuInstances::new(scene);
        check_triangle_count(packed.triangles.len())?;
        let mut chunks = packed.triangles.chunks(TRIANGLE_CHUNK as usize);
        let triangles = std::array::from_fn(|_| {
            storage_buffer(device, "triangles", chunks.next().unwrap_or(&[]))
        });
        let split = packed.triangles.len() > TRIANGLE_CHUNK as usize;
        let group = SceneGroup {
            nodes: node_texture(device, queue, &packed.nodes)?,
            triangles,
            materials: storage_buffer(device, "materials", &scene.materials),
            lights: storage_buffer(device, "lights", &scene.lights),
            instances: storage_buffer(device, "instances", &packed.records),
            instance_entries: storage_buffer(device, "instance entries", &packed.entries),
            tlas: storage_buffer(device, "tlas", &packed.tlas),
        };
        Ok((group, split))
    }

    pub fn bind(&self, device: &wgpu::Device, layout: &wgpu::BindGroupLayout) -> wgpu::BindGroup {
        let b = Self::BINDINGS;
        bind(
            device,
            "scene",
            layout,
            &[
                (
                    b[0].1,
                    wgpu::BindingResource::TextureView(
                        &self
                            .nodes
                            .create_view(&wgpu::TextureViewDescriptor::default()),
                    ),
                ),
                (b[1].1, self.triangles[0].as_entire_binding()),
                (b[2].1, self.materials.as_entire_binding()),
                (b[3].1, self.lights.as_entire_binding()),
                (b[4].1, self.instances.as_entire_binding()),
                (b[5].1, self.instance_entries.as_entire_binding()),
                (b[6].1, self.triangles[1].as_entire_binding()),
                (b[7].1, self.triangles[2].as_entire_binding()),
                (b[8].1, self.triangles[3].as_entire_binding()),
                (b[9].1, self.tlas.as_entire_binding()),
            ],
        )
    }
}

fn texture_entry(binding: u32) -> wgpu::BindGroupLayoutEntry {
    wgpu::BindGroupLayoutEntry {
        binding,
        visibility: wgpu::ShaderStages::COMPUTE,
        ty: wgpu::BindingType::Texture {
            sample_type: wgpu::TextureSampleType::Uint,
            view_dimension: wgpu::TextureViewDimension::D2,
            multisampled: false,
        },
        count: None,
    }
}

const _: () = assert!(size_of::<CwBvhNode>() == 16 * NODE_TEXELS as usize);

/// The rows of the node texture that `nodes` nodes take (at least one).
fn node_rows(nodes: usize) -> usize {
    (nodes * NODE_TEXELS as usize)
        .max(1)
        .div_ceil(1 << NODE_ROW_BITS)
}

/// Refuse a tree whose node texture would have more rows than the adapter's
/// `max_texture_dimension_2d` (`max_rows`).
pub(crate) fn check_node_count(nodes: usize, max_rows: u32) -> Result<(), RenderError> {
    if node_rows(nodes) > max_rows as usize {
        let most = (max_rows as usize) << NODE_ROW_BITS;
        return Err(RenderError::Gpu(format!(
            "{nodes} BVH nodes: the GPU path's node texture holds at most {} ({max_rows} rows of {} texels, {NODE_TEXELS} a node); render on the CPU reference (--device cpu)",
            most / NODE_TEXELS as usize,
            1u32 << NODE_ROW_BITS
        )));
    }
    Ok(())
}

/// The nodes as an `Rgba32Uint` texture (`layout::NODE_ROW_BITS`): node i in texels
/// 5i … 5i + 4, rows of 2^`NODE_ROW_BITS` texels, the last row padded with zeros.
///
/// # Errors
/// `RenderError::Gpu` when the tree needs more rows than the adapter allows
/// ([`check_node_count`]).
fn node_texture(
    device: &wgpu::Device,
    queue: &wgpu::Queue,
    nodes: &[CwBvhNode],
) -> Result<wgpu::Texture, RenderError> {
    check_node_count(nodes.len(), device.limits().max_texture_dimension_2d)?;
    let width = 1usize << NODE_ROW_BITS;
    let height = node_rows(nodes.len());
    let mut bytes = vec![0u8; width * height * 16];
    let node_bytes: &[u8] = bytemuck::cast_slice(nodes);
    bytes[..node_bytes.len()].copy_from_slice(node_bytes);
    Ok(device.create_texture_with_data(
        queue,
        &wgpu::TextureDescriptor {
            label: Some("cwbvh nodes"),
            size: wgpu::Extent3d {
                width: width as u32,
                height: height as u32,
                depth_or_array_layers: 1,
            },
            mip_level_count: 1,
            sample_count: 1,
            dimension: wgpu::TextureDimension::D2,
            format: wgpu::TextureFormat::Rgba32Uint,
            usage: wgpu::TextureUsages::TEXTURE_BINDING,
            view_formats: &[],
        },
        wgpu::util::TextureDataOrder::LayerMajor,
        &bytes,
    ))
}

/// Refuse more triangles than the triangle bindings hold (`TRIANGLE_BINDINGS` ×
/// `TRIANGLE_CHUNK`): the rest would not be read.
pub(crate) fn check_triangle_count(n: usize) -> Result<(), RenderError> {
    let most = TRIANGLE_BINDINGS * TRIANGLE_CHUNK as usize;
    if n > most {
        return Err(RenderError::Gpu(format!(
            "{n} triangles: the GPU path binds at most {most}; render on the CPU reference (--device cpu)"
        )));
    }
    Ok(())
}

/// `@group(1)`: the frame (its constants, the camera parameters, table and keys).
pub(crate) struct FrameGroup {
    frame: wgpu::Buffer,
    camera: wgpu::Buffer,
    camera_entries: wgpu::Buffer,
    camera_keys: wgpu::Buffer,
    camera_fovs: wgpu::Buffer,
}

impl FrameGroup {
    /// `@group(1)`.
    pub const GROUP: u32 = 1;
    /// (WGSL name, binding).
    pub const BINDINGS: [Binding; 5] = [
        ("frame", 0),
        ("camera", 1),
        ("camera_entries", 2),
        ("camera_keys", 3),
        ("camera_fovs", 4),
    ];

    pub fn layout(device: &wgpu::Device) -> wgpu::BindGroupLayout {
        let b = Self::BINDINGS;
        layout(
            device,
            "frame",
            &[
                uniform_entry(b[0].1, false, size_of_u64::<FrameParams>()),
                uniform_entry(b[1].1, false, size_of_u64::<CameraParams>()),
                storage_entry(b[2].1, true, size_of_u64::<CameraEntry>()),
                storage_entry(b[3].1, true, size_of_u64::<ExactKey>()),
                storage_entry(b[4].1, true, size_of_u64::<f32>()),
            ],
        )
    }

    pub fn upload(device: &wgpu::Device, frame: &FrameParams, camera: &CameraTwin) -> FrameGroup {
        FrameGroup {
            frame: uniform_buffer(device, "frame", bytemuck::bytes_of(frame)),
            camera: uniform_buffer(device, "camera", bytemuck::bytes_of(camera.params())),
            camera_entries: storage_buffer(device, "camera table", camera.entries()),
            camera_keys: storage_buffer(device, "camera keys", camera.keys()),
            camera_fovs: storage_buffer(device, "camera fovs", camera.fovs()),
        }
    }

    pub fn bind(&self, device: &wgpu::Device, layout: &wgpu::BindGroupLayout) -> wgpu::BindGroup {
        let b = Self::BINDINGS;
        bind(
            device,
            "frame",
            layout,
            &[
                (b[0].1, self.frame.as_entire_binding()),
                (b[1].1, self.camera.as_entire_binding()),
                (b[2].1, self.camera_entries.as_entire_binding()),
                (b[3].1, self.camera_keys.as_entire_binding()),
                (b[4].1, self.camera_fovs.as_entire_binding()),
            ],
        )
    }
}

/// Bytes a pixel takes in `accum` (vec4<f32>: rgb sum, distance).
pub(crate) const ACCUM_BYTES: u64 = 16;
/// Bytes a pixel takes in `first_hit` (u32).
pub(crate) const FIRST_HIT_BYTES: u64 = 4;

/// `@group(2)`: one dispatch's tile and sample (a dynamic offset into a table of
/// `PassParams`), and the tile's accumulator and first hits.
pub(crate) struct PassGroup {
    pub pass_params: wgpu::Buffer,
    pub accum: wgpu::Buffer,
    pub first_hit: wgpu::Buffer,
}

impl PassGroup {
    /// `@group(2)`.
    pub const GROUP: u32 = 2;
    /// (WGSL name, binding).
    pub const BINDINGS: [Binding; 3] = [("pass_params", 0), ("accum", 1), ("first_hit", 2)];

    pub fn layout(device: &wgpu::Device) -> wgpu::BindGroupLayout {
        let b = Self::BINDINGS;
        layout(
            device,
            "pass",
            &[
                uniform_entry(b[0].1, true, size_of_u64::<PassParams>()),
                storage_entry(b[1].1, false, ACCUM_BYTES),
                storage_entry(b[2].1, false, FIRST_HIT_BYTES),
            ],
        )
    }

    /// Buffers for `passes` dispatches of `stride` bytes each, over tiles of at most
    /// `tile_pixels` pixels.
    pub fn create(device: &wgpu::Device, tile_pixels: u64, stride: u64, passes: u64) -> PassGroup {
        let buffer = |label: &str, size: u64, usage: wgpu::BufferUsages| {
            device.create_buffer(&wgpu::BufferDescriptor {
                label: Some(label),
                size,
                usage,
                mapped_at_creation: false,
            })
        };
        let out = wgpu::BufferUsages::STORAGE | wgpu::BufferUsages::COPY_SRC;
        PassGroup {
            pass_params: buffer(
                "pass table",
                stride * passes,
                wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST,
            ),
            accum: buffer("accumulator", tile_pixels * ACCUM_BYTES, out),
            first_hit: buffer("first hit", tile_pixels * FIRST_HIT_BYTES, out),
        }
    }

    pub fn bind(&self, device: &wgpu::Device, layout: &wgpu::BindGroupLayout) -> wgpu::BindGroup {
        let b = Self::BINDINGS;
        let pass = wgpu::BindingResource::Buffer(wgpu::BufferBinding {
            buffer: &self.pass_params,
            offset: 0,
            size: NonZeroU64::new(size_of_u64::<PassParams>()),
        });
        bind(
            device,
            "pass",
            layout,
            &[
                (b[0].1, pass),
                (b[1].1, self.accum.as_entire_binding()),
                (b[2].1, self.first_hit.as_entire_binding()),
            ],
        )
    }
}

/// `@group(3)`: the ray-list kernel's rays in and hits out.
pub(crate) struct RayGroup {
    pub rays: wgpu::Buffer,
    pub hits: wgpu::Buffer,
}

impl RayGroup {
    /// `@group(3)`.
    pub const GROUP: u32 = 3;
    /// (WGSL name, binding).
    pub const BINDINGS: [Binding; 2] = [("trace_rays_in", 0), ("trace_hits_out", 1)];

    pub fn layout(device: &wgpu::Device) -> wgpu::BindGroupLayout {
        let b = Self::BINDINGS;
        layout(
            device,
            "rays",
            &[
                storage_entry(b[0].1, true, size_of_u64::<TraceRay>()),
                storage_entry(b[1].1, false, size_of_u64::<TraceHit>()),
            ],
        )
    }

    pub fn upload(device: &wgpu::Device, rays: &[TraceRay]) -> RayGroup {
        RayGroup {
            rays: storage_buffer(device, "rays", rays),
            hits: device.create_buffer(&wgpu::BufferDescriptor {
                label: Some("hits"),
                size: (rays.len().max(1) * size_of::<TraceHit>()) as u64,
                usage: wgpu::BufferUsages::STORAGE | wgpu::BufferUsages::COPY_SRC,
                mapped_at_creation: false,
            }),
        }
    }

    pub fn bind(&self, device: &wgpu::Device, layout: &wgpu::BindGroupLayout) -> wgpu::BindGroup {
        let b = Self::BINDINGS;
        bind(
            device,
            "rays",
            layout,
            &[
                (b[0].1, self.rays.as_entire_binding()),
                (b[1].1, self.hits.as_entire_binding()),
            ],
        )
    }
}

/// Each host type's group and bindings, for the naga contract test.
#[cfg(test)]
pub(crate) const GROUPS: [(&str, u32, &[Binding]); 4] = [
    ("scene", SceneGroup::GROUP, &SceneGroup::BINDINGS),
    ("frame", FrameGroup::GROUP, &FrameGroup::BINDINGS),
    ("pass", PassGroup::GROUP, &PassGroup::BINDINGS),
    ("rays", RayGroup::GROUP, &RayGroup::BINDINGS),
];

#[cfg(test)]
mod tests {
    use super::{check_node_count, check_triangle_count};

    /// 16384 rows of 4096 texels hold 13,421,772 nodes of 5 texels; one more is refused,
    /// naming the count and the CPU reference.
    #[test]
    fn the_node_texture_holds_its_rows() {
        assert!(check_node_count(0, 1).is_ok());
        assert!(check_node_count(819, 1).is_ok());
        assert!(check_node_count(820, 1).is_err());
        let most = (16384usize * 4096) / 5;
        assert!(check_node_count(most, 16384).is_ok());
        let e = check_node_count(most + 1, 16384).unwrap_err().to_string();
        assert!(
            e.contains("13421773 BVH nodes")
                && e.contains("at most 13421772")
                && e.contains("--device cpu"),
            "{e}"
        );
    }

    #[test]
    fn the_triangle_bindings_hold_four_chunks() {
        assert!(check_triangle_count(0).is_ok());
        assert!(check_triangle_count(4 << 21).is_ok());
        let e = check_triangle_count((4 << 21) + 1).unwrap_err().to_string();
        assert!(
            e.contains("8388609 triangles") && e.contains("--device cpu"),
            "{e}"
        );
    }
}
