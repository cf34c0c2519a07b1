//! Shared helpers of the GPU tests: the device (shared by the tests of one binary),
//! procedural geometry, camera descriptions and image comparison with artefacts.
#![allow(dead_code)]

use std::path::PathBuf;
use std::sync::OnceLock;

use glam::{DMat4, DVec3};
use shutter_core::scene::{AreaLight, CameraDesc, Sun, TableSize};
use shutter_core::{CameraPath, Key, Lookup, Scheme, Shutter};
use shutter_render::{
    FrameCamera, Gpu, GpuRenderer, Image, ImageSettings, Lighting, Material, RenderJob, Scene,
};

/// The device and kernels, made once per test binary. A missing adapter fails the test.
pub fn gpu() -> &'static (Gpu, GpuRenderer) {
    static GPU: OnceLock<(Gpu, GpuRenderer)> = OnceLock::new();
    GPU.get_or_init(|| {
        let gpu =
            Gpu::new().unwrap_or_else(|e| panic!("the GPU tests need an adapter (lavapipe): {e}"));
        let renderer = GpuRenderer::new(&gpu.device).unwrap_or_else(|e| panic!("kernels: {e}"));
        eprintln!("{}", gpu.describe());
        (gpu, renderer)
    })
}

/// The job of a render (the camera must fit the settings).
pub fn job<'a>(
    scene: &'a Scene,
    camera: &'a FrameCamera,
    settings: &ImageSettings,
) -> RenderJob<'a> {
    RenderJob::new(scene, camera, settings).unwrap_or_else(|e| panic!("render job: {e}"))
}

/// Render on the GPU.
pub fn render_gpu(scene: &Scene, camera: &FrameCamera, settings: &ImageSettings) -> Image {
    let (g, r) = gpu();
    r.render(
        &g.device,
        &g.queue,
        &job(scene, camera, settings),
        &mut |_, _| {},
    )
    .unwrap_or_else(|e| panic!("GPU render: {e}"))
}

/// Render on the CPU.
pub fn render_cpu(scene: &Scene, camera: &FrameCamera, settings: &ImageSettings) -> Image {
    shutter_render::render_cpu(&job(scene, camera, settings), &mut |_, _| {})
}

/// Two triangles: corner, corner + u, corner + u + v, corner + v.
pub fn quad(corner: DVec3, u: DVec3, v: DVec3) -> [[DVec3; 3]; 2] {
    [
        [corner, corner + u, corner + u + v],
        [corner, corner + u + v, corner + v],
    ]
}

/// An axis-aligned box's 12 triangles.
pub fn cuboid(min: DVec3, max: DVec3) -> Vec<[DVec3; 3]> {
    let d = max - min;
    let (x, y, z) = (DVec3::X * d.x, DVec3::Y * d.y, DVec3::Z * d.z);
    let mut t = Vec::new();
    t.extend(quad(min, y, x)); // −z
    t.extend(quad(min + z, x, y)); // +z
    t.extend(quad(min, z, y)); // −x
    t.extend(quad(min + x, y, z)); // +x
    t.extend(quad(min, x, z)); // −y
    t.extend(quad(min + y, z, x)); // +y
    t
}

/// A white diffuse material and a bright emitter.
pub fn materials() -> Vec<Material> {
    vec![
        Material {
            albedo: DVec3::splat(0.8),
            emission: DVec3::ZERO,
        },
        Material {
            albedo: DVec3::ZERO,
            emission: DVec3::splat(4.0),
        },
        Material {
            albedo: DVec3::new(0.7, 0.3, 0.2),
            emission: DVec3::ZERO,
        },
    ]
}

/// An OBJ from assets/meshes as world-space triangles.
pub fn load_mesh(name: &str, world_from_object: DMat4) -> Vec<[DVec3; 3]> {
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("assets/meshes")
        .join(name);
    let (models, _) = tobj_free_load(&path);
    models
        .into_iter()
        .map(|t| t.map(|p| world_from_object.transform_point3(p)))
        .collect::<Vec<_>>()
}

fn tobj_free_load(path: &std::path::Path) -> (Vec<[DVec3; 3]>, ()) {
    // A minimal OBJ reader (v and f lines, fan-triangulated) so the tests do not depend on
    // the renderer's loader.
    let text = std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    let mut v = Vec::new();
    let mut tris = Vec::new();
    for line in text.lines() {
        let mut it = line.split_whitespace();
        match it.next() {
            Some("v") => {
                let c: Vec<f64> = it.take(3).map(|x| x.parse().unwrap()).collect();
                v.push(DVec3::new(c[0], c[1], c[2]));
            }
            Some("f") => {
                let idx: Vec<usize> = it
                    .map(|s| {
                        let i: i64 = s.split('/').next().unwrap().parse().unwrap();
                        if i < 0 {
                            (v.len() as i64 + i) as usize
                        } else {
                            i as usize - 1
                        }
                    })
                    .collect();
                for k in 1..idx.len() - 1 {
                    tris.push([v[idx[0]], v[idx[k]], v[idx[k + 1]]]);
                }
            }
            _ => {}
        }
    }
    (tris, ())
}

/// A LookAt key.
pub fn key(time: f64, eye: DVec3, look: DVec3, up: DVec3, fov_deg: f64) -> Key {
    Key::look_at(time, eye, look, up, fov_deg)
}

/// A camera over [0, 1] with a linear shutter and a budget of 0.25 px.
pub fn camera_desc(scheme: Scheme, keys: Vec<Key>, lookup: Lookup, table: TableSize) -> CameraDesc {
    let path = CameraPath::new(scheme, keys).expect("valid keys");
    CameraDesc {
        max_error_px: 0.25,
        ..CameraDesc::new(path, Shutter::UNIT, table, lookup)
    }
}

