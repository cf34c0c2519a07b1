//! The subcommands: argument handling and messages; the work is in the libraries.

use std::path::Path;
use std::time::Instant;

use anyhow::{Context, Result};
use shutter_core::scene::{load_camera, load_scene_with_warnings, SceneDesc};
use shutter_core::{CameraPath, Lookup, Scheme};
use shutter_render::{write_image, FrameCamera, Gpu, RenderJob, Scene};

use crate::args::{BenchArgs, Cli, Command, CompareArgs, Overrides, PathArgs, RenderArgs};
use crate::device::Device;
use crate::error::{bad, is_bad_input, render_error};
use crate::grid;
use crate::shot;

/// Run one command.
pub fn run(cli: Cli) -> Result<()> {
    match cli.command {
        Command::Render(a) => render(a),
        Command::Compare(a) => compare(a),
        Command::Path(a) => path(a),
        Command::Info => info(),
        Command::Bench(a) => bench(a),
    }
}

/// `shutter bench`: the flags as the benchmark's options; the work is in `shutter-bench`.
fn bench(a: BenchArgs) -> Result<()> {
    shutter_bench::run(shutter_bench::Options {
        out: a.out.unwrap_or_else(|| shutter_bench::default_out(a.quick)),
        quick: a.quick,
        skip_gpu: a.skip_gpu,
        assets: a.assets,
        objects_only: a.objects_only,
        throughput_only: a.throughput_only,
    })
}

/// Apply command-line overrides to a scene (each already checked by its value parser).
pub(crate) fn apply_overrides(
    scene: &mut SceneDesc,
    scheme: Option<Scheme>,
    o: &Overrides,
) -> Result<()> {
    if let Some(s) = scheme {
        scene.camera.path = with_scheme(&scene.camera.path, s)?;
    }
    if let Some(spp) = o.spp {
        scene.image.spp = spp;
    }
    if let Some(t) = o.table {
        scene.camera.table = t;
    }
    if let Some(l) = o.lookup {
        scene.camera.lookup = l;
    }
    if let Some((w, h)) = o.size {
        if let Some(aspect) = &scene.aspect {
            aspect
                .check(w, h)
                .map_err(|e| bad(anyhow::anyhow!("--size {w}x{h}: {e}")))?;
        }
        scene.image.width = w;
        scene.image.height = h;
    }
    if let Some(seed) = o.seed {
        scene.image.seed = seed;
    }
    Ok(())
}

fn with_scheme(path: &CameraPath, scheme: Scheme) -> Result<CameraPath> {
    path.with_scheme(scheme)
        .map_err(|e| bad(anyhow::anyhow!("the camera path cannot use {scheme}: {e}")))
}

/// Check the output path before any work, so a bad one costs nothing.
pub(crate) fn check_output(out: &Path, allowed: &[&str]) -> Result<()> {
    let ext = out
        .extension()
        .and_then(|e| e.to_str())
        .map(str::to_ascii_lowercase);
    match ext {
        Some(e) if allowed.contains(&e.as_str()) => {}
        _ => {
            return Err(bad(anyhow::anyhow!(
                "{}: unknown output format: expected a file name ending in {}",
                out.display(),
                allowed
                    .iter()
                    .map(|a| format!(".{a}"))
                    .collect::<Vec<_>>()
                    .join(" or ")
            )))
        }
    }
    let dir = match out.parent() {
        Some(d) if !d.as_os_str().is_empty() => d,
        _ => Path::new("."),
    };
    if !dir.is_dir() {
        return Err(bad(anyhow::anyhow!(
            "{}: the output folder {} does not exist",
            out.display(),
            dir.display()
        )));
    }
    Ok(())
}

/// The closing line of a render: what was written, how fast, where, and the camera table.
pub(crate) fn wrote_line(
    output: &Path,
    desc: &SceneDesc,
    camera: &FrameCamera,
    seconds: f64,
    device: &Device,
) -> String {
    let settings = desc.image;
    let rays = f64::from(settings.width) * f64::from(settings.height) * f64::from(settings.spp);
    format!(
        "wrote {} ({}x{}, {} spp, {}) in {seconds:.2} s, {:.2} M camera rays/s on {}; {}",
        output.display(),
        settings.width,
        settings.height,
        settings.spp,
        desc.camera.path.scheme(),
        rays / seconds / 1e6,
        device.name(),
        describe_table(camera, desc.camera.lookup),
    )
}

fn describe_table(camera: &FrameCamera, lookup: Lookup) -> String {
    match (lookup, camera.error_bound_px()) {
        (Lookup::Exact, _) => "camera exact (evaluated per ray)".to_string(),
        (_, Some(b)) => format!(
            "camera table {} entries ({lookup}), error bound {b:.3e} px",
            camera.table_len()
        ),
        (_, None) => format!("camera table {} entries ({lookup})", camera.table_len()),
    }
}

/// Read a scene (a scene file, or a `.gltf`/`.glb` shot), printing on stderr what it
/// read but ignored (`warning: …`, one line each).
pub(crate) fn load(scene: &Path) -> Result<SceneDesc> {
    let (desc, warnings) = load_scene_with_warnings(scene).map_err(bad)?;
    for w in warnings {
        eprintln!("warning: {w}");
    }
    Ok(desc)
}

