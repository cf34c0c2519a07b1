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

use anyhow::{anyhow, bail, Context, Result};
use glam::DVec3;
use shutter_core::scene::{load_scene, CameraDesc, SceneDesc, TableSize};
use shutter_core::{CameraPath, Key, LookAt, Lookup, Pose, Scheme, Shutter, TimeWarp};
use shutter_render::layout::{MODE_PRIMARY, MODE_SHADE};
use shutter_render::{
    FrameCamera, Gpu, GpuRenderer, Image, Lighting, Material, PreparedScene, RenderError,
    RenderSettings, Scene,
};

use super::mesh;
use super::paths::BenchPath;
use super::stats::{Quartiles, Stat};
use crate::cpu_time;

/// Bytes of one triangle and one CWBVH node on the GPU.
const TRIANGLE_BYTES: u64 = 48;
const NODE_BYTES: u64 = 80;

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
        let cpu_adapter = format!("{:?}", i.device_type) == "Cpu";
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
        let tri = scene.triangle_count() as u64 * TRIANGLE_BYTES;
        let nodes = scene.node_count() as u64 * NODE_BYTES;
        if tri > binding || nodes > binding || tri > limits.max_buffer_size {
            return Err(format!(
                "the triangle buffer ({} MiB) or node buffer ({} MiB) exceeds the adapter's largest storage binding ({} MiB)",
                tri >> 20,
                nodes >> 20,
                binding >> 20
            ));
        }
        Ok(self.renderer.prepare(&self.gpu.device, scene))
    }

    /// One warm-up frame, then `repeats` (at least one) timed frames.
    pub(crate) fn time_frames(
        &self,
        scene: &Scene,
        prepared: &PreparedScene,
        camera: &FrameCamera,
        settings: &RenderSettings,
        mode: u32,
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
    fn render(
        &self,
        scene: &Scene,
        prepared: &PreparedScene,
        camera: &FrameCamera,
        settings: &RenderSettings,
        mode: u32,
    ) -> Result<(Frame, Image)> {
        let cpu = cpu_time::process();
        let start = Instant::now();
        let image = self.renderer.render_prepared(
            &self.gpu.device,
            &self.gpu.queue,
            scene,
            prepared,
            camera,
            settings,
            mode,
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
    let desc = CameraDesc {
        path: CameraPath::new(scheme, keys.to_vec())?,
        shutter: Shutter {
            open: 0.0,
            close: 1.0,
            warp: TimeWarp::Linear,
        },
        table,
        lookup,
        max_error_px: 0.1,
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

// ---------------------------------------------------------------------------------
// The camera lookup's share of frame time.

/// One camera mode of the lookup-cost measurement.
#[derive(Clone, Debug)]
pub struct LookupCost {
    /// The scene and kernel: `subject, primary rays`, `subject, direct lighting`, `sky
    /// only (every ray misses), primary rays`.
    pub setup: &'static str,
    /// `static (1 entry)`, `nearest, N = 64`, `linear, N = 64`, `exact trs-slerp`, …
    pub mode: String,
    /// Wall time of a frame, milliseconds.
    pub ms: Stat,
    /// CPU time of a frame (this process, every thread), milliseconds.
    pub cpu_ms: Option<Stat>,
    /// Wall time of this mode's frame in each round, milliseconds, in round order.
    pub rounds_ms: Vec<f64>,
    /// This mode's frame over the static camera's frame of the same round, over the
    /// rounds.
    pub ratio: Quartiles,
}

impl LookupCost {
    /// How far the fastest frame can be trusted: (third fastest − fastest) / fastest.
    pub fn fastest_resolution(&self) -> f64 {
        let mut s = self.rounds_ms.clone();
        s.sort_by(f64::total_cmp);
        match s.as_slice() {
            [a, _, c, ..] => (c - a) / a,
            [a, b] => (b - a) / a,
            _ => 0.0,
        }
    }
}

/// A mode's cost relative to the static camera of its setup, and the noise of that
/// figure: the fastest frame over the static camera's fastest (a quiet machine), or the
/// median of the per-round ratios (`paired`, a busy one).
pub fn lookup_ratio(all: &[LookupCost], x: &LookupCost, paired: bool) -> (f64, f64) {
    let base = all
        .iter()
        .find(|b| b.setup == x.setup && b.mode.starts_with("static"));
    match base {
        Some(b) if !paired => (
            x.ms.min / b.ms.min,
            x.fastest_resolution().max(b.fastest_resolution()),
        ),
        _ => (x.ratio.median, x.ratio.spread()),
    }
}

/// Settings of the lookup-cost measurement.
#[derive(Clone, Copy, Debug)]
pub struct LookupConfig {
    /// Frame.
    pub width: u32,
    /// Frame.
    pub height: u32,
    /// Samples per pixel.
    pub spp: u32,
    /// Interleaved repeats.
    pub repeats: usize,
    /// Entries of the tables.
    pub table_n: usize,
}

/// A scene whose one triangle lies behind the camera of `path`: every camera ray
/// misses, so a frame is ray generation, the camera lookup and one root test.
fn sky_only_scene(path: &BenchPath) -> Result<Scene> {
    let eye = match path.keys[0].pose {
        Pose::LookAt(l) => l.eye,
        Pose::Matrix(m) => m.w_axis.truncate(),
    };
    let behind = eye + DVec3::new(0.0, 0.0, 100.0);
    let tri = [behind, behind + DVec3::X, behind + DVec3::Y];
    Ok(Scene::from_triangles(
        &[tri],
        &[0],
        &[material()],
        &lighting(),
        eye,
    )?)
}

/// Render the same scene through a static camera and through a near-identity path
/// (1e-6 rad: the same rays, to a millionth of a pixel) looked up by `nearest`,
/// `linear` and `exact`, interleaved (the order reversed every other round), so the
/// differences are the lookup's cost alone. Three setups: the subject scene with
/// primary rays and with direct lighting, and a scene every ray misses (the largest
/// share the lookup can take).
pub fn lookup_cost(
    g: &GpuBench,
    subject: &Scene,
    path: &BenchPath,
    cfg: LookupConfig,
) -> Result<Vec<LookupCost>> {
    let sky = sky_only_scene(path)?;
    let (w, h) = (cfg.width, cfg.height);
    let still = vec![
        path.keys[0],
        Key {
            time: 1.0,
            ..path.keys[0]
        },
    ];
    let n = TableSize::Fixed(cfg.table_n);
    let modes: Vec<(String, FrameCamera)> = vec![
        (
            "static (1 entry)".into(),
            camera(&still, Scheme::TrsSlerp, n, Lookup::Nearest, w, h)?,
        ),
        (
            format!("nearest, N = {}", cfg.table_n),
            camera(&path.keys, Scheme::TrsSlerp, n, Lookup::Nearest, w, h)?,
        ),
        (
            format!("linear, N = {}", cfg.table_n),
            camera(&path.keys, Scheme::TrsSlerp, n, Lookup::Linear, w, h)?,
        ),
        (
            "exact matrix-lerp".into(),
            camera(&path.keys, Scheme::MatrixLerp, n, Lookup::Exact, w, h)?,
        ),
        (
            "exact lookat-lerp".into(),
            camera(&path.keys, Scheme::LookAtLerp, n, Lookup::Exact, w, h)?,
        ),
        (
            "exact trs-slerp".into(),
            camera(&path.keys, Scheme::TrsSlerp, n, Lookup::Exact, w, h)?,
        ),
    ];
    let settings = RenderSettings {
        width: w,
        height: h,
        spp: cfg.spp,
        seed: 1,
    };
    let tiny = RenderSettings {
        width: 1,
        height: 1,
        spp: 1,
        seed: 1,
    };
    let mut out = Vec::new();
    let setups: [(&'static str, &Scene, u32); 3] = [
        ("subject, primary rays", subject, MODE_PRIMARY),
        ("subject, direct lighting", subject, MODE_SHADE),
        (
            "sky only (every ray misses), primary rays",
            &sky,
            MODE_PRIMARY,
        ),
    ];
    for (setup, scene, mode) in setups {
        let prepared = g.prepare(scene).map_err(|e| anyhow!(e))?;
        // Warm-up: one frame of each mode.
        for (_, cam) in &modes {
            g.render(scene, &prepared, cam, &settings, mode)?;
        }
        let mut times: Vec<Vec<Frame>> = vec![Vec::new(); modes.len() + 1];
        for round in 0..cfg.repeats.max(1) {
            let mut order: Vec<usize> = (0..modes.len()).collect();
            if round % 2 == 1 {
                order.reverse();
            }
            for i in order {
                times[i].push(g.render(scene, &prepared, &modes[i].1, &settings, mode)?.0);
            }
            // The fixed cost of one call: a 1×1 frame of the static camera.
            times[modes.len()].push(g.render(scene, &prepared, &modes[0].1, &tiny, mode)?.0);
        }
        let base: Vec<f64> = times[0].iter().map(|f| f.wall_ms).collect();
        let names = modes.iter().map(|m| m.0.clone()).chain(std::iter::once(
            "1×1 frame (fixed cost of a call)".to_string(),
        ));
        for (name, t) in names.zip(&times) {
            let (ms, cpu_ms) = frame_stats(t);
            let rounds_ms: Vec<f64> = t.iter().map(|f| f.wall_ms).collect();
            out.push(LookupCost {
                setup,
                mode: name,
                ms,
                cpu_ms,
                ratio: Quartiles::paired(&rounds_ms, &base),
                rounds_ms,
            });
        }
    }
    Ok(out)
}

// ---------------------------------------------------------------------------------
// Image error of tables against a many-sample exact render.

/// Settings of the image-error measurement.
#[derive(Clone, Debug)]
pub struct ImageConfig {
    /// Frame.
    pub width: u32,
    /// Frame.
    pub height: u32,
    /// Samples of every table render (and of the same-seed exact render).
    pub spp: u32,
    /// Samples of the reference `exact` render.
    pub reference_spp: u32,
    /// Table sizes.
    pub table_sizes: Vec<usize>,
    /// Paths (by name) measured.
    pub paths: Vec<&'static str>,
}

/// One table render against the references.
#[derive(Clone, Debug)]
pub struct ImageError {
    /// Path name.
    pub path: &'static str,
    /// Scheme.
    pub scheme: Scheme,
    /// `nearest`, `linear`, or `exact` (the same-seed exact render itself).
    pub lookup: Lookup,
    /// Entries (0 for exact).
    pub n: usize,
    /// RMSE (linear RGB) against the many-sample exact render.
    pub rmse_vs_reference: f64,
    /// RMSE against the exact render with the same samples (seed and spp): the camera's
    /// share of the error, with the sampling noise cancelled.
    pub rmse_vs_same_samples: f64,
    /// Mean pixel value of the reference, for scale.
    pub reference_mean: f64,
}

/// RMSE over pixels and channels.
pub fn rmse(a: &Image, b: &Image) -> f64 {
    let n = a.rgb.len().min(b.rgb.len()).max(1);
    let sum: f64 = a
        .rgb
        .iter()
        .zip(&b.rgb)
        .map(|(x, y)| {
            (0..3)
                .map(|c| (f64::from(x[c]) - f64::from(y[c])).powi(2))
                .sum::<f64>()
        })
        .sum();
    (sum / (3 * n) as f64).sqrt()
}

fn mean(a: &Image) -> f64 {
    let n = a.rgb.len().max(1);
    a.rgb
        .iter()
        .map(|p| p.iter().map(|&c| f64::from(c)).sum::<f64>())
        .sum::<f64>()
        / (3 * n) as f64
}

/// For each path (trs-slerp): an `exact` render at `reference_spp`, one at `spp`, and
/// tables of each size by `nearest` and `linear` at `spp`, all with seed 1.
pub fn image_error(
    g: &GpuBench,
    scene: &Scene,
    paths: &[BenchPath],
    cfg: &ImageConfig,
) -> Result<Vec<ImageError>> {
    let prepared = g.prepare(scene).map_err(|e| anyhow!(e))?;
    let (w, h) = (cfg.width, cfg.height);
    let mut out = Vec::new();
    for name in &cfg.paths {
        let Some(p) = paths.iter().find(|p| p.name == *name) else {
            bail!("no benchmark path `{name}`")
        };
        let scheme = Scheme::TrsSlerp;
        let exact = camera(&p.keys, scheme, TableSize::Fixed(2), Lookup::Exact, w, h)?;
        let reference = g
            .render(
                scene,
                &prepared,
                &exact,
                &RenderSettings {
                    width: w,
                    height: h,
                    spp: cfg.reference_spp,
                    seed: 1,
                },
                MODE_SHADE,
            )?
            .1;
        let settings = RenderSettings {
            width: w,
            height: h,
            spp: cfg.spp,
            seed: 1,
        };
        let same = g.render(scene, &prepared, &exact, &settings, MODE_SHADE)?.1;
        let reference_mean = mean(&reference);
        out.push(ImageError {
            path: p.name,
            scheme,
            lookup: Lookup::Exact,
            n: 0,
            rmse_vs_reference: rmse(&same, &reference),
            rmse_vs_same_samples: 0.0,
            reference_mean,
        });
        for &n in &cfg.table_sizes {
            for lookup in [Lookup::Nearest, Lookup::Linear] {
                let cam = camera(&p.keys, scheme, TableSize::Fixed(n), lookup, w, h)?;
                let img = g.render(scene, &prepared, &cam, &settings, MODE_SHADE)?.1;
                out.push(ImageError {
                    path: p.name,
                    scheme,
                    lookup,
                    n,
                    rmse_vs_reference: rmse(&img, &reference),
                    rmse_vs_same_samples: rmse(&img, &same),
                    reference_mean,
                });
            }
        }
    }
    Ok(out)
}

/// The shader's `exact` against a 4096-entry `linear` table of the same scheme, same
/// samples: the table is within ~1e-4 px of the f64 path (see the accuracy sweep), so a
/// large RMSE here means the shader's exact evaluation is not the scheme core defines.
#[derive(Clone, Debug)]
pub struct ExactCheck {
    /// Path.
    pub path: &'static str,
    /// Scheme.
    pub scheme: Scheme,
    /// RMSE of exact against linear-4096, same samples.
    pub rmse: f64,
    /// Fraction of pixels whose first hit differs.
    pub primitive_mismatch: f64,
}

/// Run [`ExactCheck`] for the shader's three exact schemes on some paths.
pub fn exact_check(
    g: &GpuBench,
    scene: &Scene,
    paths: &[BenchPath],
    names: &[&'static str],
    size: (u32, u32),
    spp: u32,
) -> Result<Vec<ExactCheck>> {
    let prepared = g.prepare(scene).map_err(|e| anyhow!(e))?;
    let settings = RenderSettings {
        width: size.0,
        height: size.1,
        spp,
        seed: 1,
    };
    let mut out = Vec::new();
    for name in names {
        let Some(p) = paths.iter().find(|p| p.name == *name) else {
            bail!("no benchmark path `{name}`")
        };
        for scheme in [Scheme::MatrixLerp, Scheme::LookAtLerp, Scheme::TrsSlerp] {
            let exact = camera(
                &p.keys,
                scheme,
                TableSize::Fixed(2),
                Lookup::Exact,
                size.0,
                size.1,
            )?;
            let table = camera(
                &p.keys,
                scheme,
                TableSize::Fixed(4096),
                Lookup::Linear,
                size.0,
                size.1,
            )?;
            let a = g.render(scene, &prepared, &exact, &settings, MODE_SHADE)?.1;
            let b = g.render(scene, &prepared, &table, &settings, MODE_SHADE)?.1;
            let mismatch = a
                .primitive
                .iter()
                .zip(&b.primitive)
                .filter(|(x, y)| x != y)
                .count() as f64
                / a.primitive.len().max(1) as f64;
            out.push(ExactCheck {
                path: p.name,
                scheme,
                rmse: rmse(&a, &b),
                primitive_mismatch: mismatch,
            });
        }
    }
    Ok(out)
}

// ---------------------------------------------------------------------------------
// Scale.

/// One mesh of the triangle sweep.
#[derive(Clone, Debug)]
pub struct MeshScale {
    /// Mesh name.
    pub name: String,
    /// `shipped` (assets/meshes) or `procedural` (bumpy torus).
    pub kind: &'static str,
    /// Triangles.
    pub triangles: usize,
    /// BVH nodes.
    pub nodes: usize,
    /// Wall time of the CWBVH build (obvhs, the renderer's preset), ms.
    pub build_ms: Stat,
    /// Upload of the scene's buffers and a first 1×1 frame, ms.
    pub upload_ms: Option<f64>,
    /// Frame time, primary rays only, ms.
    pub primary_ms: Option<Stat>,
    /// Frame time, direct lighting, ms.
    pub shade_ms: Option<Stat>,
    /// CPU time of a primary-ray frame (this process), ms.
    pub primary_cpu_ms: Option<Stat>,
    /// CPU time of a shaded frame, ms.
    pub shade_cpu_ms: Option<Stat>,
    /// Why it was not rendered.
    pub skipped: Option<String>,
}

/// Settings of the scale sweeps.
#[derive(Clone, Debug)]
pub struct ScaleConfig {
    /// Shipped meshes (file names in assets/meshes).
    pub meshes: Vec<&'static str>,
    /// Procedural mesh sizes (triangles).
    pub procedural: Vec<usize>,
    /// Frame and samples of the triangle sweep (primary kernel).
    pub primary: RenderSettings,
    /// Frame and samples of the triangle sweep (shading kernel).
    pub shade: RenderSettings,
    /// Repeats of each frame.
    pub repeats: usize,
    /// Builds of each BVH below a million triangles (one above).
    pub build_repeats: usize,
    /// Image sizes of the image-size sweep.
    pub sizes: Vec<(u32, u32)>,
    /// Samples per pixel of the image-size sweep.
    pub sizes_spp: u32,
    /// Samples of the sample sweep.
    pub spps: Vec<u32>,
    /// Frame of the sample sweep.
    pub spp_size: (u32, u32),
}

/// A static camera framing a box: looking at its centre from 2.6 radii away, slightly
/// above and to the side.
fn framing_keys(lo: DVec3, hi: DVec3) -> Vec<Key> {
    let c = 0.5 * (lo + hi);
    let r = (0.5 * (hi - lo).length()).max(1e-6);
    let eye = c + DVec3::new(0.35, 0.45, 1.0).normalize() * (r / (20f64.to_radians().sin()));
    let k = Key {
        time: 0.0,
        pose: Pose::LookAt(LookAt {
            eye,
            look: c,
            up: DVec3::Y,
        }),
        fov_deg: 40.0,
    };
    vec![k, Key { time: 1.0, ..k }]
}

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

fn material() -> Material {
    Material {
        albedo: DVec3::new(0.7, 0.7, 0.7),
        emission: DVec3::ZERO,
    }
}

/// Triangles of an OBJ file: `v` lines and `f` lines (fan-triangulated; `v/t/n` and
/// negative indices accepted). Enough for the shipped meshes.
pub fn read_obj(path: &Path) -> Result<Vec<[DVec3; 3]>> {
    let text =
        std::fs::read_to_string(path).with_context(|| format!("reading {}", path.display()))?;
    let mut v: Vec<DVec3> = Vec::new();
    let mut tris = Vec::new();
    for (line_no, line) in text.lines().enumerate() {
        let mut it = line.split_whitespace();
        match it.next() {
            Some("v") => {
                let c: Vec<f64> = it
                    .take(3)
                    .map(str::parse)
                    .collect::<Result<_, _>>()
                    .with_context(|| format!("{}:{}: bad vertex", path.display(), line_no + 1))?;
                if c.len() != 3 {
                    bail!(
                        "{}:{}: a vertex needs 3 coordinates",
                        path.display(),
                        line_no + 1
                    );
                }
                v.push(DVec3::new(c[0], c[1], c[2]));
            }
            Some("f") => {
                let idx: Vec<usize> = it
                    .map(|s| {
                        let i: i64 = s.split('/').next().unwrap_or("").parse().ok()?;
                        let k = if i < 0 { v.len() as i64 + i } else { i - 1 };
                        (0..v.len() as i64).contains(&k).then_some(k as usize)
                    })
                    .collect::<Option<_>>()
                    .ok_or_else(|| anyhow!("{}:{}: bad face", path.display(), line_no + 1))?;
                for k in 1..idx.len().saturating_sub(1) {
                    tris.push([v[idx[0]], v[idx[k]], v[idx[k + 1]]]);
                }
            }
            _ => {}
        }
    }
    Ok(tris)
}

fn bounds(tris: &[[DVec3; 3]]) -> (DVec3, DVec3) {
    tris.iter().flatten().fold(
        (DVec3::splat(f64::INFINITY), DVec3::splat(f64::NEG_INFINITY)),
        |(lo, hi), p| (lo.min(*p), hi.max(*p)),
    )
}

/// Build, upload and render one mesh.
fn one_mesh(
    g: &GpuBench,
    name: String,
    kind: &'static str,
    tris: &[[DVec3; 3]],
    cfg: &ScaleConfig,
) -> Result<MeshScale> {
    let (lo, hi) = bounds(tris);
    let keys = framing_keys(lo, hi);
    let materials = vec![0u32; tris.len()];
    let eye = match keys[0].pose {
        Pose::LookAt(l) => l.eye,
        Pose::Matrix(m) => m.w_axis.truncate(),
    };
    let build = || Scene::from_triangles(tris, &materials, &[material()], &lighting(), eye);
    let scene = build()?;
    let mut builds = vec![scene.build_time().as_secs_f64() * 1e3];
    // Large builds take seconds each: two of them are enough to see the noise.
    let repeats = if tris.len() < 1_000_000 {
        cfg.build_repeats
    } else {
        cfg.build_repeats.min(2)
    };
    for _ in 1..repeats {
        builds.push(build()?.build_time().as_secs_f64() * 1e3);
    }
    let mut row = MeshScale {
        name,
        kind,
        triangles: scene.triangle_count(),
        nodes: scene.node_count(),
        build_ms: Stat::of(&builds),
        upload_ms: None,
        primary_ms: None,
        shade_ms: None,
        primary_cpu_ms: None,
        shade_cpu_ms: None,
        skipped: None,
    };
    let start = Instant::now();
    let prepared = match g.prepare(&scene) {
        Ok(p) => p,
        Err(e) => {
            row.skipped = Some(e);
            return Ok(row);
        }
    };
    // The upload is queued; the first render waits for it.
    let cam = camera(
        &keys,
        Scheme::TrsSlerp,
        TableSize::Fixed(1),
        Lookup::Nearest,
        cfg.primary.width,
        cfg.primary.height,
    )?;
    g.render(
        &scene,
        &prepared,
        &cam,
        &RenderSettings {
            width: 1,
            height: 1,
            spp: 1,
            seed: 1,
        },
        MODE_PRIMARY,
    )?;
    row.upload_ms = Some(start.elapsed().as_secs_f64() * 1e3);
    let shade_cam = camera(
        &keys,
        Scheme::TrsSlerp,
        TableSize::Fixed(1),
        Lookup::Nearest,
        cfg.shade.width,
        cfg.shade.height,
    )?;
    let (mut p, mut s) = (Vec::new(), Vec::new());
    for _ in 0..cfg.repeats.max(1) {
        p.push(
            g.render(&scene, &prepared, &cam, &cfg.primary, MODE_PRIMARY)?
                .0,
        );
        s.push(
            g.render(&scene, &prepared, &shade_cam, &cfg.shade, MODE_SHADE)?
                .0,
        );
    }
    let (p, p_cpu) = frame_stats(&p);
    let (s, s_cpu) = frame_stats(&s);
    row.primary_ms = Some(p);
    row.shade_ms = Some(s);
    row.primary_cpu_ms = p_cpu;
    row.shade_cpu_ms = s_cpu;
    Ok(row)
}

/// Render time against triangle count: the shipped meshes and the procedural torus.
pub fn triangle_sweep(g: &GpuBench, assets: &Path, cfg: &ScaleConfig) -> Result<Vec<MeshScale>> {
    let mut rows = Vec::new();
    for m in &cfg.meshes {
        let t = Instant::now();
        let tris = read_obj(&assets.join("meshes").join(m))?;
        let row = one_mesh(
            g,
            m.trim_end_matches(".obj").to_string(),
            "shipped",
            &tris,
            cfg,
        )?;
        eprintln!(
            "  scale: {m} ({} triangles) in {:.1} s",
            row.triangles,
            t.elapsed().as_secs_f64()
        );
        rows.push(row);
    }
    for &n in &cfg.procedural {
        let t = Instant::now();
        let (u, v) = mesh::torus_segments(n);
        let tris = mesh::bumpy_torus(u, v);
        let row = one_mesh(g, format!("torus {u}×{v}"), "procedural", &tris, cfg)?;
        eprintln!(
            "  scale: torus of {} triangles in {:.1} s",
            row.triangles,
            t.elapsed().as_secs_f64()
        );
        rows.push(row);
    }
    Ok(rows)
}

/// One point of the image-size or sample sweep.
#[derive(Clone, Debug)]
pub struct FramePoint {
    /// Width.
    pub width: u32,
    /// Height.
    pub height: u32,
    /// Samples per pixel.
    pub spp: u32,
    /// Kernel.
    pub kernel: &'static str,
    /// Wall time of a frame, ms.
    pub ms: Stat,
    /// CPU time of a frame (this process), ms.
    pub cpu_ms: Option<Stat>,
}

impl FramePoint {
    /// Pixel samples of the frame.
    pub fn samples(&self) -> f64 {
        f64::from(self.width) * f64::from(self.height) * f64::from(self.spp)
    }
}

/// The image-size and sample sweeps.
#[derive(Clone, Debug)]
pub struct FrameSweeps {
    /// The mesh of the image-size sweep.
    pub mesh: String,
    /// Image-size sweep.
    pub sizes: Vec<FramePoint>,
    /// Sample sweep.
    pub spps: Vec<FramePoint>,
}

/// Render time against image size (primary rays, the 203k-triangle dragon, or the
/// largest shipped mesh listed) and against samples per pixel (the subject scene, direct
/// lighting, the orbit path's table).
pub fn frame_sweeps(
    g: &GpuBench,
    assets: &Path,
    subject: &Scene,
    orbit: &BenchPath,
    cfg: &ScaleConfig,
) -> Result<FrameSweeps> {
    let mesh_name = cfg.meshes.last().copied().unwrap_or("dragon_res2.obj");
    let tris = read_obj(&assets.join("meshes").join(mesh_name))?;
    let (lo, hi) = bounds(&tris);
    let keys = framing_keys(lo, hi);
    let eye = match keys[0].pose {
        Pose::LookAt(l) => l.eye,
        Pose::Matrix(m) => m.w_axis.truncate(),
    };
    let scene =
        Scene::from_triangles(&tris, &vec![0; tris.len()], &[material()], &lighting(), eye)?;
    let prepared = g.prepare(&scene).map_err(|e| anyhow!(e))?;
    let mut sizes = Vec::new();
    for &(w, h) in &cfg.sizes {
        let cam = camera(
            &keys,
            Scheme::TrsSlerp,
            TableSize::Fixed(1),
            Lookup::Nearest,
            w,
            h,
        )?;
        let settings = RenderSettings {
            width: w,
            height: h,
            spp: cfg.sizes_spp,
            seed: 1,
        };
        g.render(&scene, &prepared, &cam, &settings, MODE_PRIMARY)?;
        let t: Vec<Frame> = (0..cfg.repeats.max(1))
            .map(|_| {
                g.render(&scene, &prepared, &cam, &settings, MODE_PRIMARY)
                    .map(|r| r.0)
            })
            .collect::<Result<_>>()?;
        let (ms, cpu_ms) = frame_stats(&t);
        sizes.push(FramePoint {
            width: w,
            height: h,
            spp: cfg.sizes_spp,
            kernel: "primary",
            ms,
            cpu_ms,
        });
    }
    drop(prepared);
    let prepared = g.prepare(subject).map_err(|e| anyhow!(e))?;
    let (w, h) = cfg.spp_size;
    let cam = camera(
        &orbit.keys,
        Scheme::TrsSlerp,
        TableSize::Fixed(64),
        Lookup::Linear,
        w,
        h,
    )?;
    let mut spps = Vec::new();
    for &spp in &cfg.spps {
        let settings = RenderSettings {
            width: w,
            height: h,
            spp,
            seed: 1,
        };
        g.render(subject, &prepared, &cam, &settings, MODE_SHADE)?;
        let t: Vec<Frame> = (0..cfg.repeats.max(1))
            .map(|_| {
                g.render(subject, &prepared, &cam, &settings, MODE_SHADE)
                    .map(|r| r.0)
            })
            .collect::<Result<_>>()?;
        let (ms, cpu_ms) = frame_stats(&t);
        spps.push(FramePoint {
            width: w,
            height: h,
            spp,
            kernel: "shade",
            ms,
            cpu_ms,
        });
    }
    Ok(FrameSweeps {
        mesh: mesh_name.trim_end_matches(".obj").to_string(),
        sizes,
        spps,
    })
}
