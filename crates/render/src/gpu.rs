//! The wgpu side: the device, the kernels, uploads, passes and readback.

use std::num::NonZeroU64;
use std::sync::{mpsc, Mutex};

use wgpu::util::DeviceExt;

use crate::camera::FrameCamera;
use crate::layout::{
    AreaLight, CameraEntry, CameraParams, ExactKey, FrameParams, Material, PassParams, TraceHit,
    TraceRay, Triangle, MODE_SHADE,
};
use crate::{check_settings, Image, RenderError, RenderSettings, Scene};

/// Workgroup width of the pixel kernel (the `WORKGROUP_X` override).
pub const WORKGROUP_X: u32 = 8;
/// Workgroup height of the pixel kernel (the `WORKGROUP_Y` override).
pub const WORKGROUP_Y: u32 = 8;
/// Workgroup size of the ray-list kernel (the `TRACE_WORKGROUP` override).
pub const TRACE_WORKGROUP: u32 = 64;
/// The shaders' `MAX_WORKGROUP_INVOCATIONS`: the workgroup stack array holds this many
/// traversal stacks.
pub const MAX_WORKGROUP_INVOCATIONS: u32 = 64;
const _: () = assert!(WORKGROUP_X * WORKGROUP_Y <= MAX_WORKGROUP_INVOCATIONS);
const _: () = assert!(TRACE_WORKGROUP <= MAX_WORKGROUP_INVOCATIONS);
/// Pixel samples per queue submission: progress is reported after each.
const SAMPLES_PER_SUBMIT: u64 = 1 << 21;
/// Most pixels in one tile: keeps the accumulator binding (16 bytes a pixel) at 32 MiB,
/// well under lavapipe's 128 MiB storage-binding limit.
const MAX_TILE_PIXELS: u64 = 1 << 21;

/// What to install when no adapter is found.
pub const DRIVER_HINT: &str = "Shutter needs a Vulkan driver; on Debian/Ubuntu install the package \
`mesa-vulkan-drivers` (lavapipe, a Vulkan implementation on the CPU), or render with the CPU reference";

/// The error for a missing adapter, naming the driver package.
pub fn no_adapter_error(detail: &str) -> RenderError {
    RenderError::NoAdapter(format!("{detail}. {DRIVER_HINT}"))
}

/// The WGSL source: the files of `shaders/`, concatenated.
pub const SHADER_SOURCE: [&str; 5] = [
    include_str!("../../../shaders/common.wgsl"),
    include_str!("../../../shaders/sampling.wgsl"),
    include_str!("../../../shaders/camera.wgsl"),
    include_str!("../../../shaders/traverse.wgsl"),
    include_str!("../../../shaders/shade.wgsl"),
];

/// A device and queue on the best adapter.
pub struct Gpu {
    /// The device.
    pub device: wgpu::Device,
    /// Its queue.
    pub queue: wgpu::Queue,
    /// The adapter's description.
    pub adapter_info: wgpu::AdapterInfo,
}

impl Gpu {
    /// Open the first high-performance adapter of the primary backends (Vulkan, Metal,
    /// DX12; `WGPU_BACKEND` overrides), with the adapter's own limits.
    ///
    /// # Errors
    /// `RenderError::NoAdapter` (naming `mesa-vulkan-drivers`) when there is none;
    /// `RenderError::Gpu` when the device request fails.
    pub fn new() -> Result<Gpu, RenderError> {
        let mut desc = wgpu::InstanceDescriptor::new_without_display_handle();
        desc.backends = wgpu::Backends::PRIMARY;
        let instance = wgpu::Instance::new(desc.with_env());
        let adapter = pollster::block_on(instance.request_adapter(&wgpu::RequestAdapterOptions {
            power_preference: wgpu::PowerPreference::HighPerformance,
            force_fallback_adapter: false,
            compatible_surface: None,
            ..Default::default()
        }))
        .map_err(|e| no_adapter_error(&e.to_string()))?;
        let adapter_info = adapter.get_info();
        let (device, queue) = pollster::block_on(adapter.request_device(&wgpu::DeviceDescriptor {
            label: Some("shutter"),
            required_features: wgpu::Features::empty(),
            required_limits: adapter.limits(),
            memory_hints: wgpu::MemoryHints::Performance,
            ..Default::default()
        }))
        .map_err(|e| RenderError::Gpu(format!("device request on {}: {e}", adapter_info.name)))?;
        Ok(Gpu {
            device,
            queue,
            adapter_info,
        })
    }

