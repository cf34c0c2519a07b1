//! One frame on the GPU: the frame's uniforms, the pass table, a dispatch per sample and
//! tile, and the readback.

use super::bindings::{FrameGroup, PassGroup, SceneGroup};
use super::pipelines::{PipelineKey, WORKGROUP_X, WORKGROUP_Y};
use super::readback::{copy_tile, read_buffer, staging_bytes, unpack_tile};
use super::tiles::{Tile, TilePlan};
use super::{GpuRenderer, PreparedScene};
use crate::error::RenderError;
use crate::image::Image;
use crate::job::RenderJob;
use crate::layout::{FrameParams, LightSet, PassParams};
use crate::twin::CameraTwin;

/// The frame's constants (`FrameParams`).
fn frame_params(job: &RenderJob, node_count: u32) -> FrameParams {
    let (scene, settings) = (job.scene(), job.settings());
    let (sun_direction, sun_irradiance) = scene.sun.unwrap_or_default();
    FrameParams {
        width: settings.width,
        height: settings.height,
        seed: settings.seed,
        mode: job.mode() as u32,
        node_count,
        light_count: scene.lights.len() as u32,
        sun_enabled: u32::from(scene.sun.is_some()),
        _pad0: 0,
        sky: scene.sky.extend(0.0).to_array(),
        sun_direction: sun_direction.extend(0.0).to_array(),
        sun_irradiance: sun_irradiance.extend(0.0).to_array(),
    }
}

/// The pass table of one tile: a `PassParams` per sample, `stride` bytes apart (the
/// uniform offset alignment).
fn pass_table(tile: &Tile, spp: u32, stride: u64) -> Vec<u8> {
    let mut table = vec![0u8; (stride * u64::from(spp)) as usize];
    for s in 0..spp {
        let p = PassParams {
            tile_x: tile.x,
            tile_y: tile.y,
            tile_width: tile.width,
            tile_height: tile.height,
            sample_index: s,
            ..Default::default()
        };
        let at = (stride * u64::from(s)) as usize;
        table[at..at + size_of::<PassParams>()].copy_from_slice(bytemuck::bytes_of(&p));
    }
    table
}

/// Everything the dispatch loop binds.
struct Bound<'a> {
    pipeline: wgpu::ComputePipeline,
    scene: &'a wgpu::BindGroup,
    frame: wgpu::BindGroup,
    pass: wgpu::BindGroup,
    stride: u64,
}

impl GpuRenderer {
    /// [`GpuRenderer::render`] on an uploaded scene.
    ///
    /// # Errors
    /// As [`GpuRenderer::render`].
    pub fn render_prepared(
        &self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        prepared: &PreparedScene,
        job: &RenderJob,
        progress: &mut dyn FnMut(u64, u64),
    ) -> Result<Image, RenderError> {
        let scope = device.push_error_scope(wgpu::ErrorFilter::Validation);
        let (scene, settings) = (job.scene(), *job.settings());
        let camera = CameraTwin::new(job.camera(), scene.origin());
        let key = PipelineKey {
            mode: job.mode(),
            lookup: camera.lookup(),
            lights: LightSet {
                area: !scene.lights.is_empty(),
                sun: scene.sun.is_some(),
            },
            instances: scene.has_moving_meshes(),
        };
        let frame = FrameGroup::upload(device, &frame_params(job, prepared.node_count), &camera);
        let limits = device.limits();
        let plan = TilePlan::new(
            settings.width,
            settings.height,
            limits.max_storage_buffer_binding_size,
            limits.max_compute_workgroups_per_dimension,
        );
        let pass = PassGroup::create(
            device,
            plan.tile_pixels(),
            self.pass_stride,
            u64::from(settings.spp),
        );
        let staging = device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("readback"),
            size: staging_bytes(plan.tile_pixels()),
            usage: wgpu::BufferUsages::MAP_READ | wgpu::BufferUsages::COPY_DST,
            mapped_at_creation: false,
        });
        let bound = Bound {
            pipeline: self.pipelines.render(device, key),
            scene: &prepared.bind_group,
            frame: frame.bind(device, &self.layouts.frame),
            pass: pass.bind(device, &self.layouts.pass),
            stride: self.pass_stride,
        };
        let mut image = Image::empty(settings.width, settings.height);
        let total = job.total_samples();
        let mut done = 0u64;
        progress(0, total);
        for tile in plan.tiles() {
            let table = pass_table(&tile, settings.spp, self.pass_stride);
            queue.write_buffer(&pass.pass_params, 0, &table);
            let per_submit = TilePlan::samples_per_submit(&tile, settings.spp);
            let mut s0 = 0;
            while s0 < settings.spp {
                let s1 = (s0 + per_submit).min(settings.spp);
                dispatch_samples(device, queue, &bound, &tile, s0..s1)?;
                done += tile.pixels() * u64::from(s1 - s0);
                progress(done, total);
                s0 = s1;
            }
            let mut encoder = device.create_command_encoder(&wgpu::CommandEncoderDescriptor {
                label: Some("readback"),
            });
            copy_tile(
                &mut encoder,
                &pass.accum,
                &pass.first_hit,
                &staging,
                tile.pixels(),
            );
            queue.submit([encoder.finish()]);
            let bytes = read_buffer(device, &staging, staging_bytes(tile.pixels()))?;
            unpack_tile(&bytes, &tile, settings.spp, scene, &mut image);
        }
        if let Some(e) = pollster::block_on(scope.pop()) {
            return Err(RenderError::Gpu(e.to_string()));
        }
        Ok(image)
    }
}

/// One submission: a dispatch per sample in `samples` over `tile`, then wait.
fn dispatch_samples(
    device: &wgpu::Device,
    queue: &wgpu::Queue,
    bound: &Bound,
    tile: &Tile,
    samples: std::ops::Range<u32>,
) -> Result<(), RenderError> {
    let mut encoder = device.create_command_encoder(&wgpu::CommandEncoderDescriptor {
        label: Some("samples"),
    });
    {
        let mut cpass = encoder.begin_compute_pass(&wgpu::ComputePassDescriptor {
            label: Some("samples"),
            timestamp_writes: None,
        });
        cpass.set_pipeline(&bound.pipeline);
        cpass.set_bind_group(SceneGroup::GROUP, bound.scene, &[]);
        cpass.set_bind_group(FrameGroup::GROUP, &bound.frame, &[]);
        for s in samples {
            cpass.set_bind_group(
                PassGroup::GROUP,
                &bound.pass,
                &[(bound.stride * u64::from(s)) as u32],
            );
            cpass.dispatch_workgroups(
                tile.width.div_ceil(WORKGROUP_X),
                tile.height.div_ceil(WORKGROUP_Y),
                1,
            );
        }
    }
    queue.submit([encoder.finish()]);
    device
        .poll(wgpu::PollType::wait_indefinitely())
        .map_err(|e| RenderError::Gpu(format!("waiting for a pass: {e}")))?;
    Ok(())
}
