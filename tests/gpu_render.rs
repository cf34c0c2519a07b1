//! The GPU renderer on lavapipe against the CPU reference, and its edge cases.
//! These tests need a GPU adapter and fail (never skip) without one.

mod gpu_common;

use glam::{DMat4, DVec3};
use gpu_common::*;
use shutter_core::scene::TableSize;
use shutter_core::{Lookup, Scheme};
use shutter_render::layout::{TraceRay, LIGHT_HIT_BIT, MISS};
use shutter_render::{
    FrameCamera, GpuRenderer, Image, ImageSettings, KernelOptions, Lighting, Material, Profile,
    Scene,
};

/// GPU and CPU agree on the primitive of ≥ 99.9% of primary rays, and per pixel
/// (|Δ| ≤ 2e-3 + 1% for all but 0.5% of the pixels, set on lavapipe: the rest are
/// pixels whose sample rays graze an edge and hit a different triangle).
#[test]
fn gpu_matches_cpu_reference() {
    let teapot = load_mesh("teapot.obj", DMat4::from_scale(DVec3::splat(0.12)));
    for (lookup, name) in [(Lookup::Linear, "linear"), (Lookup::Exact, "exact")] {
        let desc = camera_desc(Scheme::TrsSlerp, shift_keys(), lookup, TableSize::Fixed(32));
        let (w, h) = (96, 64);
        let camera = FrameCamera::new(&desc, w, h).unwrap();
        let scene = lit_scene(&teapot, camera.origin());
        let s = settings(w, h, 4);
        let gpu = render_gpu(&scene, &camera, &s);
        let cpu = render_cpu(&scene, &camera, &s);
        let same = same_primitive_fraction(&gpu, &cpu);
        eprintln!(
            "{name}: {:.3}% of primary rays hit the same primitive",
            same * 100.0
        );
        if same < 0.999 {
            write_artefacts(&format!("gpu-vs-cpu-{name}"), &gpu, &cpu);
            panic!(
                "{name}: only {:.4}% of primary rays hit the same primitive",
                same * 100.0
            );
        }
        assert_images_close(&format!("gpu-vs-cpu-{name}"), &gpu, &cpu, 2e-3, 0.01, 0.005);
        let hits = gpu.primitive.iter().filter(|&&p| p != MISS).count();
        assert!(
            hits > (w * h) as usize / 2,
            "{name}: the scene should fill the frame, {hits} hits"
        );
    }
}

/// The same scene, settings and seed give the same image, bit for bit.
#[test]
fn renders_are_deterministic() {
    let desc = camera_desc(
        Scheme::MatrixLerp,
        roll_keys(),
        Lookup::Linear,
        TableSize::Fixed(16),
    );
    let camera = FrameCamera::new(&desc, 48, 32).unwrap();
    let scene = lit_scene(
        &cuboid(DVec3::splat(-0.5), DVec3::splat(0.5)),
        camera.origin(),
    );
    let s = settings(48, 32, 3);
    let a = render_gpu(&scene, &camera, &s);
    let b = render_gpu(&scene, &camera, &s);
    assert!(a.rgb == b.rgb && a.depth == b.depth && a.primitive == b.primitive);
}

/// Looping over samples inside the kernel sums the same f32 samples in the same order as
/// one dispatch a sample: the image is bit-identical whatever the pass length, and with
/// the traversal stack in private memory.
#[test]
fn passes_of_any_length_render_the_same_image() {
    let desc = camera_desc(
        Scheme::TrsSlerp,
        shift_keys(),
        Lookup::Linear,
        TableSize::Fixed(16),
    );
    let camera = FrameCamera::new(&desc, 40, 24).unwrap();
    let scene = lit_scene(
        &cuboid(DVec3::splat(-0.5), DVec3::splat(0.5)),
        camera.origin(),
    );
    let s = settings(40, 24, 5);
    let whole = render_gpu(&scene, &camera, &s);
    let (g, _) = gpu();
    for (per_dispatch, private_stack) in [(1, false), (2, false), (3, true)] {
        let r = GpuRenderer::new(&g.device)
            .unwrap()
            .with_options(KernelOptions {
                samples_per_dispatch: per_dispatch,
                private_stack,
                ..KernelOptions::default()
            });
        let img = r
            .render(
                &g.device,
                &g.queue,
                &job(&scene, &camera, &s),
                &mut |_, _| {},
            )
            .unwrap();
        assert!(
            img.rgb == whole.rgb && img.depth == whole.depth && img.primitive == whole.primitive,
            "{per_dispatch} samples a dispatch, private stack {private_stack}"
        );
    }
}

