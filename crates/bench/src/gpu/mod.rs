//! The GPU half of the benchmark: the camera lookup's share of frame time, the image
//! error of tables against a many-sample `exact` render, and how render time grows
//! with triangles, pixels and samples (with the BVH build time beside it).
//!
//! Every figure is a time of `GpuRenderer::render_prepared` (upload of the frame's
//! camera, every pass, readback) on an already uploaded scene, repeated: wall time,
//! and the CPU time of this process (on lavapipe, the kernels' own work). Modes that
//! are compared are interleaved in rounds and compared within a round, so they share
//! the machine's state.

use std::path::Path;
use std::time::Instant;

use anyhow::{anyhow, Context, Result};
use glam::DVec3;
use shutter_core::scene::{load_scene, CameraDesc, SceneDesc, TableSize};
use shutter_core::{CameraPath, Key, Lookup, Scheme, Shutter};
use shutter_render::{
    FrameCamera, Gpu, GpuRenderer, Image, ImageSettings, Lighting, Material, PreparedScene,
    RenderError, RenderJob, RenderMode, Scene,
};

mod image_error;
pub(crate) mod lookup_cost;
mod scale;

pub use image_error::{exact_check, image_error, ExactCheck, ImageConfig, ImageError};
pub use lookup_cost::{lookup_cost, lookup_ratio, LookupConfig, LookupCost};
pub use scale::{frame_sweeps, triangle_sweep, FrameSweeps, MeshScale, ScaleConfig};

use crate::cpu_time;
use crate::stats::Stat;
use shutter_render::layout::{TRIANGLE_BINDINGS, TRIANGLE_CHUNK};

/// Bytes of one triangle and one CWBVH node on the GPU.
pub(crate) const TRIANGLE_BYTES: u64 = size_of::<shutter_render::layout::Triangle>() as u64;
pub(crate) const NODE_BYTES: u64 = size_of::<obvhs::cwbvh::node::CwBvhNode>() as u64;

/// The device, the kernels and the adapter's name.
pub struct GpuBench {
    pub(crate) gpu: Gpu,
    pub(crate) renderer: GpuRenderer,
    /// Adapter name and backend, as printed beside every GPU figure.
    pub device_name: String,
    /// The driver's own description.
    pub driver: String,
    /// The adapter runs on the CPU (lavapipe): the CPU time of this process's threads
    /// is then the work a frame took, which other work on the machine does not inflate.
    pub cpu_adapter: bool,
}

impl GpuBench {
    /// Open the adapter the renderer would use.
    ///
    /// # Errors
    /// When there is no adapter (the message names the driver package) or the kernels
    /// cannot be built.
    pub fn open() -> Result<GpuBench> {
        let gpu = Gpu::new().map_err(|e| match e {
            RenderError::NoAdapter(m) => anyhow!(
                "no GPU adapter for the GPU half of the benchmark: {m}; run with --skip-gpu to measure the CPU half only"
            ),
            e => anyhow!(e),
        })?;
        let renderer = GpuRenderer::new(&gpu.device)?;
        let i = &gpu.adapter_info;
        let device_name = format!("{} ({:?}, {:?})", i.name, i.backend, i.device_type);
        let driver = format!("{} {}", i.driver, i.driver_info).trim().to_string();
        let cpu_adapter = i.device_type == wgpu::DeviceType::Cpu;
        Ok(GpuBench {
            gpu,
            renderer,
            device_name,
            driver,
            cpu_adapter,
        })
    }

    /// Upload a scene, or say why the adapter cannot hold it.
    pub(crate) fn prepare(&self, scene: &Scene) -> Result<PreparedScene, String> {
        let limits = self.gpu.device.limits();
        let binding = limits.max_storage_buffer_binding_size;
        // The triangles bind TRIANGLE_CHUNK at a time over TRIANGLE_BINDINGS bindings.
        let chunk = u64::from(TRIANGLE_CHUNK) * TRIANGLE_BYTES;
        let tris = scene.triangle_count() as u64;
        let most = TRIANGLE_BINDINGS as u64 * u64::from(TRIANGLE_CHUNK);
        if tris > most || chunk.min(tris * TRIANGLE_BYTES) > binding {
            return Err(format!(
                "{tris} triangles (at most {most}, {} MiB a binding) exceed the adapter's largest storage binding ({} MiB)",
                chunk >> 20,
                binding >> 20
            ));
        }
        // The nodes: the renderer refuses more than its node texture holds.
        self.renderer
            .prepare(&self.gpu.device, &self.gpu.queue, scene)
            .map_err(|e| e.to_string())
    }

