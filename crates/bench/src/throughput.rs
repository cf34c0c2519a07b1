//! The renderer's throughput (issue 3, "Speed"), the last section of the benchmark;
//! it writes `throughput.md`.
//!
//! 1. The BVH build preset: build time against primary-ray time on the 203k-triangle
//!    dragon.
//! 2. Primary-ray throughput on the dragon, GPU and CPU reference.
//! 3. Samples per second with direct lighting from one area light, a box of walls
//!    around the dragon.
//! 4. Where the lit kernel's time goes (`breakdown.rs`), on the lit box and on the peer
//!    scene (`assets/peer/`) when its meshes are generated.
//! 5. The camera lookup's cost: nearest, linear and exact against a static camera, as
//!    a share of frame time.
//!
//! Every time is the best of several runs (the machine is shared); GPU and CPU, and
//! the lookup modes, are interleaved round after round so a load spike does not land on
//! one of them only.

use std::fmt::Write as _;
use std::path::Path;
use std::time::{Duration, Instant};

use anyhow::{Context, Result};
use glam::{DMat4, DVec3};
use obvhs::BvhBuildParams;
use shutter_core::scene::{AreaLight, TableSize};
use shutter_core::{Key, Lookup, Scheme};
use shutter_render::layout::MISS;
use shutter_render::RenderMode;
use shutter_render::{FrameCamera, ImageSettings, Lighting, Material, RenderJob, Scene};

use crate::gpu::{camera, GpuBench};

/// The size of the throughput section.
#[derive(Clone, Debug)]
pub struct ThroughputConfig {
    /// The mesh (in assets/meshes), placed as the Stanford dragon: ×20, on y ≈ 1.05.
    pub mesh: &'static str,
    /// Frame width.
    pub width: u32,
    /// Frame height.
    pub height: u32,
    /// Runs of each BVH preset's frame (the fastest counts).
    pub runs: usize,
    /// Interleaved GPU/CPU rounds of the primary-ray table.
    pub primary_rounds: usize,
    /// Interleaved GPU/CPU rounds of the direct-lighting table.
    pub shade_rounds: usize,
    /// Interleaved rounds of the lookup-cost tables.
    pub lookup_rounds: usize,
}

impl ThroughputConfig {
    /// The full run: the 203k-triangle dragon at 640×480.
    pub fn full() -> ThroughputConfig {
        ThroughputConfig {
            mesh: "dragon_res2.obj",
            width: 640,
            height: 480,
            runs: 3,
            primary_rounds: 5,
            shade_rounds: 3,
            lookup_rounds: 25,
        }
    }

    /// The smoke run: the 11k-triangle dragon at 160×120, one run of each.
    pub fn quick() -> ThroughputConfig {
        ThroughputConfig {
            mesh: "dragon_res4.obj",
            width: 160,
            height: 120,
            runs: 1,
            primary_rounds: 1,
            shade_rounds: 1,
            lookup_rounds: 2,
        }
    }

    fn settings(&self, spp: u32) -> ImageSettings {
        ImageSettings {
            width: self.width,
            height: self.height,
            spp,
            seed: 1,
        }
    }

    fn rays(&self, spp: u32) -> u64 {
        u64::from(self.width) * u64::from(self.height) * u64::from(spp)
    }
}

/// Samples per pixel of the GPU primary-ray and lookup frames, of the CPU reference,
/// and of the GPU's direct-lighting frame.
const PRESET_SPP: u32 = 4;
const PRIMARY_SPP: u32 = 8;
const CPU_SPP: u32 = 2;
const SHADE_SPP: u32 = 16;

/// The scenes and the still camera the tables share.
struct Setup<'a> {
    g: &'a GpuBench,
    cfg: &'a ThroughputConfig,
    mesh_name: &'a str,
    dragon: Vec<[DVec3; 3]>,
    eye: DVec3,
    centre: DVec3,
    still: FrameCamera,
}

/// The camera of the two-key look-at path from `eye0` to `eye1`, looking at `look`.
fn look_camera(
    cfg: &ThroughputConfig,
    eye0: DVec3,
    eye1: DVec3,
    look: DVec3,
    lookup: Lookup,
    table: usize,
) -> Result<FrameCamera> {
    let key = |time, eye| Key::look_at(time, eye, look, DVec3::Y, 40.0);
    camera(
        &[key(0.0, eye0), key(1.0, eye1)],
        Scheme::TrsSlerp,
        TableSize::Fixed(table),
        lookup,
        cfg.width,
        cfg.height,
    )
}