/// Issue 13: a mesh past one storage binding (3.0M triangles, 137 MiB of 48-byte
/// triangles against lavapipe's 128 MiB binding limit) renders, its triangles read from
/// two bindings (the second holds 30% of the plane, in the tree's spatial leaf order), and
/// agrees with the CPU reference on the primitive of ≥ 99.9% of primary rays.
#[test]
fn a_mesh_past_one_binding_renders() {
    let n = 1225; // n² cells, two triangles each: 3,001,250 triangles.
    let (lo, step) = (-1.5, 3.0 / f64::from(n));
    let mut tris = Vec::with_capacity(2 * (n * n) as usize);
    for j in 0..n {
        for i in 0..n {
            let p = |a: u32, b: u32| {
                DVec3::new(lo + f64::from(a) * step, lo + f64::from(b) * step, 0.0)
            };
            tris.push([p(i, j), p(i + 1, j), p(i + 1, j + 1)]);
            tris.push([p(i, j), p(i + 1, j + 1), p(i, j + 1)]);
        }
    }
    assert!(tris.len() > 1 << 21);
    let eye = DVec3::new(0.2, 0.1, 3.0);
    let keys = vec![
        key(0.0, eye, DVec3::ZERO, DVec3::Y, 40.0),
        key(1.0, eye, DVec3::ZERO, DVec3::Y, 40.0),
    ];
    let desc = camera_desc(Scheme::TrsSlerp, keys, Lookup::Nearest, TableSize::Fixed(1));
    let camera = FrameCamera::new(&desc, 48, 32).unwrap();
    let scene = Scene::from_triangles(
        &tris,
        &vec![0; tris.len()],
        &white(),
        &Lighting::default(),
        camera.origin(),
    )
    .unwrap();
    let s = settings(48, 32, 1);
    let gpu = render_gpu(&scene, &camera, &s);
    let cpu = render_cpu(&scene, &camera, &s);
    let hits = gpu.primitive.iter().filter(|&&p| p != MISS).count();
    assert!(hits > 48 * 32 / 2, "{hits} hits");
    let same = same_primitive_fraction(&gpu, &cpu);
    assert!(
        same >= 0.999,
        "{:.4}% of primary rays hit the same primitive",
        100.0 * same
    );
}

fn white() -> Vec<Material> {
    vec![Material {
        albedo: DVec3::splat(0.8),
        emission: DVec3::ZERO,
    }]
}