    /// One warm-up frame, then `repeats` (at least one) timed frames.
    pub(crate) fn time_frames(
        &self,
        scene: &Scene,
        prepared: &PreparedScene,
        camera: &FrameCamera,
        settings: &ImageSettings,
        mode: RenderMode,
        repeats: usize,
    ) -> Result<Vec<Frame>> {
        self.render(scene, prepared, camera, settings, mode)?;
        (0..repeats.max(1))
            .map(|_| {
                self.render(scene, prepared, camera, settings, mode)
                    .map(|r| r.0)
            })
            .collect()
    }

    /// One timed render.
    pub(crate) fn render(
        &self,
        scene: &Scene,
        prepared: &PreparedScene,
        camera: &FrameCamera,
        settings: &ImageSettings,
        mode: RenderMode,
    ) -> Result<(Frame, Image)> {
        let job = RenderJob::new(scene, camera, settings)?.with_mode(mode);
        let cpu = cpu_time::process();
        let start = Instant::now();
        let image = self.renderer.render_prepared(
            &self.gpu.device,
            &self.gpu.queue,
            prepared,
            &job,
            &mut |_, _| {},
        )?;
        let wall_ms = start.elapsed().as_secs_f64() * 1e3;
        let cpu_ms = match (cpu, cpu_time::process()) {
            (Some(a), Some(b)) => Some(b.saturating_sub(a).as_secs_f64() * 1e3),
            _ => None,
        };
        Ok((Frame { wall_ms, cpu_ms }, image))
    }
}

/// The cost of one frame.
#[derive(Clone, Copy, Debug)]
pub struct Frame {
    /// Wall time, ms.
    pub wall_ms: f64,
    /// CPU time of this process (all its threads), ms. On a CPU adapter (lavapipe) the
    /// kernels run on this process's threads, so this is the work the frame took,
    /// whatever else the machine was doing.
    pub cpu_ms: Option<f64>,
}

/// Statistics of the frames' wall times and (where known) CPU times.
fn frame_stats(frames: &[Frame]) -> (Stat, Option<Stat>) {
    let wall: Vec<f64> = frames.iter().map(|f| f.wall_ms).collect();
    let cpu: Option<Vec<f64>> = frames.iter().map(|f| f.cpu_ms).collect();
    (Stat::of(&wall), cpu.map(|c| Stat::of(&c)))
}

/// The camera of a benchmark path under `scheme`, for a `width` × `height` frame.
pub(crate) fn camera(
    keys: &[Key],
    scheme: Scheme,
    table: TableSize,
    lookup: Lookup,
    width: u32,
    height: u32,
) -> Result<FrameCamera> {
    let path = CameraPath::new(scheme, keys.to_vec())?;
    let desc = CameraDesc {
        max_error_px: 0.1,
        ..CameraDesc::new(path, Shutter::UNIT, table, lookup)
    };
    Ok(FrameCamera::new(&desc, width, height)?)
}

/// The subject scene that ships with the lab's scenes (bunny, teapot, dragon on a
/// floor, an area light and a sun), from `assets/scenes/orbit-90.toml`.
pub fn subject_scene(assets: &Path) -> Result<(SceneDesc, Scene)> {
    let file = assets.join("scenes").join("orbit-90.toml");
    let desc = load_scene(&file).with_context(|| format!("loading {}", file.display()))?;
    let scene = Scene::load(&desc)?;
    Ok((desc, scene))
}

/// The sun and sky of the scale and sky-only scenes.
fn lighting() -> Lighting {
    Lighting {
        sun: Some(shutter_core::scene::Sun {
            direction: DVec3::new(0.4, 1.0, 0.6).normalize(),
            irradiance: DVec3::new(2.2, 2.1, 1.9),
        }),
        area_lights: Vec::new(),
        sky: DVec3::new(0.35, 0.45, 0.6),
    }
}

/// The grey of every mesh the sweeps render.
fn material() -> Material {
    Material {
        albedo: DVec3::new(0.7, 0.7, 0.7),
        emission: DVec3::ZERO,
    }
}