/// Millions of samples (or rays) per second.
pub(crate) fn rate(samples: u64, d: Duration) -> f64 {
    samples as f64 / d.as_secs_f64() / 1e6
}

/// Best GPU and CPU times over `rounds` rounds that alternate the two, so both see the
/// same share of a busy machine.
pub(crate) fn interleaved(
    rounds: usize,
    mut gpu: impl FnMut() -> Result<Duration>,
    mut cpu: impl FnMut() -> Result<Duration>,
) -> Result<(Duration, Duration)> {
    let mut best = (Duration::MAX, Duration::MAX);
    for _ in 0..rounds {
        best.0 = best.0.min(gpu()?);
        best.1 = best.1.min(cpu()?);
    }
    Ok(best)
}

/// The best wall time of `runs` timed GPU frames after a warm-up frame (the scene
/// uploaded first).
pub(crate) fn best_gpu_frame(
    g: &GpuBench,
    scene: &Scene,
    cam: &FrameCamera,
    settings: &ImageSettings,
    mode: RenderMode,
    runs: usize,
) -> Result<Duration> {
    let prepared = g.prepare(scene).map_err(anyhow::Error::msg)?;
    let frames = g.time_frames(scene, &prepared, cam, settings, mode, runs)?;
    let best = frames
        .iter()
        .map(|f| f.wall_ms)
        .fold(f64::INFINITY, f64::min);
    Ok(Duration::from_secs_f64(best * 1e-3))
}

/// The wall time of one frame of the CPU reference.
pub(crate) fn cpu_frame(
    scene: &Scene,
    cam: &FrameCamera,
    settings: &ImageSettings,
    mode: RenderMode,
) -> Result<Duration> {
    let t = Instant::now();
    let job = RenderJob::new(scene, cam, settings)?.with_mode(mode);
    shutter_render::render_cpu(&job, &mut |_, _| {});
    Ok(t.elapsed())
}

