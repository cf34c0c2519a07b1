//! Writes `assets/shots/shot.glb`, the shipped glTF shot: 2 s at 24 fps (frames 1–49,
//! key times f/24 s as Blender writes them), a camera trucking right and pushing in, a
//! cube that slides across a ground plane while spinning a full turn about its vertical
//! axis, two still pillars, and a low sun. Geometry is generated here (no third-party
//! assets); every animation is `LINEAR`, keyed every 6 frames.
//!
//! `cargo run -p shutter-core --example make-shot [OUT]` (default
//! `assets/shots/shot.glb`, relative to the current folder).

use std::f32::consts::TAU;

use shutter_core::gltf::fixture::GltfWriter;

/// An axis-aligned box from `lo` to `hi`: 8 corners, 12 triangles (counter-clockwise
/// seen from outside).
fn cuboid(lo: [f32; 3], hi: [f32; 3]) -> (Vec<f32>, Vec<u32>) {
    let mut p = Vec::new();
    for i in 0..8u32 {
        p.push(if i & 1 == 0 { lo[0] } else { hi[0] });
        p.push(if i & 2 == 0 { lo[1] } else { hi[1] });
        p.push(if i & 4 == 0 { lo[2] } else { hi[2] });
    }
    let faces = [
        [0, 2, 3, 1], // −z
        [4, 5, 7, 6], // +z
        [0, 1, 5, 4], // −y
        [2, 6, 7, 3], // +y
        [0, 4, 6, 2], // −x
        [1, 3, 7, 5], // +x
    ];
    let idx = faces
        .iter()
        .flat_map(|f| [f[0], f[1], f[2], f[0], f[2], f[3]])
        .collect();
    (p, idx)
}

fn main() {
    let out = std::env::args()
        .nth(1)
        .unwrap_or_else(|| "assets/shots/shot.glb".into());
    let mut w = GltfWriter::new();
    let (cube_p, cube_i) = cuboid([-0.5, -0.5, -0.5], [0.5, 0.5, 0.5]);
    let cube = (w.floats(&cube_p, "VEC3", 3), w.indices(&cube_i));
    let (ground_p, ground_i) = cuboid([-8.0, -0.1, -8.0], [8.0, 0.0, 8.0]);
    let ground = (w.floats(&ground_p, "VEC3", 3), w.indices(&ground_i));
    let (pillar_p, pillar_i) = cuboid([-0.3, 0.0, -0.3], [0.3, 2.5, 0.3]);
    let pillar = (w.floats(&pillar_p, "VEC3", 3), w.indices(&pillar_i));

    // Keys every 6 frames from frame 1 to 49.
    let frames: Vec<f32> = (0..=8).map(|k| 1.0 + 6.0 * k as f32).collect();
    let times: Vec<f32> = frames.iter().map(|f| f / 24.0).collect();
    let u = |f: f32| (f - 1.0) / 48.0; // 0 → 1 over the shot
    let t = w.floats(&times, "SCALAR", 1);
    let cube_t: Vec<f32> = frames
        .iter()
        .flat_map(|&f| [-2.5 + 5.0 * u(f), 0.5, 0.0])
        .collect();
    let cube_r: Vec<f32> = frames
        .iter()
        .flat_map(|&f| {
            let half = 0.5 * TAU * u(f);
            // Written with w ≥ 0 as exporters do: from 180° on, the key is −q.
            let (s, c) = half.sin_cos();
            if c < 0.0 {
                [0.0, -s, 0.0, -c]
            } else {
                [0.0, s, 0.0, c]
            }
        })
        .collect();
    let cam_t: Vec<f32> = frames
        .iter()
        .flat_map(|&f| [-1.0 + 2.0 * u(f), 1.6, 7.0 - 1.5 * u(f)])
        .collect();
    let (ct, cr, camt) = (
        w.floats(&cube_t, "VEC3", 3),
        w.floats(&cube_r, "VEC4", 4),
        w.floats(&cam_t, "VEC3", 3),
    );
    // The camera looks slightly down: −8° about x.
    let (s, c) = (-8f32.to_radians() * 0.5).sin_cos();
    let prim = |m: (usize, usize), mat: usize| {
        format!(
            "{{\"primitives\": [{{\"attributes\": {{\"POSITION\": {}}}, \"indices\": {}, \"material\": {mat}}}]}}",
            m.0, m.1
        )
    };
    let members = format!(
        "\"extensionsUsed\": [\"KHR_lights_punctual\"], \
         \"extensions\": {{\"KHR_lights_punctual\": {{\"lights\": [{{\"name\": \"Sun\", \"type\": \"directional\", \"color\": [1.0, 0.95, 0.85], \"intensity\": 3.0}}]}}}}, \
         \"scene\": 0, \"scenes\": [{{\"name\": \"Shot\", \"nodes\": [0, 1, 2, 3, 4, 5]}}], \
         \"nodes\": [\
           {{\"name\": \"Ground\", \"mesh\": 0}}, \
           {{\"name\": \"Cube\", \"mesh\": 1, \"translation\": [-2.5, 0.5, 0.0]}}, \
           {{\"name\": \"PillarL\", \"mesh\": 2, \"translation\": [-2.0, 0.0, -2.0]}}, \
           {{\"name\": \"PillarR\", \"mesh\": 2, \"translation\": [2.5, 0.0, -1.5]}}, \
           {{\"name\": \"Camera\", \"camera\": 0, \"translation\": [-1.0, 1.6, 7.0], \"rotation\": [{s:?}, 0.0, 0.0, {c:?}]}}, \
           {{\"name\": \"SunNode\", \"rotation\": [-0.4, 0.3, 0.1, 0.86], \"extensions\": {{\"KHR_lights_punctual\": {{\"light\": 0}}}}}}], \
         \"meshes\": [{}, {}, {}], \
         \"materials\": [\
           {{\"name\": \"Ground\", \"pbrMetallicRoughness\": {{\"baseColorFactor\": [0.6, 0.6, 0.55, 1.0]}}, \"doubleSided\": true}}, \
           {{\"name\": \"Cube\", \"pbrMetallicRoughness\": {{\"baseColorFactor\": [0.8, 0.25, 0.1, 1.0]}}, \"doubleSided\": true}}, \
           {{\"name\": \"Pillar\", \"pbrMetallicRoughness\": {{\"baseColorFactor\": [0.3, 0.45, 0.7, 1.0]}}, \"doubleSided\": true}}], \
         \"cameras\": [{{\"name\": \"Camera\", \"type\": \"perspective\", \"perspective\": {{\"yfov\": 0.6, \"aspectRatio\": 1.7777778, \"znear\": 0.1}}}}], \
         \"animations\": [{{\"name\": \"Shot\", \"samplers\": [\
             {{\"input\": {t}, \"output\": {ct}}}, {{\"input\": {t}, \"output\": {cr}}}, {{\"input\": {t}, \"output\": {camt}}}], \
           \"channels\": [\
             {{\"sampler\": 0, \"target\": {{\"node\": 1, \"path\": \"translation\"}}}}, \
             {{\"sampler\": 1, \"target\": {{\"node\": 1, \"path\": \"rotation\"}}}}, \
             {{\"sampler\": 2, \"target\": {{\"node\": 4, \"path\": \"translation\"}}}}]}}]",
        prim(ground, 0),
        prim(cube, 1),
        prim(pillar, 2),
    );
    std::fs::write(&out, w.glb(&members)).unwrap_or_else(|e| panic!("cannot write {out}: {e}"));
    println!("wrote {out}");
}
