//! Shared by the moving-mesh tests (CPU and GPU): scenes with moving teapots and a
//! brute-force oracle that places every mesh at a ray's exact f64 time.
#![allow(dead_code)]

use std::path::{Path, PathBuf};

use glam::{DMat4, DQuat, DVec3};
use shutter_core::scene::{parse_scene, FrameTable, SceneDesc, WindowTable};
use shutter_core::{CameraTable, Lookup, Scheme, TransformKey, TransformPath};
use shutter_render::layout::{TraceHit, TraceRay};
use shutter_render::sampling::{sample_1d, sample_2d, DIM_PIXEL, DIM_TIME};
use shutter_render::twin::CameraTwin;
use shutter_render::{mesh_triangles, FrameCamera, Image, Scene};

pub fn meshes() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("assets/meshes")
}

pub fn scene(text: &str) -> SceneDesc {
    let text = text.replace("MESHES", &meshes().display().to_string());
    parse_scene(&text, Path::new("moving.toml")).unwrap_or_else(|e| panic!("{e}"))
}

/// A static camera; a teapot translating, one spinning 360° about y in four keys, one
/// scaling; all three share one OBJ file (one object-space BVH).
pub const THREE_MOVERS: &str = r#"
[image]
width = 96
height = 64
spp = 1

[camera]
scheme = "trs-slerp"
shutter = [0.0, 1.0]   # one camera key: the default shutter would be [0, 0]
[[camera.keys]]
time = 0.0
eye = [0.0, 0.5, 9.0]
look = [0.0, 0.0, 0.0]
up = [0.0, 1.0, 0.0]
fov = 45.0

[[mesh]]
path = "MESHES/teapot.obj"
[[mesh.keys]]
time = 0.0
scale = [0.12, 0.12, 0.12]
translate = [-3.5, 1.2, 0.0]
[[mesh.keys]]
time = 1.0
scale = [0.12, 0.12, 0.12]
translate = [-1.5, 1.6, 0.0]

[[mesh]]
path = "MESHES/teapot.obj"
scheme = "trs-slerp"
[[mesh.keys]]
time = 0.0
scale = [0.13, 0.13, 0.13]
translate = [1.8, 0.9, 0.0]
[[mesh.keys]]
time = 0.3333333333333333
scale = [0.13, 0.13, 0.13]
rotate = { axis = [0.0, 1.0, 0.0], degrees = 120.0 }
translate = [1.8, 0.9, 0.0]
[[mesh.keys]]
time = 0.6666666666666666
scale = [0.13, 0.13, 0.13]
rotate = { axis = [0.0, 1.0, 0.0], degrees = 240.0 }
translate = [1.8, 0.9, 0.0]
[[mesh.keys]]
time = 1.0
scale = [0.13, 0.13, 0.13]
rotate = { axis = [0.0, 1.0, 0.0], degrees = 360.0 }
translate = [1.8, 0.9, 0.0]

[[mesh]]
path = "MESHES/teapot.obj"
[[mesh.keys]]
time = 0.0
scale = [0.06, 0.06, 0.06]
translate = [0.0, -1.6, 1.0]
[[mesh.keys]]
time = 1.0
scale = [0.16, 0.12, 0.16]
translate = [0.0, -1.6, 1.0]

[[mesh]]
path = "MESHES/floor.obj"
scale = [6.0, 1.0, 6.0]
translate = [0.0, -2.5, 0.0]

[sun]
direction = [0.3, 1.0, 0.8]
irradiance = [2.0, 2.0, 2.0]
[sky]
radiance = [0.3, 0.4, 0.5]
"#;