/// Rays along the axes (with zero and −0.0 components, where WGSL's sign(0) = 0 and
/// Rust's signum(0) = 1 part ways) hit an axis-aligned box where they should, on the
/// GPU and the CPU; rays beside it miss; any-hit queries agree.
#[test]
fn axis_aligned_rays() {
    let tris = cuboid(DVec3::splat(-1.0), DVec3::splat(1.0));
    let mats = white();
    let scene = Scene::from_triangles(
        &tris,
        &vec![0; tris.len()],
        &mats,
        &Lighting::default(),
        DVec3::ZERO,
    )
    .unwrap();
    let (g, r) = gpu();
    let prepared = r.prepare(&g.device, &g.queue, &scene).unwrap();
    let mut rays = Vec::new();
    let mut expect = Vec::new();
    for axis in 0..3 {
        for sign in [-1.0f32, 1.0] {
            for offset in [[0.0f32, 0.0], [0.3, -0.7], [-0.99, 0.99]] {
                let mut origin = [0.0f32; 3];
                let mut dir = [0.0f32, 0.0, 0.0];
                origin[axis] = -5.0 * sign;
                dir[axis] = sign;
                origin[(axis + 1) % 3] = offset[0];
                origin[(axis + 2) % 3] = offset[1];
                // The zero components as +0.0 and as −0.0.
                for negative_zero in [false, true] {
                    let mut d = dir;
                    if negative_zero {
                        d[(axis + 1) % 3] = -0.0;
                        d[(axis + 2) % 3] = -0.0;
                    }
                    for any_hit in [0, 1] {
                        rays.push(TraceRay {
                            origin,
                            tmax: f32::INFINITY,
                            direction: d,
                            any_hit,
                        });
                        expect.push(Some(4.0));
                    }
                }
                // Beside the box: a miss.
                let mut o = origin;
                o[(axis + 1) % 3] = 1.5;
                rays.push(TraceRay {
                    origin: o,
                    tmax: f32::INFINITY,
                    direction: dir,
                    any_hit: 0,
                });
                expect.push(None);
                // Pointing away: a miss.
                let back = dir.map(|c| -c);
                rays.push(TraceRay {
                    origin,
                    tmax: f32::INFINITY,
                    direction: back,
                    any_hit: 0,
                });
                expect.push(None);
                // tmax short of the box: a miss.
                rays.push(TraceRay {
                    origin,
                    tmax: 3.5,
                    direction: dir,
                    any_hit: 1,
                });
                expect.push(None);
            }
        }
    }
    let gpu_hits = r.trace_rays(&g.device, &g.queue, &prepared, &rays).unwrap();
    let cpu_hits = shutter_render::trace_rays_cpu(&scene, &rays);
    for (i, ((ray, e), (gh, ch))) in rays
        .iter()
        .zip(&expect)
        .zip(gpu_hits.iter().zip(&cpu_hits))
        .enumerate()
    {
        for (who, h) in [("GPU", gh), ("CPU", ch)] {
            match e {
                Some(t) => {
                    assert!(h.primitive != MISS, "{who} ray {i} {ray:?} missed the box");
                    if ray.any_hit == 0 {
                        assert!(
                            (h.t - t).abs() < 1e-5,
                            "{who} ray {i} {ray:?}: t = {} not {t}",
                            h.t
                        );
                    }
                }
                None => assert_eq!(
                    h.primitive, MISS,
                    "{who} ray {i} {ray:?} should miss, hit at {}",
                    h.t
                ),
            }
        }
        if ray.any_hit == 0 {
            assert_eq!(
                gh.primitive, ch.primitive,
                "ray {i} {ray:?}: GPU and CPU hit different triangles"
            );
        }
    }
}

/// A camera looking straight down −z at axis-aligned boxes: GPU and CPU renders agree.
#[test]
fn axis_aligned_camera() {
    let keys = vec![
        key(0.0, DVec3::new(0.0, 0.0, 6.0), DVec3::ZERO, DVec3::Y, 50.0),
        key(1.0, DVec3::new(0.0, 0.0, 6.0), DVec3::ZERO, DVec3::Y, 50.0),
    ];
    let desc = camera_desc(
        Scheme::MatrixLerp,
        keys,
        Lookup::Nearest,
        TableSize::Fixed(1),
    );
    let camera = FrameCamera::new(&desc, 33, 33).unwrap();
    let mut extra = cuboid(DVec3::splat(-1.0), DVec3::splat(1.0));
    extra.extend(cuboid(
        DVec3::new(1.5, -0.5, -2.0),
        DVec3::new(2.5, 0.5, 0.0),
    ));
    let scene = lit_scene(&extra, camera.origin());
    let s = settings(33, 33, 2);
    let gpu = render_gpu(&scene, &camera, &s);
    let cpu = render_cpu(&scene, &camera, &s);
    assert!(same_primitive_fraction(&gpu, &cpu) >= 0.999);
    assert_images_close("axis-aligned-camera", &gpu, &cpu, 2e-3, 0.01, 0.005);
    // The centre pixel looks at the box's front face at distance 5.
    let c = (16 * 33 + 16) as usize;
    assert!(
        (gpu.depth[c] - 5.0).abs() < 1e-3,
        "centre depth {}",
        gpu.depth[c]
    );
}

