//! Moving objects (issue 10): the object tables' error against N, and what instancing
//! and motion bounds cost the tracer.
//!
//! 1. **Error against N** (CPU only). The bunny's object box moves along three paths in
//!    front of a still 640×480 camera (fov 40°, 6 units away): a translation, a 360° spin
//!    about y in four keys (120° each) and a scaling, under every scheme that accepts
//!    the path. For uniform tables of N entries (and the N that `auto` picks for the
//!    default 0.05 px, [`CameraDesc::object_table`]) it states the bound of
//!    [`CameraTable::object_error_bound`] in pixels and the error measured
//!    independently: the exact f64 path against the table's lookup at every box corner
//!    (where an affine error is largest over the box) at many times off the bound's
//!    samples, converted to pixels with the same budget ([`CameraDesc::object_budget`]).
//! 2. **Instancing** (GPU and CPU reference): 1, 10 and 100 bunnies, each moving in its own
//!    small straight line (one object-space tree shared, a box each, under the top level
//!    over the boxes), against the same copies placed at their opening position and merged into
//!    the static tree; primary rays per second, interleaved rounds, best of each.
//! 3. **Motion bounds** (GPU and CPU reference): one large bunny static (in the world
//!    tree), at rest as an instance (moving by 1e-6: the instance path's own cost),
//!    moving in a straight line, and spinning 360° in four keys (its box is the spin's
//!    swept box), primary rays per second, with each box's volume against the static one.

use std::path::Path;
use std::time::Duration;

use anyhow::{Context, Result};
use glam::{DMat4, DQuat, DVec3};
use shutter_core::scene::{parse_scene, CameraDesc, FrameTable, SceneDesc, TableSize};
use shutter_core::transform_path::{TransformKey, TransformPath};
use shutter_core::warp::Shutter;
use shutter_core::{Aabb, CameraPath, CameraTable, Key, Lookup, MotionBounds, Scheme};
use shutter_render::{FrameCamera, ImageSettings, RenderMode, Scene};

use crate::gpu::GpuBench;
use crate::throughput::{best_gpu_frame, cpu_frame, interleaved, rate};

/// The size of the moving-objects section.
#[derive(Clone, Debug)]
pub struct ObjectsConfig {
    /// Table sizes of the error sweep.
    pub table_sizes: Vec<usize>,
    /// Times of the measured error over the shutter (odd, off the bound's samples).
    pub times: usize,
    /// Instance counts of the instancing table.
    pub instances: Vec<usize>,
    /// Frame and samples of the cost tables (GPU and CPU alike).
    pub frame: ImageSettings,
    /// Interleaved rounds of the cost tables.
    pub rounds: usize,
}

impl ObjectsConfig {
    /// The full run.
    pub fn full() -> ObjectsConfig {
        ObjectsConfig {
            table_sizes: (1..=12).map(|k| 1usize << k).collect(),
            times: 4099,
            instances: vec![1, 10, 100],
            frame: ImageSettings {
                width: 320,
                height: 240,
                spp: 8,
                seed: 1,
            },
            rounds: 3,
        }
    }

    /// The smoke run.
    pub fn quick() -> ObjectsConfig {
        ObjectsConfig {
            table_sizes: vec![2, 4, 8, 16],
            times: 257,
            instances: vec![1, 10, 100],
            frame: ImageSettings {
                width: 64,
                height: 48,
                spp: 1,
                seed: 1,
            },
            rounds: 1,
        }
    }
}

/// One row of the error sweep.
#[derive(Clone, Debug)]
pub struct ObjectErrorRow {
    /// `translate`, `spin-360` or `scale`.
    pub path: &'static str,
    /// The scheme.
    pub scheme: Scheme,
    /// `nearest` or `linear`.
    pub lookup: Lookup,
    /// Table entries.
    pub n: usize,
    /// The N that `auto` picked for the default budget.
    pub auto: bool,
    /// The table's bound, pixels.
    pub bound_px: f64,
    /// The measured error, pixels.
    pub measured_px: f64,
}

