//! The reader against hand-computed values: hierarchy products, materials, cameras,
//! LINEAR tracks against lerp/slerp closed forms, and every bad input naming its object.

use std::path::{Path, PathBuf};

use glam::{DMat4, DQuat, DVec3};

use super::fixture::GltfWriter;
use super::{read_gltf, GltfError};
use crate::path::Pose;

/// A fresh folder for one test's files.
pub(super) fn dir(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("shutter-gltf-{}-{name}", std::process::id()));
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// Write `bytes` to `name` in the test's folder.
pub(super) fn write(dir: &Path, name: &str, bytes: &[u8]) -> PathBuf {
    let p = dir.join(name);
    std::fs::write(&p, bytes).unwrap();
    p
}

/// One triangle (0,0,0), (1,0,0), (0,1,0): positions and indices.
pub(super) fn triangle(w: &mut GltfWriter) -> (usize, usize) {
    let pos = w.floats(&[0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0, 0.0], "VEC3", 3);
    let idx = w.indices(&[0, 1, 2]);
    (pos, idx)
}

pub(super) const CAMERA: &str = "\"cameras\": [{\"type\": \"perspective\", \"perspective\": {\"yfov\": 0.5, \"aspectRatio\": 1.5, \"znear\": 0.1}}]";

pub(super) fn err(file: &Path, camera: Option<&str>) -> GltfError {
    match read_gltf(file, camera) {
        Err(e) => e,
        Ok(_) => panic!("{} accepted", file.display()),
    }
}

/// Three levels, TRS and matrix mixed: the world matrix is the hand-made product
/// T(1,2,3) · Rz(90°) · S(2), so the vertex (1,0,0) lands at (1,4,3).
#[test]
fn three_level_hierarchy_is_the_product() {
    let d = dir("hierarchy");
    let mut w = GltfWriter::new();
    let (pos, idx) = triangle(&mut w);
    let h = std::f32::consts::FRAC_1_SQRT_2;
    let members = format!(
        "\"scene\": 0, \"scenes\": [{{\"nodes\": [0]}}], \"nodes\": [\
         {{\"translation\": [1.0, 2.0, 3.0], \"children\": [1]}}, \
         {{\"rotation\": [0.0, 0.0, {h:?}, {h:?}], \"children\": [2]}}, \
         {{\"matrix\": [2.0,0.0,0.0,0.0, 0.0,2.0,0.0,0.0, 0.0,0.0,2.0,0.0, 0.0,0.0,0.0,1.0], \"mesh\": 0}}], \
         \"meshes\": [{{\"primitives\": [{{\"attributes\": {{\"POSITION\": {pos}}}, \"indices\": {idx}}}]}}]"
    );
    let f = write(&d, "h.glb", &w.glb(&members));
    let shot = read_gltf(&f, None).unwrap();
    assert_eq!(shot.meshes.len(), 1);
    let m = shot.meshes[0].world_from_object;
    let rz = DMat4::from_cols_array(&[
        0.0, 1.0, 0.0, 0.0, -1.0, 0.0, 0.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0, 1.0,
    ]);
    let want = DMat4::from_translation(DVec3::new(1.0, 2.0, 3.0))
        * rz
        * DMat4::from_scale(DVec3::splat(2.0));
    assert!(m.abs_diff_eq(want, 1e-7), "{m:?}\n{want:?}");
    let p = m.transform_point3(DVec3::X);
    assert!((p - DVec3::new(1.0, 4.0, 3.0)).length() < 1e-6, "{p}");
    assert!(shot.meshes[0].motion.is_none());
    assert!(shot.camera.is_none());
}

/// A scene of one mesh node (`mesh_node`, JSON members of node 0 besides `mesh`), a
/// camera node named "Cam" and `extra` top-level members.
pub(super) fn simple(w: &mut GltfWriter, mesh_node: &str, prim_extra: &str, extra: &str) -> String {
    let (pos, idx) = triangle(w);
    format!(
        "\"scenes\": [{{\"nodes\": [0, 1]}}], \"nodes\": [{{\"mesh\": 0{mesh_node}}}, \
         {{\"name\": \"Cam\", \"camera\": 0, \"translation\": [0.0, 0.0, 5.0]}}], \
         \"meshes\": [{{\"primitives\": [{{\"attributes\": {{\"POSITION\": {pos}}}, \"indices\": {idx}{prim_extra}}}]}}], \
         {CAMERA}{extra}"
    )
}

