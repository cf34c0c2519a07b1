//! Where the lit kernel's time goes (issue 13, goal 1): the render kernel timed whole and
//! with parts switched off by override constants (`shutter_render::Profile`), with one
//! dispatch per sample, with the traversal stack in private memory, and in primary-ray
//! mode, beside the CPU reference on the same scene, interleaved round after round. Part
//! of the throughput section (`throughput.md`).
//!
//! Each frame's CPU time (this process's, every thread) is timed beside its wall time: on
//! a CPU adapter the kernel runs on this process's threads, so the ratio by CPU time
//! compares the two renderers' work and moves less with the load of a shared machine.
//!
//! The parts are differences of best frame times: shadow traversal = whole − no shadow
//! traversal; shading and light sampling = no shadow traversal − primary mode; primary
//! traversal = primary mode − no traversal; the rest (sampling, camera, accumulation and
//! dispatch) = no traversal.

use std::fmt::Write as _;
use std::time::{Duration, Instant};

use anyhow::Result;
use shutter_render::{
    render_cpu, FrameCamera, GpuRenderer, ImageSettings, KernelOptions, Profile, RenderJob,
    RenderMode, Scene,
};

use crate::gpu::GpuBench;

/// One timed kernel: its name, its options and its mode.
struct Variant {
    name: &'static str,
    options: KernelOptions,
    mode: RenderMode,
}

/// The kernels of the breakdown, the whole kernel first.
fn variants() -> [Variant; 6] {
    let whole = KernelOptions::default();
    let v = |name, options, mode| Variant {
        name,
        options,
        mode,
    };
    [
        v("whole kernel (as rendered)", whole, RenderMode::Shade),
        v(
            "one dispatch per sample",
            KernelOptions {
                samples_per_dispatch: 1,
                ..whole
            },
            RenderMode::Shade,
        ),
        v(
            "traversal stack in private memory",
            KernelOptions {
                private_stack: true,
                ..whole
            },
            RenderMode::Shade,
        ),
        v(
            "no shadow traversal",
            KernelOptions {
                profile: Profile::NoShadowTrace,
                ..whole
            },
            RenderMode::Shade,
        ),
        v("primary rays only (mode)", whole, RenderMode::Primary),
        v(
            "no traversal",
            KernelOptions {
                profile: Profile::NoTrace,
                ..whole
            },
            RenderMode::Shade,
        ),
    ]
}

/// Indices into [`variants`].
const WHOLE: usize = 0;
const NO_SHADOW: usize = 3;
const PRIMARY: usize = 4;
const NO_TRACE: usize = 5;

/// A frame's best wall time and best CPU time of this process (every thread: on a CPU
/// adapter the kernel runs on this process's threads, so it is the frame's work whatever
/// else the machine runs; `None` where the platform does not say).
#[derive(Clone, Copy)]
struct Best {
    wall: Duration,
    cpu: Option<Duration>,
}

impl Best {
    const NONE: Best = Best {
        wall: Duration::MAX,
        cpu: Some(Duration::MAX),
    };

    /// Keep the better of this and a frame that took `wall` and `cpu`.
    fn keep(&mut self, wall: Duration, cpu: Option<Duration>) {
        self.wall = self.wall.min(wall);
        self.cpu = self.cpu.zip(cpu).map(|(a, b)| a.min(b));
    }
}

/// Time `f`: its wall time and this process's CPU time.
fn timed(f: impl FnOnce() -> Result<()>) -> Result<(Duration, Option<Duration>)> {
    let cpu = crate::cpu_time::process();
    let t = Instant::now();
    f()?;
    let wall = t.elapsed();
    let cpu = cpu
        .zip(crate::cpu_time::process())
        .map(|(a, b)| b.saturating_sub(a));
    Ok((wall, cpu))
}