/// A zoom (fov 30° → 60°, the eye still): the table's entries differ in fov, so the
/// kernel reads each entry's (`CAMERA_FOV_VARIES`), and its render agrees with the CPU
/// reference under `nearest` and `linear`; a path of one fov reads none a ray. Against
/// the closed form: the box's front face (half-width 1 at depth 5) spans 2·f/5 pixels at
/// focal length f = (H/2)/tan(fov/2), so through the zoom it is no narrower than the 60°
/// frame's and no wider than the 30° frame's.
#[test]
fn a_zoom_reads_each_entrys_fov() {
    use shutter_render::twin::CameraTwin;
    let eye = DVec3::new(0.0, 0.0, 6.0);
    let zoom = vec![
        key(0.0, eye, DVec3::ZERO, DVec3::Y, 30.0),
        key(1.0, eye, DVec3::ZERO, DVec3::Y, 60.0),
    ];
    let extra = cuboid(DVec3::splat(-1.0), DVec3::splat(1.0));
    let s = settings(48, 48, 4);
    for lookup in [Lookup::Nearest, Lookup::Linear] {
        let desc = camera_desc(Scheme::TrsSlerp, zoom.clone(), lookup, TableSize::Fixed(9));
        let camera = FrameCamera::new(&desc, 48, 48).unwrap();
        assert!(CameraTwin::new(&camera, camera.origin()).fov_varies());
        let scene = lit_scene(&extra, camera.origin());
        let gpu = render_gpu(&scene, &camera, &s);
        let cpu = render_cpu(&scene, &camera, &s);
        assert!(same_primitive_fraction(&gpu, &cpu) >= 0.999, "{lookup:?}");
        assert_images_close(&format!("zoom-{lookup:?}"), &gpu, &cpu, 2e-3, 0.01, 0.005);
        // Sample 0's hits on the box's front face (z = 1, at distances 5 to √26 from the
        // eye; the floor and the wall lie farther) span between the two frames' widths.
        let box_width = |img: &Image| -> usize {
            let row = 24 * 48;
            (0..48)
                .filter(|&x| img.depth[row + x] < 26f32.sqrt() + 1e-3)
                .count()
        };
        assert!((gpu.depth[24 * 48 + 24] - 5.0).abs() < 1e-3);
        let half = |fov: f64| 24.0 / (fov.to_radians() * 0.5).tan() / 5.0;
        let w = box_width(&gpu) as f64;
        assert!(
            w <= 2.0 * half(30.0) + 1.0 && w >= 2.0 * half(60.0) - 1.0,
            "{lookup:?}: box {w} px wide, frames {} and {} px",
            2.0 * half(60.0),
            2.0 * half(30.0)
        );
    }
    let still = vec![
        key(0.0, eye, DVec3::ZERO, DVec3::Y, 40.0),
        key(1.0, DVec3::new(0.5, 0.0, 6.0), DVec3::ZERO, DVec3::Y, 40.0),
    ];
    let desc = camera_desc(Scheme::TrsSlerp, still, Lookup::Linear, TableSize::Fixed(9));
    let camera = FrameCamera::new(&desc, 48, 48).unwrap();
    assert!(!CameraTwin::new(&camera, camera.origin()).fov_varies());
}

