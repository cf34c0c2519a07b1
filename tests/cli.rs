//! End-to-end tests of the `shutter` binary: every command, and every bad input of
//! issue 4, with the exit code and the message that names the problem.
//!
//! The binary is built by `cargo test --workspace` (crates/cli has an integration test,
//! so cargo builds `target/<profile>/shutter` before running tests).

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

mod bin_common;
use bin_common::{binary, root, run, stderr};

/// A fresh folder for one test's files.
fn scratch(name: &str) -> PathBuf {
    bin_common::scratch("cli", name)
}

fn assert_bad_input(o: &Output, needles: &[&str]) {
    let err = stderr(o);
    assert_eq!(o.status.code(), Some(2), "exit code; stderr:\n{err}");
    for n in needles {
        assert!(err.contains(n), "stderr lacks `{n}`:\n{err}");
    }
    assert!(!err.contains("panicked"), "panic:\n{err}");
    assert_eq!(err.trim().lines().count(), 1, "one message:\n{err}");
}

const CAMERA: &str = r#"
[camera]
scheme = "trs-slerp"

[[camera.keys]]
time = 0.0
eye = [1.0, 1.0, 8.0]
look = [0.0, 0.0, 0.0]
up = [0.0, 1.0, 0.0]
fov = 45.0

[[camera.keys]]
time = 1.0
eye = [5.0, 1.0, 8.0]
look = [0.0, 0.0, 0.0]
up = [0.0, 1.0, 0.0]
fov = 45.0
"#;

const TRIANGLE_OBJ: &str = "v -1 -1 0\nv 1 -1 0\nv 0 1 0\nf 1 2 3\n";

/// A small scene in `dir`: one triangle mesh in front of the lab's shift camera.
fn small_scene(dir: &Path, extra: &str) -> PathBuf {
    std::fs::write(dir.join("tri.obj"), TRIANGLE_OBJ).unwrap();
    let text = format!(
        "[image]\nwidth = 24\nheight = 16\nspp = 2\n{CAMERA}\n[[mesh]]\npath = \"tri.obj\"\nalbedo = [0.8, 0.8, 0.8]\n\n[sky]\nradiance = [0.2, 0.3, 0.4]\n{extra}"
    );
    let p = dir.join("scene.toml");
    std::fs::write(&p, text).unwrap();
    p
}

fn s(p: &Path) -> &str {
    p.to_str().unwrap()
}

