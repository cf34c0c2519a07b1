//! Single-sided materials (TOML `double_sided = false`, glTF `doubleSided: false`) on the
//! GPU (lavapipe) and on the CPU reference, against closed forms: a single-sided
//! triangle exists only seen from its front, the side its object-space
//! counter-clockwise winding faces; a world_from_object of negative determinant, static
//! or moving, reverses the winding in world space but not the front. Seen from the back
//! it is not there for any ray: camera rays pass through it, shadow rays are not
//! blocked by it, and it emits nothing backwards.
//!
//! The oracles are planes and squares in f64: which square a ray meets, at which t, and
//! with which of the square's sides, written from the geometry, not from the tracer.

mod gpu_common;

use std::path::{Path, PathBuf};

use glam::DVec3;
use gpu_common::{gpu, render_cpu, render_gpu};
use shutter_core::gltf::fixture::GltfWriter;
use shutter_core::scene::{load_scene_with_warnings, parse_scene, SceneDesc};
use shutter_render::layout::{TraceHit, TraceRay, MISS};
use shutter_render::sampling::{sample_2d, DIM_PIXEL};
use shutter_render::twin::CameraTwin;
use shutter_render::{trace_rays_cpu, FrameCamera, Image, Scene};

/// A fresh folder holding `quad.obj`, the square [−1, 1]² at z = 0 wound
/// counter-clockwise seen from +z (e1 × e2 = +z), and `floor.obj`, the square
/// [−1, 1]² in y = 0 wound counter-clockwise seen from +y.
fn folder(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("shutter-sided-{}-{name}", std::process::id()));
    std::fs::create_dir_all(&d).unwrap();
    std::fs::write(
        d.join("quad.obj"),
        "v -1 -1 0\nv 1 -1 0\nv 1 1 0\nv -1 1 0\nf 1 2 3\nf 1 3 4\n",
    )
    .unwrap();
    std::fs::write(
        d.join("floor.obj"),
        "v -1 0 -1\nv -1 0 1\nv 1 0 1\nv 1 0 -1\nf 1 2 3\nf 1 3 4\n",
    )
    .unwrap();
    d
}

fn scene_in(dir: &Path, text: &str) -> SceneDesc {
    parse_scene(text, &dir.join("sided.toml")).unwrap_or_else(|e| panic!("{e}\n{text}"))
}

/// The camera and image of every scene here: 48×32, one sample, looking down −z from
/// z = 6 (or `camera` in its place).
fn head(camera: &str) -> String {
    let camera = if camera.is_empty() {
        "eye = [0.0, 0.0, 6.0]\nlook = [0.0, 0.0, 0.0]\nup = [0.0, 1.0, 0.0]"
    } else {
        camera
    };
    format!(
        "[image]\nwidth = 48\nheight = 32\nspp = 1\n[camera]\nshutter = [0.0, 1.0]\n\
         [[camera.keys]]\ntime = 0.0\n{camera}\nfov = 40.0\n"
    )
}

/// Rows of diag(sx, sy, sz) translated by (0, 0, tz).
fn diag(s: [f64; 3], tz: f64) -> String {
    format!(
        "[[{:?}, 0.0, 0.0, 0.0], [0.0, {:?}, 0.0, 0.0], [0.0, 0.0, {:?}, {tz:?}], [0.0, 0.0, 0.0, 1.0]]",
        s[0], s[1], s[2]
    )
}

/// How the quad of the facing test is placed, and which side of z = 0 its front then
/// faces: +1.0 (+z), −1.0 (−z) or 0.0 (double-sided: both).
struct Placement {
    what: &'static str,
    mesh: String,
    front: f64,
}