/// One row of the cost tables.
#[derive(Clone, Debug)]
pub struct ObjectCostRow {
    /// `instancing` or `motion bounds`.
    pub table: &'static str,
    /// What is traced (`static`, `moving`, `at rest`, `translate`, `spin-360`).
    pub case: String,
    /// Bunnies in the scene.
    pub copies: usize,
    /// Moving instances (the rest are in the static tree).
    pub instances: usize,
    /// Triangles traced (static tree plus every instance's).
    pub triangles: usize,
    /// The box the tracer tests against the static box's volume (motion bounds only).
    pub box_volume_ratio: Option<f64>,
    /// GPU primary rays per second, millions.
    pub gpu_mrays: f64,
    /// CPU reference primary rays per second, millions.
    pub cpu_mrays: f64,
}

/// What the section measured (each `Err` holds why a part failed).
pub struct ObjectResults {
    /// The error sweep.
    pub errors: Result<Vec<ObjectErrorRow>, String>,
    /// The cost tables, `None` without a GPU.
    pub cost: Option<Result<Vec<ObjectCostRow>, String>>,
    /// The frame of the cost tables.
    pub frame: ImageSettings,
    /// Times of the measured error.
    pub times: usize,
    /// Table sizes shown in the report's table.
    pub shown: Vec<usize>,
}

/// Run the section: the error sweep always, the cost tables on `device`.
pub fn run(device: Option<&GpuBench>, assets: &Path, cfg: &ObjectsConfig) -> ObjectResults {
    use crate::flat;
    ObjectResults {
        errors: flat(errors(assets, cfg)),
        cost: device.map(|g| flat(cost(g, assets, cfg))),
        frame: cfg.frame,
        times: cfg.times,
        shown: [2, 16, 128, 1024]
            .into_iter()
            .filter(|n| cfg.table_sizes.contains(n))
            .collect(),
    }
}

/// The bunny's object-space triangles.
fn bunny(assets: &Path) -> Result<(std::path::PathBuf, Vec<[DVec3; 3]>)> {
    let file = assets.join("meshes").join("bunny.obj");
    let tris = shutter_render::load_obj_triangles(&file)
        .with_context(|| format!("loading {}", file.display()))?;
    let file = std::fs::canonicalize(&file).unwrap_or(file);
    Ok((file, tris))
}

/// The still camera of the error sweep: the eye at the origin looking down −z.
fn still_camera(lookup: Lookup) -> Result<CameraDesc> {
    let key = Key::look_at(0.0, DVec3::ZERO, -DVec3::Z, DVec3::Y, 40.0);
    let path = CameraPath::new(Scheme::TrsSlerp, vec![key])?;
    Ok(CameraDesc::new(
        path,
        Shutter::UNIT,
        TableSize::Auto,
        lookup,
    ))
}

/// The three object paths as (name, keys): the bunny (≈ 10 units) at 0.1, 6 units in
/// front of the camera.
fn object_keys() -> Vec<(&'static str, Vec<TransformKey>)> {
    let at = |time: f64, scale: f64, degrees: f64, x: f64| TransformKey {
        time,
        world_from_object: DMat4::from_scale_rotation_translation(
            DVec3::splat(scale),
            DQuat::from_rotation_y(degrees.to_radians()),
            DVec3::new(x, -0.5, -6.0),
        ),
    };
    vec![
        (
            "translate",
            vec![at(0.0, 0.1, 0.0, -0.5), at(1.0, 0.1, 0.0, 0.5)],
        ),
        (
            "spin-360",
            (0..4)
                .map(|i| at(f64::from(i) / 3.0, 0.1, 120.0 * f64::from(i), 0.0))
                .collect(),
        ),
        (
            "scale",
            vec![at(0.0, 0.05, 0.0, 0.0), at(1.0, 0.15, 0.0, 0.0)],
        ),
    ]
}

/// The largest distance over the box's corners between `table`'s lookup and the exact
/// matrices `exact` at `times`.
fn measured(
    table: &CameraTable,
    path: &CameraPath,
    lookup: Lookup,
    corners: &[DVec3; 8],
    times: &[f64],
    exact: &[DMat4],
) -> f64 {
    times
        .iter()
        .zip(exact)
        .map(|(&t, m)| {
            let l = table.lookup(path, lookup, t).world_from_camera;
            corners
                .iter()
                .map(|c| (l.transform_point3(*c) - m.transform_point3(*c)).length())
                .fold(0.0, f64::max)
        })
        .fold(0.0, f64::max)
}

