//! Shutter's benchmark, run by `shutter bench`: speed against error (issue 5).
//!
//! One command measures, on this machine and in this run, for every way of giving the
//! GPU its camera, what it costs and how wrong it is, and how the renderer's cost grows
//! with its work; it writes a CSV per table, one Markdown report (`report.md`) with
//! the Pareto front, and SVG plots into a folder.
//!
//! Sections, in order (each timed; the report lists the times):
//! 1. accuracy: every scheme × path, the shader's f32 `exact` (emulated on the host,
//!    see [`shader_f32`]) and the tables (`nearest`, `linear`, N = 2 … 4096, and the N
//!    that `CameraTable::auto` picks for 0.1 and 0.01 px), against the scheme's own f64
//!    path, densely over the shutter, at 640×480 and 3840×2160;
//! 2. between schemes: each scheme against `trs-slerp` and `lookat-lerp`, rigidity,
//!    angular-speed uniformity;
//! 3. CPU cost: ns per camera evaluation;
//! 4. GPU (unless `--skip-gpu`): the lookup's share of frame time against a static
//!    camera, the image RMSE of tables against a many-sample `exact` render, a check of
//!    the shader's `exact` against a fine table, and render time against triangles,
//!    pixels and samples, with BVH build time against triangles.

mod accuracy;
mod analysis;
mod cpu_time;
mod fit;
mod gpu;
mod mesh;
mod metric;
mod paths;
mod plot;
mod report;
mod schemes;
mod shader_f32;
mod stats;
mod table_out;
mod throughput;
mod timing;

use std::fmt::Write as _;
use std::path::PathBuf;
use std::time::Instant;

use anyhow::{Context, Result};
use shutter_render::RenderSettings;

use accuracy::SweepConfig;
use metric::ImageGrid;

/// What one run of the benchmark does (the flags of `shutter bench`).
#[derive(Clone, Debug)]
pub struct Options {
    /// Folder for the CSV, Markdown and SVG outputs (created if missing); see
    /// [`default_out`].
    pub out: PathBuf,
    /// A smoke run (well under a minute): few paths, small tables, tiny frames. Its
    /// figures are not for quoting.
    pub quick: bool,
    /// Measure the CPU half only (no Vulkan adapter needed).
    pub skip_gpu: bool,
    /// The assets folder (scenes and meshes).
    pub assets: PathBuf,
}

/// The output folder when none is given: `docs/bench` (the figures the README quotes),
/// or `target/bench-quick` for a quick run, so a smoke run never overwrites them.
pub fn default_out(quick: bool) -> PathBuf {
    PathBuf::from(if quick {
        "target/bench-quick"
    } else {
        "docs/bench"
    })
}

