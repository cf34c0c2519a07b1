//! The camera lookup's share of frame time: a static camera against a near-identity
//! path looked up by `nearest`, `linear` and `exact`, interleaved in rounds.

use crate::paths::BenchPath;
use crate::stats::{Quartiles, Stat};
use anyhow::{anyhow, Result};
use glam::DVec3;
use shutter_core::scene::TableSize;
use shutter_core::{Key, Lookup, Pose, Scheme};
use shutter_render::RenderMode;
use shutter_render::{FrameCamera, ImageSettings, Scene};

use super::{camera, frame_stats, lighting, material, Frame, GpuBench};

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
    /// The same by CPU time (on lavapipe the frame's work, which the machine's load does
    /// not inflate); `None` where the platform does not say.
    pub cpu_ratio: Option<Quartiles>,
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

/// A scene whose one triangle lies 100 units behind a camera at `eye` looking down −z
/// (or anywhere but +z): every camera ray misses, so a frame is ray generation, the
/// camera lookup and one root test.
pub(crate) fn sky_only_scene(eye: DVec3) -> Result<Scene> {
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
    let sky = sky_only_scene(match path.keys[0].pose {
        Pose::LookAt(l) => l.eye,
        Pose::Matrix(m) => m.w_axis.truncate(),
    })?;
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
    let settings = ImageSettings {
        width: w,
        height: h,
        spp: cfg.spp,
        seed: 1,
    };
    let tiny = ImageSettings {
        width: 1,
        height: 1,
        spp: 1,
        seed: 1,
    };
    // The static camera, made for the 1×1 frame (a camera renders only its own size).
    let tiny_camera = camera(&still, Scheme::TrsSlerp, n, Lookup::Nearest, 1, 1)?;
    let mut out = Vec::new();
    let setups: [(&'static str, &Scene, RenderMode); 3] = [
        ("subject, primary rays", subject, RenderMode::Primary),
        ("subject, direct lighting", subject, RenderMode::Shade),
        (
            "sky only (every ray misses), primary rays",
            &sky,
            RenderMode::Primary,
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
            times[modes.len()].push(g.render(scene, &prepared, &tiny_camera, &tiny, mode)?.0);
        }
        let base: Vec<f64> = times[0].iter().map(|f| f.wall_ms).collect();
        let base_frames = times[0].clone();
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
                cpu_ratio: crate::lookup_rounds::cpu_ratio(t, &base_frames),
                rounds_ms,
            });
        }
    }
    Ok(out)
}
