//! Moving meshes on the GPU (lavapipe), issue 10: every primary ray's hit against the
//! brute-force f64 oracle at the ray's time, the GPU image against the CPU reference
//! within the tolerances of `gpu_render.rs`, with nearest and linear object tables.

mod gpu_common;
mod moving_common;

use gpu_common::{assert_images_close, gpu, render_cpu, render_gpu, same_primitive_fraction};
use moving_common::{
    boundary_pixel, card_grid, check_ray_list, keyed_jump, oracle, oracle_with, ray_list, rig_shot,
    scene, tracking_shot, TwoWindows, JUMPING_TEAPOT, STILL, THREE_MOVERS,
};
use shutter_core::Lookup;
use shutter_render::{FrameCamera, Image, Scene};

/// The GPU image equals the CPU reference's: the same primitive at ≥ 99.9% of the
/// pixels and the colours within `gpu_render.rs`'s tolerances (written as `name` on
/// failure).
fn assert_gpu_equals_cpu(name: &str, gpu: &Image, cpu: &Image) {
    let same = same_primitive_fraction(gpu, cpu);
    eprintln!("{name}: same primitive {same:.5}");
    assert!(same >= 0.999, "{name}: {same}");
    assert_images_close(name, gpu, cpu, 2e-3, 0.01, 0.005);
}

/// The GPU's sample-0 hits equal the oracle's for ≥ 99.9% of the pixels on a scene with
/// a translating, a spinning (360° in four keys) and a scaling teapot sharing one tree.
#[test]
fn gpu_primary_hits_match_a_brute_force_oracle_at_each_rays_time() {
    let desc = scene(THREE_MOVERS);
    let s = &desc.image;
    let scene = Scene::load(&desc).unwrap();
    let camera = FrameCamera::new(&desc.camera, s.width, s.height).unwrap();
    let image = render_gpu(&scene, &camera, s);
    oracle(&desc, &scene, &camera, &image, 3 * 992).check("GPU");
}

/// Forty moving cards over a static floor (a top level with inner nodes six deep, the
/// static tree its first leaf): the GPU's sample-0 hits equal the brute-force oracle's
/// for ≥ 99.9% of the pixels.
#[test]
fn gpu_hits_through_a_deep_top_level_match_the_oracle() {
    let desc = scene(&card_grid());
    let s = &desc.image;
    let scene = Scene::load(&desc).unwrap();
    assert_eq!(scene.instance_count(), 40);
    let camera = FrameCamera::new(&desc.camera, s.width, s.height).unwrap();
    let image = render_gpu(&scene, &camera, s);
    oracle(&desc, &scene, &camera, &image, 80).check("GPU");
}

/// A teapot whose path jumps once (two windows, two instances over one tree): the GPU's
/// sample-0 hits equal the brute-force oracle's with the teapot where its window puts it
/// at each ray's time, and the ray exactly at the jump sees the later window.
#[test]
fn gpu_path_with_a_jump_matches_the_oracle_in_each_window() {
    let desc = scene(JUMPING_TEAPOT);
    let s = &desc.image;
    let (pixel, u) = boundary_pixel(&desc);
    let windows = TwoWindows::new(f64::from(u));
    let scene = windows.load(&desc, Lookup::Linear, 65);
    let camera = FrameCamera::new(&desc.camera, s.width, s.height).unwrap();
    let image = render_gpu(&scene, &camera, s);
    oracle_with(&desc, &scene, &camera, &image, 992, &|m, t| {
        windows.place(m, t)
    })
    .check("GPU");
    assert!(
        image.primitive[pixel as usize] < 992,
        "the ray at the jump (u = {u}) sees {}, not the teapot after it",
        image.primitive[pixel as usize]
    );
}