/// Everything one run measures, sized for a full or a quick run.
#[derive(Clone, Debug)]
pub struct Config {
    /// Quick (smoke) run.
    pub quick: bool,
    /// Paths measured by the CPU sections.
    pub paths: Vec<paths::BenchPath>,
    /// Accuracy sweep.
    pub sweep: SweepConfig,
    /// Shutter times of the between-schemes comparison (and of the screen displacement).
    pub scheme_times: (usize, usize),
    /// CPU timing loop.
    pub timing: timing::TimingConfig,
    /// The lookup-cost measurement.
    pub lookup: gpu::LookupConfig,
    /// The image-error measurement.
    pub image: gpu::ImageConfig,
    /// The exact-against-table check: paths, frame, spp.
    pub exact_check: (Vec<&'static str>, (u32, u32), u32),
    /// Scale sweeps.
    pub scale: gpu::ScaleConfig,
    /// The renderer's throughput.
    pub throughput: throughput::ThroughputConfig,
}

fn powers_of_two(max: usize) -> Vec<usize> {
    (1..)
        .map(|k| 1usize << k)
        .take_while(|&n| n <= max)
        .collect()
}

impl Config {
    /// The default run: ~10 minutes on a 2-core machine with lavapipe.
    pub fn full() -> Config {
        Config {
            quick: false,
            paths: paths::all(),
            sweep: SweepConfig {
                table_sizes: powers_of_two(4096),
                budgets_px: vec![0.1, 0.01],
                grids: vec![ImageGrid::new(640, 480), ImageGrid::new(3840, 2160)],
                per_interval: 8,
                max_intervals: 1024,
                exact_times: 8193,
            },
            scheme_times: (1025, 129),
            timing: timing::TimingConfig {
                evals: 2048,
                repeats: 51,
            },
            lookup: gpu::LookupConfig {
                width: 640,
                height: 480,
                spp: 2,
                repeats: 25,
                table_n: 64,
            },
            image: gpu::ImageConfig {
                width: 160,
                height: 120,
                spp: 32,
                reference_spp: 256,
                table_sizes: vec![2, 8, 32, 128, 512],
                paths: vec![
                    "shift",
                    "roll",
                    "orbit-90",
                    "turn-179",
                    "spin-360",
                    "dolly-zoom",
                ],
            },
            exact_check: (vec!["shift", "orbit-90", "dolly-zoom"], (160, 120), 8),
            scale: gpu::ScaleConfig {
                meshes: vec![
                    "teapot.obj",
                    "bunny.obj",
                    "dragon_res4.obj",
                    "dragon_res3.obj",
                    "dragon_res2.obj",
                ],
                procedural: vec![
                    10_000, 31_600, 100_000, 316_000, 1_000_000, 2_500_000, 4_000_000,
                ],
                primary: RenderSettings {
                    width: 640,
                    height: 480,
                    spp: 2,
                    seed: 1,
                },
                shade: RenderSettings {
                    width: 320,
                    height: 240,
                    spp: 4,
                    seed: 1,
                },
                repeats: 7,
                build_repeats: 3,
                sizes: vec![
                    (80, 60),
                    (160, 120),
                    (320, 240),
                    (640, 480),
                    (1280, 960),
                    (1920, 1440),
                ],
                sizes_spp: 2,
                spps: vec![1, 2, 4, 8, 16, 32, 64],
                spp_size: (320, 240),
            },
            throughput: throughput::ThroughputConfig::full(),
        }
    }