/// A still camera looking down on 40 small cards (floor.obj's quad, 2 triangles each) on
/// an 8 × 5 grid, every card moving in its own direction by a third of its cell, every
/// third one also turning 90° about y, over a static floor: the top level over 40 boxes
/// has inner nodes six deep. Neighbours can overlap as they move, so each card has its own
/// height (0.02 apart): no exact ties, whose winner depends on the order of the search
/// (the oracle's is input order, the tracers' the top level's walk). The movers'
/// triangles are inputs 0..80.
pub fn card_grid() -> String {
    let mut text = String::from(
        r#"
[image]
width = 96
height = 64
spp = 1
[camera]
shutter = [0.0, 1.0]
[[camera.keys]]
time = 0.0
eye = [0.0, 9.0, 0.0]
look = [0.0, 0.0, 0.0]
up = [0.0, 0.0, -1.0]
fov = 45.0
"#,
    );
    for i in 0..40 {
        let (c, r) = (f64::from(i % 8), f64::from(i / 8));
        let (x, z) = ((c - 3.5) * 1.2, (r - 2.0) * 1.2);
        let a = 2.4 * f64::from(i);
        let (dx, dz) = (0.4 * a.cos(), 0.4 * a.sin());
        let turn = if i % 3 == 0 { 90.0 } else { 0.0 };
        let y = 0.02 * f64::from(i);
        let key = |time: f64, degrees: f64, x: f64, z: f64| {
            format!(
                "[[mesh.keys]]\ntime = {time:?}\nscale = [0.4, 1.0, 0.4]\nrotate = {{ axis = [0.0, 1.0, 0.0], degrees = {degrees:?} }}\ntranslate = [{x:?}, {y:?}, {z:?}]\n"
            )
        };
        text += "[[mesh]]\npath = \"MESHES/floor.obj\"\n";
        text += &key(0.0, 0.0, x, z);
        text += &key(1.0, turn, x + dx, z + dz);
    }
    text += "[[mesh]]\npath = \"MESHES/floor.obj\"\nscale = [8.0, 1.0, 6.0]\ntranslate = [0.0, -2.0, 0.0]\n[sky]\nradiance = [0.3, 0.4, 0.5]\n";
    text
}

/// Möller–Trumbore in f64: t if 0 < t < tmax.
pub fn intersect(o: DVec3, d: DVec3, t: &[DVec3; 3], tmax: f64) -> Option<f64> {
    let (e1, e2) = (t[1] - t[0], t[2] - t[0]);
    let p = d.cross(e2);
    let det = e1.dot(p);
    if det == 0.0 {
        return None;
    }
    let s = o - t[0];
    let u = s.dot(p) / det;
    let q = s.cross(e1);
    let v = d.dot(q) / det;
    let h = e2.dot(q) / det;
    (u >= 0.0 && v >= 0.0 && u + v <= 1.0 && h > 0.0 && h < tmax).then_some(h)
}

/// The oracle's verdict on one image: pixels whose sample-0 input triangle equals the
/// oracle's at the ray's time, equals it with every mesh at the shutter's opening, and
/// pixels whose oracle hit is on a mover (inputs below `movers`), of `pixels`.
pub struct Verdict {
    pub same: usize,
    pub same_at_open: usize,
    pub moving_hits: usize,
    pub pixels: usize,
}

/// Rebuild each pixel's sample-0 ray (as the render kernel and `render_cpu` do), find its
/// time, and intersect every triangle of every mesh placed at that time in f64.
impl Verdict {
    /// The oracle's verdict on a render labelled `device`: at least 99.9% of primary rays
    /// hit the oracle's primitive, the movers cover over 5% of the pixels, and placing the
    /// meshes at the shutter's opening instead (the control) agrees on under 99%.
    pub fn check(&self, device: &str) {
        let fraction = self.same as f64 / self.pixels as f64;
        let control = self.same_at_open as f64 / self.pixels as f64;
        eprintln!(
            "{device}: same primitive {} of {} ({fraction:.5}); {} on movers; {control:.5} with the meshes at the opening",
            self.same, self.pixels, self.moving_hits
        );
        assert!(
            self.moving_hits > self.pixels / 20,
            "the movers cover too little"
        );
        assert!(fraction >= 0.999, "{fraction}");
        assert!(control < 0.99, "{control}");
    }
}