/// Rays that miss everything see exactly the sky, at infinite depth.
#[test]
fn rays_that_miss_see_the_sky() {
    // The camera looks up and away from the scene.
    let keys = vec![
        key(
            0.0,
            DVec3::new(0.0, 2.0, 8.0),
            DVec3::new(0.0, 12.0, 20.0),
            DVec3::Y,
            40.0,
        ),
        key(
            1.0,
            DVec3::new(1.0, 2.0, 8.0),
            DVec3::new(1.0, 12.0, 20.0),
            DVec3::Y,
            40.0,
        ),
    ];
    let desc = camera_desc(Scheme::TrsSlerp, keys, Lookup::Linear, TableSize::Fixed(8));
    let camera = FrameCamera::new(&desc, 32, 24).unwrap();
    let scene = lit_scene(
        &cuboid(DVec3::splat(-1.0), DVec3::splat(1.0)),
        camera.origin(),
    );
    let s = settings(32, 24, 3);
    for img in [
        render_gpu(&scene, &camera, &s),
        render_cpu(&scene, &camera, &s),
    ] {
        let sky = [0.1f32, 0.2, 0.4];
        // The mean of 3 equal samples: exact up to the rounding of (3·x)·(1/3).
        assert!(
            img.rgb
                .iter()
                .all(|p| (0..3).all(|c| (p[c] - sky[c]).abs() <= 1e-7)),
            "every pixel is the sky"
        );
        assert!(img.depth.iter().all(|d| *d == f32::INFINITY));
        assert!(img.primitive.iter().all(|p| *p == MISS));
    }
}

/// A scene without triangles renders (sky, and the area light where the camera sees it).
#[test]
fn empty_scene() {
    let desc = camera_desc(
        Scheme::LookAtLerp,
        shift_keys(),
        Lookup::Exact,
        TableSize::Auto,
    );
    let camera = FrameCamera::new(&desc, 24, 16).unwrap();
    let lighting = Lighting {
        sky: DVec3::new(0.5, 0.25, 0.125),
        ..Lighting::default()
    };
    let scene = Scene::from_triangles(&[], &[], &white(), &lighting, camera.origin()).unwrap();
    assert_eq!(scene.triangle_count(), 0);
    let s = settings(24, 16, 2);
    let g = render_gpu(&scene, &camera, &s);
    let c = render_cpu(&scene, &camera, &s);
    assert!(g == c, "GPU and CPU differ on an empty scene");
    assert!(g.rgb.iter().all(|p| *p == [0.5, 0.25, 0.125]));
    assert!(g.depth.iter().all(|d| *d == f32::INFINITY));
}