#[test]
fn materials_and_their_warnings() {
    let d = dir("materials");
    let mut w = GltfWriter::new();
    let members = simple(
        &mut w,
        "",
        ", \"material\": 0",
        ", \"extensionsUsed\": [\"KHR_materials_emissive_strength\"], \"textures\": [{\"source\": 0}], \"images\": [{\"uri\": \"absent.png\"}], \
         \"materials\": [{\"pbrMetallicRoughness\": {\"baseColorFactor\": [0.25, 0.5, 0.75, 0.5], \"baseColorTexture\": {\"index\": 0}}, \
         \"emissiveFactor\": [1.0, 0.5, 0.0], \"extensions\": {\"KHR_materials_emissive_strength\": {\"emissiveStrength\": 4.0}}}]",
    );
    let f = write(&d, "m.glb", &w.glb(&members));
    let shot = read_gltf(&f, None).unwrap();
    let m = &shot.meshes[0];
    assert_eq!(m.albedo, DVec3::new(0.25, 0.5, 0.75));
    assert_eq!(m.emission, DVec3::new(4.0, 2.0, 0.0));
    // `doubleSided` absent: false (glTF 2.0 §3.9.5), read without a warning.
    assert!(!m.double_sided);
    assert_eq!(shot.warnings.len(), 1, "{:?}", shot.warnings);
    assert!(
        shot.warnings[0].contains("materials[0].baseColorTexture"),
        "{:?}",
        shot.warnings
    );
    // No material: glTF's default, white and single-sided (§3.9.6: every default).
    let mut w = GltfWriter::new();
    let members = simple(&mut w, "", "", "");
    let shot = read_gltf(&write(&d, "d.glb", &w.glb(&members)), None).unwrap();
    assert_eq!(
        (
            shot.meshes[0].albedo,
            shot.meshes[0].emission,
            shot.meshes[0].double_sided
        ),
        (DVec3::ONE, DVec3::ZERO, false)
    );
    assert!(shot.warnings.is_empty(), "{:?}", shot.warnings);
    // `doubleSided` given either way is taken as written.
    for sided in [true, false] {
        let mut w = GltfWriter::new();
        let members = simple(
            &mut w,
            "",
            ", \"material\": 0",
            &format!(", \"materials\": [{{\"doubleSided\": {sided}}}]"),
        );
        let shot = read_gltf(&write(&d, "s.glb", &w.glb(&members)), None).unwrap();
        assert_eq!(shot.meshes[0].double_sided, sided);
        assert!(shot.warnings.is_empty(), "{:?}", shot.warnings);
    }
}

#[test]
fn camera_first_or_by_name_and_the_sun() {
    let d = dir("camera");
    let mut w = GltfWriter::new();
    let members = simple(
        &mut w,
        "",
        "",
        ", \"extensionsUsed\": [\"KHR_lights_punctual\"], \"extensions\": {\"KHR_lights_punctual\": {\"lights\": [\
         {\"type\": \"point\", \"intensity\": 3.0}, {\"type\": \"directional\", \"color\": [1.0, 0.5, 0.25], \"intensity\": 2.0}]}}",
    );
    // Light nodes: a point light, and a directional one turned 90° about x (its +Z,
    // toward the light, becomes −Y... i.e. Rx(90°)·Z = −Y).
    let h = std::f32::consts::FRAC_1_SQRT_2;
    let members = members.replace(
        "\"scenes\": [{\"nodes\": [0, 1]}], \"nodes\": [",
        &format!("\"scenes\": [{{\"nodes\": [0, 1, 2, 3]}}], \"nodes\": [{{\"extensions\": {{\"KHR_lights_punctual\": {{\"light\": 0}}}}}}, {{\"rotation\": [{h:?}, 0.0, 0.0, {h:?}], \"extensions\": {{\"KHR_lights_punctual\": {{\"light\": 1}}}}}}, "),
    );
    // Node indices moved by two: the mesh is node 2, the camera node 3.
    let f = write(&d, "c.glb", &w.glb(&members));
    let shot = read_gltf(&f, None).unwrap();
    let cam = shot.camera.as_ref().unwrap();
    assert_eq!(cam.node, 3);
    assert_eq!(cam.aspect_ratio, Some(1.5));
    assert_eq!(cam.keys.len(), 1);
    assert_eq!(cam.keys[0].fov_deg, f64::from(0.5f32).to_degrees());
    let Pose::Matrix(m) = cam.keys[0].pose else {
        panic!()
    };
    assert_eq!(m, DMat4::from_translation(DVec3::new(0.0, 0.0, 5.0)));
    let sun = shot.sun.unwrap();
    assert!(
        (sun.direction - DVec3::NEG_Y).length() < 1e-7,
        "{}",
        sun.direction
    );
    assert_eq!(sun.irradiance, DVec3::new(2.0, 1.0, 0.5));
    assert_eq!(shot.warnings.len(), 1, "{:?}", shot.warnings);
    assert!(
        shot.warnings[0].contains("KHR_lights_punctual.lights[0] (nodes[0])")
            && shot.warnings[0].contains("point")
    );
    assert_eq!(read_gltf(&f, Some("Cam")).unwrap().camera.unwrap().node, 3);
    let e = err(&f, Some("Nobody"));
    assert_eq!(e.object, "nodes");
    assert!(
        e.to_string()
            .starts_with(&format!("{}: nodes: no node", f.display())),
        "{e}"
    );
    assert!(e.message.contains("`Nobody`"), "{e}");
}