/// The input index (over `desc.meshes` in order, `objects` their OBJ triangles) of the
/// nearest triangle that the world-space ray o + t·d meets with every mesh placed at
/// `time` from its f64 path; `u32::MAX` (MISS) when none.
pub fn brute_force_hit(
    desc: &SceneDesc,
    objects: &[Vec<[DVec3; 3]>],
    o: DVec3,
    d: DVec3,
    time: f64,
) -> u32 {
    brute_force_hit_with(desc, objects, o, d, time, &|_, _| None)
}

/// A placement of the meshes other than their own paths: world_from_object of mesh
/// `index` at scene time `time`, or `None` for its own.
pub type Placement<'a> = &'a dyn Fn(usize, f64) -> Option<DMat4>;

/// [`brute_force_hit`] with the meshes that `place` names placed by it.
pub fn brute_force_hit_with(
    desc: &SceneDesc,
    objects: &[Vec<[DVec3; 3]>],
    o: DVec3,
    d: DVec3,
    time: f64,
    place: Placement,
) -> u32 {
    let (mut best, mut hit, mut index) = (f64::INFINITY, u32::MAX, 0u32);
    for (mi, (mesh, tris)) in desc.meshes.iter().zip(objects).enumerate() {
        let m = place(mi, time).unwrap_or_else(|| {
            mesh.motion
                .as_ref()
                .map_or(mesh.world_from_object, |p| p.world_from_object(time))
        });
        for t in tris {
            let w = t.map(|p| m.transform_point3(p));
            if let Some(h) = intersect(o, d, &w, best) {
                (best, hit) = (h, index);
            }
            index += 1;
        }
    }
    hit
}

pub fn oracle(
    desc: &SceneDesc,
    scene: &Scene,
    camera: &FrameCamera,
    image: &Image,
    movers: u32,
) -> Verdict {
    oracle_with(desc, scene, camera, image, movers, &|_, _| None)
}

/// [`oracle`] with the meshes that `place` names placed by it ([`brute_force_hit_with`]).
pub fn oracle_with(
    desc: &SceneDesc,
    scene: &Scene,
    camera: &FrameCamera,
    image: &Image,
    movers: u32,
    place: Placement,
) -> Verdict {
    let s = &desc.image;
    let twin = CameraTwin::new(camera, scene.origin());
    let objects: Vec<_> = desc
        .meshes
        .iter()
        .map(|m| mesh_triangles(&m.source).unwrap().into_owned())
        .collect();
    let (open, close) = (desc.camera.shutter.open, desc.camera.shutter.close);
    let (mut same, mut same_at_open, mut moving_hits) = (0usize, 0usize, 0usize);
    for y in 0..s.height {
        for x in 0..s.width {
            let pixel = y * s.width + x;
            let jitter = sample_2d(pixel, 0, DIM_PIXEL, s.seed);
            let u = sample_1d(pixel, 0, DIM_TIME, s.seed);
            let w = twin.row_fraction(y, twin.warp(u));
            let ray = twin.generate_ray(
                [x as f32 + jitter[0], y as f32 + jitter[1]],
                twin.sample_row(u, y),
                s.width,
                s.height,
            );
            let time = open * (1.0 - f64::from(w)) + close * f64::from(w);
            let (o, d) = (
                ray.origin.as_dvec3() + scene.origin(),
                ray.direction.as_dvec3(),
            );
            let oracle = |time: f64| brute_force_hit_with(desc, &objects, o, d, time, place);
            let hit = oracle(time);
            let got = image.primitive[pixel as usize];
            same += usize::from(got == hit);
            same_at_open += usize::from(got == oracle(open));
            moving_hits += usize::from(hit < movers);
        }
    }
    Verdict {
        same,
        same_at_open,
        moving_hits,
        pixels: (s.width * s.height) as usize,
    }
}

