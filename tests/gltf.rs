//! glTF shots through the `shutter` binary (issue 12): a shot with an animated camera
//! and a moving object renders bit for bit as the scene file that writes the same keys
//! by hand, on the CPU reference and on the GPU; bad glTF files exit 2 naming the file
//! and the glTF object, and write nothing.

use std::path::{Path, PathBuf};

use shutter_core::gltf::fixture::GltfWriter;

mod bin_common;
use bin_common::{root, run, scratch, stderr};

fn dir(name: &str) -> PathBuf {
    scratch("gltf", name)
}

/// The unit quad (0,0,0), (1,0,0), (1,1,0), (0,1,0) as two triangles.
const QUAD: [f32; 12] = [0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 1.0, 1.0, 0.0, 0.0, 1.0, 0.0];
const QUAD_INDICES: [u32; 6] = [0, 1, 2, 0, 2, 3];
/// The second key time: frame 1 at 24 fps, as the file stores it (f32).
const T1: f32 = 1.0 / 24.0;
const YFOV: f32 = 0.6;

/// The shot: a static background (the quad scaled by 4 at z = −1, grey), an emissive
/// quad moving +0.5 in x from t = 0 to T1, a camera moving from (0.5, 0.5, 4) to
/// (1, 0.5, 4) over the same keys, and a directional light along −Z (the sun at +Z).
fn shot_glb() -> Vec<u8> {
    shot_glb_with([0.0, T1], "LINEAR")
}

/// [`shot_glb`] with the emissive quad's translation keyed at `object_times` by a
/// sampler of `interpolation` (the camera's keys as there).
fn shot_glb_with(object_times: [f32; 2], interpolation: &str) -> Vec<u8> {
    let mut w = GltfWriter::new();
    let pos = w.floats(&QUAD, "VEC3", 3);
    let idx = w.indices(&QUAD_INDICES);
    let t = w.floats(&[0.0, T1], "SCALAR", 1);
    let t_obj = w.floats(&object_times, "SCALAR", 1);
    let obj = w.floats(&[0.0, 0.0, 0.0, 0.5, 0.0, 0.0], "VEC3", 3);
    let cam = w.floats(&[0.5, 0.5, 4.0, 1.0, 0.5, 4.0], "VEC3", 3);
    let members = format!(
        "\"extensionsUsed\": [\"KHR_lights_punctual\"], \
         \"extensions\": {{\"KHR_lights_punctual\": {{\"lights\": [{{\"type\": \"directional\", \"color\": [1.0, 0.5, 0.25], \"intensity\": 2.0}}]}}}}, \
         \"scenes\": [{{\"nodes\": [0, 1, 2, 3]}}], \
         \"nodes\": [{{\"mesh\": 0, \"translation\": [-1.5, -1.5, -1.0], \"scale\": [4.0, 4.0, 4.0]}}, {{\"mesh\": 1}}, \
           {{\"name\": \"Cam\", \"camera\": 0, \"translation\": [0.5, 0.5, 4.0]}}, {{\"extensions\": {{\"KHR_lights_punctual\": {{\"light\": 0}}}}}}], \
         \"meshes\": [{{\"primitives\": [{{\"attributes\": {{\"POSITION\": {pos}}}, \"indices\": {idx}, \"material\": 0}}]}}, \
           {{\"primitives\": [{{\"attributes\": {{\"POSITION\": {pos}}}, \"indices\": {idx}, \"material\": 1}}]}}], \
         \"materials\": [{{\"pbrMetallicRoughness\": {{\"baseColorFactor\": [0.5, 0.5, 0.5, 1.0]}}, \"doubleSided\": true}}, \
           {{\"pbrMetallicRoughness\": {{\"baseColorFactor\": [0.25, 0.25, 0.25, 1.0]}}, \"emissiveFactor\": [1.0, 0.75, 0.5], \"doubleSided\": true}}], \
         \"cameras\": [{{\"type\": \"perspective\", \"perspective\": {{\"yfov\": {YFOV:?}, \"aspectRatio\": 1.5, \"znear\": 0.1}}}}], \
         \"animations\": [{{\"samplers\": [{{\"input\": {t_obj}, \"output\": {obj}, \"interpolation\": \"{interpolation}\"}}, {{\"input\": {t}, \"output\": {cam}}}], \
           \"channels\": [{{\"sampler\": 0, \"target\": {{\"node\": 1, \"path\": \"translation\"}}}}, {{\"sampler\": 1, \"target\": {{\"node\": 2, \"path\": \"translation\"}}}}]}}]"
    );
    w.glb(&members)
}