/// The placements: as stored; mirrored in z (det −1: the front turns to −z); mirrored
/// in x (det −1: the world winding is clockwise seen from +z, the front stays +z);
/// turned 180° about y (a rotation); each mirror again as a moving mesh (matrix-lerp,
/// two keys 0.001 apart in z; the ray list is at the shutter's opening, the first key);
/// double-sided.
fn placements() -> Vec<Placement> {
    let single = "double_sided = false\n";
    let moving = |s: [f64; 3]| {
        format!(
            "{single}scheme = \"matrix-lerp\"\n[[mesh.keys]]\ntime = 0.0\nobject_to_world = {}\n\
             [[mesh.keys]]\ntime = 1.0\nobject_to_world = {}\n",
            diag(s, 0.0),
            diag(s, 1e-3)
        )
    };
    vec![
        Placement {
            what: "as stored",
            mesh: single.into(),
            front: 1.0,
        },
        Placement {
            what: "static, mirrored in z",
            mesh: format!(
                "{single}object_to_world = {}\n",
                diag([1.0, 1.0, -1.0], 0.0)
            ),
            front: -1.0,
        },
        Placement {
            what: "static, mirrored in x",
            mesh: format!(
                "{single}object_to_world = {}\n",
                diag([-1.0, 1.0, 1.0], 0.0)
            ),
            front: 1.0,
        },
        Placement {
            what: "turned about y",
            mesh: format!("{single}rotate = {{ axis = [0.0, 1.0, 0.0], degrees = 180.0 }}\n"),
            front: -1.0,
        },
        Placement {
            what: "moving, mirrored in z",
            mesh: moving([1.0, 1.0, -1.0]),
            front: -1.0,
        },
        Placement {
            what: "moving, mirrored in x",
            mesh: moving([-1.0, 1.0, 1.0]),
            front: 1.0,
        },
        Placement {
            what: "moving, as stored",
            mesh: moving([1.0, 1.0, 1.0]),
            front: 1.0,
        },
        Placement {
            what: "double-sided",
            mesh: "double_sided = true\n".into(),
            front: 0.0,
        },
    ]
}

/// One ray of the facing test and what it must find.
struct Case {
    ray: TraceRay,
    /// The input triangles it may hit (either half of one square); empty: a miss.
    inputs: [u32; 2],
    /// The distance of that hit (tmax for a miss).
    t: f64,
}

/// The ray list of the facing test in render space: from z = +1 down through the quad
/// (inputs 0, 1) to the backdrop at z = −2 (inputs 2, 3), and from z = −1 up through
/// it to the backdrop at z = +2 (inputs 4, 5), straight and oblique, each as a
/// closest-hit query and as an any-hit query ending between the quad and the backdrop.
/// `front` as in [`Placement`].
fn facing_cases(scene: &Scene, front: f64) -> Vec<Case> {
    let mut cases = Vec::new();
    for (px, py) in [(-0.7, -0.45), (0.3, -0.8), (0.65, 0.2), (-0.35, 0.55)] {
        for (dx, dy) in [(0.0, 0.0), (0.15, -0.1), (-0.2, 0.05)] {
            for side in [1.0, -1.0] {
                // From z = side, toward −side.
                let d = DVec3::new(dx, dy, -side).normalize();
                let s = 1.0 / d.z.abs();
                let p = DVec3::new(px, py, 0.0);
                let origin = scene.to_render_space(p - d * s).to_array();
                let seen = front == 0.0 || front == side;
                let behind = if side > 0.0 { [2, 3] } else { [4, 5] };
                let (inputs, t) = if seen { ([0, 1], s) } else { (behind, 3.0 * s) };
                let ray = |any: bool, tmax: f64| TraceRay {
                    origin,
                    tmax: tmax as f32,
                    direction: d.as_vec3().to_array(),
                    any_hit: u32::from(any),
                };
                cases.push(Case {
                    ray: ray(false, f64::from(f32::MAX)),
                    inputs,
                    t,
                });
                let tmax = 2.0 * s;
                cases.push(Case {
                    ray: ray(true, tmax),
                    inputs: if seen { [0, 1] } else { [MISS, MISS] },
                    t: if seen { s } else { tmax },
                });
            }
        }
    }
    cases
}

fn check_cases(scene: &Scene, cases: &[Case], hits: &[TraceHit], label: &str) {
    assert_eq!(hits.len(), cases.len());
    for (i, (c, h)) in cases.iter().zip(hits).enumerate() {
        let input = scene.original_index(h.primitive);
        let what = format!(
            "{label}: ray {i} from {:?} along {:?} (any = {}): hit {input} at {}, want {:?} at {}",
            c.ray.origin, c.ray.direction, c.ray.any_hit, h.t, c.inputs, c.t
        );
        assert!(c.inputs.contains(&input), "{what}");
        if c.ray.any_hit == 0 || input != MISS {
            assert!((f64::from(h.t) - c.t).abs() < 1e-5 * c.t, "{what}");
        }
    }
}