    /// The smoke run of the test suite.
    pub fn quick() -> Config {
        let keep = ["shift", "roll", "orbit-90"];
        Config {
            quick: true,
            paths: paths::all()
                .into_iter()
                .filter(|p| keep.contains(&p.name))
                .collect(),
            sweep: SweepConfig {
                table_sizes: powers_of_two(16),
                budgets_px: vec![0.1],
                grids: vec![ImageGrid::new(640, 480), ImageGrid::new(3840, 2160)],
                per_interval: 4,
                max_intervals: 64,
                exact_times: 65,
            },
            scheme_times: (65, 9),
            timing: timing::TimingConfig {
                evals: 256,
                repeats: 3,
            },
            lookup: gpu::LookupConfig {
                width: 160,
                height: 120,
                spp: 1,
                repeats: 2,
                table_n: 16,
            },
            image: gpu::ImageConfig {
                width: 64,
                height: 48,
                spp: 4,
                reference_spp: 16,
                table_sizes: vec![2, 16],
                paths: vec!["shift"],
            },
            exact_check: (vec!["shift"], (64, 48), 1),
            scale: gpu::ScaleConfig {
                meshes: vec!["teapot.obj"],
                procedural: vec![10_000, 40_000],
                primary: RenderSettings {
                    width: 160,
                    height: 120,
                    spp: 1,
                    seed: 1,
                },
                shade: RenderSettings {
                    width: 80,
                    height: 60,
                    spp: 1,
                    seed: 1,
                },
                repeats: 1,
                build_repeats: 1,
                sizes: vec![(80, 60), (160, 120)],
                sizes_spp: 1,
                spps: vec![1, 2],
                spp_size: (80, 60),
            },
            throughput: throughput::ThroughputConfig::quick(),
        }
    }
}

/// What the GPU sections measured (each `Err` holds why it failed).
#[derive(Default)]
pub struct GpuResults {
    /// Adapter name and driver.
    pub device: Option<(String, String)>,
    /// Lookup share of frame time.
    pub lookup: Option<Result<Vec<gpu::LookupCost>, String>>,
    /// Image RMSE.
    pub image: Option<Result<Vec<gpu::ImageError>, String>>,
    /// Exact against a fine table.
    pub exact_check: Option<Result<Vec<gpu::ExactCheck>, String>>,
    /// Triangle sweep.
    pub meshes: Option<Result<Vec<gpu::MeshScale>, String>>,
    /// Image-size and sample sweeps (mesh name, sizes, samples).
    pub frames: Option<Result<gpu::FrameSweeps, String>>,
    /// Why the GPU half did not run at all.
    pub not_run: Option<String>,
    /// The adapter runs on the CPU (lavapipe).
    pub cpu_adapter: bool,
    /// The triangle sweep's growth rates use CPU time instead of wall time: the adapter
    /// runs on the CPU and other processes used more than [`CONTENDED`] of the machine
    /// during the sweep.
    pub scale_cpu_basis: bool,
    /// The same for the image-size and sample sweeps.
    pub frames_cpu_basis: bool,
    /// The lookup costs are stated by the per-round ratios (other processes used more
    /// than [`CONTENDED`] of the machine meanwhile) rather than by the fastest frames.
    pub lookup_paired: bool,
}

/// Everything one run measured.
pub struct Results {
    /// The configuration.
    pub config: Config,
    /// Accuracy sweep.
    pub sweep: accuracy::Sweep,
    /// Between schemes.
    pub schemes: (Vec<schemes::SchemeRow>, Vec<schemes::Refusal>),
    /// CPU cost.
    pub cost: Vec<timing::CostRow>,
    /// GPU sections.
    pub gpu: GpuResults,
    /// Wall time of each section, seconds.
    pub sections: Vec<Section>,
    /// Start time (UTC, ISO 8601).
    pub started: String,
    /// The command line.
    pub command: String,
}

/// Share of the machine's CPU time used by other processes above which a CPU
/// adapter's wall times are judged disturbed (one core of two busy elsewhere is 0.5).
pub const CONTENDED: f64 = 0.15;

/// One timed section of the run.
#[derive(Clone, Debug)]
pub struct Section {
    /// Its name.
    pub name: String,
    /// Wall time, seconds.
    pub seconds: f64,
    /// Share of the machine's CPU time that other processes used meanwhile (Linux),
    /// which disturbs every timing, lavapipe's most: it runs on the same cores.
    pub others_cpu: Option<f64>,
}

fn section<T>(sections: &mut Vec<Section>, name: &str, f: impl FnOnce() -> T) -> T {
    eprintln!("bench: {name} …");
    let before = cpu_time::Snapshot::now();
    let start = Instant::now();
    let v = f();
    let seconds = start.elapsed().as_secs_f64();
    let others_cpu = match (before, cpu_time::Snapshot::now()) {
        (Some(a), Some(b)) => a.others_share(&b),
        _ => None,
    };
    eprintln!(
        "bench: {name} done in {seconds:.1} s{}",
        others_cpu.map_or(String::new(), |o| format!(
            " (other processes used {:.0}% of the CPU meanwhile)",
            100.0 * o
        ))
    );
    sections.push(Section {
        name: name.to_string(),
        seconds,
        others_cpu,
    });
    v
}

fn flat<T>(r: Result<T>) -> Result<T, String> {
    r.map_err(|e| format!("{e:#}"))
}

/// Run the benchmark.
///
/// # Errors
/// When the output folder cannot be written, when `--skip-gpu` is absent and no GPU
/// adapter opens, or when a GPU section fails (after the report, which names the failure,
/// is written).
pub fn run(args: Options) -> Result<()> {
    let start = Instant::now();
    let started = report::utc_now();
    let config = if args.quick {
        Config::quick()
    } else {
        Config::full()
    };
    let out = args.out.clone();
    std::fs::create_dir_all(&out).with_context(|| format!("creating {}", out.display()))?;
    let threads = std::thread::available_parallelism().map_or(1, |n| n.get());
    let mut sections = Vec::new();

    // The GPU first opens, so a missing adapter fails before minutes of CPU work.
    let device = if args.skip_gpu {
        None
    } else {
        Some(gpu::GpuBench::open()?)
    };

    let sweep = section(&mut sections, "accuracy sweep", || {
        accuracy::run(&config.sweep, &config.paths, threads)
    });
    let schemes = section(&mut sections, "between schemes", || {
        schemes::run(
            &config.paths,
            &config.sweep.grids[0],
            config.scheme_times.0,
            config.scheme_times.1,
        )
    });
    let cost = section(&mut sections, "CPU cost", || {
        timing::run(
            config.timing,
            &config.paths,
            &config.sweep.table_sizes,
            "orbit-90",
        )
    });

    let mut g = GpuResults::default();
    match &device {
        None => g.not_run = Some("--skip-gpu".into()),
        Some(dev) => {
            g.device = Some((dev.device_name.clone(), dev.driver.clone()));
            g.cpu_adapter = dev.cpu_adapter;
            eprintln!("bench: GPU sections on {}", dev.device_name);
            let subject = section(&mut sections, "GPU: load the subject scene", || {
                gpu::subject_scene(&args.assets)
            });
            match subject {
                Err(e) => g.not_run = Some(format!("the subject scene did not load: {e:#}")),
                Ok((_desc, scene)) => {
                    let near = config
                        .paths
                        .iter()
                        .find(|p| p.name == "near-identity")
                        .cloned();
                    let near = near.unwrap_or_else(|| {
                        paths::all()
                            .into_iter()
                            .find(|p| p.name == "near-identity")
                            .expect("near-identity path")
                    });
                    g.lookup = Some(section(&mut sections, "GPU: lookup cost", || {
                        flat(gpu::lookup_cost(dev, &scene, &near, config.lookup))
                    }));
                    let all_paths = paths::all();
                    g.image = Some(section(&mut sections, "GPU: image error", || {
                        flat(gpu::image_error(dev, &scene, &all_paths, &config.image))
                    }));
                    g.exact_check = Some(section(
                        &mut sections,
                        "GPU: exact against a fine table",
                        || {
                            let (names, size, spp) = &config.exact_check;
                            flat(gpu::exact_check(
                                dev, &scene, &all_paths, names, *size, *spp,
                            ))
                        },
                    ));
                    g.meshes = Some(section(
                        &mut sections,
                        "GPU: triangles and BVH build",
                        || flat(gpu::triangle_sweep(dev, &args.assets, &config.scale)),
                    ));
                    let orbit = all_paths
                        .iter()
                        .find(|p| p.name == "orbit-90")
                        .expect("orbit-90 path");
                    g.frames = Some(section(&mut sections, "GPU: pixels and samples", || {
                        flat(gpu::frame_sweeps(
                            dev,
                            &args.assets,
                            &scene,
                            orbit,
                            &config.scale,
                        ))
                    }));
                    let contended = |name: &str| {
                        sections
                            .iter()
                            .find(|s| s.name == name)
                            .and_then(|s| s.others_cpu)
                            .is_some_and(|o| o > CONTENDED)
                    };
                    g.scale_cpu_basis =
                        dev.cpu_adapter && contended("GPU: triangles and BVH build");
                    g.frames_cpu_basis = dev.cpu_adapter && contended("GPU: pixels and samples");
                }
            }
        }
    }
    // The renderer's throughput, last: the tables measured so far, then the failure.
    let (throughput_md, throughput_failure) = match &device {
        None => ("Not measured (--skip-gpu).\n".to_string(), None),
        Some(dev) => section(&mut sections, "throughput", || {
            let mut md = String::new();
            match throughput::run(dev, &args.assets, &config.throughput, &mut md) {
                Ok(()) => (md, None),
                Err(e) => {
                    let _ = writeln!(md, "\n**Failed**: {e:#}");
                    (md, Some(format!("throughput: {e:#}")))
                }
            }
        }),
    };
    sections.push(Section {
        name: "total".into(),
        seconds: start.elapsed().as_secs_f64(),
        others_cpu: None,
    });
    let command = std::env::args()
        .map(|a| if a.contains(' ') { format!("'{a}'") } else { a })
        .collect::<Vec<_>>()
        .join(" ");
    let results = Results {
        config,
        sweep,
        schemes,
        cost,
        gpu: g,
        sections,
        started,
        command,
    };
    let written = report::write(&results, &out)?;
    throughput::write(&out, &results.command, &results.started, &throughput_md)?;
    let mut failures = written.failures;
    failures.extend(throughput_failure);
    // The front on stdout: the part of the report a reader wants first.
    println!("{}", written.front.trim_end());
    eprintln!(
        "bench: wrote {} in {:.0} s",
        out.join("report.md").display(),
        start.elapsed().as_secs_f64()
    );
    if !failures.is_empty() {
        anyhow::bail!(
            "GPU sections failed (see report.md): {}",
            failures.join("; ")
        );
    }
    Ok(())
}