/// Rows of [I | t] as a scene file writes a matrix.
fn translation_rows(t: [f64; 3]) -> String {
    format!(
        "[[1.0, 0.0, 0.0, {:?}], [0.0, 1.0, 0.0, {:?}], [0.0, 0.0, 1.0, {:?}], [0.0, 0.0, 0.0, 1.0]]",
        t[0], t[1], t[2]
    )
}

/// The same shot written by hand as a scene file: the keys, the 24 fps film shutter,
/// the fov (yfov in degrees, from the same f32), the materials and the sun. The
/// background's matrix is diag(4, 4, 4) with translation (−1.5, −1.5, −1).
fn equivalent_toml(t1: f64, dx: f64) -> String {
    let fov = f64::from(YFOV).to_degrees();
    let key = |time: f64, eye: [f64; 3]| {
        format!(
            "[[camera.keys]]\ntime = {time:?}\ncamera_to_world = {}\nfov = {fov:?}\n",
            translation_rows(eye)
        )
    };
    format!(
        "[camera]\nfps = 24.0\n{}{}\
         [[mesh]]\npath = \"quad.obj\"\nalbedo = [0.5, 0.5, 0.5]\n\
         object_to_world = [[4.0, 0.0, 0.0, -1.5], [0.0, 4.0, 0.0, -1.5], [0.0, 0.0, 4.0, -1.0], [0.0, 0.0, 0.0, 1.0]]\n\
         [[mesh]]\npath = \"quad.obj\"\nalbedo = [0.25, 0.25, 0.25]\nemission = [1.0, 0.75, 0.5]\n\
         [[mesh.keys]]\ntime = 0.0\nobject_to_world = {}\n[[mesh.keys]]\ntime = {t1:?}\nobject_to_world = {}\n\
         [sun]\ndirection = [0.0, 0.0, 1.0]\nirradiance = [2.0, 1.0, 0.5]\n",
        key(0.0, [0.5, 0.5, 4.0]),
        key(t1, [1.0, 0.5, 4.0]),
        translation_rows([0.0; 3]),
        translation_rows([dx, 0.0, 0.0]),
    )
}

/// Write the shot, the OBJ quad and the scene file into `d`.
fn write_pair(d: &Path) -> (PathBuf, PathBuf) {
    let glb = d.join("shot.glb");
    std::fs::write(&glb, shot_glb()).unwrap();
    std::fs::write(
        d.join("quad.obj"),
        "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nf 1 2 3\nf 1 3 4\n",
    )
    .unwrap();
    let toml = d.join("same.toml");
    std::fs::write(&toml, equivalent_toml(f64::from(T1), 0.5)).unwrap();
    (glb, toml)
}

/// Render `scene` to `out` (48×32, 4 spp), on the CPU reference when `cpu`.
fn render(scene: &Path, out: &Path, cpu: bool) -> Vec<u8> {
    let (s, o) = (scene.display().to_string(), out.display().to_string());
    let mut args = vec!["render", &s, "--size", "48x32", "--spp", "4", "-o", &o];
    if cpu {
        args.push("--cpu");
    } else {
        args.extend(["--device", "gpu"]);
    }
    let r = run(&args);
    assert!(r.status.success(), "{}", stderr(&r));
    assert!(
        !stderr(&r).contains("no Vulkan adapter"),
        "the GPU half needs an adapter: {}",
        stderr(&r)
    );
    std::fs::read(out).unwrap()
}