/// Part 1: the error sweep.
///
/// # Errors
/// When the bunny does not load.
pub fn errors(assets: &Path, cfg: &ObjectsConfig) -> Result<Vec<ObjectErrorRow>> {
    let (_, tris) = bunny(assets)?;
    let object = Aabb::of_points(tris.iter().flatten().copied());
    let corners = object.corners();
    let (width, height) = (640, 480);
    let times: Vec<f64> = (0..cfg.times)
        .map(|j| j as f64 / (cfg.times - 1) as f64)
        .collect();
    let mut rows = Vec::new();
    for (name, keys) in object_keys() {
        for scheme in Scheme::ALL {
            let Ok(motion) = TransformPath::new(scheme, &keys) else {
                continue; // the scheme refuses the path (e.g. alexa on a half turn)
            };
            let path = motion.as_camera_path();
            let exact: Vec<DMat4> = times.iter().map(|&t| motion.world_from_object(t)).collect();
            for lookup in [Lookup::Nearest, Lookup::Linear] {
                let cam = still_camera(lookup)?;
                let budget = cam.object_budget(&motion, &object, width, height);
                let mut row = |n: usize, auto: bool, table: &CameraTable, bound_px: f64| {
                    let m = measured(table, path, lookup, &corners, &times, &exact);
                    rows.push(ObjectErrorRow {
                        path: name,
                        scheme,
                        lookup,
                        n,
                        auto,
                        bound_px,
                        measured_px: budget.pixels(m),
                    });
                };
                for &n in &cfg.table_sizes {
                    let table = CameraTable::uniform(path, 0.0, 1.0, n);
                    let bound = budget.pixels(table.object_error_bound(path, lookup, &object));
                    row(n, false, &table, bound);
                }
                if let FrameTable::Table {
                    table, bound_px, ..
                } = cam.object_table(&motion, &object, width, height)?
                {
                    row(table.len(), true, &table, bound_px.unwrap_or(f64::NAN));
                }
            }
        }
    }
    Ok(rows)
}

/// A `[[mesh]]` of the bunny: `scale`, at `at` (its base on y = at.y), moving by `by`
/// over the shutter when `by` is given, spinning 360° in four keys when `spin`.
fn bunny_mesh(file: &Path, scale: f64, at: DVec3, by: Option<DVec3>, spin: bool) -> String {
    let v = |p: DVec3| format!("[{:?}, {:?}, {:?}]", p.x, p.y, p.z);
    let head = format!(
        "[[mesh]]\npath = {:?}\nalbedo = [0.8, 0.8, 0.8]\n",
        file.display().to_string()
    );
    let key = |time: f64, degrees: f64, p: DVec3| {
        format!(
            "[[mesh.keys]]\ntime = {time:?}\nscale = {s}\nrotate = {{ axis = [0.0, 1.0, 0.0], degrees = {degrees:?} }}\ntranslate = {t}\n",
            s = v(DVec3::splat(scale)),
            t = v(p)
        )
    };
    if spin {
        let keys: String = (0..4)
            .map(|i| key(f64::from(i) / 3.0, 120.0 * f64::from(i), at))
            .collect();
        return head + &keys;
    }
    match by {
        Some(d) => head + &key(0.0, 0.0, at) + &key(1.0, 0.0, at + d),
        None => {
            head + &format!(
                "scale = {}\ntranslate = {}\n",
                v(DVec3::splat(scale)),
                v(at)
            )
        }
    }
}

/// A scene of `meshes` under a still camera at (0, 0, 8) looking at the origin, shutter
/// [0, 1], linear auto tables.
fn scene_of(meshes: &str, frame: &ImageSettings) -> Result<(SceneDesc, Scene, FrameCamera)> {
    let text = format!(
        "[image]\nwidth = {}\nheight = {}\nspp = {}\nseed = {}\n[camera]\nshutter = [0.0, 1.0]\n[[camera.keys]]\ntime = 0.0\neye = [0.0, 0.0, 8.0]\nlook = [0.0, 0.0, 0.0]\nup = [0.0, 1.0, 0.0]\nfov = 40.0\n[sky]\nradiance = [0.3, 0.4, 0.5]\n{meshes}",
        frame.width, frame.height, frame.spp, frame.seed
    );
    let desc = parse_scene(&text, Path::new("objects-bench.toml"))?;
    let scene = Scene::load(&desc)?;
    let camera = FrameCamera::new(&desc.camera, frame.width, frame.height)?;
    Ok((desc, scene, camera))
}