/// A camera trucking from x = −1 to 1 over a teapot that moves with it (`track`) or stays
/// at x = −1... (not tracked: still at −1).
pub fn tracking_shot(track: bool) -> String {
    let object_dx = if track { 2.0 } else { 0.0 };
    format!(
        r#"
[image]
width = 64
height = 48
spp = 8
[camera]
[[camera.keys]]
time = 0.0
eye = [-1.0, 0.0, 8.0]
look = [-1.0, 0.0, 0.0]
up = [0.0, 1.0, 0.0]
fov = 40.0
[[camera.keys]]
time = 1.0
eye = [1.0, 0.0, 8.0]
look = [1.0, 0.0, 0.0]
up = [0.0, 1.0, 0.0]
fov = 40.0
[[mesh]]
path = "MESHES/teapot.obj"
[[mesh.keys]]
time = 0.0
scale = [0.1, 0.1, 0.1]
translate = [-1.0, 0.0, 0.0]
[[mesh.keys]]
time = 1.0
scale = [0.1, 0.1, 0.1]
translate = [{}, 0.0, 0.0]
[sun]
direction = [0.3, 1.0, 0.8]
irradiance = [2.0, 2.0, 2.0]
[sky]
radiance = [0.3, 0.4, 0.5]
"#,
        -1.0 + object_dx
    )
}

/// The tracking shot's still frame: the camera and the teapot at mid-shutter.
pub const STILL: &str = r#"
[image]
width = 64
height = 48
spp = 8
[camera]
[[camera.keys]]
time = 0.0
eye = [0.0, 0.0, 8.0]
look = [0.0, 0.0, 0.0]
up = [0.0, 1.0, 0.0]
fov = 40.0
[[mesh]]
path = "MESHES/teapot.obj"
scale = [0.1, 0.1, 0.1]
[sun]
direction = [0.3, 1.0, 0.8]
irradiance = [2.0, 2.0, 2.0]
[sky]
radiance = [0.3, 0.4, 0.5]
"#;

/// The eye of [`THREE_MOVERS`].
const EYE: DVec3 = DVec3::new(0.0, 0.5, 9.0);

/// The world points of a 96×64 lattice over [−4, 3] × [−2, 2] on z = 0, across the movers.
fn lattice() -> Vec<DVec3> {
    (0..64)
        .flat_map(|j| {
            (0..96).map(move |i| {
                DVec3::new(
                    -4.0 + 7.0 * i as f64 / 95.0,
                    -2.0 + 4.0 * j as f64 / 63.0,
                    0.0,
                )
            })
        })
        .collect()
}

/// Closest-hit rays of [`THREE_MOVERS`]'s eye through [`lattice`], in render space.
pub fn ray_list(scene: &Scene) -> Vec<TraceRay> {
    lattice()
        .iter()
        .map(|&p| TraceRay {
            origin: scene.to_render_space(EYE).to_array(),
            tmax: 1e30,
            direction: (p - EYE).normalize().as_vec3().to_array(),
            any_hit: 0,
        })
        .collect()
}

/// The ray list's hits (`hits` of [`ray_list`], traced by `device`) equal the brute-force
/// oracle's triangle with every mesh at the shutter's opening for ≥ 99.9% of the rays,
/// and under 99% with them at the close (the control: the movers moved), with over 5%
/// of the rays on a mover.
pub fn check_ray_list(desc: &SceneDesc, scene: &Scene, hits: &[TraceHit], device: &str) {
    let objects: Vec<_> = desc
        .meshes
        .iter()
        .map(|m| mesh_triangles(&m.source).unwrap().into_owned())
        .collect();
    let (open, close) = (desc.camera.shutter.open, desc.camera.shutter.close);
    let targets = lattice();
    assert_eq!(hits.len(), targets.len());
    let (mut at_open, mut at_close, mut on_movers) = (0usize, 0usize, 0usize);
    for (hit, &p) in hits.iter().zip(&targets) {
        let got = scene.original_index(hit.primitive);
        let d = (p - EYE).normalize();
        let first = brute_force_hit(desc, &objects, EYE, d, open);
        at_open += usize::from(got == first);
        at_close += usize::from(got == brute_force_hit(desc, &objects, EYE, d, close));
        on_movers += usize::from(first < 3 * 992);
    }
    let n = targets.len() as f64;
    eprintln!(
        "{device}: at the opening {at_open}, at the close {at_close}, on movers {on_movers} of {n}"
    );
    assert!(on_movers as f64 > 0.05 * n, "{on_movers}");
    assert!(at_open as f64 >= 0.999 * n, "{at_open}");
    assert!((at_close as f64) < 0.99 * n, "{at_close}");
}