impl Setup<'_> {
    /// The best of `runs` timed GPU frames after a warm-up frame.
    fn gpu_time(
        &self,
        scene: &Scene,
        cam: &FrameCamera,
        spp: u32,
        mode: RenderMode,
        runs: usize,
    ) -> Result<Duration> {
        best_gpu_frame(self.g, scene, cam, &self.cfg.settings(spp), mode, runs)
    }

    fn cpu_time(&self, scene: &Scene, spp: u32, mode: RenderMode) -> Result<Duration> {
        cpu_frame(scene, &self.still, &self.cfg.settings(spp), mode)
    }

    fn dragon_scene(&self, params: BvhBuildParams) -> Result<Scene> {
        let white = [Material {
            albedo: DVec3::splat(0.75),
            emission: DVec3::ZERO,
        }];
        Ok(Scene::from_triangles_with(
            &self.dragon,
            &vec![0; self.dragon.len()],
            &white,
            &Lighting::default(),
            self.still.origin(),
            params,
        )?)
    }

    /// Table 1: build time and primary-ray rate of each obvhs preset.
    fn presets(&self, md: &mut String) -> Result<()> {
        let (w, h) = (self.cfg.width, self.cfg.height);
        let _ = writeln!(
            md,
            "## BVH build preset ({}, {} triangles; primary rays {w}×{h}×{PRESET_SPP} spp on the GPU)\n",
            self.mesh_name,
            self.dragon.len()
        );
        let _ = writeln!(
            md,
            "| preset | build (s) | nodes | GPU primary Mrays/s | build + 16 spp frame (s) |"
        );
        let _ = writeln!(md, "|---|---:|---:|---:|---:|");
        let presets: [(&str, BvhBuildParams); 5] = [
            ("fastest_build", BvhBuildParams::fastest_build()),
            ("very_fast_build", BvhBuildParams::very_fast_build()),
            ("fast_build", BvhBuildParams::fast_build()),
            ("medium_build", BvhBuildParams::medium_build()),
            ("slow_build", BvhBuildParams::slow_build()),
        ];
        for (name, params) in presets {
            let t = Instant::now();
            let scene = self.dragon_scene(params)?;
            let build = t.elapsed();
            let frame = self.gpu_time(
                &scene,
                &self.still,
                PRESET_SPP,
                RenderMode::Primary,
                self.cfg.runs,
            )?;
            let mrays = rate(self.cfg.rays(PRESET_SPP), frame);
            let _ = writeln!(
                md,
                "| {name} | {:.3} | {} | {mrays:.2} | {:.2} |",
                build.as_secs_f64(),
                scene.node_count(),
                build.as_secs_f64() + 4.0 * frame.as_secs_f64()
            );
        }
        Ok(())
    }

    /// Table 2, primary rays: GPU against the CPU reference.
    fn primary(&self, md: &mut String, scene: &Scene) -> Result<()> {
        let (w, h) = (self.cfg.width, self.cfg.height);
        let settings = self.cfg.settings(1);
        let img = self.g.renderer.render(
            &self.g.gpu.device,
            &self.g.gpu.queue,
            &RenderJob::new(scene, &self.still, &settings)?,
            &mut |_, _| {},
        )?;
        let hits = img.primitive.iter().filter(|p| **p != MISS).count();
        let (g, c) = interleaved(
            self.cfg.primary_rounds,
            || self.gpu_time(scene, &self.still, PRIMARY_SPP, RenderMode::Primary, 1),
            || self.cpu_time(scene, CPU_SPP, RenderMode::Primary),
        )?;
        let _ = writeln!(
            md,
            "\n## Primary rays, {} ({} triangles), {w}×{h} ({:.0}% of pixels on the dragon)\n",
            self.mesh_name,
            scene.triangle_count(),
            100.0 * hits as f64 / f64::from(w * h)
        );
        let _ = writeln!(md, "| tracer | rays | time (s) | Mrays/s |");
        let _ = writeln!(md, "|---|---:|---:|---:|");
        let _ = writeln!(
            md,
            "| GPU (wgpu compute) | {} | {:.3} | {:.2} |",
            self.cfg.rays(PRIMARY_SPP),
            g.as_secs_f64(),
            rate(self.cfg.rays(PRIMARY_SPP), g)
        );
        let _ = writeln!(
            md,
            "| CPU reference (obvhs, {} threads) | {} | {:.3} | {:.2} |",
            std::thread::available_parallelism().map_or(1, |n| n.get()),
            self.cfg.rays(CPU_SPP),
            c.as_secs_f64(),
            rate(self.cfg.rays(CPU_SPP), c)
        );
        Ok(())
    }

    /// The lit-kernel breakdowns: the lit box, then the peer scene.
    fn breakdowns(&self, assets: &Path, md: &mut String, box_scene: &Scene) -> Result<()> {
        let lit = self.cfg.settings(BREAKDOWN_SPP);
        let title = format!("lit box around {}", self.mesh_name);
        crate::breakdown::write(
            self.g,
            md,
            &title,
            box_scene,
            &self.still,
            &lit,
            self.cfg.shade_rounds,
        )?;
        peer_breakdown(self.g, assets, self.cfg, md)
    }

    /// The dragon in a box of walls lit by one area light.
    fn box_scene(&self) -> Result<Scene> {
        let (lo, hi) = (DVec3::new(-5.0, 1.05, -5.0), DVec3::new(5.0, 7.0, 10.0));
        let mut tris = self.dragon.clone();
        let mut mats = vec![0u32; self.dragon.len()];
        let quad = |c: DVec3, u: DVec3, v: DVec3| [[c, c + u, c + u + v], [c, c + u + v, c + v]];
        let d = hi - lo;
        for (q, m) in [
            (quad(lo, DVec3::Z * d.z, DVec3::X * d.x), 1), // floor
            (
                quad(DVec3::new(lo.x, hi.y, lo.z), DVec3::X * d.x, DVec3::Z * d.z),
                1,
            ), // ceiling
            (quad(lo, DVec3::X * d.x, DVec3::Y * d.y), 2), // back
            (quad(lo, DVec3::Y * d.y, DVec3::Z * d.z), 3), // left
            (
                quad(DVec3::new(hi.x, lo.y, lo.z), DVec3::Z * d.z, DVec3::Y * d.y),
                4,
            ), // right
        ] {
            tris.extend(q);
            mats.extend([m, m]);
        }
        let material = |albedo| Material {
            albedo,
            emission: DVec3::ZERO,
        };
        let box_mats = [
            material(DVec3::splat(0.75)),
            material(DVec3::splat(0.8)),
            material(DVec3::new(0.6, 0.6, 0.7)),
            material(DVec3::new(0.7, 0.2, 0.2)),
            material(DVec3::new(0.2, 0.6, 0.2)),
        ];
        let lighting = Lighting {
            sun: None,
            area_lights: vec![AreaLight {
                corner: DVec3::new(-1.0, 6.99, 0.0),
                edge_u: DVec3::X * 2.0,
                edge_v: DVec3::Z * 2.0, // X × Z = −Y: facing down
                emission: DVec3::splat(12.0),
            }],
            sky: DVec3::ZERO,
        };
        Ok(Scene::from_triangles(
            &tris,
            &mats,
            &box_mats,
            &lighting,
            self.still.origin(),
        )?)
    }

    /// Table 3, direct lighting in the box: GPU against the CPU reference; the GPU's image
    /// is written to the temporary folder.
    fn direct(&self, md: &mut String, box_scene: &Scene) -> Result<()> {
        let (w, h) = (self.cfg.width, self.cfg.height);
        let (g, c) = interleaved(
            self.cfg.shade_rounds,
            || self.gpu_time(box_scene, &self.still, SHADE_SPP, RenderMode::Shade, 1),
            || self.cpu_time(box_scene, CPU_SPP, RenderMode::Shade),
        )?;
        let out = std::env::temp_dir().join("shutter-throughput-box.png");
        let settings = self.cfg.settings(SHADE_SPP);
        let img = self.g.renderer.render(
            &self.g.gpu.device,
            &self.g.gpu.queue,
            &RenderJob::new(box_scene, &self.still, &settings)?,
            &mut |_, _| {},
        )?;
        shutter_render::write_image(&img, &out)?;
        let _ = writeln!(
            md,
            "\n## Direct lighting: one area light, box of walls around {} ({} triangles), {w}×{h}×{SHADE_SPP} spp (image: {})\n",
            self.mesh_name,
            box_scene.triangle_count(),
            out.display()
        );
        let _ = writeln!(md, "| tracer | samples | time (s) | Msamples/s |");
        let _ = writeln!(md, "|---|---:|---:|---:|");
        let _ = writeln!(
            md,
            "| GPU | {} | {:.3} | {:.2} |",
            self.cfg.rays(SHADE_SPP),
            g.as_secs_f64(),
            rate(self.cfg.rays(SHADE_SPP), g)
        );
        let _ = writeln!(
            md,
            "| CPU reference ({CPU_SPP} spp) | {} | {:.3} | {:.2} |",
            self.cfg.rays(CPU_SPP),
            c.as_secs_f64(),
            rate(self.cfg.rays(CPU_SPP), c)
        );
        Ok(())
    }

    /// Table 4, the camera lookup: keys 1 µm apart, so every mode traces the same rays. The
    /// modes are interleaved round after round (`lookup_rounds.rs`), each frame timed by
    /// wall clock and by CPU time, and compared with the static camera of its round.
    fn lookup(&self, md: &mut String, box_scene: &Scene, dragon: &Scene) -> Result<()> {
        let (w, h) = (self.cfg.width, self.cfg.height);
        let (eye, eye1, centre) = (self.eye, self.eye + DVec3::X * 1e-6, self.centre);
        let cam = |lookup, n| look_camera(self.cfg, eye, eye1, centre, lookup, n);
        let modes: [(&str, FrameCamera); 4] = [
            ("static (1 entry)", self.still.clone()),
            ("nearest (64 entries)", cam(Lookup::Nearest, 64)?),
            ("linear (64 entries)", cam(Lookup::Linear, 64)?),
            ("exact (trs-slerp in the shader)", cam(Lookup::Exact, 1)?),
        ];
        let names: Vec<&str> = modes.iter().map(|m| m.0).collect();
        let cameras: Vec<&FrameCamera> = modes.iter().map(|m| &m.1).collect();
        let settings = self.cfg.settings(PRIMARY_SPP);
        let box_title = format!("box scene, direct lighting, {w}×{h}×{PRIMARY_SPP} spp");
        let dragon_title = format!("dragon, primary rays only, {w}×{h}×{PRIMARY_SPP} spp");
        let mut lit = Vec::new();
        for (title, scene, mode) in [
            (box_title, box_scene, RenderMode::Shade),
            (dragon_title, dragon, RenderMode::Primary),
        ] {
            let rounds = self.cfg.lookup_rounds;
            let frames =
                crate::lookup_rounds::measure(self.g, scene, &cameras, &settings, mode, rounds)?;
            crate::lookup_rounds::write(md, &title, &names, &frames);
            if lit.is_empty() {
                lit = frames;
            }
        }
        // The lookup alone: every camera ray misses the one triangle behind the eye, so
        // the frames are short and the lookup's CPU time per frame is resolved to a few
        // percent of itself in rounds that cost a tenth of a lit round.
        let sky = crate::gpu::lookup_cost::sky_only_scene(self.eye)?;
        let rounds = 4 * self.cfg.lookup_rounds;
        let frames = crate::lookup_rounds::measure(
            self.g,
            &sky,
            &cameras,
            &settings,
            RenderMode::Primary,
            rounds,
        )?;
        let title = format!("sky only (every camera ray misses), {w}×{h}×{PRIMARY_SPP} spp");
        crate::lookup_rounds::write(md, &title, &names, &frames);
        let box_title =
            format!("the box scene's direct-lighting frame ({w}×{h}×{PRIMARY_SPP} spp)");
        crate::lookup_rounds::write_alone(md, &names, &frames, &lit, &box_title);
        Ok(())
    }
}