/// Key times 0, 1 (translation 0 → (2,0,0)) and 0, 2 (rotation identity → 90° about y,
/// the second key written on the opposite hemisphere, as −q): the path is trs-slerp
/// through {0, 1, 2}; at t = 0.5 the translation is (1,0,0) and the rotation 22.5°, at
/// t = 1.5 the translation holds (2,0,0) and the rotation is 67.5°, the shorter way.
#[test]
fn linear_tracks_lerp_and_slerp_the_shorter_arc() {
    let d = dir("linear");
    let mut w = GltfWriter::new();
    let t01 = w.floats(&[0.0, 1.0], "SCALAR", 1);
    let t02 = w.floats(&[0.0, 2.0], "SCALAR", 1);
    let tr = w.floats(&[0.0, 0.0, 0.0, 2.0, 0.0, 0.0], "VEC3", 3);
    let h = std::f32::consts::FRAC_1_SQRT_2;
    let rot = w.floats(&[0.0, 0.0, 0.0, 1.0, 0.0, -h, 0.0, -h], "VEC4", 4);
    let members = simple(
        &mut w,
        "",
        "",
        &format!(", \"animations\": [{{\"samplers\": [{{\"input\": {t01}, \"output\": {tr}}}, {{\"input\": {t02}, \"output\": {rot}, \"interpolation\": \"LINEAR\"}}], \
          \"channels\": [{{\"sampler\": 0, \"target\": {{\"node\": 0, \"path\": \"translation\"}}}}, {{\"sampler\": 1, \"target\": {{\"node\": 0, \"path\": \"rotation\"}}}}]}}]"),
    );
    let f = write(&d, "l.glb", &w.glb(&members));
    let shot = read_gltf(&f, None).unwrap();
    let path = shot.meshes[0].motion.as_ref().expect("a moving mesh");
    assert_eq!(path.key_matrices().len(), 3);
    for (t, x, deg) in [
        (0.0, 0.0, 0.0),
        (0.5, 1.0, 22.5),
        (1.0, 2.0, 45.0),
        (1.5, 2.0, 67.5),
        (2.0, 2.0, 90.0),
    ] {
        let m = path.world_from_object(t);
        let want = DMat4::from_rotation_translation(
            DQuat::from_rotation_y(f64::to_radians(deg)),
            DVec3::new(x, 0.0, 0.0),
        );
        assert!(m.abs_diff_eq(want, 1e-7), "t = {t}: {m:?}\nwant {want:?}");
    }
    assert_eq!(shot.start_time, 0.0);
}

/// A file with one animation of node 0's translation over `times` with `values`
/// (sampler `interp`); returns the `.glb` bytes.
pub(super) fn animated(times: &[f32], values: &[f32], interp: &str) -> Vec<u8> {
    let mut w = GltfWriter::new();
    let t = w.floats(times, "SCALAR", 1);
    let v = w.floats(values, "VEC3", 3);
    let members = simple(
        &mut w,
        "",
        "",
        &format!(", \"animations\": [{{\"samplers\": [{{\"input\": {t}, \"output\": {v}, \"interpolation\": \"{interp}\"}}], \
          \"channels\": [{{\"sampler\": 0, \"target\": {{\"node\": 0, \"path\": \"translation\"}}}}]}}]"),
    );
    w.glb(&members)
}