/// The same scene 1e5 units from the origin (camera, lights and all) renders as it
/// does at the origin: traced relative to the camera, it has no f32 cracks.
#[test]
fn far_from_origin() {
    let offset = DVec3::new(1.0e5, -1.0e5, 1.0e5);
    let teapot = load_mesh("teapot.obj", DMat4::from_scale(DVec3::splat(0.08)));
    // `world_space`: trace in world coordinates (origin 0), the naive f32 way.
    let render_at = |o: DVec3, world_space: bool| {
        let keys = shift_keys()
            .into_iter()
            .map(|mut k| {
                if let shutter_core::Pose::LookAt(l) = &mut k.pose {
                    l.eye += o;
                    l.look += o;
                }
                k
            })
            .collect();
        let desc = camera_desc(Scheme::TrsSlerp, keys, Lookup::Linear, TableSize::Fixed(64));
        let camera = FrameCamera::new(&desc, 96, 64).unwrap();
        let moved: Vec<_> = teapot.iter().map(|t| t.map(|p| p + o)).collect();
        let mut tris = moved.clone();
        tris.extend(quad(
            DVec3::new(-6.0, -1.0, -6.0) + o,
            DVec3::new(0.0, 0.0, 12.0),
            DVec3::new(12.0, 0.0, 0.0),
        ));
        let mats = white();
        let lighting = Lighting {
            sun: Some(shutter_core::scene::Sun {
                direction: DVec3::new(0.3, 1.0, 0.5).normalize(),
                irradiance: DVec3::ONE,
            }),
            area_lights: vec![shutter_core::scene::AreaLight {
                corner: DVec3::new(-1.0, 4.0, -1.0) + o,
                edge_u: DVec3::X * 2.0,
                edge_v: DVec3::Z * 2.0,
                emission: DVec3::splat(3.0),
            }],
            sky: DVec3::new(0.1, 0.2, 0.4),
        };
        let scene = Scene::from_triangles(
            &tris,
            &vec![0; tris.len()],
            &mats,
            &lighting,
            if world_space {
                DVec3::ZERO
            } else {
                camera.origin()
            },
        )
        .unwrap();
        render_gpu(&scene, &camera, &settings(96, 64, 4))
    };
    let near = render_at(DVec3::ZERO, false);
    let far = render_at(offset, false);
    // The test has teeth: traced in world-space f32, the same scene fails the 99.9% bar
    // (and its shading, with shadow offsets scaled by |p| ≈ 1e5, is wrong).
    let naive = render_at(offset, true);
    let naive_same = same_primitive_fraction(&near, &naive);
    let naive_bad = naive
        .rgb
        .iter()
        .zip(&near.rgb)
        .filter(|(a, b)| (0..3).any(|c| (a[c] - b[c]).abs() > 0.05))
        .count();
    eprintln!(
        "world-space f32 at 1e5: {naive_bad} of {} pixels off by more than 0.05",
        near.rgb.len()
    );
    assert!(
        naive_bad * 100 > near.rgb.len(),
        "world-space tracing at 1e5 should shade visibly wrong"
    );
    eprintln!(
        "world-space f32 at 1e5: {:.2}% of primary rays hit the same triangle",
        naive_same * 100.0
    );
    assert!(
        naive_same < 0.999,
        "world-space tracing at 1e5 should fail the bar ({naive_same})"
    );
    let same = same_primitive_fraction(&near, &far);
    if same < 0.999 {
        write_artefacts("far-from-origin", &far, &near);
        panic!(
            "only {:.3}% of the primary rays hit the same triangle 1e5 from the origin",
            same * 100.0
        );
    }
    // Floor pixels are covered: no cracks let the sky through.
    let sky_near = near.primitive.iter().filter(|p| **p == MISS).count();
    let sky_far = far.primitive.iter().filter(|p| **p == MISS).count();
    assert_eq!(
        sky_near, sky_far,
        "sky pixels near the origin and far from it"
    );
    assert_images_close("far-from-origin", &far, &near, 5e-3, 0.02, 0.005);
}

/// A 1×1 image renders on both paths and agrees.
#[test]
fn one_pixel_image() {
    let desc = camera_desc(Scheme::Screw, roll_keys(), Lookup::Linear, TableSize::Auto);
    let camera = FrameCamera::new(&desc, 1, 1).unwrap();
    let scene = lit_scene(
        &cuboid(DVec3::splat(-1.0), DVec3::splat(1.0)),
        camera.origin(),
    );
    let s = settings(1, 1, 16);
    let g = render_gpu(&scene, &camera, &s);
    let c = render_cpu(&scene, &camera, &s);
    assert_eq!((g.width, g.height, g.rgb.len()), (1, 1, 1));
    assert!(g.depth[0].is_finite(), "the centre ray hits the box");
    assert_images_close("one-pixel", &g, &c, 2e-3, 0.01, 0.0);
}