/// A still camera over a static floor and a teapot (inputs 0..992) whose path jumps at
/// a boundary time (see [`TwoWindows`]); its own keys only make it a moving mesh.
pub const JUMPING_TEAPOT: &str = r#"
[image]
width = 96
height = 64
spp = 1
[camera]
shutter = [0.0, 1.0]
[[camera.keys]]
time = 0.0
eye = [0.0, 0.5, 7.0]
look = [0.0, 0.0, 0.0]
up = [0.0, 1.0, 0.0]
fov = 45.0
[[mesh]]
path = "MESHES/teapot.obj"
[[mesh.keys]]
time = 0.0
scale = [0.15, 0.15, 0.15]
[[mesh.keys]]
time = 1.0
scale = [0.15, 0.15, 0.15]
translate = [1.0, 0.0, 0.0]
[[mesh]]
path = "MESHES/floor.obj"
scale = [6.0, 1.0, 6.0]
translate = [0.0, -1.5, 0.0]
[sun]
direction = [0.3, 1.0, 0.8]
irradiance = [2.0, 2.0, 2.0]
[sky]
radiance = [0.3, 0.4, 0.5]
"#;

/// The jumping teapot's path: `before` over [0, boundary), `after` over [boundary, 1],
/// both keyed over the whole shutter [0, 1] (a translation and a 60° turn about y each,
/// far apart), so the teapot jumps from one to the other at the boundary. Each window
/// gets a uniform table of `entries` over its own times.
pub struct TwoWindows {
    /// The scene time of the jump.
    pub boundary: f64,
    before: TransformPath,
    after: TransformPath,
}

impl TwoWindows {
    pub fn new(boundary: f64) -> TwoWindows {
        let path = |from: DVec3, to: DVec3, turn: f64| {
            let key = |time: f64, at: DVec3, degrees: f64| TransformKey {
                time,
                world_from_object: DMat4::from_scale_rotation_translation(
                    DVec3::splat(0.15),
                    DQuat::from_rotation_y(degrees.to_radians()),
                    at,
                ),
            };
            let keys = [
                key(0.0, from, 0.0),
                key(0.5, (from + to) / 2.0, turn / 2.0),
                key(1.0, to, turn),
            ];
            TransformPath::new(Scheme::TrsSlerp, &keys).unwrap()
        };
        TwoWindows {
            boundary,
            before: path(DVec3::new(-2.2, 0.2, 0.0), DVec3::new(-1.2, 0.5, 0.0), 60.0),
            after: path(DVec3::new(1.5, -0.3, 0.5), DVec3::new(2.2, 0.0, 0.5), -60.0),
        }
    }

    /// The teapot's (mesh 0's) world_from_object at scene time `t`.
    pub fn place(&self, mesh: usize, t: f64) -> Option<DMat4> {
        let path = if t < self.boundary {
            &self.before
        } else {
            &self.after
        };
        (mesh == 0).then(|| path.world_from_object(t))
    }

    /// The two windows, each with a uniform table of `entries` under `lookup`.
    pub fn windows(&self, lookup: Lookup, entries: usize) -> Vec<WindowTable> {
        let window = |path: &TransformPath, open: f64, close: f64| WindowTable {
            open,
            close,
            table: FrameTable::Table {
                table: CameraTable::uniform(path.as_camera_path(), open, close, entries),
                lookup,
                bound_px: None,
            },
        };
        vec![
            window(&self.before, 0.0, self.boundary),
            window(&self.after, self.boundary, 1.0),
        ]
    }

    /// The scene of `desc` ([`JUMPING_TEAPOT`]) with the teapot in these windows.
    pub fn load(&self, desc: &SceneDesc, lookup: Lookup, entries: usize) -> Scene {
        Scene::load_with_windows(desc, |_, _, _| Ok(self.windows(lookup, entries)))
            .unwrap_or_else(|e| panic!("{e}"))
    }
}