    /// Adapter name, driver, backend and the limits that matter here.
    pub fn describe(&self) -> String {
        let i = &self.adapter_info;
        let l = self.device.limits();
        format!(
            "adapter: {} ({:?})\ndriver: {} {}\nbackend: {:?}\nmax storage buffer binding: {} MiB\nmax buffer size: {} MiB\nmax compute workgroup: {}×{}×{} ({} invocations)\nmax workgroups per dimension: {}",
            i.name,
            i.device_type,
            i.driver,
            i.driver_info,
            i.backend,
            l.max_storage_buffer_binding_size >> 20,
            l.max_buffer_size >> 20,
            l.max_compute_workgroup_size_x,
            l.max_compute_workgroup_size_y,
            l.max_compute_workgroup_size_z,
            l.max_compute_invocations_per_workgroup,
            l.max_compute_workgroups_per_dimension,
        )
    }
}

/// A scene's buffers on the device.
pub struct PreparedScene {
    bind_group: wgpu::BindGroup,
    node_count: u32,
    _buffers: Vec<wgpu::Buffer>,
}

/// The compute kernels and their layouts.
pub struct GpuRenderer {
    scene_layout: wgpu::BindGroupLayout,
    frame_layout: wgpu::BindGroupLayout,
    pass_layout: wgpu::BindGroupLayout,
    ray_layout: wgpu::BindGroupLayout,
    module: wgpu::ShaderModule,
    render_layout: wgpu::PipelineLayout,
    /// Render pipelines by (`RENDER_MODE`, `CAMERA_LOOKUP`, `SCENE_LIGHTS`), compiled on first use: the
    /// constants let the compiler drop the other modes' and lookups' code.
    render_pipelines: Mutex<Vec<(PipelineKey, wgpu::ComputePipeline)>>,
    trace_pipeline: wgpu::ComputePipeline,
    pass_stride: u64,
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

fn size_of_u64<T>() -> u64 {
    size_of::<T>() as u64
}

/// A storage buffer with at least one element (bindings cannot be empty).
fn storage_buffer<T: bytemuck::Pod + Default>(
    device: &wgpu::Device,
    label: &str,
    data: &[T],
    usage: wgpu::BufferUsages,
) -> wgpu::Buffer {
    let dummy = [T::default()];
    let data = if data.is_empty() { &dummy[..] } else { data };
    device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
        label: Some(label),
        contents: bytemuck::cast_slice(data),
        usage: wgpu::BufferUsages::STORAGE | usage,
    })
}

/// A render pipeline's constants: (`RENDER_MODE`, `CAMERA_LOOKUP`, `SCENE_LIGHTS`).
type PipelineKey = (u32, u32, u32);

/// `SCENE_LIGHTS` with every light code path (area lights and the sun); the trace kernel
/// does not read it.
const ALL_LIGHTS: u32 = 3;