/// A 4096×4096 image renders in tiles within the 128 MiB binding limit; spot checks
/// against the CPU reference straddle the tile boundaries. 1 spp on a 12-triangle box.
#[test]
fn image_4096() {
    let (w, h) = (4096, 4096);
    let desc = camera_desc(
        Scheme::MatrixLerp,
        shift_keys(),
        Lookup::Nearest,
        TableSize::Fixed(16),
    );
    let camera = FrameCamera::new(&desc, w, h).unwrap();
    let scene = lit_scene(
        &cuboid(DVec3::splat(-1.0), DVec3::splat(1.0)),
        camera.origin(),
    );
    let s = settings(w, h, 1);
    let (g, r) = gpu();
    let mut calls = Vec::new();
    let job = job(&scene, &camera, &s);
    let img = r
        .render(&g.device, &g.queue, &job, &mut |d, t| calls.push((d, t)))
        .unwrap();
    assert_eq!(img.rgb.len(), (w * h) as usize);
    assert!(calls.len() > 2, "progress is reported per pass: {calls:?}");
    assert!(calls.windows(2).all(|p| p[0].0 <= p[1].0));
    assert_eq!(*calls.last().unwrap(), (u64::from(w * h), u64::from(w * h)));
    // Tiles are 512 rows; check rows on both sides of each boundary and a spread.
    let mut bad = 0;
    let mut checked = 0;
    for y in [0, 511, 512, 1023, 1024, 2047, 2048, 2560, 3583, 3584, 4095] {
        for x in (0..w).step_by(61) {
            let (c, d, p) = shutter_render::render_cpu_pixel(&job, x, y).unwrap();
            let i = (y * w + x) as usize;
            let close = (0..3).all(|k| (img.rgb[i][k] - c[k]).abs() <= 2e-3 + 0.01 * c[k].abs());
            if !(close
                && img.primitive[i] == p
                && (img.depth[i] == d || (img.depth[i] - d).abs() < 1e-3))
            {
                bad += 1;
            }
            checked += 1;
        }
    }
    assert!(
        bad * 200 <= checked,
        "{bad} of {checked} spot-checked pixels differ from the CPU reference"
    );
}

/// `lookup = exact` with a scheme the shader does not evaluate is a typed error that
/// names the schemes it does (cubic: the shader reads its table, see the README).
#[test]
fn exact_lookup_of_other_schemes_is_refused() {
    for scheme in [
        Scheme::Alexa,
        Scheme::AlexaLocal,
        Scheme::Screw,
        Scheme::Cubic,
    ] {
        let desc = camera_desc(scheme, roll_keys(), Lookup::Exact, TableSize::Auto);
        let e = FrameCamera::new(&desc, 8, 8).unwrap_err();
        assert!(matches!(
            e,
            shutter_render::RenderError::ExactUnsupported { .. }
        ));
        let m = e.to_string();
        assert!(
            m.contains(scheme.name()) && m.contains("trs-slerp") && m.contains("lookat-lerp"),
            "{m}"
        );
    }
}

/// No adapter is a clear error naming the driver package (the mapping the constructor uses).
#[test]
fn no_adapter_is_a_clear_error() {
    let e = shutter_render::no_adapter_error("wgpu found no adapter");
    assert!(matches!(e, shutter_render::RenderError::NoAdapter(_)));
    let m = e.to_string();
    assert!(
        m.contains("mesa-vulkan-drivers") && m.contains("no GPU adapter"),
        "{m}"
    );
}