/// A pixel of `desc` ([`JUMPING_TEAPOT`]) whose sample-0 ray meets the teapot placed
/// after the jump but not before it, at that ray's own time u (in [0.3, 0.7]): (pixel,
/// u). With the jump at u, that ray is exactly at the boundary.
pub fn boundary_pixel(desc: &SceneDesc) -> (u32, f32) {
    let s = &desc.image;
    let camera = FrameCamera::new(&desc.camera, s.width, s.height).unwrap();
    let twin = CameraTwin::new(&camera, desc.camera.render_origin());
    let objects: Vec<_> = desc
        .meshes
        .iter()
        .map(|m| mesh_triangles(&m.source).unwrap().into_owned())
        .collect();
    for y in 0..s.height {
        for x in 0..s.width {
            let pixel = y * s.width + x;
            let u = sample_1d(pixel, 0, DIM_TIME, s.seed);
            if !(0.3..=0.7).contains(&u) {
                continue;
            }
            let jitter = sample_2d(pixel, 0, DIM_PIXEL, s.seed);
            let ray = twin.generate_ray(
                [x as f32 + jitter[0], y as f32 + jitter[1]],
                twin.sample_row(u, y),
                s.width,
                s.height,
            );
            let o = ray.origin.as_dvec3() + desc.camera.render_origin();
            let d = ray.direction.as_dvec3();
            // Just before u the teapot is still before the jump; at u it has jumped.
            let before = TwoWindows::new(f64::from(u) + 1e-3);
            let after = TwoWindows::new(f64::from(u));
            let hit = |w: &TwoWindows| {
                brute_force_hit_with(desc, &objects, o, d, f64::from(u), &|m, t| w.place(m, t))
            };
            if hit(&after) < 992 && hit(&before) >= 992 {
                return (pixel, u);
            }
        }
    }
    panic!("no pixel sees the teapot only after the jump");
}

/// The teapot of [`JUMPING_TEAPOT`] keyed in the scene file with a jump: two keys at
/// t = 0.5 (the scene format's jump rule), so it slides left over [0, ½), then appears
/// far to the right, turned, and slides on over [½, 1]; the tables are the scene's own
/// (`auto`, one per window through `CameraDesc::object_tables`).
pub fn keyed_jump() -> String {
    let keys = |time: f64, degrees: f64, [x, y, z]: [f64; 3]| {
        format!("[[mesh.keys]]\ntime = {time:?}\nscale = [0.15, 0.15, 0.15]\nrotate = {{ axis = [0.0, 1.0, 0.0], degrees = {degrees:?} }}\ntranslate = [{x:?}, {y:?}, {z:?}]\n")
    };
    let jumping = [
        keys(0.0, 0.0, [-2.2, 0.2, 0.0]),
        keys(0.5, 0.0, [-1.4, 0.4, 0.0]),
        keys(0.5, 60.0, [1.5, -0.3, 0.5]),
        keys(1.0, 30.0, [2.2, 0.0, 0.5]),
    ]
    .concat();
    let own = "[[mesh.keys]]\ntime = 0.0\nscale = [0.15, 0.15, 0.15]\n[[mesh.keys]]\ntime = 1.0\nscale = [0.15, 0.15, 0.15]\ntranslate = [1.0, 0.0, 0.0]\n";
    assert!(JUMPING_TEAPOT.contains(own));
    JUMPING_TEAPOT.replace(own, &format!("scheme = \"trs-slerp\"\n{jumping}"))
}