/// Across a jump (shaded: sun shadows and normals at each ray's time, in its window) the
/// GPU render equals the CPU reference, for both table lookups.
#[test]
fn gpu_equals_cpu_across_a_jump() {
    let desc = scene(&JUMPING_TEAPOT.replace("spp = 1", "spp = 4"));
    let s = &desc.image;
    let windows = TwoWindows::new(0.5);
    let camera = FrameCamera::new(&desc.camera, s.width, s.height).unwrap();
    for lookup in [Lookup::Nearest, Lookup::Linear] {
        let scene = windows.load(&desc, lookup, 5);
        let gpu = render_gpu(&scene, &camera, s);
        let cpu = render_cpu(&scene, &camera, s);
        assert_gpu_equals_cpu(&format!("gpu-vs-cpu-jump-{lookup:?}"), &gpu, &cpu);
    }
}

/// The GPU's ray list, like `trace_rays_cpu`, places moving meshes at the shutter's
/// opening (a `TraceRay` carries no time), against the brute-force oracle.
#[test]
fn gpu_ray_list_places_moving_meshes_at_the_opening() {
    let desc = scene(THREE_MOVERS);
    let scene = Scene::load(&desc).unwrap();
    let (g, r) = gpu();
    let prepared = r.prepare(&g.device, &g.queue, &scene).unwrap();
    let hits = r
        .trace_rays(&g.device, &g.queue, &prepared, &ray_list(&scene))
        .unwrap();
    check_ray_list(&desc, &scene, &hits, "GPU");
}

/// The GPU render of moving meshes (shaded: sun shadows at the ray's time, normals of
/// the moving triangles) equals the CPU reference, for both table lookups.
#[test]
fn gpu_equals_cpu_for_moving_meshes() {
    for lookup in ["nearest", "linear"] {
        let text = THREE_MOVERS.replace("spp = 1", "spp = 4").replace(
            "shutter = [0.0, 1.0]",
            &format!("shutter = [0.0, 1.0]\nlookup = \"{lookup}\"\ntable = 5"),
        );
        let desc = scene(&text);
        let s = &desc.image;
        let scene = Scene::load(&desc).unwrap();
        let camera = FrameCamera::new(&desc.camera, s.width, s.height).unwrap();
        let gpu = render_gpu(&scene, &camera, s);
        let cpu = render_cpu(&scene, &camera, s);
        assert_gpu_equals_cpu(&format!("gpu-vs-cpu-moving-{lookup}"), &gpu, &cpu);
    }
}