#[test]
fn a_gltf_shot_renders_bit_for_bit_as_its_scene_file() {
    let d = dir("same");
    let (glb, toml) = write_pair(&d);
    for cpu in [true, false] {
        let a = render(&glb, &d.join(format!("glb-{cpu}.exr")), cpu);
        let b = render(&toml, &d.join(format!("toml-{cpu}.exr")), cpu);
        assert!(
            a == b,
            "cpu = {cpu}: the glTF shot and its scene file render differently"
        );
    }
    // The motion is seen: the same scene file with the object's second key at its
    // first renders differently.
    let still = equivalent_toml(f64::from(T1), 0.0);
    let still_toml = d.join("still.toml");
    std::fs::write(&still_toml, still).unwrap();
    let a = render(&toml, &d.join("moving.exr"), true);
    let b = render(&still_toml, &d.join("still.exr"), true);
    assert!(a != b, "the moving object leaves no trace");
}

/// A `STEP` sampler through the binary: the quad keyed at t = −1 and t = 0 holds its first
/// value until 0, the middle of frame 0's shutter [−1/96, 1/96], and jumps there. It
/// renders bit for bit as the scene file whose mesh keys jump at 0 (two keys at one
/// time), on the CPU reference and on lavapipe, and unlike the same file without the
/// jump.
#[test]
fn a_step_sampler_renders_bit_for_bit_as_a_keyed_jump() {
    let d = dir("step");
    let (_, _) = write_pair(&d);
    let glb = d.join("step.glb");
    std::fs::write(&glb, shot_glb_with([-1.0, 0.0], "STEP")).unwrap();
    let keys = |ks: &[(f64, f64)]| -> String {
        ks.iter()
            .map(|&(time, dx)| {
                format!(
                    "[[mesh.keys]]\ntime = {time:?}\nobject_to_world = {}\n",
                    translation_rows([dx, 0.0, 0.0])
                )
            })
            .collect()
    };
    let linear = equivalent_toml(f64::from(T1), 0.5);
    let own = keys(&[(0.0, 0.0), (f64::from(T1), 0.5)]);
    assert!(linear.contains(&own));
    let jump = linear.replace(&own, &keys(&[(-1.0, 0.0), (0.0, 0.0), (0.0, 0.5)]));
    let toml = d.join("jump.toml");
    std::fs::write(&toml, jump).unwrap();
    for cpu in [true, false] {
        let a = render(&glb, &d.join(format!("step-{cpu}.exr")), cpu);
        let b = render(&toml, &d.join(format!("jump-{cpu}.exr")), cpu);
        assert!(
            a == b,
            "cpu = {cpu}: the STEP shot and its keyed jump differ"
        );
    }
    let held = linear.replace(&own, &keys(&[(-1.0, 0.0), (0.0, 0.0)]));
    let held_toml = d.join("held.toml");
    std::fs::write(&held_toml, held).unwrap();
    let a = render(&toml, &d.join("jump.exr"), true);
    let b = render(&held_toml, &d.join("held.exr"), true);
    assert!(a != b, "the jump leaves no trace");
}

