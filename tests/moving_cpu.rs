//! Moving meshes on the CPU reference (issue 10): every primary ray's hit against a
//! brute-force oracle that places each mesh at the ray's exact f64 time and intersects
//! every triangle; a tracking shot renders its object sharp.

mod moving_common;

use moving_common::{
    boundary_pixel, card_grid, check_ray_list, keyed_jump, oracle, oracle_with, ray_list, rig_shot,
    scene, tracking_shot, TwoWindows, JUMPING_TEAPOT, STILL, THREE_MOVERS,
};
use shutter_core::Lookup;
use shutter_render::trace_rays_cpu;
use shutter_render::{render_cpu, render_cpu_pixel, FrameCamera, Image, RenderJob, Scene};

/// Every primary ray of sample 0 against a brute-force oracle at its exact time: the
/// same input triangle for ≥ 99.9% of the pixels (and far fewer against the meshes held
/// at the shutter's opening, so the time matters).
#[test]
fn primary_hits_match_a_brute_force_oracle_at_each_rays_time() {
    let desc = scene(THREE_MOVERS);
    let s = &desc.image;
    let scene = Scene::load(&desc).unwrap();
    assert_eq!(scene.instance_count(), 3);
    assert_eq!(scene.blas_count(), 1, "one file, one object-space BVH");
    let camera = FrameCamera::new(&desc.camera, s.width, s.height).unwrap();
    let job = RenderJob::new(&scene, &camera, s).unwrap();
    let image = render_cpu(&job, &mut |_, _| {});
    oracle(&desc, &scene, &camera, &image, 3 * 992).check("CPU");
}

/// Forty moving cards over a static floor, through a top level with inner nodes six deep
/// (the static tree its first leaf): the same input triangle as the brute-force oracle for
/// ≥ 99.9% of the pixels.
#[test]
fn hits_through_a_deep_top_level_match_the_oracle() {
    let desc = scene(&card_grid());
    let s = &desc.image;
    let scene = Scene::load(&desc).unwrap();
    assert_eq!(scene.instance_count(), 40);
    let camera = FrameCamera::new(&desc.camera, s.width, s.height).unwrap();
    let job = RenderJob::new(&scene, &camera, s).unwrap();
    let image = render_cpu(&job, &mut |_, _| {});
    oracle(&desc, &scene, &camera, &image, 80).check("CPU");
}

/// The ray list carries no time: `trace_rays_cpu` places every moving mesh at the
/// shutter's opening (checked against the brute-force oracle, `check_ray_list`).
#[test]
fn the_ray_list_places_moving_meshes_at_the_opening() {
    let desc = scene(THREE_MOVERS);
    let scene = Scene::load(&desc).unwrap();
    check_ray_list(
        &desc,
        &scene,
        &trace_rays_cpu(&scene, &ray_list(&scene)),
        "CPU",
    );
}

/// The camera and a teapot truck by the same 2 units: the teapot renders as in a
/// still frame at mid-shutter (within the noise of the time samples), while a still
/// teapot under the same camera blurs.
#[test]
fn a_tracking_shot_keeps_its_object_sharp() {
    let render = |text: &str| -> Image {
        let desc = scene(text);
        let scene = Scene::load(&desc).unwrap();
        let camera = FrameCamera::new(&desc.camera, desc.image.width, desc.image.height).unwrap();
        let job = RenderJob::new(&scene, &camera, &desc.image).unwrap();
        render_cpu(&job, &mut |_, _| {})
    };
    let reference = render(STILL);
    let tracked = render(&tracking_shot(true));
    let blurred = render(&tracking_shot(false));
    let tracked_error = shutter_render::rmse(&tracked, &reference);
    let blurred_error = shutter_render::rmse(&blurred, &reference);
    eprintln!("rmse against the still frame: tracked {tracked_error}, not tracked {blurred_error}");
    assert!(tracked_error < 1e-3, "{tracked_error}");
    assert!(
        blurred_error > 20.0 * tracked_error.max(1e-4),
        "{blurred_error}"
    );
}

/// Objects are looked up in tables only: a moving mesh under `lookup = "exact"` is a
/// mesh error naming its file and the lookups that work.
#[test]
fn a_moving_mesh_under_exact_lookup_is_refused() {
    let text = THREE_MOVERS.replace(
        "shutter = [0.0, 1.0]",
        "shutter = [0.0, 1.0]\nlookup = \"exact\"",
    );
    let e = Scene::load(&scene(&text)).unwrap_err();
    let m = e.to_string();
    assert!(matches!(e, shutter_render::RenderError::Mesh { .. }), "{m}");
    assert!(
        m.contains("teapot.obj") && m.contains("exact") && m.contains("linear"),
        "{m}"
    );
}