/// Measure the four tables into `md` (Markdown, after the adapter's description).
///
/// # Errors
/// When the mesh does not load, a scene cannot be built or a render fails.
pub fn run(g: &GpuBench, assets: &Path, cfg: &ThroughputConfig, md: &mut String) -> Result<()> {
    let setup = described_setup(g, assets, cfg, md)?;
    setup.presets(md)?;
    let scene = setup.dragon_scene(shutter_render::default_build_params())?;
    setup.primary(md, &scene)?;
    let box_scene = setup.box_scene()?;
    setup.direct(md, &box_scene)?;
    setup.breakdowns(assets, md, &box_scene)?;
    mitsuba(md);
    setup.lookup(md, &box_scene, &scene)
}

/// The dragon of `cfg` in world space, placed as the Stanford dragon: ×20 (≈ 4 units
/// tall), standing on y ≈ 1.05.
fn load_dragon(assets: &Path, cfg: &ThroughputConfig) -> Result<Vec<[DVec3; 3]>> {
    let file = assets.join("meshes").join(cfg.mesh);
    let mesh = shutter_render::load_obj_triangles(&file)
        .with_context(|| format!("loading {}", file.display()))?;
    let to_world = DMat4::from_scale(DVec3::splat(20.0));
    Ok(mesh
        .iter()
        .map(|t| t.map(|p| to_world.transform_point3(p)))
        .collect())
}

