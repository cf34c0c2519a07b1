//! How render time grows with triangles (shipped meshes and a procedural torus, with
//! the BVH build time beside it), pixels and samples.

use crate::mesh;
use crate::paths::BenchPath;
use crate::stats::Stat;
use anyhow::{anyhow, Result};
use glam::DVec3;
use shutter_core::scene::TableSize;
use shutter_core::{Key, Lookup, Pose, Scheme};
use shutter_render::RenderMode;
use shutter_render::{ImageSettings, Scene};
use std::path::Path;
use std::time::Instant;

use super::{camera, frame_stats, lighting, material, GpuBench};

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
    pub primary: ImageSettings,
    /// Frame and samples of the triangle sweep (shading kernel).
    pub shade: ImageSettings,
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
    let k = Key::look_at(0.0, eye, c, DVec3::Y, 40.0);
    vec![k, Key { time: 1.0, ..k }]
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
    // The upload is queued; the first render (a 1×1 frame) waits for it.
    let upload_cam = camera(
        &keys,
        Scheme::TrsSlerp,
        TableSize::Fixed(1),
        Lookup::Nearest,
        1,
        1,
    )?;
    g.render(
        &scene,
        &prepared,
        &upload_cam,
        &ImageSettings {
            width: 1,
            height: 1,
            spp: 1,
            seed: 1,
        },
        RenderMode::Primary,
    )?;
    row.upload_ms = Some(start.elapsed().as_secs_f64() * 1e3);
    let cam = camera(
        &keys,
        Scheme::TrsSlerp,
        TableSize::Fixed(1),
        Lookup::Nearest,
        cfg.primary.width,
        cfg.primary.height,
    )?;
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
            g.render(&scene, &prepared, &cam, &cfg.primary, RenderMode::Primary)?
                .0,
        );
        s.push(
            g.render(&scene, &prepared, &shade_cam, &cfg.shade, RenderMode::Shade)?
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
        let tris = shutter_render::load_obj_triangles(&assets.join("meshes").join(m))?;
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
    let tris = shutter_render::load_obj_triangles(&assets.join("meshes").join(mesh_name))?;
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
        let settings = ImageSettings {
            width: w,
            height: h,
            spp: cfg.sizes_spp,
            seed: 1,
        };
        let t = g.time_frames(
            &scene,
            &prepared,
            &cam,
            &settings,
            RenderMode::Primary,
            cfg.repeats,
        )?;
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
        let settings = ImageSettings {
            width: w,
            height: h,
            spp,
            seed: 1,
        };
        let t = g.time_frames(
            subject,
            &prepared,
            &cam,
            &settings,
            RenderMode::Shade,
            cfg.repeats,
        )?;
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
