//! The shader module and its pipelines: the WGSL source, the workgroup sizes, and the
//! render pipelines specialised by override constants, compiled on first use.

use std::sync::{Mutex, OnceLock};

use crate::error::RenderError;
use crate::layout::{CameraLookup, LightSet, RenderMode, MAX_WORKGROUP_INVOCATIONS};

/// Workgroup width of the pixel kernel (the `WORKGROUP_X` override).
pub const WORKGROUP_X: u32 = 8;
/// Workgroup height of the pixel kernel (the `WORKGROUP_Y` override).
pub const WORKGROUP_Y: u32 = 8;
/// Workgroup size of the ray-list kernel (the `TRACE_WORKGROUP` override).
pub const TRACE_WORKGROUP: u32 = 64;
const _: () = assert!(WORKGROUP_X * WORKGROUP_Y <= MAX_WORKGROUP_INVOCATIONS);
const _: () = assert!(TRACE_WORKGROUP <= MAX_WORKGROUP_INVOCATIONS);

/// The WGSL source: the files of `shaders/`, concatenated in this order.
pub const SHADER_SOURCE: [&str; 7] = [
    include_str!("../../../../shaders/common.wgsl"),
    include_str!("../../../../shaders/sampling.wgsl"),
    include_str!("../../../../shaders/camera.wgsl"),
    include_str!("../../../../shaders/traverse.wgsl"),
    include_str!("../../../../shaders/instances.wgsl"),
    include_str!("../../../../shaders/shade.wgsl"),
    include_str!("../../../../shaders/counters_off.wgsl"),
];

/// `shaders/counters.wgsl`: the divergence counters, in place of [`SHADER_SOURCE`]'s last
/// file (`counters_off.wgsl`) in the counting module of the `PROFILE_COUNT_*` profiles.
/// It uses subgroup operations, so that module needs `wgpu::Features::SUBGROUP`.
pub const COUNTERS_SOURCE: &str = include_str!("../../../../shaders/counters.wgsl");

/// The counting module's source: [`SHADER_SOURCE`] with [`COUNTERS_SOURCE`] last.
pub fn counting_source() -> String {
    let n = SHADER_SOURCE.len();
    let mut s: String = SHADER_SOURCE[..n - 1].concat();
    s.push_str(COUNTERS_SOURCE);
    s
}

/// A render pipeline's override constants: they let the compiler drop the other modes',
/// lookups' and lights' code (llvmpipe compiles every branch otherwise).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct PipelineKey {
    /// `RENDER_MODE`.
    pub mode: RenderMode,
    /// `CAMERA_LOOKUP`.
    pub lookup: CameraLookup,
    /// `CAMERA_FOV_VARIES`: the camera table's entries differ in fov (false: the kernel
    /// takes the one fov from `CameraParams` and reads none a ray).
    pub fov_varies: bool,
    /// `SCENE_LIGHTS`.
    pub lights: LightSet,
    /// `SCENE_INSTANCES`: the scene has moving meshes (false: the kernel traverses the
    /// static tree only, as before instances existed).
    pub instances: bool,
    /// `SCENE_SINGLE_SIDED`: some triangle is single-sided (false: the kernel has no
    /// facing test, as before single-sided materials existed).
    pub single_sided: bool,
    /// `PROFILE`: parts of the kernel switched off for the benchmark's breakdown
    /// ([`Profile::Full`] in every render).
    pub profile: Profile,
    /// `PRIVATE_STACK`: the traversal stack in a private array (false: in workgroup
    /// memory, as every render).
    pub private_stack: bool,
    /// `SPLIT_TRIANGLES`: the scene's triangles span more than one binding
    /// (`layout::TRIANGLE_CHUNK`).
    pub split_triangles: bool,
}

/// Parts of the render kernel switched off to measure where its time goes (the `PROFILE`
/// override). Only [`Profile::Full`] renders the image; the others are for timing.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub enum Profile {
    /// The whole kernel.
    #[default]
    Full = 0,
    /// Shadow rays are taken as unoccluded without being traced.
    NoShadowTrace = 1,
    /// Nothing is traced: sampling, the camera and accumulation only.
    NoTrace = 2,
    /// The whole kernel, counting: each pixel holds its traversal loop's steps
    /// (`shaders/counters.wgsl`: camera rays, shadow rays, subgroup) instead of its
    /// radiance. Needs `wgpu::Features::SUBGROUP`.
    CountSteps = 4,
    /// The whole kernel, counting triangle tests (as [`Profile::CountSteps`]).
    CountTests = 8,
    /// The whole kernel, counting traversals (as [`Profile::CountSteps`]).
    CountTraversals = 16,
}

impl Profile {
    /// The profile writes counters instead of the image (the counting module's).
    pub fn counts(self) -> bool {
        matches!(
            self,
            Profile::CountSteps | Profile::CountTests | Profile::CountTraversals
        )
    }
}

impl PipelineKey {
    /// The ray-list kernel's constants (it reads none of them but must set them).
    const TRACE: PipelineKey = PipelineKey {
        mode: RenderMode::Shade,
        lookup: CameraLookup::Nearest,
        fov_varies: true,
        lights: LightSet::ALL,
        // The general kernel: a static scene's placeholder instance has an empty box.
        instances: true,
        single_sided: true,
        profile: Profile::Full,
        private_stack: false,
        // The ray-list kernel reads every binding, whatever the scene's size.
        split_triangles: true,
    };
}