/// `k` bunnies on a grid over [−2.4, 2.4] × [−1.8, 1.8], each moving by a tenth of its
/// cell in its own direction when `moving`, else at its opening position.
fn grid(file: &Path, k: usize, moving: bool) -> String {
    let cols = (k as f64).sqrt().ceil() as usize;
    let rows = k.div_ceil(cols);
    let cell = (4.8 / cols as f64).min(3.6 / rows as f64);
    let scale = 0.8 * cell / 10.0; // the bunny is ≈ 10 units wide and tall
    (0..k)
        .map(|i| {
            let (c, r) = ((i % cols) as f64, (i / cols) as f64);
            let at = DVec3::new(
                (c + 0.5 - cols as f64 / 2.0) * cell,
                (r + 0.5 - rows as f64 / 2.0) * cell - 0.45 * cell,
                0.0,
            );
            let a = 2.4 * i as f64; // a direction of its own
            let by = DVec3::new(a.cos(), a.sin(), 0.0) * 0.1 * cell;
            bunny_mesh(file, scale, at, moving.then_some(by), false)
        })
        .collect()
}

/// The volume of the box that the tracer tests for mesh 0 (the union of its object box
/// at every entry of its table, as `Instance::new` builds it) against its box at the
/// opening.
fn box_ratio(desc: &SceneDesc, object: &Aabb) -> Result<f64> {
    let m = &desc.meshes[0];
    let volume = |b: &Aabb| {
        let d = b.max - b.min;
        d.x * d.y * d.z
    };
    let still = volume(&object.transformed(&m.world_from_object));
    let Some(motion) = &m.motion else {
        return Ok(1.0);
    };
    let (w, h) = (desc.image.width, desc.image.height);
    let FrameTable::Table { table, .. } = desc.camera.object_table(motion, object, w, h)? else {
        anyhow::bail!("an exact object table");
    };
    let entries: Vec<DMat4> = table
        .entries()
        .iter()
        .map(|e| e.world_from_camera)
        .collect();
    Ok(volume(&MotionBounds::from_table(&entries, object)) / still)
}

/// Time every scene in interleaved rounds (GPU, then CPU, scene after scene), best of each.
fn time_all(
    g: &GpuBench,
    scenes: &[(Scene, FrameCamera)],
    frame: &ImageSettings,
    rounds: usize,
) -> Result<Vec<(Duration, Duration)>> {
    let mut best = vec![(Duration::MAX, Duration::MAX); scenes.len()];
    for _ in 0..rounds {
        for (b, (scene, cam)) in best.iter_mut().zip(scenes) {
            let (gt, ct) = interleaved(
                1,
                || best_gpu_frame(g, scene, cam, frame, RenderMode::Primary, 1),
                || cpu_frame(scene, cam, frame, RenderMode::Primary),
            )?;
            *b = (b.0.min(gt), b.1.min(ct));
        }
    }
    Ok(best)
}