/// A kernel's pipeline, with the workgroup sizes and the render kernel's mode, camera
/// lookup and `SCENE_LIGHTS` as pipeline constants.
fn create_pipeline(
    device: &wgpu::Device,
    module: &wgpu::ShaderModule,
    layout: &wgpu::PipelineLayout,
    entry: &str,
    (mode, lookup, lights): PipelineKey,
) -> wgpu::ComputePipeline {
    let constants = [
        ("WORKGROUP_X", f64::from(WORKGROUP_X)),
        ("WORKGROUP_Y", f64::from(WORKGROUP_Y)),
        ("TRACE_WORKGROUP", f64::from(TRACE_WORKGROUP)),
        ("RENDER_MODE", f64::from(mode)),
        ("CAMERA_LOOKUP", f64::from(lookup)),
        ("SCENE_LIGHTS", f64::from(lights)),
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

fn block<T>(f: impl std::future::Future<Output = T>) -> T {
    pollster::block_on(f)
}

impl GpuRenderer {
    /// Compile the kernels and make the layouts.
    ///
    /// # Errors
    /// `RenderError::Gpu` when the shader or a pipeline fails validation.
    pub fn new(device: &wgpu::Device) -> Result<GpuRenderer, RenderError> {
        let scope = device.push_error_scope(wgpu::ErrorFilter::Validation);
        let source: String = SHADER_SOURCE.concat();
        let desc = wgpu::ShaderModuleDescriptor {
            label: Some("shutter kernels"),
            source: wgpu::ShaderSource::Wgsl(source.into()),
        };
        let mut checks = wgpu::ShaderRuntimeChecks::checked();
        // Naga's loop bounding adds a 64-bit counter to every loop iteration: measurable in
        // the traversal loop on llvmpipe. Bounds checks stay on.
        checks.force_loop_bounding = false;
        // SAFETY: every loop in shaders/ terminates: the traversal loop clears one bit of a
        // finite mask per iteration and pops a finite stack; the others run to constants or
        // to counts from the host (keys, lights).
        let module = unsafe { device.create_shader_module_trusted(desc, checks) };
        let scene_layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("scene"),
            entries: &[
                storage_entry(0, true, 80),
                storage_entry(1, true, size_of_u64::<Triangle>()),
                storage_entry(2, true, size_of_u64::<Material>()),
                storage_entry(3, true, size_of_u64::<AreaLight>()),
            ],
        });
        let frame_layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("frame"),
            entries: &[
                uniform_entry(0, false, size_of_u64::<FrameParams>()),
                uniform_entry(1, false, size_of_u64::<CameraParams>()),
                storage_entry(2, true, size_of_u64::<CameraEntry>()),
                storage_entry(3, true, size_of_u64::<ExactKey>()),
            ],
        });
        let pass_layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("pass"),
            entries: &[
                uniform_entry(0, true, size_of_u64::<PassParams>()),
                storage_entry(1, false, 16),
                storage_entry(2, false, 4),
            ],
        });
        let ray_layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("rays"),
            entries: &[
                storage_entry(0, true, size_of_u64::<TraceRay>()),
                storage_entry(1, false, size_of_u64::<TraceHit>()),
            ],
        });
        let render_layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
            label: Some("render"),
            bind_group_layouts: &[Some(&scene_layout), Some(&frame_layout), Some(&pass_layout)],
            immediate_size: 0,
        });
        let trace_layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
            label: Some("trace"),
            bind_group_layouts: &[Some(&scene_layout), None, None, Some(&ray_layout)],
            immediate_size: 0,
        });
        // Render pipelines are compiled on first use, one per combination of constants
        // (render_pipeline); the trace kernel validates the module here.
        let trace_pipeline = create_pipeline(
            device,
            &module,
            &trace_layout,
            "trace_rays",
            (MODE_SHADE, 0, ALL_LIGHTS),
        );
        if let Some(e) = block(scope.pop()) {
            return Err(RenderError::Gpu(format!("kernel compilation: {e}")));
        }
        let align = u64::from(device.limits().min_uniform_buffer_offset_alignment);
        let pass_stride = size_of_u64::<PassParams>().div_ceil(align) * align;
        Ok(GpuRenderer {
            scene_layout,
            frame_layout,
            pass_layout,
            ray_layout,
            module,
            render_layout,
            render_pipelines: Mutex::new(Vec::new()),
            trace_pipeline,
            pass_stride,
        })
    }

    /// The render pipeline for (mode, camera lookup, `SCENE_LIGHTS`), compiled on first use.
    fn render_pipeline(&self, device: &wgpu::Device, key: PipelineKey) -> wgpu::ComputePipeline {
        let mut cache = self
            .render_pipelines
            .lock()
            .unwrap_or_else(|e| e.into_inner());
        if let Some((_, p)) = cache.iter().find(|(k, _)| *k == key) {
            return p.clone();
        }
        let p = create_pipeline(device, &self.module, &self.render_layout, "render", key);
        cache.push((key, p.clone()));
        p
    }

    /// Upload a scene's BVH nodes, triangles, materials and lights.
    pub fn prepare(&self, device: &wgpu::Device, scene: &Scene) -> PreparedScene {
        let nodes: &[u8] = bytemuck::cast_slice(&scene.bvh.nodes);
        let zero_node = [0u8; 80];
        let nodes = if nodes.is_empty() {
            &zero_node[..]
        } else {
            nodes
        };
        let node_buffer = device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
            label: Some("cwbvh nodes"),
            contents: nodes,
            usage: wgpu::BufferUsages::STORAGE,
        });
        let tri_buffer = storage_buffer(
            device,
            "triangles",
            &scene.triangles,
            wgpu::BufferUsages::empty(),
        );
        let mat_buffer = storage_buffer(
            device,
            "materials",
            &scene.materials,
            wgpu::BufferUsages::empty(),
        );
        let light_buffer =
            storage_buffer(device, "lights", &scene.lights, wgpu::BufferUsages::empty());
        let bind_group = device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("scene"),
            layout: &self.scene_layout,
            entries: &[
                wgpu::BindGroupEntry {
                    binding: 0,
                    resource: node_buffer.as_entire_binding(),
                },
                wgpu::BindGroupEntry {
                    binding: 1,
                    resource: tri_buffer.as_entire_binding(),
                },
                wgpu::BindGroupEntry {
                    binding: 2,
                    resource: mat_buffer.as_entire_binding(),
                },
                wgpu::BindGroupEntry {
                    binding: 3,
                    resource: light_buffer.as_entire_binding(),
                },
            ],
        });
        PreparedScene {
            bind_group,
            node_count: scene.bvh.nodes.len() as u32,
            _buffers: vec![node_buffer, tri_buffer, mat_buffer, light_buffer],
        }
    }

    /// Render `scene` through `camera`: upload, trace every pixel sample with direct
    /// lighting, read back the mean of each pixel.
    ///
    /// `progress(done, total)` counts pixel samples and is called after each submission.
    ///
    /// # Errors
    /// `RenderError::Settings` for bad settings; `RenderError::Gpu` on a device error.
    pub fn render(
        &self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        scene: &Scene,
        camera: &FrameCamera,
        settings: &RenderSettings,
        progress: &mut dyn FnMut(u64, u64),
    ) -> Result<Image, RenderError> {
        let prepared = self.prepare(device, scene);
        self.render_prepared(
            device, queue, scene, &prepared, camera, settings, MODE_SHADE, progress,
        )
    }

    /// [`GpuRenderer::render`] on an uploaded scene, with a kernel mode
    /// (`layout::MODE_SHADE`, or `layout::MODE_PRIMARY` for primary rays only).
    ///
    /// # Errors
    /// As [`GpuRenderer::render`].
    #[allow(clippy::too_many_arguments)]
    pub fn render_prepared(
        &self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        scene: &Scene,
        prepared: &PreparedScene,
        camera: &FrameCamera,
        settings: &RenderSettings,
        mode: u32,
        progress: &mut dyn FnMut(u64, u64),
    ) -> Result<Image, RenderError> {
        check_settings(settings)?;
        let scope = device.push_error_scope(wgpu::ErrorFilter::Validation);
        let (width, height) = (settings.width, settings.height);
        let cam = camera.gpu_data(scene.origin());
        let scene_lights =
            u32::from(!scene.lights.is_empty()) | (u32::from(scene.sun.is_some()) << 1);
        let render_pipeline = self.render_pipeline(device, (mode, cam.params.lookup, scene_lights));
        let (sun_direction, sun_irradiance) = scene.sun.unwrap_or_default();
        let frame = FrameParams {
            width,
            height,
            seed: settings.seed,
            mode,
            node_count: prepared.node_count,
            light_count: scene.lights.len() as u32,
            sun_enabled: u32::from(scene.sun.is_some()),
            _pad0: 0,
            sky: scene.sky.extend(0.0).to_array(),
            sun_direction: sun_direction.extend(0.0).to_array(),
            sun_irradiance: sun_irradiance.extend(0.0).to_array(),
        };
        let uniform = |label: &str, bytes: &[u8]| {
            device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
                label: Some(label),
                contents: bytes,
                usage: wgpu::BufferUsages::UNIFORM,
            })
        };
        let frame_buffer = uniform("frame", bytemuck::bytes_of(&frame));
        let camera_buffer = uniform("camera", bytemuck::bytes_of(&cam.params));
        let entry_buffer = storage_buffer(
            device,
            "camera table",
            &cam.entries,
            wgpu::BufferUsages::empty(),
        );
        let key_buffer = storage_buffer(
            device,
            "camera keys",
            &cam.keys,
            wgpu::BufferUsages::empty(),
        );
        let frame_group = device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("frame"),
            layout: &self.frame_layout,
            entries: &[
                wgpu::BindGroupEntry {
                    binding: 0,
                    resource: frame_buffer.as_entire_binding(),
                },
                wgpu::BindGroupEntry {
                    binding: 1,
                    resource: camera_buffer.as_entire_binding(),
                },
                wgpu::BindGroupEntry {
                    binding: 2,
                    resource: entry_buffer.as_entire_binding(),
                },
                wgpu::BindGroupEntry {
                    binding: 3,
                    resource: key_buffer.as_entire_binding(),
                },
            ],
        });

        // Tiles: whole rows, at most MAX_TILE_PIXELS (and the binding limit) each.
        let limit = device.limits().max_storage_buffer_binding_size / 16;
        let max_pixels = MAX_TILE_PIXELS.min(limit).max(1);
        let tile_w = u64::from(width).min(max_pixels);
        let max_groups = u64::from(device.limits().max_compute_workgroups_per_dimension);
        let tile_h = (max_pixels / tile_w)
            .clamp(1, u64::from(height))
            .min(max_groups * u64::from(WORKGROUP_Y));
        let tile_pixels = tile_w * tile_h;
        let accum = device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("accumulator"),
            size: tile_pixels * 16,
            usage: wgpu::BufferUsages::STORAGE | wgpu::BufferUsages::COPY_SRC,
            mapped_at_creation: false,
        });
        let first_hit = device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("first hit"),
            size: tile_pixels * 4,
            usage: wgpu::BufferUsages::STORAGE | wgpu::BufferUsages::COPY_SRC,
            mapped_at_creation: false,
        });
        let staging = device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("readback"),
            size: tile_pixels * 20,
            usage: wgpu::BufferUsages::MAP_READ | wgpu::BufferUsages::COPY_DST,
            mapped_at_creation: false,
        });
        let pass_buffer = device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("pass table"),
            size: self.pass_stride * u64::from(settings.spp),
            usage: wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST,
            mapped_at_creation: false,
        });
        let pass_group = device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("pass"),
            layout: &self.pass_layout,
            entries: &[
                wgpu::BindGroupEntry {
                    binding: 0,
                    resource: wgpu::BindingResource::Buffer(wgpu::BufferBinding {
                        buffer: &pass_buffer,
                        offset: 0,
                        size: NonZeroU64::new(size_of_u64::<PassParams>()),
                    }),
                },
                wgpu::BindGroupEntry {
                    binding: 1,
                    resource: accum.as_entire_binding(),
                },
                wgpu::BindGroupEntry {
                    binding: 2,
                    resource: first_hit.as_entire_binding(),
                },
            ],
        });

        let n = width as usize * height as usize;
        let mut image = Image {
            width,
            height,
            rgb: vec![[0.0; 3]; n],
            depth: vec![f32::INFINITY; n],
            primitive: vec![crate::layout::MISS; n],
        };
        let total = u64::from(width) * u64::from(height) * u64::from(settings.spp);
        let mut done = 0u64;
        progress(0, total);
        let inv_spp = 1.0 / settings.spp as f32;
        let mut table = vec![0u8; (self.pass_stride * u64::from(settings.spp)) as usize];
        for ty in (0..u64::from(height)).step_by(tile_h as usize) {
            for tx in (0..u64::from(width)).step_by(tile_w as usize) {
                let w = tile_w.min(u64::from(width) - tx) as u32;
                let h = tile_h.min(u64::from(height) - ty) as u32;
                for s in 0..settings.spp {
                    let p = PassParams {
                        tile_x: tx as u32,
                        tile_y: ty as u32,
                        tile_width: w,
                        tile_height: h,
                        sample_index: s,
                        ..Default::default()
                    };
                    let at = (self.pass_stride * u64::from(s)) as usize;
                    table[at..at + size_of::<PassParams>()].copy_from_slice(bytemuck::bytes_of(&p));
                }
                queue.write_buffer(&pass_buffer, 0, &table);
                let per_submit = (SAMPLES_PER_SUBMIT / (u64::from(w) * u64::from(h)))
                    .clamp(1, u64::from(settings.spp)) as u32;
                let mut s0 = 0;
                while s0 < settings.spp {
                    let s1 = (s0 + per_submit).min(settings.spp);
                    let mut encoder =
                        device.create_command_encoder(&wgpu::CommandEncoderDescriptor {
                            label: Some("samples"),
                        });
                    {
                        let mut cpass = encoder.begin_compute_pass(&wgpu::ComputePassDescriptor {
                            label: Some("samples"),
                            timestamp_writes: None,
                        });
                        cpass.set_pipeline(&render_pipeline);
                        cpass.set_bind_group(0, &prepared.bind_group, &[]);
                        cpass.set_bind_group(1, &frame_group, &[]);
                        for s in s0..s1 {
                            cpass.set_bind_group(
                                2,
                                &pass_group,
                                &[(self.pass_stride * u64::from(s)) as u32],
                            );
                            cpass.dispatch_workgroups(
                                w.div_ceil(WORKGROUP_X),
                                h.div_ceil(WORKGROUP_Y),
                                1,
                            );
                        }
                    }
                    queue.submit([encoder.finish()]);
                    device
                        .poll(wgpu::PollType::wait_indefinitely())
                        .map_err(|e| RenderError::Gpu(format!("waiting for a pass: {e}")))?;
                    done += u64::from(w) * u64::from(h) * u64::from(s1 - s0);
                    progress(done, total);
                    s0 = s1;
                }
                let px = u64::from(w) * u64::from(h);
                let mut encoder = device.create_command_encoder(&wgpu::CommandEncoderDescriptor {
                    label: Some("readback"),
                });
                encoder.copy_buffer_to_buffer(&accum, 0, &staging, 0, px * 16);
                encoder.copy_buffer_to_buffer(&first_hit, 0, &staging, px * 16, px * 4);
                queue.submit([encoder.finish()]);
                let bytes = read_buffer(device, &staging, px * 20)?;
                let acc: &[[f32; 4]] = bytemuck::cast_slice(&bytes[..(px * 16) as usize]);
                let hits: &[u32] = bytemuck::cast_slice(&bytes[(px * 16) as usize..]);
                for row in 0..h as usize {
                    for col in 0..w as usize {
                        let l = row * w as usize + col;
                        let g = (ty as usize + row) * width as usize + tx as usize + col;
                        let a = acc[l];
                        image.rgb[g] = [a[0] * inv_spp, a[1] * inv_spp, a[2] * inv_spp];
                        // The shader writes f32::MAX for "no hit" (WGSL has no ∞ literal).
                        image.depth[g] = if a[3] >= f32::MAX {
                            f32::INFINITY
                        } else {
                            a[3]
                        };
                        image.primitive[g] = scene.original_index(hits[l]);
                    }
                }
                staging.unmap();
            }
        }
        if let Some(e) = block(scope.pop()) {
            return Err(RenderError::Gpu(e.to_string()));
        }
        Ok(image)
    }

    /// Trace a list of render-space rays: closest hit, or any hit where `any_hit ≠ 0`.
    /// The hit's `primitive` is the triangle's BVH slot (see [`Scene::original_index`]).
    ///
    /// # Errors
    /// `RenderError::Gpu` on a device error.
    pub fn trace_rays(
        &self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        prepared: &PreparedScene,
        rays: &[TraceRay],
    ) -> Result<Vec<TraceHit>, RenderError> {
        if rays.is_empty() {
            return Ok(Vec::new());
        }
        let scope = device.push_error_scope(wgpu::ErrorFilter::Validation);
        let ray_buffer = storage_buffer(device, "rays", rays, wgpu::BufferUsages::empty());
        let size = (rays.len() * size_of::<TraceHit>()) as u64;
        let hits = device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("hits"),
            size,
            usage: wgpu::BufferUsages::STORAGE | wgpu::BufferUsages::COPY_SRC,
            mapped_at_creation: false,
        });
        let staging = device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("hits readback"),
            size,
            usage: wgpu::BufferUsages::MAP_READ | wgpu::BufferUsages::COPY_DST,
            mapped_at_creation: false,
        });
        let group = device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("rays"),
            layout: &self.ray_layout,
            entries: &[
                wgpu::BindGroupEntry {
                    binding: 0,
                    resource: ray_buffer.as_entire_binding(),
                },
                wgpu::BindGroupEntry {
                    binding: 1,
                    resource: hits.as_entire_binding(),
                },
            ],
        });
        let mut encoder = device.create_command_encoder(&wgpu::CommandEncoderDescriptor {
            label: Some("trace rays"),
        });
        {
            let mut cpass = encoder.begin_compute_pass(&wgpu::ComputePassDescriptor {
                label: Some("trace rays"),
                timestamp_writes: None,
            });
            cpass.set_pipeline(&self.trace_pipeline);
            cpass.set_bind_group(0, &prepared.bind_group, &[]);
            cpass.set_bind_group(3, &group, &[]);
            cpass.dispatch_workgroups((rays.len() as u32).div_ceil(TRACE_WORKGROUP), 1, 1);
        }
        encoder.copy_buffer_to_buffer(&hits, 0, &staging, 0, size);
        queue.submit([encoder.finish()]);
        let bytes = read_buffer(device, &staging, size)?;
        let out = bytemuck::cast_slice(&bytes).to_vec();
        staging.unmap();
        if let Some(e) = block(scope.pop()) {
            return Err(RenderError::Gpu(e.to_string()));
        }
        Ok(out)
    }
}

/// Map `buffer`, copy `size` bytes out. The caller unmaps.
fn read_buffer(
    device: &wgpu::Device,
    buffer: &wgpu::Buffer,
    size: u64,
) -> Result<Vec<u8>, RenderError> {
    let (tx, rx) = mpsc::channel();
    buffer.map_async(wgpu::MapMode::Read, 0..size, move |r| {
        let _ = tx.send(r);
    });
    device
        .poll(wgpu::PollType::wait_indefinitely())
        .map_err(|e| RenderError::Gpu(format!("waiting for readback: {e}")))?;
    rx.recv()
        .map_err(|e| RenderError::Gpu(format!("readback callback lost: {e}")))?
        .map_err(|e| RenderError::Gpu(format!("mapping the readback buffer: {e}")))?;
    let view = buffer
        .get_mapped_range(0..size)
        .map_err(|e| RenderError::Gpu(format!("mapped range: {e:?}")))?;
    Ok(view.to_vec())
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