/// A small emitter (0.1 wide, 1 tall, facing the camera) moving in a straight line from
/// x = −2 to x = 2 under a still camera: its streak starts and ends where the closed-form
/// projection of its edges at the shutter's ends puts them, within a pixel, and stays in
/// the emitter's rows (horizontal).
#[test]
fn a_moving_emitter_streaks_as_the_closed_form_says() {
    let (w, h, fov_deg, d) = (128u32, 64u32, 40.0f64, 10.0f64);
    let text = format!(
        r#"
[image]
width = {w}
height = {h}
spp = 256
[camera]
shutter = [0.0, 1.0]
[[camera.keys]]
time = 0.0
eye = [0.0, 0.0, {d}]
look = [0.0, 0.0, 0.0]
up = [0.0, 1.0, 0.0]
fov = {fov_deg}
[[mesh]]
path = "MESHES/floor.obj"
albedo = [0.0, 0.0, 0.0]
emission = [4.0, 4.0, 4.0]
[[mesh.keys]]
time = 0.0
scale = [0.05, 1.0, 0.5]
rotate = {{ axis = [1.0, 0.0, 0.0], degrees = 90.0 }}
translate = [-2.0, 0.0, 0.0]
[[mesh.keys]]
time = 1.0
scale = [0.05, 1.0, 0.5]
rotate = {{ axis = [1.0, 0.0, 0.0], degrees = 90.0 }}
translate = [2.0, 0.0, 0.0]
"#
    );
    let desc = scene(&text);
    let scene = Scene::load(&desc).unwrap();
    let camera = FrameCamera::new(&desc.camera, w, h).unwrap();
    let image = render_gpu(&scene, &camera, &desc.image);
    // Raster x of a world x at depth d: (X/(d·tan(fov/2)·aspect) + 1)·W/2.
    let tan_half = (fov_deg.to_radians() / 2.0).tan();
    let aspect = f64::from(w) / f64::from(h);
    let raster_x = |x: f64| (x / (d * tan_half * aspect) + 1.0) * f64::from(w) / 2.0;
    let raster_y = |y: f64| (1.0 - y / (d * tan_half)) * f64::from(h) / 2.0;
    let lit = |x: u32, y: u32| image.rgb[(y * w + x) as usize][0] > 0.0;
    let row = raster_y(0.0).floor() as u32;
    let columns: Vec<u32> = (0..w).filter(|&x| lit(x, row)).collect();
    let rows: Vec<u32> = (0..h).filter(|&y| (0..w).any(|x| lit(x, y))).collect();
    let (left, right) = (columns[0], *columns.last().unwrap());
    let (expect_left, expect_right) = (raster_x(-2.05).floor(), raster_x(2.05).floor());
    let (top, bottom) = (rows[0], *rows.last().unwrap());
    let (expect_top, expect_bottom) = (raster_y(0.5).floor(), raster_y(-0.5).floor());
    eprintln!(
        "streak columns {left}..={right} (closed form {expect_left}..={expect_right}), rows {top}..={bottom} (closed form {expect_top}..={expect_bottom})"
    );
    assert_eq!(
        columns.len() as u32,
        right - left + 1,
        "the streak has gaps"
    );
    for (got, want) in [
        (left, expect_left),
        (right, expect_right),
        (top, expect_top),
        (bottom, expect_bottom),
    ] {
        assert!((f64::from(got) - want).abs() <= 1.0, "{got} vs {want}");
    }
    // Away from its ends, every point of the streak sees the emitter for q/L of the
    // shutter (q = 0.1 its width, L = 4 its travel): brightness emission·q/L.
    let mid: Vec<f32> = (left + 4..right - 4)
        .map(|x| image.rgb[(row * w + x) as usize][0])
        .collect();
    let mean = mid.iter().sum::<f32>() / mid.len() as f32;
    let expected = 4.0 * 0.1 / 4.0;
    eprintln!("mean along the streak {mean}, closed form {expected}");
    assert!(
        (f64::from(mean) - expected).abs() < 0.25 * expected,
        "{mean} vs {expected}"
    );
}