/// The lab's shift: eye (1,1,8) → (5,1,8), look at the origin, up +y.
pub fn shift_keys() -> Vec<Key> {
    vec![
        key(0.0, DVec3::new(1.0, 1.0, 8.0), DVec3::ZERO, DVec3::Y, 40.0),
        key(1.0, DVec3::new(5.0, 1.0, 8.0), DVec3::ZERO, DVec3::Y, 40.0),
    ]
}

/// The lab's roll: eye (1,1,8), look at the origin, up +y → +x.
pub fn roll_keys() -> Vec<Key> {
    vec![
        key(0.0, DVec3::new(1.0, 1.0, 8.0), DVec3::ZERO, DVec3::Y, 40.0),
        key(1.0, DVec3::new(1.0, 1.0, 8.0), DVec3::ZERO, DVec3::X, 40.0),
    ]
}

/// A scene with a sun and one area light: a floor, a back wall, and `extra` triangles.
pub fn lit_scene(extra: &[[DVec3; 3]], origin: DVec3) -> Scene {
    let mut tris = Vec::new();
    let mut mat = Vec::new();
    for t in quad(
        DVec3::new(-6.0, -1.0, -6.0),
        DVec3::new(0.0, 0.0, 12.0),
        DVec3::new(12.0, 0.0, 0.0),
    ) {
        tris.push(t);
        mat.push(0);
    }
    for t in quad(
        DVec3::new(-6.0, -1.0, -4.0),
        DVec3::new(12.0, 0.0, 0.0),
        DVec3::new(0.0, 8.0, 0.0),
    ) {
        tris.push(t);
        mat.push(2);
    }
    for t in extra {
        tris.push(*t);
        mat.push(0);
    }
    let lighting = Lighting {
        sun: Some(Sun {
            direction: DVec3::new(0.3, 1.0, 0.5).normalize(),
            irradiance: DVec3::new(1.0, 0.95, 0.9),
        }),
        area_lights: vec![AreaLight {
            corner: DVec3::new(-1.0, 4.0, -1.0),
            edge_u: DVec3::new(2.0, 0.0, 0.0),
            edge_v: DVec3::new(0.0, 0.0, 2.0),
            emission: DVec3::splat(3.0),
        }],
        sky: DVec3::new(0.1, 0.2, 0.4),
    };
    Scene::from_triangles(&tris, &mat, &materials(), &lighting, origin).expect("scene")
}

/// Where test artefacts go.
pub fn output_dir() -> PathBuf {
    let d = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("target/test-output");
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// Write `name-actual.png`, `name-expected.png` and `name-difference.png` (|a − b| × 10).
pub fn write_artefacts(name: &str, actual: &Image, expected: &Image) {
    let d = output_dir();
    shutter_render::write_image(actual, &d.join(format!("{name}-actual.png"))).unwrap();
    shutter_render::write_image(expected, &d.join(format!("{name}-expected.png"))).unwrap();
    let diff = Image {
        width: actual.width,
        height: actual.height,
        rgb: actual
            .rgb
            .iter()
            .zip(&expected.rgb)
            .map(|(a, b)| [0, 1, 2].map(|c| (a[c] - b[c]).abs() * 10.0))
            .collect(),
        depth: actual.depth.clone(),
        primitive: actual.primitive.clone(),
    };
    shutter_render::write_image(&diff, &d.join(format!("{name}-difference.png"))).unwrap();
    eprintln!(
        "wrote {}/{name}-{{actual,expected,difference}}.png",
        d.display()
    );
}

/// Fraction of pixels whose sample 0 hit the same primitive.
pub fn same_primitive_fraction(a: &Image, b: &Image) -> f64 {
    let same = a
        .primitive
        .iter()
        .zip(&b.primitive)
        .filter(|(x, y)| x == y)
        .count();
    same as f64 / a.primitive.len() as f64
}

/// Per-pixel comparison: a pixel fails when any channel differs by more than
/// `abs + rel·|expected|`; the images agree when at most `max_bad_fraction` of the pixels fail.
/// On disagreement, writes the artefacts and panics with the figures.
pub fn assert_images_close(
    name: &str,
    actual: &Image,
    expected: &Image,
    abs: f32,
    rel: f32,
    max_bad_fraction: f64,
) {
    assert_eq!(
        (actual.width, actual.height),
        (expected.width, expected.height)
    );
    let mut bad = 0usize;
    let mut worst = 0.0f32;
    for (a, b) in actual.rgb.iter().zip(&expected.rgb) {
        let mut fail = false;
        for c in 0..3 {
            let d = (a[c] - b[c]).abs();
            worst = worst.max(d);
            // NaN fails too.
            if d.is_nan() || d > abs + rel * b[c].abs() {
                fail = true;
            }
        }
        bad += usize::from(fail);
    }
    let frac = bad as f64 / actual.rgb.len() as f64;
    eprintln!(
        "{name}: {bad} of {} pixels beyond {abs} + {rel}·|expected|; largest difference {worst}",
        actual.rgb.len()
    );
    if std::env::var_os("SHUTTER_TEST_ARTEFACTS").is_some() {
        write_artefacts(name, actual, expected);
    }
    if frac > max_bad_fraction {
        write_artefacts(name, actual, expected);
        panic!("{name}: {bad} pixels ({:.3}%) differ by more than {abs} + {rel}·|expected| (allowed {:.3}%); worst {worst}", frac * 100.0, max_bad_fraction * 100.0);
    }
}

/// Settings shorthand.
pub fn settings(width: u32, height: u32, spp: u32) -> ImageSettings {
    ImageSettings {
        width,
        height,
        spp,
        seed: 7,
    }
}
