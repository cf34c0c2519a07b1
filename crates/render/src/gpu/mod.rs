//! The wgpu side: the device, the bind groups as host types, the pipelines, the tile
//! plan, one frame's dispatches and readback, and the ray-list kernel.

mod bindings;
#[cfg(test)]
mod contract;
mod device;
mod frame;
mod pipelines;
mod readback;
mod tiles;
mod trace;

pub use device::{no_adapter_error, Gpu, DRIVER_HINT};
pub use pipelines::{
    PipelineKey, Profile, SHADER_SOURCE, TRACE_WORKGROUP, WORKGROUP_X, WORKGROUP_Y,
};
pub use tiles::{Tile, TilePlan, MAX_TILE_PIXELS, SAMPLES_PER_SUBMIT};

use bindings::{FrameGroup, PassGroup, RayGroup, SceneGroup};
use pipelines::Pipelines;

use crate::error::RenderError;
use crate::image::Image;
use crate::job::RenderJob;
use crate::layout::PassParams;
use crate::scene::Scene;

/// A scene's buffers on the device, bound as `@group(0)`.
pub struct PreparedScene {
    bind_group: wgpu::BindGroup,
    node_count: u32,
    /// The triangles span more than one binding (`SPLIT_TRIANGLES`).
    split_triangles: bool,
    _buffers: SceneGroup,
}

/// The bind group layouts, one per WGSL group.
struct Layouts {
    scene: wgpu::BindGroupLayout,
    frame: wgpu::BindGroupLayout,
    pass: wgpu::BindGroupLayout,
    rays: wgpu::BindGroupLayout,
}

/// The compute kernels and their layouts.
pub struct GpuRenderer {
    layouts: Layouts,
    pipelines: Pipelines,
    /// Bytes between two `PassParams` in the pass table (the uniform offset alignment).
    pass_stride: u64,
    /// How frames are dispatched and which parts of the kernel run.
    options: KernelOptions,
}

/// How [`GpuRenderer`] runs a frame's kernel: the defaults render; the benchmark changes
/// them to measure where the time goes.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct KernelOptions {
    /// Most samples one dispatch traces per pixel (a loop in the kernel, summed in a
    /// register); `u32::MAX` (the default): every sample of a submission in one dispatch.
    /// 1 is one dispatch per sample. The image is the same for every value.
    pub samples_per_dispatch: u32,
    /// Parts of the kernel switched off ([`Profile::Full`]: none).
    pub profile: Profile,
    /// The traversal stack in a private array instead of workgroup memory (false, the
    /// default, is faster on lavapipe; the image is the same).
    pub private_stack: bool,
}

impl Default for KernelOptions {
    fn default() -> KernelOptions {
        KernelOptions {
            samples_per_dispatch: u32::MAX,
            profile: Profile::Full,
            private_stack: false,
        }
    }
}

impl GpuRenderer {
    /// Compile the kernels and make the layouts.
    ///
    /// # Errors
    /// `RenderError::Gpu` when the shader or a pipeline fails validation.
    pub fn new(device: &wgpu::Device) -> Result<GpuRenderer, RenderError> {
        let layouts = Layouts {
            scene: SceneGroup::layout(device),
            frame: FrameGroup::layout(device),
            pass: PassGroup::layout(device),
            rays: RayGroup::layout(device),
        };
        let pipelines = Pipelines::new(
            device,
            [&layouts.scene, &layouts.frame, &layouts.pass, &layouts.rays],
        )?;
        let align = u64::from(device.limits().min_uniform_buffer_offset_alignment);
        let pass_stride = (size_of::<PassParams>() as u64).div_ceil(align) * align;
        Ok(GpuRenderer {
            layouts,
            pipelines,
            pass_stride,
            options: KernelOptions::default(),
        })
    }

    /// The renderer with `options` for its later frames.
    pub fn with_options(mut self, options: KernelOptions) -> GpuRenderer {
        self.options = options;
        self
    }

    /// Set the options of later frames.
    pub fn set_options(&mut self, options: KernelOptions) {
        self.options = options;
    }

    /// The options frames run with.
    pub fn options(&self) -> KernelOptions {
        self.options
    }

    /// Upload a scene's BVH nodes (a texture, written through `queue`), triangles,
    /// materials and lights.
    ///
    /// # Errors
    /// `RenderError::Gpu` when the scene has more triangles than the triangle bindings
    /// hold (`layout::TRIANGLE_BINDINGS` × `layout::TRIANGLE_CHUNK`) or more nodes than
    /// the node texture's rows (`layout::NODE_ROW_BITS`; the adapter's
    /// `max_texture_dimension_2d`).
    pub fn prepare(
        &self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        scene: &Scene,
    ) -> Result<PreparedScene, RenderError> {
        let (buffers, split_triangles) = SceneGroup::upload(device, queue, scene)?;
        Ok(PreparedScene {
            bind_group: buffers.bind(device, &self.layouts.scene),
            node_count: scene.bvh.nodes.len() as u32,
            split_triangles,
            _buffers: buffers,
        })
    }

    /// Render a job: upload its scene, trace every pixel sample, read back the mean of
    /// each pixel.
    ///
    /// `progress(done, total)` counts pixel samples and is called after each submission.
    ///
    /// # Errors
    /// `RenderError::Gpu` on a device error.
    pub fn render(
        &self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        job: &RenderJob,
        progress: &mut dyn FnMut(u64, u64),
    ) -> Result<Image, RenderError> {
        let prepared = self.prepare(device, queue, job.scene())?;
        self.render_prepared(device, queue, &prepared, job, progress)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The concatenated kernels parse and validate with naga (no device needed).
    #[test]
    fn shaders_validate() {
        let source: String = SHADER_SOURCE.concat();
        let module = naga::front::wgsl::parse_str(&source)
            .unwrap_or_else(|e| panic!("{}", e.emit_to_string(&source)));
        naga::valid::Validator::new(
            naga::valid::ValidationFlags::all(),
            naga::valid::Capabilities::empty(),
        )
        .validate(&module)
        .unwrap_or_else(|e| panic!("{}", e.emit_to_string(&source)));
    }

    /// The counting module (the benchmark's divergence counters) validates with the
    /// subgroup capability, and not without it: the render module never needs it.
    #[test]
    fn counting_module_validates_with_subgroups_only() {
        let source = pipelines::counting_source();
        let module = naga::front::wgsl::parse_str(&source)
            .unwrap_or_else(|e| panic!("{}", e.emit_to_string(&source)));
        let caps = naga::valid::Capabilities::SUBGROUP;
        let mut v = naga::valid::Validator::new(naga::valid::ValidationFlags::all(), caps);
        v.subgroup_stages(naga::valid::ShaderStages::COMPUTE)
            .subgroup_operations(naga::valid::SubgroupOperationSet::all());
        v.validate(&module)
            .unwrap_or_else(|e| panic!("{}", e.emit_to_string(&source)));
        assert!(
            naga::valid::Validator::new(
                naga::valid::ValidationFlags::all(),
                naga::valid::Capabilities::empty()
            )
            .validate(&module)
            .is_err(),
            "the counting module validated without subgroups"
        );
    }

    #[test]
    fn no_adapter_names_the_driver_package() {
        let e = no_adapter_error("no suitable adapter");
        assert!(matches!(e, RenderError::NoAdapter(_)));
        let m = e.to_string();
        assert!(
            m.contains("mesa-vulkan-drivers") && m.contains("no suitable adapter"),
            "{m}"
        );
    }
}