/// Bad glTF through the binary: exit 2, a message naming the file and the object, and
/// no output file.
#[test]
fn bad_gltf_exits_2_and_writes_nothing() {
    let d = dir("bad");
    let good = shot_glb();
    let mut lines = GltfWriter::new();
    let pos = lines.floats(&QUAD, "VEC3", 3);
    let lines_members = format!("\"nodes\": [{{\"mesh\": 0}}], \"meshes\": [{{\"primitives\": [{{\"attributes\": {{\"POSITION\": {pos}}}, \"mode\": 1}}]}}]");
    let cases: Vec<(&str, Vec<u8>, &str)> = vec![
        (
            "truncated.glb",
            good[..good.len() - 40].to_vec(),
            ": file: ",
        ),
        (
            "lines.glb",
            lines.glb(&lines_members),
            ": meshes[0].primitives[0]: ",
        ),
        (
            "nocamera.glb",
            {
                let mut w = GltfWriter::new();
                let pos = w.floats(&QUAD[..9], "VEC3", 3);
                w.glb(&format!("\"nodes\": [{{\"mesh\": 0}}], \"meshes\": [{{\"primitives\": [{{\"attributes\": {{\"POSITION\": {pos}}}}}]}}]"))
            },
            ": cameras: ",
        ),
        (
            "nobuffer.gltf",
            {
                let mut w = GltfWriter::new();
                let pos = w.floats(&QUAD[..9], "VEC3", 3);
                w.json(Some("gone.bin"), &format!("\"nodes\": [{{\"mesh\": 0}}], \"meshes\": [{{\"primitives\": [{{\"attributes\": {{\"POSITION\": {pos}}}}}]}}]")).into_bytes()
            },
            ": buffers[0]: ",
        ),
    ];
    for (name, bytes, object) in cases {
        let f = d.join(name);
        std::fs::write(&f, bytes).unwrap();
        let out = d.join(format!("{name}.png"));
        let (s, o) = (f.display().to_string(), out.display().to_string());
        let r = run(&["render", &s, "-o", &o, "--cpu"]);
        let e = stderr(&r);
        assert_eq!(r.status.code(), Some(2), "{name}: {e}");
        assert!(
            e.contains(&format!("{}{object}", f.display())),
            "{name}: {e}"
        );
        assert!(!out.exists(), "{name}: an output was written");
    }
    // A scene file naming a camera node that is absent.
    std::fs::write(d.join("shot.glb"), &good).unwrap();
    let scene = d.join("crane.toml");
    std::fs::write(&scene, "[gltf]\npath = \"shot.glb\"\ncamera = \"Crane\"\n").unwrap();
    let out = d.join("crane.png");
    let r = run(&[
        "render",
        &scene.display().to_string(),
        "-o",
        &out.display().to_string(),
        "--cpu",
    ]);
    assert_eq!(r.status.code(), Some(2), "{}", stderr(&r));
    assert!(
        stderr(&r).contains("shot.glb: nodes: no node of the scene is named `Crane`"),
        "{}",
        stderr(&r)
    );
    assert!(!out.exists());
}

/// The shipped shot (`cargo run -p shutter-core --example make-shot`): 2 s at 24 fps,
/// keyed every 6 frames from frame 1 (1/24 s) to 49; an animated camera, the moving
/// cube and three still meshes; it renders frame 1 (its default) on the CPU reference.
#[test]
fn the_shipped_shot_reads_and_renders() {
    let shot = root().join("assets/shots/shot.glb");
    let (s, warnings) = shutter_core::scene::load_scene_with_warnings(&shot).unwrap();
    assert!(warnings.is_empty(), "{warnings:?}");
    let keys = s.camera.path.keys();
    assert_eq!(keys.len(), 9);
    assert!((keys[0].time - 1.0 / 24.0).abs() < 1e-7 && (keys[8].time - 49.0 / 24.0).abs() < 1e-6);
    assert_eq!(s.meshes.len(), 4);
    assert_eq!(s.meshes.iter().filter(|m| m.motion.is_some()).count(), 1);
    assert!(s.sun.is_some());
    assert_eq!((s.image.width, s.image.height), (640, 360));
    let d = dir("shipped");
    let out = d.join("frame1.png");
    let r = run(&[
        "render",
        &shot.display().to_string(),
        "--size",
        "64x36",
        "--spp",
        "2",
        "--cpu",
        "-o",
        &out.display().to_string(),
    ]);
    assert!(r.status.success(), "{}", stderr(&r));
    assert!(out.exists());
}