/// The quad single-sided in every placement, between two double-sided backdrops: every
/// ray from the quad's front meets it at the closed-form distance, every ray from its
/// back passes to the backdrop behind it (and an any-hit query that ends before the
/// backdrop finds nothing); double-sided, every ray meets it. On the GPU's ray list and
/// on the CPU's.
#[test]
fn a_single_sided_quad_is_met_from_its_front_only_static_mirrored_and_moving() {
    let d = folder("facing");
    let backdrops = "[[mesh]]\npath = \"quad.obj\"\nscale = [4.0, 4.0, 1.0]\ntranslate = [0.0, 0.0, -2.0]\n\
                     [[mesh]]\npath = \"quad.obj\"\nscale = [4.0, 4.0, 1.0]\ntranslate = [0.0, 0.0, 2.0]\n";
    let (g, r) = gpu();
    for p in placements() {
        // The quad is mesh 0 (inputs 0, 1), the backdrops meshes 1 and 2.
        let text = format!(
            "{}[[mesh]]\npath = \"quad.obj\"\n{}{backdrops}",
            head(""),
            p.mesh
        );
        let desc = scene_in(&d, &text);
        assert_eq!(desc.meshes[0].double_sided, p.front == 0.0, "{}", p.what);
        let scene = Scene::load(&desc).unwrap();
        assert_eq!(scene.has_single_sided(), p.front != 0.0, "{}", p.what);
        assert_eq!(scene.has_moving_meshes(), p.what.starts_with("moving"));
        let cases = facing_cases(&scene, p.front);
        let rays: Vec<TraceRay> = cases.iter().map(|c| c.ray).collect();
        check_cases(
            &scene,
            &cases,
            &trace_rays_cpu(&scene, &rays),
            &format!("CPU, {}", p.what),
        );
        let prepared = r.prepare(&g.device, &g.queue, &scene).unwrap();
        let hits = r.trace_rays(&g.device, &g.queue, &prepared, &rays).unwrap();
        check_cases(&scene, &cases, &hits, &format!("GPU, {}", p.what));
    }
}

/// Each pixel's sample-0 ray (as the render kernel and the CPU reference make it) in
/// world space; with one sample a pixel's value is that ray's radiance.
fn pixel_rays(desc: &SceneDesc, scene: &Scene, camera: &FrameCamera) -> Vec<(DVec3, DVec3)> {
    let s = &desc.image;
    assert_eq!(s.spp, 1);
    let twin = CameraTwin::new(camera, scene.origin());
    let mut rays = Vec::new();
    for y in 0..s.height {
        for x in 0..s.width {
            let jitter = sample_2d(y * s.width + x, 0, DIM_PIXEL, s.seed);
            // A still camera: every time gives the same matrix.
            let ray = twin.generate_ray(
                [x as f32 + jitter[0], y as f32 + jitter[1]],
                twin.sample_row(0.5, y),
                s.width,
                s.height,
            );
            rays.push((
                ray.origin.as_dvec3() + scene.origin(),
                ray.direction.as_dvec3().normalize(),
            ));
        }
    }
    rays
}

/// Render `desc` on the CPU reference and the GPU and compare every pixel whose ray the
/// oracle decides (`None`: too near an edge) with its closed-form radiance (grey).
/// Returns the decided pixels' values, for the caller to check that each case was seen.
fn check_renders(
    desc: &SceneDesc,
    oracle: impl Fn(DVec3, DVec3) -> Option<f64>,
    what: &str,
) -> Vec<f64> {
    let s = &desc.image;
    let scene = Scene::load(desc).unwrap();
    let camera = FrameCamera::new(&desc.camera, s.width, s.height).unwrap();
    let expected: Vec<Option<f64>> = pixel_rays(desc, &scene, &camera)
        .into_iter()
        .map(|(o, d)| oracle(o, d))
        .collect();
    let decided = expected.iter().flatten().count();
    assert!(
        decided * 10 > expected.len() * 9,
        "{what}: only {decided} pixels decided"
    );
    let check = |image: &Image, device: &str| {
        for (i, (e, rgb)) in expected.iter().zip(&image.rgb).enumerate() {
            let Some(e) = *e else { continue };
            for c in rgb {
                assert!(
                    (f64::from(*c) - e).abs() <= 1e-5 * (1.0 + e),
                    "{what}, {device}: pixel {i} is {rgb:?}, the closed form {e}"
                );
            }
        }
    };
    check(&render_cpu(&scene, &camera, s), "CPU");
    check(&render_gpu(&scene, &camera, s), "GPU");
    expected.into_iter().flatten().collect()
}