/// The tables' shared setup (the dragon and the still camera looking at it), after the
/// adapter's description in `md`: how every entry point of the section begins.
fn described_setup<'a>(
    g: &'a GpuBench,
    assets: &Path,
    cfg: &'a ThroughputConfig,
    md: &mut String,
) -> Result<Setup<'a>> {
    let _ = writeln!(md, "{}\n", g.gpu.describe());
    setup(g, assets, cfg)
}

/// The tables' shared setup: the dragon and the still camera looking at it.
fn setup<'a>(g: &'a GpuBench, assets: &Path, cfg: &'a ThroughputConfig) -> Result<Setup<'a>> {
    let centre = DVec3::new(-0.2, 2.5, -0.2);
    let eye = centre + DVec3::new(0.0, 0.8, 8.0);
    Ok(Setup {
        g,
        cfg,
        mesh_name: cfg.mesh.trim_end_matches(".obj"),
        dragon: load_dragon(assets, cfg)?,
        eye,
        centre,
        still: look_camera(cfg, eye, eye, centre, Lookup::Nearest, 1)?,
    })
}

/// The camera lookup's cost alone (the lit box, then the dragon's primary rays): the
/// part of the section that `examples/lookup-cost.rs` prints (issue 13, goal 5).
///
/// # Errors
/// When the mesh does not load, a scene cannot be built or a render fails.
pub fn lookup_costs(
    g: &GpuBench,
    assets: &Path,
    cfg: &ThroughputConfig,
    md: &mut String,
) -> Result<()> {
    let setup = described_setup(g, assets, cfg, md)?;
    let scene = setup.dragon_scene(shutter_render::default_build_params())?;
    let box_scene = setup.box_scene()?;
    setup.lookup(md, &box_scene, &scene)
}