/// Two moving nodes instancing one glTF mesh share one object-space tree (the sharing
/// keys on the mesh source: the same in-memory triangles), as two moving meshes of one
/// OBJ file do; a third moving node with another mesh gets its own.
#[test]
fn moving_instances_of_one_gltf_mesh_share_their_tree() {
    let d = dir("share");
    let mut w = GltfWriter::new();
    let pos = w.floats(&QUAD, "VEC3", 3);
    let idx = w.indices(&QUAD_INDICES);
    let pos2 = w.floats(&QUAD[..9], "VEC3", 3);
    let t = w.floats(&[0.0, 1.0], "SCALAR", 1);
    let v = w.floats(&[0.0, 0.0, 0.0, 1.0, 0.0, 0.0], "VEC3", 3);
    let channel = |s: usize, n: usize| {
        format!("{{\"sampler\": {s}, \"target\": {{\"node\": {n}, \"path\": \"translation\"}}}}")
    };
    let members = format!(
        "\"nodes\": [{{\"mesh\": 0}}, {{\"mesh\": 0}}, {{\"mesh\": 1}}, {{\"camera\": 0, \"translation\": [0.0, 0.0, 5.0]}}], \
         \"meshes\": [{{\"primitives\": [{{\"attributes\": {{\"POSITION\": {pos}}}, \"indices\": {idx}}}]}}, {{\"primitives\": [{{\"attributes\": {{\"POSITION\": {pos2}}}}}]}}], \
         \"cameras\": [{{\"type\": \"perspective\", \"perspective\": {{\"yfov\": 0.8, \"znear\": 0.1}}}}], \
         \"animations\": [{{\"samplers\": [{{\"input\": {t}, \"output\": {v}}}, {{\"input\": {t}, \"output\": {v}}}, {{\"input\": {t}, \"output\": {v}}}], \
           \"channels\": [{}, {}, {}]}}]",
        channel(0, 0),
        channel(1, 1),
        channel(2, 2)
    );
    let f = d.join("share.glb");
    std::fs::write(&f, w.glb(&members)).unwrap();
    let mut desc = shutter_core::scene::load_scene(&f).unwrap();
    desc.camera.shutter.open = 0.0;
    desc.camera.shutter.close = 1.0;
    let scene = shutter_render::Scene::load(&desc).unwrap();
    assert_eq!(scene.instance_count(), 3);
    assert_eq!(scene.blas_count(), 2);
}

/// `shutter path` on a glTF shot, on its own and through a `[gltf]` scene file (whose
/// `[camera]` scheme overrides the glTF's trs-slerp), prints the path of the scene file
/// that writes the same keys by hand, flags and all; and the keys are the file's: at
/// T1/2 the camera sits halfway between (0.5, 0.5, 4) and (1, 0.5, 4).
#[test]
fn path_reads_a_gltf_shot() {
    let d = dir("path");
    let (glb, toml) = write_pair(&d);
    let gltf_toml = d.join("screw.toml");
    std::fs::write(
        &gltf_toml,
        "[gltf]\npath = \"shot.glb\"\n[camera]\nscheme = \"screw\"\n",
    )
    .unwrap();
    let path = |scene: &Path, flags: &[&str]| {
        let s = scene.display().to_string();
        let mut args = vec!["path", s.as_str()];
        args.extend(flags);
        let r = run(&args);
        assert!(r.status.success(), "{args:?}: {}", stderr(&r));
        String::from_utf8(r.stdout).unwrap()
    };
    let half = format!("{:?}", f64::from(T1) / 2.0);
    for flags in [
        vec![],
        vec!["--json"],
        vec!["--scheme", "screw", "--times", "0,0.01,0.04", "--json"],
    ] {
        assert_eq!(path(&glb, &flags), path(&toml, &flags), "{flags:?}");
    }
    assert_eq!(
        path(&gltf_toml, &["--json"]),
        path(&toml, &["--scheme", "screw", "--json"])
    );
    let json: serde_json::Value =
        serde_json::from_str(&path(&glb, &["--times", &half, "--json"])).unwrap();
    assert_eq!(json["scheme"], "trs-slerp");
    let rows = &json["samples"][0]["camera_to_world"];
    for (r, want) in [0.75, 0.5, 4.0].into_iter().enumerate() {
        let got = rows[r][3].as_f64().unwrap();
        assert!((got - want).abs() < 1e-12, "row {r}: {got}");
    }
    let fov = json["samples"][0]["fov"].as_f64().unwrap();
    assert!((fov - f64::from(YFOV).to_degrees()).abs() < 1e-12, "{fov}");
}

