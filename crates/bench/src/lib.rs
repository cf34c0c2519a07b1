//! Shutter's benchmark, run by `shutter bench`: speed against error (issue 5).
//!
//! One command measures, on this machine and in this run, for every way of giving the
//! GPU its camera, what it costs and how wrong it is, and how the renderer's cost grows
//! with its work; it writes a CSV per table, one Markdown report (`report.md`) with
//! the Pareto front, and SVG plots into a folder.
//!
//! Sections, in order (each timed; the report lists the times):
//! 1. accuracy: every scheme × path, the shader's f32 `exact` (emulated on the host,
//!    see `twin.rs`) and the tables (`nearest`, `linear`, N = 2 … 4096, and the N
//!    that `CameraTable::auto` picks for 0.1 and 0.01 px), against the scheme's own f64
//!    path, densely over the shutter, at 640×480 and 3840×2160;
//! 2. between schemes: each scheme against `trs-slerp` and `lookat-lerp`, rigidity,
//!    angular-speed uniformity;
//! 3. CPU cost: ns per camera evaluation;
//! 4. GPU (unless `--skip-gpu`): the lookup's share of frame time against a static
//!    camera, the image RMSE of tables against a many-sample `exact` render, a check of
//!    the shader's `exact` against a fine table, and render time against triangles,
//!    pixels and samples, with BVH build time against triangles;
//! 5. moving objects (`objects.rs`): the object tables' error against N (CPU), and
//!    unless `--skip-gpu` the cost of 1, 10 and 100 moving instances against the same
//!    triangles static and of motion bounds on traversal (GPU and CPU reference);
//!    `--objects-only` runs this section alone into `objects.md`;
//! 6. throughput (unless `--skip-gpu`): BVH presets, primary rays and lit samples per
//!    second beside the CPU reference, and the lookup's cost, into `throughput.md`.

mod accuracy;
mod analysis;
mod breakdown;
mod config;
mod cpu_time;
mod divergence;
mod fit;
mod gpu;
mod lookup_rounds;
mod mesh;
mod metric;
mod objects;
mod paths;
mod plot;
mod report;
mod results;
mod schemes;
mod stats;
mod table_out;
mod throughput;
mod timing;
mod twin;

use std::fmt::Write as _;
use std::path::PathBuf;
use std::time::Instant;

use anyhow::{Context, Result};

pub use config::Config;
pub use gpu::GpuBench;
pub use results::{GpuResults, Results, Section, CONTENDED};
pub use throughput::{breakdowns as lit_kernel_breakdowns, lookup_costs, ThroughputConfig};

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
    /// Run the moving-objects section only: its CSVs and `objects.md`, nothing else.
    pub objects_only: bool,
    /// Run the throughput section only: `throughput.md`, nothing else (needs a GPU).
    pub throughput_only: bool,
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

/// The command line as typed (arguments with spaces quoted), for the reports.
fn command_line() -> String {
    std::env::args()
        .map(|a| if a.contains(' ') { format!("'{a}'") } else { a })
        .collect::<Vec<_>>()
        .join(" ")
}

