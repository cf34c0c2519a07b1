//! Shutter's renderer benchmark (issue 3, "Speed").
//!
//! ```text
//! cargo run --release -p shutter-render --example throughput [-- --quick]
//! ```
//!
//! 1. The BVH build preset: build time against primary-ray time on the 203k-triangle dragon.
//! 2. Primary-ray throughput on the dragon at 640×480, GPU and CPU reference.
//! 3. Samples per second with direct lighting from one area light, a box of walls around
//!    the dragon, 640×480×16 spp.
//! 4. The camera lookup's cost: nearest, linear and exact against a static camera, as a
//!    share of frame time.
//!
//! Every time is the best of several runs (the machine is shared).

use std::path::PathBuf;
use std::time::{Duration, Instant};

use glam::{DMat4, DVec3};
use obvhs::BvhBuildParams;
use shutter_core::scene::{AreaLight, CameraDesc, TableSize};
use shutter_core::{CameraPath, Key, LookAt, Lookup, Pose, Scheme, Shutter, TimeWarp};
use shutter_render::{FrameCamera, Gpu, GpuRenderer, Lighting, Material, Scene};
use shutter_render::{ImageSettings, RenderJob, RenderMode};

const W: u32 = 640;
const H: u32 = 480;

fn mesh_path(name: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("../../assets/meshes")
        .join(name)
}

fn camera(
    scheme: Scheme,
    eye0: DVec3,
    eye1: DVec3,
    look: DVec3,
    lookup: Lookup,
    table: usize,
) -> FrameCamera {
    let key = |time, eye| Key {
        time,
        pose: Pose::LookAt(LookAt {
            eye,
            look,
            up: DVec3::Y,
        }),
        fov_deg: 40.0,
    };
    let desc = CameraDesc {
        path: CameraPath::new(scheme, vec![key(0.0, eye0), key(1.0, eye1)]).expect("camera path"),
        shutter: Shutter {
            open: 0.0,
            close: 1.0,
            warp: TimeWarp::Linear,
        },
        table: TableSize::Fixed(table),
        lookup,
        max_error_px: 0.25,
    };
    FrameCamera::new(&desc, W, H).expect("camera")
}

/// CPU time of this process (all threads, user + system), from /proc/self/stat; zero
/// where that is not available.
fn process_cpu_time() -> Duration {
    let stat = std::fs::read_to_string("/proc/self/stat").unwrap_or_default();
    let fields: Vec<&str> = stat
        .rsplit(')')
        .next()
        .unwrap_or("")
        .split_whitespace()
        .collect();
    let ticks: u64 = fields.get(11).and_then(|u| u.parse().ok()).unwrap_or(0)
        + fields.get(12).and_then(|s| s.parse().ok()).unwrap_or(0);
    Duration::from_millis(ticks * 10)
}

fn best_of(runs: usize, mut f: impl FnMut() -> Duration) -> Duration {
    (0..runs).map(|_| f()).min().unwrap()
}

struct Bench<'a> {
    gpu: &'a Gpu,
    renderer: &'a GpuRenderer,
}

impl Bench<'_> {
    fn gpu_time(
        &self,
        scene: &Scene,
        cam: &FrameCamera,
        spp: u32,
        mode: RenderMode,
        runs: usize,
    ) -> Duration {
        let prepared = self.renderer.prepare(&self.gpu.device, scene);
        let s = ImageSettings {
            width: W,
            height: H,
            spp,
            seed: 1,
        };
        let job = RenderJob::new(scene, cam, &s).expect("job").with_mode(mode);
        let run = || {
            let t = Instant::now();
            self.renderer
                .render_prepared(
                    &self.gpu.device,
                    &self.gpu.queue,
                    &prepared,
                    &job,
                    &mut |_, _| {},
                )
                .expect("GPU render");
            t.elapsed()
        };
        run(); // warm-up
        let cpu0 = process_cpu_time();
        let wall0 = Instant::now();
        let best = best_of(runs, run);
        if std::env::var_os("SHUTTER_BENCH_CPU_TIME").is_some() {
            let cpu = process_cpu_time() - cpu0;
            eprintln!(
                "    [{} samples: wall {:.3} s per frame, CPU {:.3} s per frame, {:.2} M/CPU-s]",
                u64::from(W * H) * u64::from(spp),
                wall0.elapsed().as_secs_f64() / runs as f64,
                cpu.as_secs_f64() / runs as f64,
                (u64::from(W * H) * u64::from(spp)) as f64 * runs as f64 / cpu.as_secs_f64() / 1e6
            );
        }
        best
    }
}

