//! Moving meshes on the CPU reference (issue 10): every primary ray's hit against a
//! brute-force oracle that places each mesh at the ray's exact f64 time and intersects
//! every triangle; a tracking shot renders its object sharp.

mod moving_common;

use moving_common::{
    card_grid, check_ray_list, oracle, ray_list, scene, tracking_shot, STILL, THREE_MOVERS,
};
use shutter_render::trace_rays_cpu;
use shutter_render::{render_cpu, FrameCamera, Image, RenderJob, Scene};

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