/// A glTF rig (written here with `GltfWriter`) brought in by a scene file with the
/// shutter [0, ½]: a parent node translating LINEAR from x = −1.2 to 1.2 over [0, ½], its
/// child turning about z by a CUBICSPLINE rotation (identity to 90°, the file's own
/// tangents) and carrying a 4×4 grid of quads (32 triangles, the child's mesh, first in
/// the scene's meshes), over a static background grid at z = −2; a still camera at
/// (0, 0, 4), 96×64. Neither the composition nor the cubic is a keyed scheme path: the
/// mesh's path is the exact product root → node ([`shutter_core::animated`]).
pub fn rig_shot(name: &str) -> SceneDesc {
    use shutter_core::gltf::fixture::GltfWriter;
    let grid = |n: usize, size: f32, z: f32| {
        let mut pos = Vec::new();
        let mut idx = Vec::new();
        for j in 0..=n {
            for i in 0..=n {
                let s = size / n as f32;
                pos.extend([i as f32 * s - size / 2.0, j as f32 * s - size / 2.0, z]);
            }
        }
        let at = |i: usize, j: usize| (j * (n + 1) + i) as u32;
        for j in 0..n {
            for i in 0..n {
                idx.extend([at(i, j), at(i + 1, j), at(i + 1, j + 1)]);
                idx.extend([at(i, j), at(i + 1, j + 1), at(i, j + 1)]);
            }
        }
        (pos, idx)
    };
    let mut w = GltfWriter::new();
    let (pos, idx) = grid(4, 1.2, 0.0);
    let (pos, idx) = (w.floats(&pos, "VEC3", 3), w.indices(&idx));
    let (bpos, bidx) = grid(6, 8.0, -2.0);
    let (bpos, bidx) = (w.floats(&bpos, "VEC3", 3), w.indices(&bidx));
    let t = w.floats(&[0.0, 0.5], "SCALAR", 1);
    let rig = w.floats(&[-1.2, 0.0, 0.0, 1.2, 0.0, 0.0], "VEC3", 3);
    let h = std::f32::consts::FRAC_1_SQRT_2;
    // in-tangent, value, out-tangent per key (glTF 2.0 Appendix C).
    let turn = w.floats(
        &[
            0.0, 0.0, 0.0, 0.0, /**/ 0.0, 0.0, 0.0, 1.0, /**/ 0.0, 0.0, 3.0,
            -0.5, //
            0.0, 0.0, 0.5, 0.0, /**/ 0.0, 0.0, h, h, /**/ 0.0, 0.0, 0.0, 0.0,
        ],
        "VEC4",
        4,
    );
    let members = format!(
        "\"scenes\": [{{\"nodes\": [0, 2, 3]}}], \
         \"nodes\": [{{\"name\": \"Rig\", \"children\": [1]}}, {{\"name\": \"Card\", \"mesh\": 0, \"translation\": [0.3, 0.0, 0.0]}}, \
           {{\"mesh\": 1}}, {{\"name\": \"Cam\", \"camera\": 0, \"translation\": [0.0, 0.0, 4.0]}}], \
         \"meshes\": [{{\"primitives\": [{{\"attributes\": {{\"POSITION\": {pos}}}, \"indices\": {idx}, \"material\": 0}}]}}, \
           {{\"primitives\": [{{\"attributes\": {{\"POSITION\": {bpos}}}, \"indices\": {bidx}, \"material\": 0}}]}}], \
         \"materials\": [{{\"doubleSided\": true}}], \
         \"cameras\": [{{\"type\": \"perspective\", \"perspective\": {{\"yfov\": 0.9, \"aspectRatio\": 1.5, \"znear\": 0.1}}}}], \
         \"animations\": [{{\"samplers\": [{{\"input\": {t}, \"output\": {rig}}}, {{\"input\": {t}, \"output\": {turn}, \"interpolation\": \"CUBICSPLINE\"}}], \
           \"channels\": [{{\"sampler\": 0, \"target\": {{\"node\": 0, \"path\": \"translation\"}}}}, {{\"sampler\": 1, \"target\": {{\"node\": 1, \"path\": \"rotation\"}}}}]}}]"
    );
    let dir = std::env::temp_dir().join(format!("shutter-rig-{}-{name}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    std::fs::write(dir.join("rig.glb"), w.glb(&members)).unwrap();
    let text = "[gltf]\npath = \"rig.glb\"\ncamera = \"Cam\"\n[image]\nwidth = 96\nheight = 64\nspp = 1\n[camera]\nshutter = [0.0, 0.5]\n";
    let desc = parse_scene(text, &dir.join("rig.toml")).unwrap_or_else(|e| panic!("{e}"));
    assert!(
        desc.meshes[0].motion.is_some() && desc.meshes[1].motion.is_none(),
        "the card moves and comes first"
    );
    desc
}