/// The aspect rule: the camera's `aspectRatio` is 1.5, so `--size 48x48` (plain and by
/// frame) and an `[image]` of 48x48 are refused with exit 2 naming the camera object and
/// the sizes that fit, and nothing is written; `--size 48x32` and 72x48 render.
#[test]
fn a_size_of_another_shape_than_the_camera_is_refused() {
    let d = dir("aspect");
    let (glb, _) = write_pair(&d);
    let g = glb.display().to_string();
    let fits = "aspectRatio 1.5 does not fit a 48x48 image beyond rounding to whole pixels: 48x32 or 72x48 would";
    let refused = |args: &[&str], needle: &str, out: &Path| {
        let r = run(args);
        let e = stderr(&r);
        assert_eq!(r.status.code(), Some(2), "{args:?}: {e}");
        assert!(e.contains(needle), "`{needle}` not in {e}");
        assert!(e.contains(fits), "{e}");
        assert!(!out.exists(), "{args:?}: an output was written");
    };
    let out = d.join("square.png");
    let o = out.display().to_string();
    let camera = format!("--size 48x48: {g}: cameras[0] (node \"Cam\"): ");
    refused(
        &["render", &g, "--size", "48x48", "--cpu", "-o", &o],
        &camera,
        &out,
    );
    let frames = d.join("f_#.png").display().to_string();
    refused(
        &[
            "render", &g, "--size", "48x48", "--frames", "1-2", "-o", &frames,
        ],
        &camera,
        &d.join("f_1.png"),
    );
    let toml = d.join("square.toml");
    std::fs::write(
        &toml,
        "[gltf]\npath = \"shot.glb\"\n[image]\nwidth = 48\nheight = 48\n",
    )
    .unwrap();
    let located = format!(
        "{}:3:1: [image]: {g}: cameras[0] (node \"Cam\"): ",
        toml.display()
    );
    refused(
        &["render", &toml.display().to_string(), "--cpu", "-o", &o],
        &located,
        &out,
    );
    for size in ["48x32", "72x48"] {
        let out = d.join(format!("{size}.png"));
        let r = run(&[
            "render",
            &g,
            "--size",
            size,
            "--spp",
            "1",
            "--cpu",
            "-o",
            &out.display().to_string(),
        ]);
        assert!(r.status.success(), "{size}: {}", stderr(&r));
        assert!(out.exists());
    }
}

/// A STEP camera (x = 0, 1, 2 at 0, 1.5/24 and 3.1/24 s, the background quad behind):
/// frames 1 and 2 (24 fps, 180°, centred) each see one pose and render, and differ; frame
/// 3's shutter holds the cut at 3.1/24 and exits 2 naming the frame and the sampler,
/// writing nothing.
#[test]
fn a_step_camera_cuts_between_frames_and_refuses_a_cut_inside_one() {
    let d = dir("step-camera");
    let f = d.join("step.glb");
    std::fs::write(&f, step_camera_glb(&[0.0, 1.5 / 24.0, 3.1 / 24.0])).unwrap();
    let frames = |range: &str| {
        let (s, o) = (
            f.display().to_string(),
            d.join("f_#.png").display().to_string(),
        );
        run(&[
            "render",
            &s,
            "--frames",
            range,
            "--size",
            "48x32",
            "--spp",
            "2",
            "--cpu",
            "-o",
            &o,
            "--overwrite",
        ])
    };
    let r = frames("1-2");
    assert!(r.status.success(), "{}", stderr(&r));
    let (a, b) = (
        std::fs::read(d.join("f_1.png")).unwrap(),
        std::fs::read(d.join("f_2.png")).unwrap(),
    );
    assert!(a != b, "the cut between frames 1 and 2 is not seen");
    let r = frames("3");
    let e = stderr(&r);
    assert_eq!(r.status.code(), Some(2), "{e}");
    assert!(
        e.contains("frame 3") && e.contains("animations[0].samplers[0]"),
        "{e}"
    );
    assert_eq!(
        e.matches("a cut belongs between frames").count(),
        1,
        "the reason is said once: {e}"
    );
    assert!(!d.join("f_3.png").exists(), "frame 3 was written");
}