/// A moving mesh far outside the static tree's bounds, and the same scene 1e5 from the
/// origin: both render; the far copy hits the same triangles as the near one for ≥ 99.9%
/// of the primary rays, with no sky pixels through cracks.
#[test]
fn far_moving_meshes_render_without_cracks() {
    let render_at = |offset: f64| {
        let text = format!(
            r#"
[image]
width = 96
height = 64
spp = 4
[camera]
shutter = [0.0, 1.0]
[[camera.keys]]
time = 0.0
eye = [{e0}, 2.0, 12.0]
look = [{l0}, 0.0, 0.0]
up = [0.0, 1.0, 0.0]
fov = 40.0
[[camera.keys]]
time = 1.0
eye = [{e1}, 2.0, 12.0]
look = [{l1}, 0.0, 0.0]
up = [0.0, 1.0, 0.0]
fov = 40.0
[[mesh]]
path = "MESHES/floor.obj"
scale = [1.0, 1.0, 1.0]
translate = [{f}, -1.0, 0.0]
[[mesh]]
path = "MESHES/floor.obj"
scale = [60.0, 1.0, 8.0]
translate = [{g}, -1.2, 0.0]
[[mesh]]
path = "MESHES/teapot.obj"
[[mesh.keys]]
time = 0.0
scale = [0.1, 0.1, 0.1]
translate = [{a}, 0.0, 0.0]
[[mesh.keys]]
time = 1.0
scale = [0.1, 0.1, 0.1]
rotate = {{ axis = [0.0, 1.0, 0.0], degrees = 60.0 }}
translate = [{b}, 0.0, 0.0]
[sun]
direction = [0.3, 1.0, 0.5]
irradiance = [2.0, 2.0, 2.0]
[sky]
radiance = [0.2, 0.3, 0.4]
"#,
            e0 = offset + 38.0,
            e1 = offset + 42.0,
            l0 = offset + 38.0,
            l1 = offset + 42.0,
            f = offset,
            g = offset + 40.0,
            a = offset + 39.0,
            b = offset + 41.0,
        );
        let desc = scene(&text);
        let scene = Scene::load(&desc).unwrap();
        let camera = FrameCamera::new(&desc.camera, 96, 64).unwrap();
        (
            render_gpu(&scene, &camera, &desc.image),
            render_cpu(&scene, &camera, &desc.image),
        )
    };
    let (near, near_cpu) = render_at(0.0);
    let (far, far_cpu) = render_at(1e5);
    let on_teapot = near
        .primitive
        .iter()
        .filter(|&&p| (4..4 + 992).contains(&p))
        .count();
    eprintln!("{on_teapot} pixels on the moving teapot, 40 units from the static floor");
    assert!(on_teapot > 100, "{on_teapot}");
    assert_eq!(same_primitive_fraction(&near, &near_cpu), 1.0);
    let same = same_primitive_fraction(&near, &far);
    eprintln!("1e5 from the origin: {same:.5} of the primary rays hit the same triangle");
    assert!(same >= 0.999, "{same}");
    let sky = |i: &shutter_render::Image| i.primitive.iter().filter(|&&p| p == u32::MAX).count();
    assert_eq!(
        sky(&near),
        sky(&far),
        "sky pixels near the origin and far from it"
    );
    assert_images_close("far-moving", &far, &near, 5e-3, 0.02, 0.005);
    assert_images_close("far-moving-cpu", &far_cpu, &far, 2e-3, 0.01, 0.005);
}

/// The tracking shot on the GPU: the teapot that moves with the camera renders as the
/// still frame (within noise), the one that stays behind blurs.
#[test]
fn gpu_tracking_shot_keeps_its_object_sharp() {
    let render = |text: &str| {
        let desc = scene(text);
        let scene = Scene::load(&desc).unwrap();
        let camera = FrameCamera::new(&desc.camera, desc.image.width, desc.image.height).unwrap();
        render_gpu(&scene, &camera, &desc.image)
    };
    let reference = render(STILL);
    let tracked = shutter_render::rmse(&render(&tracking_shot(true)), &reference);
    let blurred = shutter_render::rmse(&render(&tracking_shot(false)), &reference);
    eprintln!("GPU rmse against the still frame: tracked {tracked}, not tracked {blurred}");
    assert!(tracked < 1e-3, "{tracked}");
    assert!(blurred > 20.0 * tracked.max(1e-4), "{blurred}");
}

/// [`moving_cpu`'s keyed jump](keyed_jump) on the GPU: the scene file's two keys at one
/// time make two windows with the scene's own tables, and every sample-0 hit is the
/// brute-force oracle's at the ray's time.
#[test]
fn gpu_keyed_jump_renders_each_window_against_the_oracle() {
    let desc = scene(&keyed_jump());
    let s = &desc.image;
    let scene = Scene::load(&desc).unwrap();
    assert_eq!(scene.instance_count(), 2);
    let camera = FrameCamera::new(&desc.camera, s.width, s.height).unwrap();
    let image = render_gpu(&scene, &camera, s);
    oracle(&desc, &scene, &camera, &image, 992).check("GPU");
}

/// [`rig_shot`] on the GPU: an animated parent over a CUBICSPLINE child, every sample-0
/// hit the brute-force oracle's at the ray's time.
#[test]
fn gpu_gltf_rig_renders_against_the_oracle() {
    let desc = rig_shot("gpu");
    let s = &desc.image;
    let scene = Scene::load(&desc).unwrap();
    let camera = FrameCamera::new(&desc.camera, s.width, s.height).unwrap();
    let image = render_gpu(&scene, &camera, s);
    oracle(&desc, &scene, &camera, &image, 32).check("GPU");
}