fn render(a: RenderArgs) -> Result<()> {
    if let Some(range) = a.frames {
        return shot::render(&a, range);
    }
    check_output(&a.output, &["png", "exr"])?;
    let mut desc = load(&a.scene)?;
    apply_overrides(&mut desc, a.scheme, &a.overrides)?;
    let scene = Scene::load(&desc).map_err(render_error)?;
    let settings = desc.image;
    let camera =
        FrameCamera::new(&desc.camera, settings.width, settings.height).map_err(render_error)?;
    for cut in desc.camera.held_cuts().unwrap_or_default() {
        eprintln!("notice: {cut}");
    }
    let job = RenderJob::new(&scene, &camera, &settings).map_err(render_error)?;
    let device = Device::open(a.overrides.device(), desc.is_lit())?;
    let start = Instant::now();
    let image = device.render(&job, "render")?;
    let seconds = start.elapsed().as_secs_f64();
    write_image(&image, &a.output).map_err(render_error)?;
    eprintln!(
        "{}",
        wrote_line(&a.output, &desc, &camera, seconds, &device)
    );
    Ok(())
}

fn compare(a: CompareArgs) -> Result<()> {
    check_output(&a.output, &["png"])?;
    let mut desc = load(&a.scene)?;
    apply_overrides(&mut desc, None, &a.overrides)?;
    let scene = Scene::load(&desc).map_err(render_error)?;
    let settings = desc.image;
    let device = Device::open(a.overrides.device(), desc.is_lit())?;
    let start = Instant::now();
    let mut tiles = Vec::new();
    for scheme in Scheme::ALL {
        let tile = match with_scheme(&desc.camera.path, scheme) {
            Err(e) => grid::Tile::Refused(format!("{e:#}")),
            Ok(path) => {
                let mut camera_desc = desc.camera.clone();
                camera_desc.path = path;
                match FrameCamera::new(&camera_desc, settings.width, settings.height) {
                    Err(e) if is_bad_input(&e) => grid::Tile::Refused(e.to_string()),
                    Err(e) => return Err(e.into()),
                    Ok(camera) => {
                        let job =
                            RenderJob::new(&scene, &camera, &settings).map_err(render_error)?;
                        grid::Tile::Image(device.render(&job, scheme.name())?)
                    }
                }
            }
        };
        tiles.push((scheme, tile));
    }
    let picture = grid::compose(&tiles, Scheme::TrsSlerp)?;
    grid::write_png_atomic(&picture, &a.output)?;
    eprintln!(
        "wrote {} ({} schemes at {}x{}, {} spp) in {:.2} s on {}",
        a.output.display(),
        tiles.len(),
        settings.width,
        settings.height,
        settings.spp,
        start.elapsed().as_secs_f64(),
        device.name()
    );
    Ok(())
}

fn path(a: PathArgs) -> Result<()> {
    let camera = load_camera(&a.scene).map_err(bad)?;
    // The motion the scene's shutter renders: held around a camera cut at its edges
    // (`CameraDesc::frame_path`), the path itself where that frame is refused.
    let held = camera
        .frame_path()
        .map_or_else(|_| camera.path.clone(), std::borrow::Cow::into_owned);
    let path = match a.scheme {
        Some(s) => with_scheme(&held, s)?,
        None => held,
    };
    let times = match a.times {
        Some(t) => t,
        None => {
            let k: Vec<f64> = path.keys().iter().map(|k| k.time).collect();
            let mut t = vec![k[0]];
            for w in k.windows(2) {
                t.push(0.5 * (w[0] + w[1]));
                t.push(w[1]);
            }
            t
        }
    };
    let samples: Vec<_> = times.iter().map(|&t| (t, path.sample(t))).collect();
    if a.json {
        let json = serde_json::json!({
            "scheme": path.scheme().name(),
            "samples": samples.iter().map(|(t, s)| {
                let m = s.world_from_camera;
                let rows: Vec<[f64; 4]> = (0..4).map(|r| m.row(r).to_array()).collect();
                serde_json::json!({ "time": t, "fov": s.fov_deg, "camera_to_world": rows })
            }).collect::<Vec<_>>(),
        });
        println!(
            "{}",
            serde_json::to_string_pretty(&json).context("printing JSON")?
        );
    } else {
        println!("scheme {}", path.scheme());
        for (t, s) in &samples {
            let m = s.world_from_camera;
            println!("t = {t}  fov = {}", s.fov_deg);
            for r in 0..4 {
                let row = m.row(r);
                println!(
                    "  [{:>14.9} {:>14.9} {:>14.9} {:>14.9}]",
                    row.x, row.y, row.z, row.w
                );
            }
        }
    }
    Ok(())
}

fn info() -> Result<()> {
    match Gpu::new() {
        Ok(gpu) => {
            println!("{}", gpu.describe());
            Ok(())
        }
        Err(e) => Err(anyhow::Error::new(e)),
    }
}