#[test]
fn render_writes_png_of_the_asked_size() {
    let d = scratch("render_png");
    let scene = small_scene(&d, "");
    let out = d.join("out.png");
    let o = run(&[
        "render",
        s(&scene),
        "-o",
        s(&out),
        "--size",
        "20x10",
        "--spp",
        "1",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let img = image::open(&out).unwrap();
    assert_eq!((img.width(), img.height()), (20, 10));
    let err = stderr(&o);
    assert!(err.contains("rays/s") && err.contains("entries"), "{err}");
}

#[test]
fn render_on_cpu_and_to_exr() {
    let d = scratch("render_exr");
    let scene = small_scene(&d, "");
    let out = d.join("out.exr");
    let o = run(&["render", s(&scene), "-o", s(&out), "--cpu"]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(stderr(&o).contains("CPU"), "{}", stderr(&o));
    let bytes = std::fs::read(&out).unwrap();
    assert_eq!(
        &bytes[..4],
        &[0x76, 0x2f, 0x31, 0x01],
        "OpenEXR magic number"
    );
}

#[test]
fn every_shipped_scene_parses_and_its_path_evaluates() {
    let dir = root().join("assets").join("scenes");
    let mut n = 0;
    for e in std::fs::read_dir(&dir).unwrap() {
        let p = e.unwrap().path();
        if p.extension().is_some_and(|x| x == "toml") {
            let o = run(&["path", s(&p), "--json"]);
            assert!(o.status.success(), "{}: {}", p.display(), stderr(&o));
            n += 1;
        }
    }
    assert!(n >= 7, "found {n} scenes");
}

/// `scheme = "cubic"` in a scene file and `--scheme cubic`: `path --json` names it, passes
/// through the keys and bends where trs-slerp kinks (a third key off the line).
#[test]
fn path_json_of_the_cubic_scheme() {
    let d = scratch("path_json_cubic");
    let p = d.join("cam.toml");
    let third = "\n[[camera.keys]]\ntime = 2.0\neye = [5.0, 1.0, 4.0]\nlook = [0.0, 0.0, 0.0]\nup = [0.0, 1.0, 0.0]\nfov = 45.0\n";
    std::fs::write(
        &p,
        format!("{}{third}", CAMERA.replace("trs-slerp", "cubic")),
    )
    .unwrap();
    let eyes = |extra: &[&str]| {
        let mut args = vec!["path", s(&p), "--times", "0,0.5,1,2", "--json"];
        args.extend_from_slice(extra);
        let o = run(&args);
        assert!(o.status.success(), "{}", stderr(&o));
        let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
        let eyes: Vec<[f64; 3]> = v["samples"]
            .as_array()
            .unwrap()
            .iter()
            .map(|x| {
                let m = &x["camera_to_world"];
                [0, 1, 2].map(|r| m[r][3].as_f64().unwrap())
            })
            .collect();
        (v["scheme"].as_str().unwrap().to_string(), eyes)
    };
    let (name, cubic) = eyes(&[]);
    assert_eq!(name, "cubic");
    let (name, kinked) = eyes(&["--scheme", "trs-slerp"]);
    assert_eq!(name, "trs-slerp");
    for i in [0, 2, 3] {
        assert_eq!(cubic[i], kinked[i], "a key time");
    }
    // trs-slerp is on the chord (3, 1, 8) at t = 0.5; cubic bends toward the third key.
    assert_eq!(kinked[1], [3.0, 1.0, 8.0]);
    assert!(cubic[1][2] > 8.0, "{:?}", cubic[1]);
    assert_eq!(eyes(&["--scheme", "cubic"]).1, cubic);
}

#[test]
fn path_json_has_rows_at_full_precision() {
    let d = scratch("path_json");
    let p = d.join("cam.toml");
    std::fs::write(&p, CAMERA.replace("trs-slerp", "lookat-lerp")).unwrap();
    let o = run(&["path", s(&p), "--times", "0,0.25,0.5,1.5", "--json"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert_eq!(v["scheme"], "lookat-lerp");
    let samples = v["samples"].as_array().unwrap();
    assert_eq!(samples.len(), 4);
    // lookat-lerp moves the eye on the straight line (1,1,8) → (5,1,8): the translation
    // column of row-major camera_to_world is the last entry of each row.
    for (sample, want_x) in samples.iter().zip([1.0, 2.0, 3.0, 5.0]) {
        let m = &sample["camera_to_world"];
        assert_eq!(m[0][3].as_f64().unwrap(), want_x, "{sample}");
        assert_eq!(m[1][3].as_f64().unwrap(), 1.0);
        assert_eq!(m[2][3].as_f64().unwrap(), 8.0);
        assert_eq!(m[3], serde_json::json!([0.0, 0.0, 0.0, 1.0]));
        assert_eq!(sample["fov"].as_f64().unwrap(), 45.0);
    }
    // The view direction at t = 0.5 is −(third column) = normalize((0,0,0) − (3,1,8)).
    let m = &samples[2]["camera_to_world"];
    let back = [
        m[0][2].as_f64().unwrap(),
        m[1][2].as_f64().unwrap(),
        m[2][2].as_f64().unwrap(),
    ];
    let len = (9.0f64 + 1.0 + 64.0).sqrt();
    for (b, e) in back.iter().zip([3.0, 1.0, 8.0]) {
        assert!((b - e / len).abs() < 1e-15, "{back:?}");
    }
}

#[test]
fn path_scheme_override_and_table_output() {
    let d = scratch("path_table");
    let p = d.join("cam.toml");
    std::fs::write(&p, CAMERA).unwrap();
    let o = run(&["path", s(&p), "--scheme", "matrix-lerp"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let text = String::from_utf8_lossy(&o.stdout);
    assert!(text.starts_with("scheme matrix-lerp"), "{text}");
    assert_eq!(
        text.matches("t = ").count(),
        3,
        "keys and midpoint:\n{text}"
    );
}

#[test]
fn compare_writes_a_grid_with_every_scheme() {
    let d = scratch("compare");
    let scene = small_scene(&d, "");
    let out = d.join("grid.png");
    let o = run(&["compare", s(&scene), "-o", s(&out), "--spp", "1"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let img = image::open(&out).unwrap();
    assert!(
        img.width() > 6 * 24 && img.height() > 2 * 16,
        "{}x{}",
        img.width(),
        img.height()
    );
}

#[test]
fn info_names_the_adapter() {
    let o = run(&["info"]);
    assert!(o.status.success(), "no Vulkan adapter? {}", stderr(&o));
    assert!(!o.stdout.is_empty());
}

#[test]
fn missing_and_unreadable_scene() {
    assert_bad_input(
        &run(&["render", "no/such/scene.toml"]),
        &["no/such/scene.toml"],
    );
    let d = scratch("unreadable");
    // A folder where a file is expected cannot be read as a scene (permission bits do not
    // stop root, who runs CI).
    assert_bad_input(
        &run(&["render", s(&d), "-o", s(&d.join("x.png"))]),
        &["cannot read"],
    );
    assert_bad_input(
        &run(&["path", "no/such/scene.toml"]),
        &["no/such/scene.toml"],
    );
}

#[test]
fn malformed_toml_names_file_and_line() {
    let d = scratch("malformed");
    let p = d.join("bad.toml");
    std::fs::write(&p, "[image]\nwidth = 64\nheight = = 3\n").unwrap();
    assert_bad_input(
        &run(&["render", s(&p), "-o", s(&d.join("o.png"))]),
        &["bad.toml:3:"],
    );
}

#[test]
fn key_with_both_forms_or_neither() {
    let d = scratch("forms");
    let both = CAMERA.replacen(
        "fov = 45.0",
        "fov = 45.0\ncamera_to_world = [[1.0, 0.0, 0.0, 0.0], [0.0, 1.0, 0.0, 0.0], [0.0, 0.0, 1.0, 0.0], [0.0, 0.0, 0.0, 1.0]]",
        1,
    );
    let p = d.join("both.toml");
    std::fs::write(&p, &both).unwrap();
    assert_bad_input(&run(&["path", s(&p)]), &["both.toml:", "both forms"]);
    let neither = CAMERA.replacen(
        "eye = [1.0, 1.0, 8.0]\nlook = [0.0, 0.0, 0.0]\nup = [0.0, 1.0, 0.0]\n",
        "",
        1,
    );
    let p = d.join("neither.toml");
    std::fs::write(&p, &neither).unwrap();
    assert_bad_input(&run(&["path", s(&p)]), &["neither.toml:", "no pose"]);
}

#[test]
fn keys_out_of_order_or_at_one_time() {
    let d = scratch("order");
    for (name, t) in [("order.toml", "time = -1.0"), ("same.toml", "time = 0.0")] {
        let p = d.join(name);
        let text = CAMERA.replace("time = 1.0", t);
        let line = text.lines().position(|l| l.starts_with("time")).unwrap();
        let line = line + 1 + text.lines().skip(line + 1).position(|l| l == t).unwrap() + 1;
        std::fs::write(&p, &text).unwrap();
        assert_bad_input(
            &run(&["path", s(&p)]),
            &[&format!("{name}:{line}:8:"), "strictly increase"],
        );
    }
}

#[test]
fn up_parallel_to_view() {
    let d = scratch("parallel");
    let p = d.join("up.toml");
    std::fs::write(
        &p,
        CAMERA.replacen("up = [0.0, 1.0, 0.0]", "up = [-1.0, -1.0, -8.0]", 1),
    )
    .unwrap();
    assert_bad_input(&run(&["path", s(&p)]), &["up.toml:", "parallel"]);
}

#[test]
fn alexa_on_a_180_degree_key_is_bad_input() {
    let d = scratch("alexa180");
    let p = d.join("z.toml");
    // Looking down world +z: the rotation part is 180° about y.
    std::fs::write(
        &p,
        CAMERA
            .replace("eye = [1.0, 1.0, 8.0]", "eye = [0.0, 0.0, -8.0]")
            .replace("eye = [5.0, 1.0, 8.0]", "eye = [1.0, 0.0, -8.0]"),
    )
    .unwrap();
    assert_bad_input(&run(&["path", s(&p), "--scheme", "alexa"]), &["alexa"]);
    let o = run(&["path", s(&p), "--scheme", "alexa-local"]);
    assert!(o.status.success(), "{}", stderr(&o));
}

#[test]
fn bad_sizes() {
    let d = scratch("sizes");
    let scene = small_scene(&d, "");
    let out = d.join("o.png");
    for size in ["0x10", "-3x10", "100000x10", "12"] {
        assert_bad_input(
            &run(&["render", s(&scene), "-o", s(&out), "--size", size]),
            &["--size"],
        );
    }
    for (from, to) in [
        ("width = 24", "width = 0"),
        ("height = 16", "height = -5"),
        ("width = 24", "width = 9999999"),
    ] {
        let text = std::fs::read_to_string(&scene).unwrap().replace(from, to);
        let p = d.join("sized.toml");
        std::fs::write(&p, text).unwrap();
        assert_bad_input(
            &run(&["render", s(&p), "-o", s(&out)]),
            &["sized.toml:", "image."],
        );
    }
    assert!(!out.exists());
}

#[test]
fn obj_with_no_faces_or_nan_vertices() {
    let d = scratch("obj");
    let scene = small_scene(&d, "");
    let out = d.join("o.png");
    std::fs::write(d.join("tri.obj"), "v 0 0 0\nv 1 0 0\nv 0 1 0\n").unwrap();
    assert_bad_input(&run(&["render", s(&scene), "-o", s(&out)]), &["tri.obj"]);
    std::fs::write(d.join("tri.obj"), "v 0 0 0\nv nan 0 0\nv 0 1 0\nf 1 2 3\n").unwrap();
    assert_bad_input(&run(&["render", s(&scene), "-o", s(&out)]), &["tri.obj"]);
    std::fs::remove_file(d.join("tri.obj")).unwrap();
    assert_bad_input(&run(&["render", s(&scene), "-o", s(&out)]), &["tri.obj"]);
    assert!(!out.exists());
}

#[test]
fn output_folder_missing_or_format_unknown() {
    let d = scratch("outdir");
    let scene = small_scene(&d, "");
    assert_bad_input(
        &run(&["render", s(&scene), "-o", s(&d.join("nope").join("o.png"))]),
        &["does not exist"],
    );
    assert_bad_input(
        &run(&["render", s(&scene), "-o", s(&d.join("o.jpg"))]),
        &[".png or .exr"],
    );
}

#[test]
fn failed_render_leaves_existing_output_intact() {
    let d = scratch("intact");
    let scene = small_scene(&d, "");
    let out = d.join("keep.png");
    std::fs::write(&out, b"precious").unwrap();
    std::fs::write(d.join("tri.obj"), "v 0 0 0\n").unwrap();
    let o = run(&["render", s(&scene), "-o", s(&out)]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert_eq!(std::fs::read(&out).unwrap(), b"precious");
    let leftovers: Vec<_> = std::fs::read_dir(&d)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .filter(|n| n.contains("tmp"))
        .collect();
    assert!(leftovers.is_empty(), "{leftovers:?}");
}

#[test]
fn bad_arguments() {
    let d = scratch("args");
    let scene = small_scene(&d, "");
    let o = run(&["render", s(&scene), "--scheme", "slurp"]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(stderr(&o).contains("slurp"));
    let o = run(&["render", s(&scene), "--lookup", "sideways"]);
    assert_eq!(o.status.code(), Some(2));
    assert_bad_input(&run(&["render", s(&scene), "--table", "0"]), &["--table"]);
    assert_bad_input(&run(&["render", s(&scene), "--spp", "0"]), &["--spp"]);
    let o = run(&["path", s(&scene), "--times", "0,abc"]);
    assert_eq!(o.status.code(), Some(2));
}

/// Run the binary with the Vulkan loader pointed at no driver: as a machine without one.
fn run_without_vulkan(args: &[&str]) -> Output {
    Command::new(binary())
        .args(args)
        .current_dir(root())
        .env("VK_ICD_FILENAMES", "/nonexistent/no-driver.json")
        .env("VK_DRIVER_FILES", "/nonexistent/no-driver.json")
        .output()
        .unwrap()
}

#[test]
fn no_vulkan_adapter_falls_back_to_the_cpu_with_a_notice() {
    let d = scratch("no_vulkan");
    let scene = small_scene(&d, "");
    let out = d.join("out.png");
    let o = run_without_vulkan(&["render", s(&scene), "-o", s(&out)]);
    let err = stderr(&o);
    assert!(o.status.success(), "{err}");
    assert!(err.contains("notice: no Vulkan adapter"), "{err}");
    assert!(err.contains("mesa-vulkan-drivers"), "{err}");
    assert!(err.contains("CPU reference"), "{err}");
    assert_eq!(image::open(&out).unwrap().width(), 24);
    // `info` has nothing to fall back to: a clear error, exit 1.
    let o = run_without_vulkan(&["info"]);
    assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
    assert!(stderr(&o).contains("mesa-vulkan-drivers"), "{}", stderr(&o));
}

/// A GPU render without a desktop session (no XDG_RUNTIME_DIR, as in CI or over ssh)
/// prints its one closing line and nothing that reads as a failure.
#[test]
fn a_successful_render_prints_no_error_lines() {
    let d = scratch("quiet");
    let scene = small_scene(&d, "");
    let out = d.join("q.png");
    let o = Command::new(binary())
        .args(["render", s(&scene), "-o", s(&out)])
        .current_dir(root())
        .env_remove("XDG_RUNTIME_DIR")
        .env_remove("NODEVICE_SELECT")
        .output()
        .unwrap();
    let err = stderr(&o);
    assert!(o.status.success(), "{err}");
    assert!(
        !err.contains("error:"),
        "a successful render printed:\n{err}"
    );
    assert_eq!(err.trim().lines().count(), 1, "one closing line:\n{err}");
    assert!(err.contains("wrote"), "{err}");
}

/// Issue 10: bad mesh keys are bad input located at the key (exit 2), as camera keys are.
#[test]
fn bad_mesh_keys_are_located_bad_input() {
    let d = scratch("mesh-keys");
    let keys =
        "\n[[mesh.keys]]\ntime = 0.0\n\n[[mesh.keys]]\ntime = -1.0\ntranslate = [1.0, 0.0, 0.0]\n";
    let p = small_scene(&d, keys);
    let text = std::fs::read_to_string(&p).unwrap();
    let lines: Vec<&str> = text.lines().collect();
    let line = lines.iter().rposition(|l| *l == "time = -1.0").unwrap() + 1;
    let out = d.join("o.png");
    assert_bad_input(
        &run(&["render", s(&p), "-o", s(&out)]),
        &[
            &format!("scene.toml:{line}:8:"),
            "mesh[0].keys[1].time",
            "must increase",
        ],
    );
    let p = small_scene(
        &d,
        "\n[[mesh.keys]]\ntime = 0.0\nscale = [1.0, -1.0, 1.0]\n",
    );
    assert_bad_input(
        &run(&["render", s(&p), "-o", s(&out)]),
        &["scene.toml:", "mesh[0].keys[0].scale", "positive"],
    );
}

/// Issue 10: the shipped picture of moving objects under a moving camera renders on the
/// GPU and on the CPU reference, to the same picture.
#[test]
fn moving_objects_render_on_gpu_and_cpu() {
    let d = scratch("moving");
    let scene = root().join("docs").join("pictures").join("moving.toml");
    let gpu = d.join("gpu.png");
    let cpu = d.join("cpu.png");
    let small = ["--size", "60x40", "--spp", "4"];
    let o = run(&[
        &["render", s(&scene), "-o", s(&gpu), "--device", "gpu"][..],
        &small[..],
    ]
    .concat());
    assert!(o.status.success(), "{}", stderr(&o));
    let o = run(&[
        &["render", s(&scene), "-o", s(&cpu), "--cpu"][..],
        &small[..],
    ]
    .concat());
    assert!(o.status.success(), "{}", stderr(&o));
    let (g, c) = (
        image::open(&gpu).unwrap().to_rgb8(),
        image::open(&cpu).unwrap().to_rgb8(),
    );
    let off = g
        .pixels()
        .zip(c.pixels())
        .filter(|(a, b)| (0..3).any(|k| a[k].abs_diff(b[k]) > 2))
        .count();
    assert!(
        off * 200 <= 60 * 40,
        "{off} pixels differ by more than 2/255"
    );
}

/// An area light for `small_scene`: the scene traces shadow rays.
const AREA_LIGHT: &str = "\n[[area_light]]\ncorner = [-0.5, 2.0, -0.5]\nedge_u = [1.0, 0.0, 0.0]\nedge_v = [0.0, 0.0, 1.0]\nemission = [5.0, 5.0, 5.0]\n";

/// True when `shutter info` names an adapter that runs on the CPU (lavapipe here).
fn adapter_runs_on_cpu() -> bool {
    let o = run(&["info"]);
    assert!(o.status.success(), "no Vulkan adapter? {}", stderr(&o));
    let first = String::from_utf8_lossy(&o.stdout)
        .lines()
        .next()
        .unwrap_or_default()
        .to_string();
    first.ends_with("(Cpu)")
}

/// Issue 13: `--device auto` (the default) renders a lit scene on the CPU reference when
/// the adapter runs on the CPU, with a one-line notice, to the same picture as
/// `--device cpu`; an unlit scene and `--device gpu` stay on the adapter.
#[test]
fn device_auto_picks_the_cpu_reference_for_lit_scenes_on_a_cpu_adapter() {
    let d = scratch("device_auto");
    let lit = small_scene(&d, AREA_LIGHT);
    let on_cpu = adapter_runs_on_cpu();
    let (auto, cpu, gpu) = (d.join("auto.png"), d.join("cpu.png"), d.join("gpu.png"));
    let o = run(&["render", s(&lit), "-o", s(&auto)]);
    let err = stderr(&o);
    assert!(o.status.success(), "{err}");
    let o = run(&["render", s(&lit), "-o", s(&cpu), "--device", "cpu"]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(!stderr(&o).contains("notice"), "{}", stderr(&o));
    let o = run(&["render", s(&lit), "-o", s(&gpu), "--device", "gpu"]);
    let gpu_err = stderr(&o);
    assert!(o.status.success(), "{gpu_err}");
    assert!(
        !gpu_err.contains("notice") && !gpu_err.contains("CPU reference"),
        "{gpu_err}"
    );
    let bytes = |p: &Path| std::fs::read(p).unwrap();
    if on_cpu {
        assert!(
            err.contains("notice: the only GPU adapter") && err.contains("--device gpu"),
            "{err}"
        );
        assert_eq!(
            err.trim().lines().count(),
            2,
            "a notice and the closing line:\n{err}"
        );
        assert!(err.contains("on CPU reference tracer"), "{err}");
        assert_eq!(
            bytes(&auto),
            bytes(&cpu),
            "auto rendered on the CPU reference"
        );
    } else {
        assert!(
            !err.contains("notice") && !err.contains("CPU reference"),
            "{err}"
        );
        assert_eq!(bytes(&auto), bytes(&gpu), "auto rendered on the adapter");
    }
    // Unlit: the adapter, whatever it is.
    let unlit = small_scene(&d, "");
    let o = run(&["render", s(&unlit), "-o", s(&auto)]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(
        !stderr(&o).contains("notice") && !stderr(&o).contains("CPU reference"),
        "{}",
        stderr(&o)
    );
}

/// Issue 13: `--device gpu` without an adapter is bad input (exit 2) naming the driver
/// package, and writes nothing; `--cpu` is `--device cpu` and may not be combined with
/// `--device`; an unknown device is refused.
#[test]
fn device_gpu_without_an_adapter_and_bad_device_arguments() {
    let d = scratch("device_gpu");
    let scene = small_scene(&d, "");
    let out = d.join("out.png");
    let o = run_without_vulkan(&["render", s(&scene), "-o", s(&out), "--device", "gpu"]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(
        stderr(&o).contains("--device gpu: no Vulkan adapter")
            && stderr(&o).contains("mesa-vulkan-drivers"),
        "{}",
        stderr(&o)
    );
    assert!(!out.exists());
    let o = run(&[
        "render",
        s(&scene),
        "-o",
        s(&out),
        "--cpu",
        "--device",
        "gpu",
    ]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(stderr(&o).contains("--device"), "{}", stderr(&o));
    let o = run(&["render", s(&scene), "-o", s(&out), "--device", "tpu"]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(stderr(&o).contains("tpu"), "{}", stderr(&o));
    assert!(!out.exists());
    let o = run(&[
        "compare",
        s(&scene),
        "-o",
        s(&out),
        "--spp",
        "1",
        "--device",
        "cpu",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(stderr(&o).contains("CPU reference"), "{}", stderr(&o));
}