/// Where the ray o + t·d meets the plane `axis` = `at`, if ahead: the point and t.
fn plane(o: DVec3, d: DVec3, axis: usize, at: f64) -> Option<(DVec3, f64)> {
    let t = (at - o[axis]) / d[axis];
    (t > 0.0).then(|| (o + d * t, t))
}

/// Whether `q` is inside the square |q[a]|, |q[b]| < half (Some), outside (Some(false)),
/// or within 2e-3 of its edge (None: undecided).
fn inside(q: DVec3, a: usize, b: usize, half: f64) -> Option<bool> {
    let m = q[a].abs().max(q[b].abs());
    ((m - half).abs() > 2e-3).then_some(m < half)
}

/// The radiance along a ray of the emission scenes: the quad (emission `emission`,
/// albedo 0) at z = 0 whose front faces `front` (as in [`Placement`]), the backdrop
/// [−4, 4]² at z = −2 (emission 0.5, albedo 0), the sky `sky` elsewhere; no lights.
fn emission_oracle(front: f64, emission: f64, sky: f64) -> impl Fn(DVec3, DVec3) -> Option<f64> {
    move |o, d| {
        let (q, _) = plane(o, d, 2, 0.0)?;
        // The ray meets the quad's front when it runs against the front's normal.
        if inside(q, 0, 1, 1.0)? && (front == 0.0 || d.z * front < 0.0) {
            return Some(emission);
        }
        let (b, _) = plane(o, d, 2, -2.0)?;
        Some(if inside(b, 0, 1, 4.0)? { 0.5 } else { sky })
    }
}

/// An emissive single-sided quad is seen (emission 2) from its front and not at all
/// from behind: the camera sees the backdrop (0.5) through it. Turned away by a
/// rotation or by a mirror (det < 0), static or moving; double-sided it is seen either
/// way. Both tracers, every decided pixel against the closed form.
#[test]
fn an_emissive_single_sided_quad_is_dark_from_behind() {
    let d = folder("emission");
    let backdrop = "[[mesh]]\npath = \"quad.obj\"\nalbedo = [0.0, 0.0, 0.0]\nemission = [0.5, 0.5, 0.5]\n\
                    scale = [4.0, 4.0, 1.0]\ntranslate = [0.0, 0.0, -2.0]\n[sky]\nradiance = [0.1, 0.1, 0.1]\n";
    for p in placements() {
        let text = format!(
            "{}[[mesh]]\npath = \"quad.obj\"\nalbedo = [0.0, 0.0, 0.0]\nemission = [2.0, 2.0, 2.0]\n{}{backdrop}",
            head(""),
            p.mesh
        );
        // A moving quad drifts to z = 0.001 over the shutter, which moves its edge in
        // the image by less than the oracle's margin.
        let desc = scene_in(&d, &text);
        let values = check_renders(&desc, emission_oracle(p.front, 2.0, 0.1), p.what);
        let quad_seen = values.iter().filter(|&&v| v == 2.0).count();
        let backdrop_seen = values.iter().filter(|&&v| v == 0.5).count();
        assert!(
            backdrop_seen > 50,
            "{}: {backdrop_seen} backdrop pixels",
            p.what
        );
        if p.front >= 0.0 {
            assert!(quad_seen > 50, "{}: {quad_seen} quad pixels", p.what);
        } else {
            assert_eq!(quad_seen, 0, "{}", p.what);
        }
    }
}