/// The lit-kernel breakdowns alone (the lit box, then the peer scene): the part of the
/// section that `examples/lit-kernel.rs` prints, to measure a kernel change in about a
/// minute instead of the whole benchmark.
///
/// # Errors
/// When the mesh does not load, a scene cannot be built or a render fails.
pub fn breakdowns(
    g: &GpuBench,
    assets: &Path,
    cfg: &ThroughputConfig,
    md: &mut String,
) -> Result<()> {
    let setup = described_setup(g, assets, cfg, md)?;
    let box_scene = setup.box_scene()?;
    setup.breakdowns(assets, md, &box_scene)
}

/// Mitsuba 3 on the peer scene (issue 13, goal 2) is measured by `scripts/peer-bench`,
/// which renders Shutter's two paths and Mitsuba alternately in one run; this section
/// says so rather than keeping a second copy of that comparison.
fn mitsuba(md: &mut String) {
    let _ = writeln!(
        md,
        "\n## Mitsuba 3 on the peer scene\n\nMeasured by `scripts/peer-bench` (Shutter's CPU reference, its GPU path and Mitsuba 3.9.1 `llvm_ad_rgb` in one run, alternating; a notice and no figure when Mitsuba is not installed), not by this section: see the README's comparison with Mitsuba."
    );
}

/// Samples per pixel of the breakdown's frames.
const BREAKDOWN_SPP: u32 = 4;

/// The breakdown on the peer scene (`assets/peer/peer.toml`, issue 13) at the section's
/// frame size, or a line saying its meshes are not generated yet (`scripts/peer-bench`
/// or `assets/peer/gen_scene.py` writes them into the git-ignored `assets/peer/scene/`).
///
/// # Errors
/// When the scene is present but does not load, or a render fails.
fn peer_breakdown(
    g: &GpuBench,
    assets: &Path,
    cfg: &ThroughputConfig,
    md: &mut String,
) -> Result<()> {
    let file = assets.join("peer/peer.toml");
    let meshes = assets.join("peer/scene/bumpy.obj");
    if !meshes.exists() {
        let _ = writeln!(
            md,
            "\n## Where the lit kernel's time goes: the peer scene\n\nNot measured: {} is absent (`cd assets/peer && python3 gen_scene.py scene`, or run `scripts/peer-bench` once).",
            meshes.display()
        );
        return Ok(());
    }
    let desc = shutter_core::scene::load_scene(&file)
        .with_context(|| format!("loading {}", file.display()))?;
    let scene = Scene::load(&desc)?;
    let camera = FrameCamera::new(&desc.camera, cfg.width, cfg.height)?;
    let title =
        "the peer scene (assets/peer/peer.toml, 165k triangles, one area light, moving camera)";
    let settings = ImageSettings {
        seed: desc.image.seed,
        ..cfg.settings(BREAKDOWN_SPP)
    };
    crate::breakdown::write(g, md, title, &scene, &camera, &settings, cfg.shade_rounds)
}

/// Write `throughput.md` into `dir`: the title, the command and start time, then the
/// measured tables, or why they were not measured. `whole`: the command ran the whole
/// benchmark, of which this is the last section (else it ran this section alone).
///
/// # Errors
/// When the file cannot be written.
pub fn write(dir: &Path, command: &str, whole: bool, started: &str, body: &str) -> Result<()> {
    let part = if whole { " (its last section)" } else { "" };
    let text = format!("# Renderer throughput\n\nCommand: `{command}`{part}, {started}.\n\n{body}");
    let path = dir.join("throughput.md");
    std::fs::write(&path, text).with_context(|| format!("writing {}", path.display()))
}