/// Every bad input is a [`GltfError`] whose message starts with the file and names the
/// glTF object at fault.
#[test]
fn bad_inputs_name_the_file_and_the_object() {
    let d = dir("bad");
    let check = |name: &str, bytes: &[u8], object: &str, needle: &str| {
        let f = write(&d, name, bytes);
        let e = err(&f, None);
        assert_eq!(e.object, object, "{name}: {e}");
        assert!(e.message.contains(needle), "{name}: {e}");
        assert!(
            e.to_string()
                .starts_with(&format!("{}: {object}: ", f.display())),
            "{e}"
        );
    };
    // Truncated .glb: half of a valid file.
    let mut w = GltfWriter::new();
    let members = simple(&mut w, "", "", "");
    let good = w.glb(&members);
    check(
        "truncated.glb",
        &good[..good.len() / 2],
        "file",
        "truncated",
    );
    check("tiny.glb", &good[..7], "file", "truncated");
    // A buffer whose file is absent.
    let mut w = GltfWriter::new();
    let members = simple(&mut w, "", "", "");
    check(
        "nobuf.gltf",
        w.json(Some("absent.bin"), &members).as_bytes(),
        "buffers[0]",
        "absent.bin",
    );
    // A buffer shorter than its byteLength.
    let mut w = GltfWriter::new();
    let members = simple(&mut w, "", "", "");
    write(&d, "short.bin", &w.bin()[..8]);
    check(
        "short.gltf",
        w.json(Some("short.bin"), &members).as_bytes(),
        "buffers[0]",
        "byteLength",
    );
    // An accessor reaching past its view: 100 positions in a 36-byte view.
    let mut w = GltfWriter::new();
    let _ = triangle(&mut w);
    let far = w.raw_accessor("{\"bufferView\": 0, \"componentType\": 5126, \"count\": 100, \"type\": \"VEC3\", \"min\": [0.0, 0.0, 0.0], \"max\": [1.0, 1.0, 0.0]}");
    let members = format!("\"nodes\": [{{\"mesh\": 0}}], \"meshes\": [{{\"primitives\": [{{\"attributes\": {{\"POSITION\": {far}}}}}]}}]");
    check(
        "range.glb",
        &w.glb(&members),
        &format!("accessors[{far}]"),
        "out of range",
    );
    // An index past the vertices.
    let mut w = GltfWriter::new();
    let pos = w.floats(&[0.0; 9], "VEC3", 3);
    let idx = w.indices(&[0, 1, 3]);
    let members = format!("\"nodes\": [{{\"mesh\": 0}}], \"meshes\": [{{\"primitives\": [{{\"attributes\": {{\"POSITION\": {pos}}}, \"indices\": {idx}}}]}}]");
    check(
        "index.glb",
        &w.glb(&members),
        &format!("accessors[{idx}]"),
        "index 3",
    );
    // A primitive of lines.
    let mut w = GltfWriter::new();
    let members = simple(&mut w, "", ", \"mode\": 1", "");
    check(
        "lines.glb",
        &w.glb(&members),
        "meshes[0].primitives[0]",
        "TRIANGLES",
    );
    // NaN in a key time and in a key value.
    check(
        "nan-time.glb",
        &animated(&[0.0, f32::NAN], &[0.0; 6], "LINEAR"),
        "animations[0].samplers[0]",
        "not finite",
    );
    check(
        "nan-value.glb",
        &animated(&[0.0, 1.0], &[0.0, 0.0, 0.0, 1.0, f32::NAN, 0.0], "LINEAR"),
        "animations[0].samplers[0]",
        "not finite",
    );
    check(
        "order.glb",
        &animated(&[1.0, 0.5], &[0.0; 6], "LINEAR"),
        "animations[0].samplers[0]",
        "strictly increase",
    );
    // A CUBICSPLINE output of one value a key instead of three.
    check(
        "cubic.glb",
        &animated(&[0.0, 1.0], &[0.0; 6], "CUBICSPLINE"),
        "animations[0].samplers[0]",
        "needs 3 × 2",
    );
    // An extension required but not read.
    let mut w = GltfWriter::new();
    let members = simple(&mut w, "", "", ", \"extensionsUsed\": [\"KHR_draco_mesh_compression\"], \"extensionsRequired\": [\"KHR_draco_mesh_compression\"]");
    check(
        "draco.glb",
        &w.glb(&members),
        "extensionsRequired[0]",
        "Unsupported extension \"KHR_draco_mesh_compression\"",
    );
    // Not JSON at all.
    check("junk.gltf", b"{ not json", "file", "JSON");
    // An absent file.
    let e = err(&d.join("absent.glb"), None);
    assert_eq!(e.object, "file");
    assert!(e.message.contains("cannot read"), "{e}");
}

/// A camera named but without a camera is refused naming the node; a moving mesh
/// under an animated node now moves with it (tests_anim.rs checks how).
#[test]
fn composed_motion_and_a_cameraless_node_are_refused() {
    let d = dir("composed");
    let f = write(
        &d,
        "ok.glb",
        &animated(&[0.0, 1.0], &[0.0, 0.0, 0.0, 1.0, 0.0, 0.0], "LINEAR"),
    );
    assert!(read_gltf(&f, None).unwrap().meshes[0].motion.is_some());
    let e = err(&f, Some("Nothing"));
    assert_eq!(e.object, "nodes");
    let mut w = GltfWriter::new();
    let members = simple(&mut w, ", \"name\": \"Box\"", "", "");
    let f = write(&d, "box.glb", &w.glb(&members));
    let e = err(&f, Some("Box"));
    assert_eq!(
        (e.object.as_str(), e.message.as_str()),
        ("nodes[0]", "`Box` has no camera")
    );
}