/// Frames 1 and 2 of `scene` (48×32, 2 spp) on the CPU reference or lavapipe, into `d`;
/// their files and stderr, the run asserted to exit 0.
fn frames_1_2(d: &Path, scene: &Path, cpu: bool) -> ([Vec<u8>; 2], String) {
    let stem = scene.file_stem().unwrap().to_str().unwrap();
    let o = d.join(format!("{stem}-{cpu}-#.exr"));
    let (s, o) = (scene.display().to_string(), o.display().to_string());
    let mut args = vec!["render", &s, "--frames", "1-2", "--size", "48x32"];
    args.extend(["--spp", "2", "-o", &o, "--overwrite"]);
    args.extend(if cpu {
        &["--cpu"][..]
    } else {
        &["--device", "gpu"][..]
    });
    let r = run(&args);
    let e = stderr(&r);
    assert!(r.status.success(), "{stem}: {e}");
    assert!(
        !e.contains("no Vulkan adapter"),
        "the GPU half needs an adapter: {e}"
    );
    let read = |f: u32| std::fs::read(d.join(format!("{stem}-{cpu}-{f}.exr"))).unwrap();
    ([read(1), read(2)], e)
}

/// The notice of a cut at `time` on the frame's time of frame `frame`.
fn cut_notice(frame: u32, time: f32) -> String {
    format!(
        "notice: frame {frame}: the camera cut at t = {time} s (animations[0].samplers[0]) is on the frame's time: \
         the frame sees the camera after the cut, held still from the opening until the cut\n"
    )
}

/// Blender's camera cut: a constant-interpolation camera keyed on whole frame 2, at
/// f32(2/24) (2.5e-9 s after 2/24, the middle of frame 2's centred shutter): frames 1-2
/// render (exit 0); frame 2 is the still camera at the post-cut pose (1, 0.5, 4) and
/// frame 1 the still camera at the pre-cut pose (0.5, 0.5, 4), rendered alike (the same
/// frames, size, samples and seed), bit for bit on the CPU reference and on lavapipe,
/// and frame 2 is not the pre-cut render; one notice, for frame 2, names the cut.
#[test]
fn a_camera_cut_on_a_whole_frame_shows_the_camera_after_it() {
    let d = dir("whole-frame-cut");
    let cut = d.join("cut.glb");
    let times = [0.0, 2.0 / 24.0, 4.5 / 24.0];
    std::fs::write(&cut, step_camera_glb(&times)).unwrap();
    for (x, name) in [(0.5, "pre"), (1.0, "post")] {
        std::fs::write(d.join(format!("{name}.glb")), camera_glb(x, None)).unwrap();
    }
    for cpu in [true, false] {
        let ([one, two], e) = frames_1_2(&d, &cut, cpu);
        let ([pre, _], _) = frames_1_2(&d, &d.join("pre.glb"), cpu);
        let ([_, post], _) = frames_1_2(&d, &d.join("post.glb"), cpu);
        assert!(
            two == post,
            "cpu = {cpu}: frame 2 is not the camera after the cut"
        );
        assert!(
            one == pre,
            "cpu = {cpu}: frame 1 is not the camera before the cut"
        );
        assert!(two != pre, "cpu = {cpu}: the cut is not seen");
        assert_eq!(e.matches(&cut_notice(2, times[1])).count(), 1, "{e}");
        assert_eq!(e.matches("notice: frame").count(), 1, "{e}");
    }
}

/// The case the README used to send away: a cut keyed on frame 1 under a shutter that
/// opens at the frame (`shutter_position = "start"`), at f32(1/24), 1.2e-9 s after the
/// opening 1/24: frame 1 renders as the still camera after the cut with that shutter,
/// bit for bit on the CPU reference, with one notice; frame 2 is that still camera too.
#[test]
fn a_cut_a_hair_after_a_start_shutter_opens_renders() {
    let d = dir("start-cut");
    let times = [0.0, 1.0 / 24.0, 4.5 / 24.0];
    std::fs::write(d.join("cut.glb"), step_camera_glb(&times)).unwrap();
    std::fs::write(d.join("post.glb"), camera_glb(1.0, None)).unwrap();
    for name in ["cut", "post"] {
        std::fs::write(
            d.join(format!("{name}.toml")),
            format!(
                "[gltf]\npath = \"{name}.glb\"\n[camera]\nfps = 24\nshutter_position = \"start\"\n"
            ),
        )
        .unwrap();
    }
    let (cut, e) = frames_1_2(&d, &d.join("cut.toml"), true);
    let (post, _) = frames_1_2(&d, &d.join("post.toml"), true);
    assert!(cut == post, "frames 1-2 are not the camera after the cut");
    assert_eq!(e.matches(&cut_notice(1, times[1])).count(), 1, "{e}");
    assert_eq!(e.matches("notice: frame").count(), 1, "{e}");
}