/// The radiance along a ray of the shadow scenes (camera above, looking down): the floor
/// [−4, 4]² at y = 0 (albedo 0.5, double-sided), the occluder [−0.5, 0.5]² at y = 1
/// (albedo 0.25) whose front faces `front` (+1.0 up, −1.0 down, 0.0 both), the sun
/// toward (1, 1, 0)/√2 with irradiance 1, the sky 0.05. A floor point p's shadow ray
/// meets y = 1 at p + (1, 1, 0); it is blocked where that is on the occluder and the
/// ray, running up, meets the occluder's front.
fn shadow_oracle(front: f64) -> impl Fn(DVec3, DVec3) -> Option<f64> {
    let cos = std::f64::consts::FRAC_1_SQRT_2;
    let lit = move |albedo: f64| albedo / std::f64::consts::PI * cos;
    move |o, d| {
        if let Some((q, _)) = plane(o, d, 1, 1.0) {
            if inside(q, 0, 2, 0.5)? && (front == 0.0 || d.y * front < 0.0) {
                return Some(lit(0.25));
            }
        }
        let (p, _) = plane(o, d, 1, 0.0)?;
        if !inside(p, 0, 2, 4.0)? {
            return Some(0.05);
        }
        let blocked = inside(p + DVec3::new(1.0, 1.0, 0.0), 0, 2, 0.5)? && front <= 0.0;
        Some(if blocked { 0.0 } else { lit(0.5) })
    }
}

/// A single-sided occluder between the sun and the floor casts a shadow only when its
/// front faces the floor (the shadow rays run into its front): facing up (toward the
/// sun and the camera) it is seen from above and casts none; facing down, turned by a
/// rotation or by a mirror (det < 0), it is not seen from above (the camera looks
/// through it at the floor) and casts its shadow; double-sided it does both. Both
/// tracers, every decided pixel against the closed form.
#[test]
fn a_single_sided_occluder_shadows_from_its_front_only() {
    let d = folder("shadow");
    let camera = "eye = [-0.5, 8.0, 0.0]\nlook = [-0.5, 0.0, 0.0]\nup = [0.0, 0.0, -1.0]";
    let floor =
        "[[mesh]]\npath = \"floor.obj\"\nalbedo = [0.5, 0.5, 0.5]\nscale = [4.0, 1.0, 4.0]\n";
    let light = "[sun]\ndirection = [1.0, 1.0, 0.0]\nirradiance = [1.0, 1.0, 1.0]\n[sky]\nradiance = [0.05, 0.05, 0.05]\n";
    let occluder = "[[mesh]]\npath = \"floor.obj\"\nalbedo = [0.25, 0.25, 0.25]\n";
    let place = "scale = [0.5, 1.0, 0.5]\ntranslate = [0.0, 1.0, 0.0]\n";
    let variants = [
        ("facing up", format!("double_sided = false\n{place}"), 1.0),
        (
            "turned down",
            format!("double_sided = false\nrotate = {{ axis = [1.0, 0.0, 0.0], degrees = 180.0 }}\n{place}"),
            -1.0,
        ),
        (
            "mirrored down",
            "double_sided = false\nobject_to_world = [[0.5, 0.0, 0.0, 0.0], [0.0, -1.0, 0.0, 1.0], [0.0, 0.0, 0.5, 0.0], [0.0, 0.0, 0.0, 1.0]]\n".to_string(),
            -1.0,
        ),
        ("double-sided", place.to_string(), 0.0),
    ];
    let occluder_value = 0.25 / std::f64::consts::PI * std::f64::consts::FRAC_1_SQRT_2;
    for (what, mesh, front) in variants {
        let text = format!("{}{floor}{occluder}{mesh}{light}", head(camera));
        let desc = scene_in(&d, &text);
        let values = check_renders(&desc, shadow_oracle(front), what);
        let shadow = values.iter().filter(|&&v| v == 0.0).count();
        let seen = values.iter().filter(|&&v| v == occluder_value).count();
        eprintln!("{what}: {shadow} shadow pixels, {seen} occluder pixels");
        assert_eq!(shadow > 10, front <= 0.0, "{what}: {shadow} shadow pixels");
        assert_eq!(shadow == 0, front > 0.0, "{what}: {shadow} shadow pixels");
        assert_eq!(seen > 10, front >= 0.0, "{what}: {seen} occluder pixels");
        assert_eq!(seen == 0, front < 0.0, "{what}: {seen} occluder pixels");
    }
}