/// The GPU sections on the subject scene and the scale sweeps.
fn gpu_sections(
    dev: &gpu::GpuBench,
    assets: &std::path::Path,
    config: &Config,
    sections: &mut Vec<Section>,
) -> GpuResults {
    let mut g = GpuResults {
        device: Some((dev.device_name.clone(), dev.driver.clone())),
        cpu_adapter: dev.cpu_adapter,
        ..GpuResults::default()
    };
    eprintln!("bench: GPU sections on {}", dev.device_name);
    let subject = section(sections, "GPU: load the subject scene", || {
        gpu::subject_scene(assets)
    });
    let scene = match subject {
        Err(e) => {
            g.not_run = Some(format!("the subject scene did not load: {e:#}"));
            return g;
        }
        Ok((_desc, scene)) => scene,
    };
    g.lookup = Some(section(sections, "GPU: lookup cost", || {
        flat(gpu::lookup_cost(
            dev,
            &scene,
            &config.lookup_path,
            config.lookup,
        ))
    }));
    let all_paths = paths::all();
    g.image = Some(section(sections, "GPU: image error", || {
        flat(gpu::image_error(dev, &scene, &all_paths, &config.image))
    }));
    g.exact_check = Some(section(sections, "GPU: exact against a fine table", || {
        let (names, size, spp) = &config.exact_check;
        flat(gpu::exact_check(
            dev, &scene, &all_paths, names, *size, *spp,
        ))
    }));
    g.meshes = Some(section(sections, "GPU: triangles and BVH build", || {
        flat(gpu::triangle_sweep(dev, assets, &config.scale))
    }));
    g.frames = Some(section(sections, "GPU: pixels and samples", || {
        flat(gpu::frame_sweeps(
            dev,
            assets,
            &scene,
            &config.orbit,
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
    g.scale_cpu_basis = dev.cpu_adapter && contended("GPU: triangles and BVH build");
    g.frames_cpu_basis = dev.cpu_adapter && contended("GPU: pixels and samples");
    g
}

/// The throughput section: its Markdown (the tables measured, then the failure if one
/// stopped it) and the failure.
fn throughput_section(
    device: Option<&gpu::GpuBench>,
    assets: &std::path::Path,
    config: &Config,
    sections: &mut Vec<Section>,
) -> (String, Option<String>) {
    let Some(dev) = device else {
        return ("Not measured (--skip-gpu).\n".to_string(), None);
    };
    section(sections, "throughput", || {
        let mut md = String::new();
        match throughput::run(dev, assets, &config.throughput, &mut md) {
            Ok(()) => (md, None),
            Err(e) => {
                let _ = writeln!(md, "\n**Failed**: {e:#}");
                (md, Some(format!("throughput: {e:#}")))
            }
        }
    })
}

/// `--objects-only`: the moving-objects section alone, into `objects.md` and its CSVs.
fn objects_only(
    device: Option<&gpu::GpuBench>,
    args: &Options,
    config: &Config,
    started: &str,
) -> Result<()> {
    let mut sections = Vec::new();
    let o = section(&mut sections, "moving objects", || {
        objects::run(device, &args.assets, &config.objects)
    });
    let dev = device.map_or_else(|| "no GPU".to_string(), |d| d.device_name.clone());
    let failures =
        report::write_objects_only(&o, &args.out, &command_line(), started, &dev, &sections[0])?;
    eprintln!("bench: wrote {}", args.out.join("objects.md").display());
    if !failures.is_empty() {
        anyhow::bail!(
            "moving objects failed (see objects.md): {}",
            failures.join("; ")
        );
    }
    Ok(())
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
    if args.objects_only {
        return objects_only(device.as_ref(), &args, &config, &started);
    }
    if args.throughput_only {
        let (md, failure) =
            throughput_section(device.as_ref(), &args.assets, &config, &mut sections);
        throughput::write(&out, &command_line(), false, &started, &md)?;
        eprintln!("bench: wrote {}", out.join("throughput.md").display());
        if let Some(f) = failure {
            anyhow::bail!("{f} (see throughput.md)");
        }
        return Ok(());
    }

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
            config.orbit.name,
        )
    });
    let gpu = match &device {
        None => GpuResults {
            not_run: Some("--skip-gpu".into()),
            ..GpuResults::default()
        },
        Some(dev) => gpu_sections(dev, &args.assets, &config, &mut sections),
    };
    let objects = section(&mut sections, "moving objects", || {
        objects::run(device.as_ref(), &args.assets, &config.objects)
    });
    // The renderer's throughput, last.
    let (throughput_md, throughput_failure) =
        throughput_section(device.as_ref(), &args.assets, &config, &mut sections);
    sections.push(Section {
        name: "total".into(),
        seconds: start.elapsed().as_secs_f64(),
        others_cpu: None,
    });
    let results = Results {
        config,
        sweep,
        schemes,
        cost,
        gpu,
        objects,
        sections,
        started,
        command: command_line(),
    };
    let written = report::write(&results, &out)?;
    throughput::write(
        &out,
        &results.command,
        true,
        &results.started,
        &throughput_md,
    )?;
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