/// `shutter path` samples the camera as the scene's frame renders it: with
/// `camera.frame = 2` (centred, [1.75/24, 2.25/24]) and the cut keyed at f32(2/24), the
/// camera at 1.9/24, between the opening and the cut, is the post-cut (1, 0.5, 4), held;
/// before the shutter, at 1.5/24, it is still the pre-cut (0.5, 0.5, 4).
#[test]
fn path_samples_the_held_camera_of_the_frame() {
    let d = dir("path-cut");
    std::fs::write(
        d.join("cut.glb"),
        step_camera_glb(&[0.0, 2.0 / 24.0, 4.5 / 24.0]),
    )
    .unwrap();
    let toml = d.join("cut.toml");
    std::fs::write(&toml, "[gltf]\npath = \"cut.glb\"\n[camera]\nframe = 2\n").unwrap();
    let times = format!("{:?},{:?}", 1.5 / 24.0, 1.9 / 24.0);
    let r = run(&[
        "path",
        &toml.display().to_string(),
        "--times",
        &times,
        "--json",
    ]);
    assert!(r.status.success(), "{}", stderr(&r));
    let json: serde_json::Value = serde_json::from_slice(&r.stdout).unwrap();
    for (i, x) in [0.5, 1.0].into_iter().enumerate() {
        let got = json["samples"][i]["camera_to_world"][0][3]
            .as_f64()
            .unwrap();
        assert_eq!(got, x, "sample {i}");
    }
}

/// A glb whose camera steps through x = 0.5, 1, 1.5 at `times` (STEP translation keys)
/// before the emissive background quad.
fn step_camera_glb(times: &[f32; 3]) -> Vec<u8> {
    camera_glb(0.5, Some(times))
}

/// The emissive background quad and a camera at (x, 0.5, 4), stepping through x = 0.5,
/// 1, 1.5 at `step` (STEP translation keys) when given, else still.
fn camera_glb(x: f32, step: Option<&[f32; 3]>) -> Vec<u8> {
    let mut w = GltfWriter::new();
    let pos = w.floats(&QUAD, "VEC3", 3);
    let idx = w.indices(&QUAD_INDICES);
    let animations = match step {
        Some(times) => {
            let t = w.floats(times, "SCALAR", 1);
            let cam = w.floats(&[0.5, 0.5, 4.0, 1.0, 0.5, 4.0, 1.5, 0.5, 4.0], "VEC3", 3);
            format!(
                ", \"animations\": [{{\"samplers\": [{{\"input\": {t}, \"output\": {cam}, \"interpolation\": \"STEP\"}}], \
                 \"channels\": [{{\"sampler\": 0, \"target\": {{\"node\": 1, \"path\": \"translation\"}}}}]}}]"
            )
        }
        None => String::new(),
    };
    let members = format!(
        "\"scenes\": [{{\"nodes\": [0, 1]}}], \
         \"nodes\": [{{\"mesh\": 0, \"translation\": [-1.5, -1.5, -1.0], \"scale\": [4.0, 4.0, 4.0]}}, \
           {{\"name\": \"Cam\", \"camera\": 0, \"translation\": [{x:?}, 0.5, 4.0]}}], \
         \"meshes\": [{{\"primitives\": [{{\"attributes\": {{\"POSITION\": {pos}}}, \"indices\": {idx}, \"material\": 0}}]}}], \
         \"materials\": [{{\"emissiveFactor\": [1.0, 0.75, 0.5], \"doubleSided\": true}}], \
         \"cameras\": [{{\"type\": \"perspective\", \"perspective\": {{\"yfov\": {YFOV:?}, \"aspectRatio\": 1.5, \"znear\": 0.1}}}}]{animations}"
    );
    w.glb(&members)
}