/// The best frame times of each variant and of the CPU reference (last) over `rounds`
/// interleaved rounds, after one warm-up frame each.
fn best_times(
    g: &GpuBench,
    scene: &Scene,
    camera: &FrameCamera,
    settings: &ImageSettings,
    rounds: usize,
) -> Result<Vec<Best>> {
    let (device, queue) = (&g.gpu.device, &g.gpu.queue);
    let mut kernels = Vec::new();
    for v in variants() {
        let renderer = GpuRenderer::new(device)?.with_options(v.options);
        let prepared = renderer.prepare(device, queue, scene)?;
        kernels.push((renderer, prepared, v.mode));
    }
    let mut best = vec![Best::NONE; kernels.len() + 1];
    for round in 0..=rounds.max(1) {
        for (i, (renderer, prepared, mode)) in kernels.iter().enumerate() {
            let job = RenderJob::new(scene, camera, settings)?.with_mode(*mode);
            let (wall, cpu) = timed(|| {
                renderer.render_prepared(device, queue, prepared, &job, &mut |_, _| {})?;
                Ok(())
            })?;
            if round > 0 {
                best[i].keep(wall, cpu);
            }
        }
        let job = RenderJob::new(scene, camera, settings)?;
        let (wall, cpu) = timed(|| {
            render_cpu(&job, &mut |_, _| {});
            Ok(())
        })?;
        if round > 0 {
            best[kernels.len()].keep(wall, cpu);
        }
    }
    Ok(best)
}

/// The breakdown of one scene into `md`: the kernels' frame times against the CPU
/// reference's, then the parts.
///
/// # Errors
/// When a kernel fails to compile or a render fails.
pub(crate) fn write(
    g: &GpuBench,
    md: &mut String,
    title: &str,
    scene: &Scene,
    camera: &FrameCamera,
    settings: &ImageSettings,
    rounds: usize,
) -> Result<()> {
    let times = best_times(g, scene, camera, settings, rounds)?;
    let best: Vec<Duration> = times.iter().map(|b| b.wall).collect();
    let samples = f64::from(settings.width) * f64::from(settings.height) * f64::from(settings.spp);
    let rate = |d: Duration| samples / d.as_secs_f64() / 1e6;
    let cpu = best[best.len() - 1];
    let cpu_work = times[times.len() - 1].cpu;
    // CPU time and the ratio by CPU time, or dashes where the platform does not say.
    let by_work = |b: &Best| match (b.cpu, cpu_work) {
        (Some(c), Some(r)) => format!(
            "{:.3} | {:.2}×",
            c.as_secs_f64(),
            r.as_secs_f64() / c.as_secs_f64()
        ),
        _ => "— | —".to_string(),
    };
    let (w, h, spp) = (settings.width, settings.height, settings.spp);
    let _ = writeln!(
        md,
        "\n## Where the lit kernel's time goes: {title}, {w}×{h}×{spp} spp (best of {rounds} interleaved rounds)\n"
    );
    let _ = writeln!(
        md,
        "| kernel | samples | frame (s) | Msamples/s | GPU / CPU reference | CPU time (s) | GPU / CPU reference by CPU time |"
    );
    let _ = writeln!(md, "|---|---:|---:|---:|---:|---:|---:|");
    for ((v, t), b) in variants().iter().zip(&best).zip(&times) {
        let _ = writeln!(
            md,
            "| {} | {samples} | {:.3} | {:.2} | {:.2}× | {} |",
            v.name,
            t.as_secs_f64(),
            rate(*t),
            cpu.as_secs_f64() / t.as_secs_f64(),
            by_work(b)
        );
    }
    let _ = writeln!(
        md,
        "| CPU reference (obvhs, {} threads) | {samples} | {:.3} | {:.2} | 1.00× | {} |",
        std::thread::available_parallelism().map_or(1, |n| n.get()),
        cpu.as_secs_f64(),
        rate(cpu),
        by_work(&times[times.len() - 1])
    );
    let s = |i: usize| best[i].as_secs_f64();
    let whole = s(WHOLE);
    let parts = [
        ("shadow-ray traversal", whole - s(NO_SHADOW)),
        ("shading and light sampling", s(NO_SHADOW) - s(PRIMARY)),
        ("primary-ray traversal", s(PRIMARY) - s(NO_TRACE)),
        ("sampling, camera, accumulation, dispatch", s(NO_TRACE)),
        ("per-sample dispatch (extra, if one a sample)", s(1) - whole),
        ("private stack (extra, if private)", s(2) - whole),
    ];
    let _ = writeln!(md, "\n| part | s | share of the whole frame |");
    let _ = writeln!(md, "|---|---:|---:|");
    for (name, t) in parts {
        let _ = writeln!(md, "| {name} | {t:+.3} | {:+.0}% |", 100.0 * t / whole);
    }
    crate::divergence::write(g, md, scene, camera, settings)
}