/// The benchmark's divergence counters (`shaders/counters.wgsl`, `Profile::Count*`)
/// against closed forms. An empty scene: every camera ray is one traversal of one step
/// (the all-zero root) and no triangle test, and every subgroup runs with all its lanes
/// (the image is whole workgroups). The lit teapot: every camera ray is one traversal of
/// at least one step; a pixel whose sample 0 hit a triangle tested one at least; a
/// pixel traces at most two shadow rays a sample (the sun and one area light); the
/// subgroups' runs lie between the lanes' work over the width and the lanes' work.
#[test]
fn divergence_counters_count() {
    let (g, _) = gpu();
    assert!(
        g.device.features().contains(wgpu::Features::SUBGROUP),
        "the adapter (lavapipe) has subgroup operations"
    );
    let lanes = g.adapter_info.subgroup_min_size;
    assert_eq!(
        lanes, g.adapter_info.subgroup_max_size,
        "one subgroup width"
    );
    let mut renderer = GpuRenderer::new(&g.device).unwrap();
    let mut counts = |scene: &Scene, camera: &FrameCamera, s: &ImageSettings, profile| {
        renderer.set_options(KernelOptions {
            profile,
            ..KernelOptions::default()
        });
        let img = renderer
            .render(&g.device, &g.queue, &job(scene, camera, s), &mut |_, _| {})
            .unwrap();
        // The mean of each pixel's samples, back to the integer sums.
        img.rgb
            .iter()
            .map(|p| p.map(|c| (c * s.spp as f32).round() as u64))
            .collect::<Vec<[u64; 3]>>()
    };
    let total = |v: &[[u64; 3]], c: usize| v.iter().map(|p| p[c]).sum::<u64>();
    let shifting = |scheme, w, h| {
        let desc = camera_desc(scheme, shift_keys(), Lookup::Linear, TableSize::Fixed(8));
        FrameCamera::new(&desc, w, h).unwrap()
    };

    let (w, h, spp) = (32, 16, 3);
    let camera = shifting(Scheme::LookAtLerp, w, h);
    let empty =
        Scene::from_triangles(&[], &[], &white(), &Lighting::default(), camera.origin()).unwrap();
    let s = settings(w, h, spp);
    let rays = u64::from(w * h * spp);
    for profile in [Profile::CountTraversals, Profile::CountSteps] {
        let c = counts(&empty, &camera, &s, profile);
        assert!(
            c.iter().all(|p| p[0] == u64::from(spp) && p[1] == 0),
            "{profile:?}: {spp} each"
        );
        assert_eq!(
            total(&c, 2),
            rays / u64::from(lanes),
            "{profile:?}: full subgroups"
        );
    }
    let c = counts(&empty, &camera, &s, Profile::CountTests);
    assert!(c.iter().all(|p| *p == [0, 0, 0]), "no triangle, no test");

    let teapot = load_mesh("teapot.obj", DMat4::from_scale(DVec3::splat(0.12)));
    let (w, h, spp) = (48, 32, 2);
    let camera = shifting(Scheme::TrsSlerp, w, h);
    let scene = lit_scene(&teapot, camera.origin());
    let s = settings(w, h, spp);
    let image = render_gpu(&scene, &camera, &s);
    let traversals = counts(&scene, &camera, &s, Profile::CountTraversals);
    let steps = counts(&scene, &camera, &s, Profile::CountSteps);
    let tests = counts(&scene, &camera, &s, Profile::CountTests);
    let spp = u64::from(spp);
    for (i, p) in image.primitive.iter().enumerate() {
        assert_eq!(
            traversals[i][0], spp,
            "pixel {i}: one traversal a camera ray"
        );
        assert!(
            traversals[i][1] <= 2 * spp,
            "pixel {i}: at most two shadow rays a sample"
        );
        assert!(steps[i][0] >= spp, "pixel {i}: a step at least a traversal");
        assert!(steps[i][1] >= traversals[i][1], "pixel {i}: shadow steps");
        if p & LIGHT_HIT_BIT == 0 {
            assert!(
                tests[i][0] >= 1,
                "pixel {i} hit triangle {p} without a test"
            );
        }
    }
    assert!(
        total(&traversals, 1) > 0,
        "the lit scene traces shadow rays"
    );
    for (name, c) in [
        ("traversals", &traversals),
        ("steps", &steps),
        ("tests", &tests),
    ] {
        let work = total(c, 0) + total(c, 1);
        let runs = total(c, 2);
        assert!(
            runs * u64::from(lanes) >= work && work >= runs && runs > 0,
            "{name}: {runs} subgroup runs for {work} lanes' work"
        );
    }
}