/// The module, the render pipelines by key, and the ray-list pipeline.
pub(crate) struct Pipelines {
    module: wgpu::ShaderModule,
    /// The counting module ([`counting_source`]), compiled on first use.
    counting: OnceLock<wgpu::ShaderModule>,
    render_layout: wgpu::PipelineLayout,
    render: Mutex<Vec<(PipelineKey, wgpu::ComputePipeline)>>,
    pub trace: wgpu::ComputePipeline,
}

/// The shader module of `source`.
fn create_module(device: &wgpu::Device, label: &str, source: String) -> wgpu::ShaderModule {
    let desc = wgpu::ShaderModuleDescriptor {
        label: Some(label),
        source: wgpu::ShaderSource::Wgsl(source.into()),
    };
    let mut checks = wgpu::ShaderRuntimeChecks::checked();
    // Naga's loop bounding adds a 64-bit counter to every loop iteration: measurable in
    // the traversal loop on llvmpipe. Bounds checks stay on.
    checks.force_loop_bounding = false;
    // SAFETY: every loop in shaders/ terminates: the traversal loop clears one bit of a
    // finite mask per iteration and pops a finite stack (the host refuses a BVH deeper
    // than STACK_SIZE, see Scene::from_triangles); the others run to constants or to
    // counts from the host (keys, lights).
    unsafe { device.create_shader_module_trusted(desc, checks) }
}

/// A kernel's pipeline, with the workgroup sizes and `key` as pipeline constants.
fn create_pipeline(
    device: &wgpu::Device,
    module: &wgpu::ShaderModule,
    layout: &wgpu::PipelineLayout,
    entry: &str,
    key: PipelineKey,
) -> wgpu::ComputePipeline {
    let constants = [
        ("WORKGROUP_X", f64::from(WORKGROUP_X)),
        ("WORKGROUP_Y", f64::from(WORKGROUP_Y)),
        ("TRACE_WORKGROUP", f64::from(TRACE_WORKGROUP)),
        ("RENDER_MODE", f64::from(key.mode as u32)),
        ("CAMERA_LOOKUP", f64::from(key.lookup as u32)),
        ("CAMERA_FOV_VARIES", f64::from(u32::from(key.fov_varies))),
        ("SCENE_LIGHTS", f64::from(key.lights.bits())),
        ("SCENE_INSTANCES", f64::from(u32::from(key.instances))),
        ("SCENE_SINGLE_SIDED", f64::from(u32::from(key.single_sided))),
        ("PROFILE", f64::from(key.profile as u32)),
        ("PRIVATE_STACK", f64::from(u32::from(key.private_stack))),
        ("SPLIT_TRIANGLES", f64::from(u32::from(key.split_triangles))),
    ];
    device.create_compute_pipeline(&wgpu::ComputePipelineDescriptor {
        label: Some(entry),
        layout: Some(layout),
        module,
        entry_point: Some(entry),
        compilation_options: wgpu::PipelineCompilationOptions {
            constants: &constants,
            zero_initialize_workgroup_memory: false,
        },
        cache: None,
    })
}

impl Pipelines {
    /// Compile the module and the ray-list pipeline (which validates the module); render
    /// pipelines are compiled by [`Pipelines::render`] on first use.
    ///
    /// # Errors
    /// `RenderError::Gpu` when the shader or the pipeline fails validation.
    pub fn new(
        device: &wgpu::Device,
        groups: [&wgpu::BindGroupLayout; 4],
    ) -> Result<Pipelines, RenderError> {
        let scope = device.push_error_scope(wgpu::ErrorFilter::Validation);
        let module = create_module(device, "shutter kernels", SHADER_SOURCE.concat());
        let [scene, frame, pass, rays] = groups;
        let render_layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
            label: Some("render"),
            bind_group_layouts: &[Some(scene), Some(frame), Some(pass)],
            immediate_size: 0,
        });
        let trace_layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
            label: Some("trace"),
            bind_group_layouts: &[Some(scene), None, None, Some(rays)],
            immediate_size: 0,
        });
        let trace = create_pipeline(
            device,
            &module,
            &trace_layout,
            "trace_rays",
            PipelineKey::TRACE,
        );
        if let Some(e) = pollster::block_on(scope.pop()) {
            return Err(RenderError::Gpu(format!("kernel compilation: {e}")));
        }
        Ok(Pipelines {
            module,
            counting: OnceLock::new(),
            render_layout,
            render: Mutex::new(Vec::new()),
            trace,
        })
    }

    /// The render pipeline for `key`, compiled on first use.
    pub fn render(&self, device: &wgpu::Device, key: PipelineKey) -> wgpu::ComputePipeline {
        let mut cache = self.render.lock().unwrap_or_else(|e| e.into_inner());
        if let Some((_, p)) = cache.iter().find(|(k, _)| *k == key) {
            return p.clone();
        }
        let module = if key.profile.counts() {
            self.counting.get_or_init(|| {
                create_module(device, "shutter counting kernels", counting_source())
            })
        } else {
            &self.module
        };
        let p = create_pipeline(device, module, &self.render_layout, "render", key);
        cache.push((key, p.clone()));
        p
    }
}