fn cpu_time(scene: &Scene, cam: &FrameCamera, spp: u32, mode: RenderMode) -> Duration {
    let s = ImageSettings {
        width: W,
        height: H,
        spp,
        seed: 1,
    };
    let t = Instant::now();
    let job = RenderJob::new(scene, cam, &s).expect("job").with_mode(mode);
    shutter_render::render_cpu(&job, &mut |_, _| {});
    t.elapsed()
}

/// Best GPU and CPU times over `rounds` rounds that alternate the two, so both see the
/// same share of a busy machine.
fn interleaved(
    rounds: usize,
    mut gpu: impl FnMut() -> Duration,
    mut cpu: impl FnMut() -> Duration,
) -> (Duration, Duration) {
    let mut best = (Duration::MAX, Duration::MAX);
    for _ in 0..rounds {
        best.0 = best.0.min(gpu());
        best.1 = best.1.min(cpu());
    }
    best
}

fn rate(samples: u64, d: Duration) -> f64 {
    samples as f64 / d.as_secs_f64() / 1e6
}

fn main() {
    let quick = std::env::args().any(|a| a == "--quick");
    let runs = if quick { 1 } else { 3 };
    let gpu = Gpu::new().unwrap_or_else(|e| {
        eprintln!("{e}");
        std::process::exit(1)
    });
    println!("{}\n", gpu.describe());
    let renderer = GpuRenderer::new(&gpu.device).expect("kernels");
    let bench = Bench {
        gpu: &gpu,
        renderer: &renderer,
    };

    // The dragon (≈ 0.2 units tall), scaled ×20 to ≈ 4 units, standing on y ≈ 1.05.
    let dragon = shutter_render::load_obj_triangles(&mesh_path("dragon_res2.obj")).expect("dragon");
    let to_world = DMat4::from_scale(DVec3::splat(20.0));
    let dragon: Vec<[DVec3; 3]> = dragon
        .iter()
        .map(|t| t.map(|p| to_world.transform_point3(p)))
        .collect();
    let centre = DVec3::new(-0.2, 2.5, -0.2);
    let eye = centre + DVec3::new(0.0, 0.8, 8.0);
    let still = camera(Scheme::TrsSlerp, eye, eye, centre, Lookup::Nearest, 1);
    let white = [Material {
        albedo: DVec3::splat(0.75),
        emission: DVec3::ZERO,
    }];
    let dragon_scene = |params: BvhBuildParams| {
        Scene::from_triangles_with(
            &dragon,
            &vec![0; dragon.len()],
            &white,
            &Lighting::default(),
            still.origin(),
            params,
        )
        .unwrap()
    };

    let only_primary = std::env::args().any(|a| a == "--primary");
    // 1. BVH presets.
    if !only_primary && !std::env::args().any(|a| a == "--lookup") {
        println!("## BVH build preset (dragon_res2, {} triangles; primary rays 640×480×4 spp on the GPU)\n", dragon.len());
        println!("| preset | build (s) | nodes | GPU primary Mrays/s | build + 16 spp frame (s) |");
        println!("|---|---:|---:|---:|---:|");
        let presets: [(&str, BvhBuildParams); 5] = [
            ("fastest_build", BvhBuildParams::fastest_build()),
            ("very_fast_build", BvhBuildParams::very_fast_build()),
            ("fast_build", BvhBuildParams::fast_build()),
            ("medium_build", BvhBuildParams::medium_build()),
            ("slow_build", BvhBuildParams::slow_build()),
        ];
        for (name, params) in presets {
            let t = Instant::now();
            let scene = dragon_scene(params);
            let build = t.elapsed();
            let frame = bench.gpu_time(&scene, &still, 4, RenderMode::Primary, runs);
            let mrays = rate(u64::from(W * H) * 4, frame);
            println!(
                "| {name} | {:.3} | {} | {mrays:.2} | {:.2} |",
                build.as_secs_f64(),
                scene.node_count(),
                build.as_secs_f64() + 4.0 * frame.as_secs_f64()
            );
        }
    }

    // 2. Primary rays.
    let scene = dragon_scene(shutter_render::default_build_params());
    let hits = {
        let img = renderer
            .render(
                &gpu.device,
                &gpu.queue,
                &RenderJob::new(
                    &scene,
                    &still,
                    &ImageSettings {
                        width: W,
                        height: H,
                        spp: 1,
                        seed: 1,
                    },
                )
                .expect("job"),
                &mut |_, _| {},
            )
            .unwrap();
        img.primitive
            .iter()
            .filter(|p| **p != shutter_render::layout::MISS)
            .count()
    };
    let spp = 8;
    let cpu_spp = 2;
    let rounds = if quick { 1 } else { 5 };
    let (g, c) = interleaved(
        rounds,
        || bench.gpu_time(&scene, &still, spp, RenderMode::Primary, 1),
        || cpu_time(&scene, &still, cpu_spp, RenderMode::Primary),
    );
    println!(
        "\n## Primary rays, dragon_res2 ({} triangles), 640×480 ({:.0}% of pixels on the dragon)\n",
        scene.triangle_count(),
        100.0 * hits as f64 / f64::from(W * H)
    );
    println!("| tracer | rays | time (s) | Mrays/s |");
    println!("|---|---:|---:|---:|");
    println!(
        "| GPU (wgpu compute) | {} | {:.3} | {:.2} |",
        W * H * spp,
        g.as_secs_f64(),
        rate(u64::from(W * H * spp), g)
    );
    println!(
        "| CPU reference (obvhs, {} threads) | {} | {:.3} | {:.2} |",
        std::thread::available_parallelism().map_or(1, |n| n.get()),
        W * H * cpu_spp,
        c.as_secs_f64(),
        rate(u64::from(W * H * cpu_spp), c)
    );
    if only_primary {
        let away = camera(
            Scheme::TrsSlerp,
            eye,
            eye,
            eye + DVec3::Z,
            Lookup::Nearest,
            1,
        );
        let g = bench.gpu_time(&scene, &away, spp, RenderMode::Primary, runs);
        println!(
            "| GPU, every ray misses | {} | {:.3} | {:.2} |",
            W * H * spp,
            g.as_secs_f64(),
            rate(u64::from(W * H * spp), g)
        );
        return;
    }

    // 3. Direct lighting in a box of walls.
    let (lo, hi) = (DVec3::new(-5.0, 1.05, -5.0), DVec3::new(5.0, 7.0, 10.0));
    let mut tris = dragon.clone();
    let mut mats = vec![0u32; dragon.len()];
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
    let box_mats = [
        Material {
            albedo: DVec3::splat(0.75),
            emission: DVec3::ZERO,
        },
        Material {
            albedo: DVec3::splat(0.8),
            emission: DVec3::ZERO,
        },
        Material {
            albedo: DVec3::new(0.6, 0.6, 0.7),
            emission: DVec3::ZERO,
        },
        Material {
            albedo: DVec3::new(0.7, 0.2, 0.2),
            emission: DVec3::ZERO,
        },
        Material {
            albedo: DVec3::new(0.2, 0.6, 0.2),
            emission: DVec3::ZERO,
        },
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
    let box_scene =
        Scene::from_triangles(&tris, &mats, &box_mats, &lighting, still.origin()).unwrap();
    let only_lookup = std::env::args().any(|a| a == "--lookup");
    let spp = 16;
    if !only_lookup {
        let rounds = if quick { 1 } else { 3 };
        let (g, c) = interleaved(
            rounds,
            || bench.gpu_time(&box_scene, &still, spp, RenderMode::Shade, 1),
            || cpu_time(&box_scene, &still, cpu_spp, RenderMode::Shade),
        );
        let out = std::env::temp_dir().join("shutter-throughput-box.png");
        let img = renderer
            .render(
                &gpu.device,
                &gpu.queue,
                &RenderJob::new(
                    &box_scene,
                    &still,
                    &ImageSettings {
                        width: W,
                        height: H,
                        spp,
                        seed: 1,
                    },
                )
                .expect("job"),
                &mut |_, _| {},
            )
            .unwrap();
        shutter_render::write_image(&img, &out).unwrap();
        println!("\n## Direct lighting: one area light, box of walls around dragon_res2 ({} triangles), 640×480×16 spp (image: {})\n", box_scene.triangle_count(), out.display());
        println!("| tracer | samples | time (s) | Msamples/s |");
        println!("|---|---:|---:|---:|");
        println!(
            "| GPU | {} | {:.3} | {:.2} |",
            W * H * spp,
            g.as_secs_f64(),
            rate(u64::from(W * H * spp), g)
        );
        println!(
            "| CPU reference ({cpu_spp} spp) | {} | {:.3} | {:.2} |",
            W * H * cpu_spp,
            c.as_secs_f64(),
            rate(u64::from(W * H * cpu_spp), c)
        );
    }

    // 4. Camera lookup: keys 1 µm apart, so every mode traces the same rays. The modes
    // are interleaved, round after round, and each keeps its best frame: the machine is
    // shared, and a load spike should not land on one mode only.
    let eye1 = eye + DVec3::X * 1e-6;
    let modes: [(&str, FrameCamera); 4] = [
        ("static (1 entry)", still.clone()),
        (
            "nearest (64 entries)",
            camera(Scheme::TrsSlerp, eye, eye1, centre, Lookup::Nearest, 64),
        ),
        (
            "linear (64 entries)",
            camera(Scheme::TrsSlerp, eye, eye1, centre, Lookup::Linear, 64),
        ),
        (
            "exact (trs-slerp in the shader)",
            camera(Scheme::TrsSlerp, eye, eye1, centre, Lookup::Exact, 1),
        ),
    ];
    let rounds = if quick { 2 } else { 7 };
    for (title, scene, spp, mode) in [
        (
            "box scene, direct lighting, 640×480×8 spp",
            &box_scene,
            8,
            RenderMode::Shade,
        ),
        (
            "dragon, primary rays only, 640×480×8 spp",
            &scene,
            8,
            RenderMode::Primary,
        ),
    ] {
        let mut best = [Duration::MAX; 4];
        for _ in 0..rounds {
            for (i, (_, cam)) in modes.iter().enumerate() {
                best[i] = best[i].min(bench.gpu_time(scene, cam, spp, mode, 1));
            }
        }
        println!("\n## Camera lookup cost ({title}; trs-slerp path, best of {rounds} interleaved rounds)\n");
        println!("| lookup | frame (s) | vs static | share of frame |");
        println!("|---|---:|---:|---:|");
        for (i, (name, _)) in modes.iter().enumerate() {
            let delta = best[i].as_secs_f64() - best[0].as_secs_f64();
            if i == 0 {
                println!("| {name} | {:.3} | — | — |", best[i].as_secs_f64());
            } else {
                println!(
                    "| {name} | {:.3} | {:+.3} s | {:+.1}% |",
                    best[i].as_secs_f64(),
                    delta,
                    100.0 * delta / best[i].as_secs_f64()
                );
            }
        }
    }
}