/// A teapot whose path jumps once (two windows of the shutter, each its own instance
/// over one shared tree, with its own table and box): every primary ray's hit equals the
/// brute-force oracle's with the teapot where its window puts it at the ray's time, and
/// the ray exactly at the jump sees the later window, while with the jump one f32 step
/// later the same ray still sees the earlier one.
#[test]
fn a_path_with_a_jump_matches_the_oracle_in_each_window() {
    let desc = scene(JUMPING_TEAPOT);
    let s = &desc.image;
    let (pixel, u) = boundary_pixel(&desc);
    let windows = TwoWindows::new(f64::from(u));
    let scene = windows.load(&desc, Lookup::Linear, 65);
    assert_eq!((scene.instance_count(), scene.blas_count()), (2, 1));
    let camera = FrameCamera::new(&desc.camera, s.width, s.height).unwrap();
    let job = RenderJob::new(&scene, &camera, s).unwrap();
    let image = render_cpu(&job, &mut |_, _| {});
    oracle_with(&desc, &scene, &camera, &image, 992, &|m, t| {
        windows.place(m, t)
    })
    .check("CPU");
    assert!(
        image.primitive[pixel as usize] < 992,
        "the ray at the jump (u = {u}) sees {}, not the teapot after it",
        image.primitive[pixel as usize]
    );
    let later = TwoWindows::new(f64::from(f32::from_bits(u.to_bits() + 1)));
    let scene = later.load(&desc, Lookup::Linear, 65);
    let job = RenderJob::new(&scene, &camera, s).unwrap();
    let (x, y) = (pixel % s.width, pixel / s.width);
    let (_, _, before) = render_cpu_pixel(&job, x, y).unwrap();
    assert!(
        before >= 992,
        "one step before the jump the ray sees the teapot ({before})"
    );
}

/// Windows must tile the shutter in time order: a gap, or none at all, is a mesh error
/// naming the file.
#[test]
fn windows_that_do_not_tile_the_shutter_are_refused() {
    let desc = scene(JUMPING_TEAPOT);
    let mut gap = TwoWindows::new(0.5).windows(Lookup::Linear, 3);
    gap[1].open = 0.6;
    for windows in [gap, Vec::new()] {
        let e = Scene::load_with_windows(&desc, |_, _, _| Ok(windows.clone())).unwrap_err();
        let m = e.to_string();
        assert!(matches!(e, shutter_render::RenderError::Mesh { .. }), "{m}");
        assert!(
            m.contains("teapot.obj") && m.contains("tile the shutter [0, 1]"),
            "{m}"
        );
    }
}

/// A jump keyed in the scene file (two keys at one time) through the scene's own tables
/// (`CameraDesc::object_tables`: one window each side, `auto` sized): two instances over
/// one tree, and the CPU reference's sample-0 hits equal the brute-force oracle's with
/// the teapot placed by its exact f64 path at each ray's time.
#[test]
fn a_keyed_jump_renders_each_window_against_the_oracle() {
    let desc = scene(&keyed_jump());
    let s = &desc.image;
    let scene = Scene::load(&desc).unwrap();
    assert_eq!((scene.instance_count(), scene.blas_count()), (2, 1));
    let camera = FrameCamera::new(&desc.camera, s.width, s.height).unwrap();
    let job = RenderJob::new(&scene, &camera, s).unwrap();
    let image = render_cpu(&job, &mut |_, _| {});
    let verdict = oracle(&desc, &scene, &camera, &image, 992);
    verdict.check("CPU");
}

/// A glTF rig (an animated parent over a CUBICSPLINE child, [`rig_shot`]) on the CPU
/// reference: every sample-0 hit is the brute-force oracle's with the card placed by the
/// exact product of its levels at the ray's time.
#[test]
fn a_gltf_rig_renders_against_the_oracle() {
    let desc = rig_shot("cpu");
    let s = &desc.image;
    let scene = Scene::load(&desc).unwrap();
    let camera = FrameCamera::new(&desc.camera, s.width, s.height).unwrap();
    let job = RenderJob::new(&scene, &camera, s).unwrap();
    let image = render_cpu(&job, &mut |_, _| {});
    oracle(&desc, &scene, &camera, &image, 32).check("CPU");
}
