//! One frame on the GPU: the frame's uniforms, the pass table, a dispatch per pass (a run
//! of consecutive samples, looped over in the kernel) and tile, and the readback.

use std::ops::Range;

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

/// The passes of one tile: runs of at most `per_dispatch` consecutive samples, grouped by
/// submission (runs of `per_submit` samples), in sample order.
fn passes(spp: u32, per_submit: u32, per_dispatch: u32) -> Vec<Vec<Range<u32>>> {
    let (per_submit, per_dispatch) = (per_submit.max(1), per_dispatch.max(1));
    (0..spp)
        .step_by(per_submit as usize)
        .map(|s0| {
            let s1 = s0.saturating_add(per_submit).min(spp);
            (s0..s1)
                .step_by(per_dispatch as usize)
                .map(|d| d..d.saturating_add(per_dispatch).min(s1))
                .collect()
        })
        .collect()
}

/// A multiplier for the kernel's block-row permutation over `rows` block rows: near
/// rows / φ (the golden ratio, so consecutive workgroup rows land far apart and any run
/// of them covers the tile evenly; Knuth, TAOCP vol. 3, §6.4) and coprime to `rows`, so
/// r ↦ r · stride mod rows is a permutation.
fn row_stride(rows: u32) -> u32 {
    let gcd = |mut a: u32, mut b: u32| {
        while b != 0 {
            (a, b) = (b, a % b);
        }
        a
    };
    let mut s = ((f64::from(rows) * 0.618_033_988_75).round() as u32).max(1);
    while gcd(s, rows.max(1)) != 1 {
        s += 1;
    }
    s
}

/// The pass table of one tile: a `PassParams` per pass, `stride` bytes apart (the uniform
/// offset alignment).
fn pass_table(tile: &Tile, passes: &[Range<u32>], stride: u64) -> Vec<u8> {
    let mut table = vec![0u8; (stride * passes.len() as u64) as usize];
    for (i, run) in passes.iter().enumerate() {
        let p = PassParams {
            tile_x: tile.x,
            tile_y: tile.y,
            tile_width: tile.width,
            tile_height: tile.height,
            sample_index: run.start,
            sample_count: run.end - run.start,
            row_stride: row_stride(tile.height.div_ceil(WORKGROUP_Y)),
            ..Default::default()
        };
        let at = (stride * i as u64) as usize;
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
        let options = self.options;
        if options.profile.counts() && !device.features().contains(wgpu::Features::SUBGROUP) {
            return Err(RenderError::Gpu(format!(
                "the divergence counters ({:?}) need subgroup operations, which this device lacks",
                options.profile
            )));
        }
        let scope = device.push_error_scope(wgpu::ErrorFilter::Validation);
        let (scene, settings) = (job.scene(), *job.settings());
        let camera = CameraTwin::new(job.camera(), scene.origin());
        let key = PipelineKey {
            mode: job.mode(),
            lookup: camera.lookup(),
            fov_varies: camera.fov_varies(),
            lights: LightSet {
                area: !scene.lights.is_empty(),
                sun: scene.sun.is_some(),
            },
            instances: scene.has_moving_meshes(),
            single_sided: scene.has_single_sided(),
            profile: options.profile,
            private_stack: options.private_stack,
            split_triangles: prepared.split_triangles,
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
            let per_submit = TilePlan::samples_per_submit(&tile, settings.spp);
            let submits = passes(settings.spp, per_submit, options.samples_per_dispatch);
            let flat: Vec<Range<u32>> = submits.iter().flatten().cloned().collect();
            queue.write_buffer(
                &pass.pass_params,
                0,
                &pass_table(&tile, &flat, self.pass_stride),
            );
            let mut first = 0;
            for submit in &submits {
                dispatch_passes(device, queue, &bound, &tile, first..first + submit.len())?;
                first += submit.len();
                let samples = submit.last().map_or(0, |r| r.end) - submit[0].start;
                done += tile.pixels() * u64::from(samples);
                progress(done, total);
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

/// One submission: the dispatches of passes `passes` (indices into the pass table) over
/// `tile`, then wait.
fn dispatch_passes(
    device: &wgpu::Device,
    queue: &wgpu::Queue,
    bound: &Bound,
    tile: &Tile,
    passes: Range<usize>,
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
        for i in passes {
            cpass.set_bind_group(
                PassGroup::GROUP,
                &bound.pass,
                &[(bound.stride * i as u64) as u32],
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

#[cfg(test)]
mod tests {
    use super::passes;

    /// The passes cover 0..spp once, in order, each within `per_dispatch` samples and
    /// inside its submission.
    #[test]
    fn passes_partition_the_samples_in_order() {
        for (spp, per_submit, per_dispatch) in [
            (64, 6, u32::MAX),
            (64, 6, 1),
            (64, 6, 4),
            (3, 3, u32::MAX),
            (1, 1, 1),
            (7, 100, 2),
        ] {
            let submits = passes(spp, per_submit, per_dispatch);
            let mut next = 0;
            for (k, submit) in submits.iter().enumerate() {
                let first = k as u32 * per_submit;
                for run in submit {
                    assert_eq!(run.start, next, "{spp} {per_submit} {per_dispatch}");
                    assert!(run.end > run.start && run.end - run.start <= per_dispatch);
                    assert!(run.start >= first && run.end <= first + per_submit);
                    next = run.end;
                }
            }
            assert_eq!(next, spp);
        }
        // The default: one dispatch per submission.
        let whole = passes(64, 6, u32::MAX);
        assert!(whole.iter().all(|submit| submit.len() == 1));
        assert_eq!((whole[0][0].clone(), whole[10][0].clone()), (0..6, 60..64));
        assert_eq!(passes(3, 3, 1), [[0..1, 1..2, 2..3]]);
    }

    /// r ↦ r · stride mod rows visits every block row once, for every tile height up
    /// to 4096 rows of workgroups; and the first half of the workgroup rows (one thread's
    /// share of two) covers both halves of the tile about equally.
    #[test]
    fn the_block_row_permutation_is_one() {
        for rows in 1..=4096u32 {
            let s = super::row_stride(rows);
            let mut seen = vec![false; rows as usize];
            for r in 0..rows {
                let b = ((u64::from(r) * u64::from(s)) % u64::from(rows)) as usize;
                assert!(!seen[b], "rows {rows}, stride {s}: block row {b} twice");
                seen[b] = true;
            }
            if rows >= 16 {
                let top = (0..rows / 2).filter(|r| (r * s) % rows < rows / 2).count() as f64;
                let half = f64::from(rows / 2);
                assert!(
                    (top / half - 0.5).abs() < 0.2,
                    "rows {rows}: {top} of {half} on top"
                );
            }
        }
    }
}