/// Parts 2 and 3: the cost of instancing and of motion bounds.
///
/// # Errors
/// When the bunny does not load, a scene cannot be built or a render fails.
pub fn cost(g: &GpuBench, assets: &Path, cfg: &ObjectsConfig) -> Result<Vec<ObjectCostRow>> {
    let (file, tris) = bunny(assets)?;
    let object = Aabb::of_points(tris.iter().flatten().copied());
    let mut cases: Vec<(&'static str, String, usize, bool, SceneDesc)> = Vec::new();
    let mut scenes = Vec::new();
    let mut add = |table, case: &str, copies, moving, meshes: String| -> Result<()> {
        let (desc, scene, cam) = scene_of(&meshes, &cfg.frame)?;
        cases.push((table, case.to_string(), copies, moving, desc));
        scenes.push((scene, cam));
        Ok(())
    };
    for &k in &cfg.instances {
        add("instancing", "static", k, false, grid(&file, k, false))?;
        add("instancing", "moving", k, true, grid(&file, k, true))?;
    }
    let big =
        |by: Option<DVec3>, spin| bunny_mesh(&file, 0.35, DVec3::new(0.0, -1.7, 0.0), by, spin);
    add("motion bounds", "static", 1, false, big(None, false))?;
    let rest = Some(DVec3::X * 1e-6);
    add("motion bounds", "at rest", 1, true, big(rest, false))?;
    add(
        "motion bounds",
        "translate",
        1,
        true,
        big(Some(DVec3::X * 0.5), false),
    )?;
    add("motion bounds", "spin-360", 1, true, big(None, true))?;
    let times = time_all(g, &scenes, &cfg.frame, cfg.rounds)?;
    let rays = u64::from(cfg.frame.width) * u64::from(cfg.frame.height) * u64::from(cfg.frame.spp);
    let mut rows = Vec::new();
    for (((table, case, copies, moving, desc), (scene, _)), (gt, ct)) in
        cases.into_iter().zip(&scenes).zip(times)
    {
        let box_volume_ratio = if table == "motion bounds" {
            Some(box_ratio(&desc, &object)?)
        } else {
            None
        };
        rows.push(ObjectCostRow {
            table,
            box_volume_ratio,
            case,
            copies,
            instances: if moving { scene.instance_count() } else { 0 },
            triangles: copies * tris.len(),
            gpu_mrays: rate(rays, gt),
            cpu_mrays: rate(rays, ct),
        });
    }
    Ok(rows)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A unit translation in x under nearest lookup of 2 entries is off by half a unit at
    /// mid-shutter (the closed form), every corner alike; linear lookup reproduces it.
    #[test]
    fn measured_error_of_a_translation_is_the_closed_form() {
        let key = |time: f64, x: f64| TransformKey {
            time,
            world_from_object: DMat4::from_translation(DVec3::new(x, 0.0, -6.0)),
        };
        let motion = TransformPath::new(Scheme::TrsSlerp, &[key(0.0, 0.0), key(1.0, 1.0)]).unwrap();
        let path = motion.as_camera_path();
        let corners = Aabb {
            min: DVec3::splat(-1.0),
            max: DVec3::ONE,
        }
        .corners();
        let times: Vec<f64> = (0..101).map(|j| f64::from(j) / 100.0).collect();
        let exact: Vec<DMat4> = times.iter().map(|&t| motion.world_from_object(t)).collect();
        let table = CameraTable::uniform(path, 0.0, 1.0, 2);
        let near = measured(&table, path, Lookup::Nearest, &corners, &times, &exact);
        assert!((near - 0.5).abs() < 1e-12, "{near}");
        let lin = measured(&table, path, Lookup::Linear, &corners, &times, &exact);
        assert!(lin < 1e-12, "{lin}");
    }

    /// The instancing scenes hold k bunnies, all moving or none, inside the camera's
    /// frame at the grid's depth (half-height 8·tan 20° ≈ 2.9).
    #[test]
    fn grids_hold_k_bunnies_in_the_frame() {
        let file = Path::new("/nowhere/bunny.obj");
        for k in [1, 10, 100] {
            for moving in [false, true] {
                let text = format!(
                    "[camera]\n[[camera.keys]]\ntime = 0.0\neye = [0.0, 0.0, 8.0]\nlook = [0.0, 0.0, 0.0]\nup = [0.0, 1.0, 0.0]\nfov = 40.0\n{}",
                    grid(file, k, moving)
                );
                let desc = parse_scene(&text, Path::new("g.toml")).unwrap();
                assert_eq!(desc.meshes.len(), k);
                assert!(desc.meshes.iter().all(|m| m.motion.is_some() == moving));
                for m in &desc.meshes {
                    let p = m.world_from_object.w_axis.truncate();
                    assert!(p.x.abs() < 2.4 && p.y.abs() < 1.8 && p.z == 0.0, "{p}");
                }
            }
        }
    }
}