/// The emission scene as a glTF file: the quad (emission 1, black) as node 0 with
/// `node` members and material `material` members, the backdrop (emission 0.5,
/// double-sided) at z = −2 scaled by 4, and a camera at z = 6 looking down −z.
fn sided_glb(node: &str, material: &str) -> Vec<u8> {
    let mut w = GltfWriter::new();
    let pos = w.floats(
        &[
            -1.0, -1.0, 0.0, 1.0, -1.0, 0.0, 1.0, 1.0, 0.0, -1.0, 1.0, 0.0,
        ],
        "VEC3",
        3,
    );
    let idx = w.indices(&[0, 1, 2, 0, 2, 3]);
    let members = format!(
        "\"scenes\": [{{\"nodes\": [0, 1, 2]}}], \
         \"nodes\": [{{\"mesh\": 0{node}}}, {{\"mesh\": 1, \"translation\": [0.0, 0.0, -2.0], \"scale\": [4.0, 4.0, 1.0]}}, \
           {{\"camera\": 0, \"translation\": [0.0, 0.0, 6.0]}}], \
         \"meshes\": [{{\"primitives\": [{{\"attributes\": {{\"POSITION\": {pos}}}, \"indices\": {idx}, \"material\": 0}}]}}, \
           {{\"primitives\": [{{\"attributes\": {{\"POSITION\": {pos}}}, \"indices\": {idx}, \"material\": 1}}]}}], \
         \"materials\": [{{\"pbrMetallicRoughness\": {{\"baseColorFactor\": [0.0, 0.0, 0.0, 1.0]}}, \"emissiveFactor\": [1.0, 1.0, 1.0]{material}}}, \
           {{\"pbrMetallicRoughness\": {{\"baseColorFactor\": [0.0, 0.0, 0.0, 1.0]}}, \"emissiveFactor\": [0.5, 0.5, 0.5], \"doubleSided\": true}}], \
         \"cameras\": [{{\"type\": \"perspective\", \"perspective\": {{\"yfov\": 0.6, \"aspectRatio\": 1.5, \"znear\": 0.1}}}}]"
    );
    w.glb(&members)
}

/// glTF's `doubleSided` through `load_scene`: absent (false, glTF's default), the quad
/// is single-sided and seen from its front only; its node scaled by −1 in z (a negative
/// determinant reverses the winding) or turned 180° about y puts its front away from
/// the camera, which then sees the backdrop through it; `doubleSided: true` shows it
/// either way. Both tracers against the closed form; no warning.
#[test]
fn gltf_double_sided_false_loads_single_sided() {
    let d = folder("gltf");
    let turned = ", \"rotation\": [0.0, 1.0, 0.0, 0.0]";
    let variants = [
        ("doubleSided absent", "", "", 1.0),
        (
            "doubleSided false, mirrored in z",
            ", \"scale\": [1.0, 1.0, -1.0]",
            ", \"doubleSided\": false",
            -1.0,
        ),
        ("doubleSided absent, turned", turned, "", -1.0),
        (
            "doubleSided true, turned",
            turned,
            ", \"doubleSided\": true",
            0.0,
        ),
    ];
    for (what, node, material, front) in variants {
        let file = d.join("sided.glb");
        std::fs::write(&file, sided_glb(node, material)).unwrap();
        let (mut desc, warnings) =
            load_scene_with_warnings(&file).unwrap_or_else(|e| panic!("{e}"));
        assert!(warnings.is_empty(), "{what}: {warnings:?}");
        let quad = desc.meshes.iter().find(|m| m.emission.x == 1.0).unwrap();
        assert_eq!(quad.double_sided, front == 0.0, "{what}");
        assert!(desc
            .meshes
            .iter()
            .any(|m| m.double_sided && m.emission.x == 0.5));
        desc.image.width = 48;
        desc.image.height = 32;
        desc.image.spp = 1;
        let values = check_renders(&desc, emission_oracle(front, 1.0, desc.sky.x), what);
        let quad_seen = values.iter().filter(|&&v| v == 1.0).count();
        assert_eq!(
            quad_seen > 50,
            front >= 0.0,
            "{what}: {quad_seen} quad pixels"
        );
        assert_eq!(
            quad_seen == 0,
            front < 0.0,
            "{what}: {quad_seen} quad pixels"
        );
    }
}
