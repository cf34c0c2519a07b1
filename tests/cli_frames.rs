//! `shutter render --frames` through the binary (issue 12, "Frames"): every frame of a
//! range is written, a frame alone is bit for bit the same frame inside a range and the
//! plain render of that frame's shutter and seed, existing frames are left alone unless
//! `--overwrite`, bad ranges and names are refused before any work, and a failing frame
//! stops the command with its number while the frames before it stay.
//!
//! Small pictures (24×16, 2 spp) on the GPU (lavapipe here).

use std::path::{Path, PathBuf};
use std::process::Output;

mod bin_common;
use bin_common::{run, stderr};
use shutter_core::scene::frame_seed;

fn scratch(name: &str) -> PathBuf {
    bin_common::scratch("cli_frames", name)
}

fn s(p: &Path) -> &str {
    p.to_str().unwrap()
}

/// A triangle seen by a camera trucking 4 units in 1 s (frames 0..=24 at 24 fps: about
/// 0.08 units of blur a frame), seed 3; `camera` goes into `[camera]`.
fn scene(dir: &Path, camera: &str) -> PathBuf {
    std::fs::write(
        dir.join("tri.obj"),
        "v -1 -1 0\nv 1 -1 0\nv 0 1 0\nf 1 2 3\n",
    )
    .unwrap();
    let key = |t: f64, x: f64| {
        format!("[[camera.keys]]\ntime = {t}\neye = [{x}, 1.0, 8.0]\nlook = [0.0, 0.0, 0.0]\nup = [0.0, 1.0, 0.0]\nfov = 20.0\n")
    };
    let text = format!(
        "[image]\nwidth = 24\nheight = 16\nspp = 2\nseed = 3\n[camera]\n{camera}\n{}{}[[mesh]]\npath = \"tri.obj\"\nalbedo = [0.8, 0.8, 0.8]\n[sky]\nradiance = [0.2, 0.3, 0.4]\n",
        key(0.0, 1.0),
        key(1.0, 5.0)
    );
    let p = dir.join("scene.toml");
    std::fs::write(&p, text).unwrap();
    p
}

fn ok(o: &Output) {
    assert!(o.status.success(), "stderr:\n{}", stderr(o));
    let err = stderr(o);
    assert!(!err.lines().any(|l| l.starts_with("error")), "{err}");
}

fn bytes(p: &Path) -> Vec<u8> {
    std::fs::read(p).unwrap_or_else(|e| panic!("{}: {e}", p.display()))
}

fn pixels(p: &Path) -> Vec<u8> {
    image::open(p).unwrap().to_rgb8().into_raw()
}

fn files(dir: &Path) -> Vec<String> {
    let mut v: Vec<String> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    v.sort();
    v
}

#[test]
fn a_range_writes_every_frame_and_a_frame_alone_is_the_same_frame() {
    let d = scratch("range");
    let sc = scene(&d, "");
    let pattern = d.join("shot_####.png");
    let o = run(&[
        "render",
        "--device",
        "gpu",
        s(&sc),
        "--frames",
        "1-3",
        "-o",
        s(&pattern),
    ]);
    ok(&o);
    let err = stderr(&o);
    for f in 1..=3 {
        let line = format!(
            "frame {f}: wrote {}",
            s(&d.join(format!("shot_000{f}.png")))
        );
        assert!(err.contains(&line), "no `{line}` in\n{err}");
    }
    assert!(err.contains("rendered 3 of 3 frames"), "{err}");
    let alone = d.join("alone");
    std::fs::create_dir(&alone).unwrap();
    let o = run(&[
        "render",
        "--device",
        "gpu",
        s(&sc),
        "--frames",
        "2",
        "-o",
        s(&alone.join("f.png")),
    ]);
    ok(&o);
    assert_eq!(bytes(&alone.join("f.png")), bytes(&d.join("shot_0002.png")));
    // Two frames differ (the camera moved 1/6 unit between them), as pixels.
    assert_ne!(
        pixels(&d.join("shot_0001.png")),
        pixels(&d.join("shot_0003.png"))
    );
    // Steps: 1-5x2 is frames 1, 3, 5, and frame 3 is the frame 3 above.
    let o = run(&[
        "render",
        "--device",
        "gpu",
        s(&sc),
        "--frames",
        "1-5x2",
        "-o",
        s(&alone.join("s_#.png")),
    ]);
    ok(&o);
    assert_eq!(
        files(&alone),
        ["f.png", "s_1.png", "s_3.png", "s_5.png"].map(String::from)
    );
    assert_eq!(
        bytes(&alone.join("s_3.png")),
        bytes(&d.join("shot_0003.png"))
    );
    // The same on the CPU reference tracer.
    let cpu = |frames: &str, name: &str| {
        let out = alone.join(name);
        ok(&run(&[
            "render",
            s(&sc),
            "--cpu",
            "--frames",
            frames,
            "-o",
            s(&out),
        ]));
    };
    cpu("2-3", "c_#.png");
    cpu("3", "c3.png");
    assert_eq!(bytes(&alone.join("c3.png")), bytes(&alone.join("c_3.png")));
}

/// Frame f by number is the plain render of the same scene with `camera.frame = f` and
/// the seed `frame_seed(seed, f)`: the frame's shutter is the film shutter's interval of
/// f (24 fps, 180°, centred), its seed the documented mix; EXR as well as PNG.
#[test]
fn a_frame_is_the_plain_render_of_its_shutter_and_seed() {
    let d = scratch("plain");
    let by_number = scene(&d, "fps = 24");
    let o = run(&[
        "render",
        "--device",
        "gpu",
        s(&by_number),
        "--frames",
        "12",
        "-o",
        s(&d.join("n_##.exr")),
    ]);
    ok(&o);
    let plain_dir = d.join("plain");
    std::fs::create_dir(&plain_dir).unwrap();
    let plain = scene(&plain_dir, "fps = 24\nframe = 12");
    let text = std::fs::read_to_string(&plain).unwrap();
    let seeded = text.replace("seed = 3", &format!("seed = {}", frame_seed(3, 12)));
    assert_ne!(text, seeded);
    std::fs::write(&plain, seeded).unwrap();
    let out = plain_dir.join("p.exr");
    ok(&run(&[
        "render",
        "--device",
        "gpu",
        s(&plain),
        "-o",
        s(&out),
    ]));
    assert_eq!(bytes(&out), bytes(&d.join("n_12.exr")));
}

#[test]
fn seed_changes_the_picture() {
    let d = scratch("seed");
    let sc = scene(&d, "");
    let render = |extra: &[&str], name: &str| {
        let out = d.join(name);
        let args = [
            &["render", "--device", "gpu", s(&sc), "-o", s(&out)][..],
            extra,
        ]
        .concat();
        ok(&run(&args));
        pixels(&out)
    };
    let base = render(&["--frames", "4"], "a.png");
    assert_ne!(base, render(&["--frames", "4", "--seed", "9"], "b.png"));
    assert_eq!(base, render(&["--frames", "4", "--seed", "3"], "c.png"));
    // A plain render takes --seed as the seed itself.
    let plain = render(&[], "d.png");
    assert_ne!(plain, render(&["--seed", "9"], "e.png"));
    assert_eq!(plain, render(&["--seed", "3"], "f.png"));
}

#[test]
fn existing_frames_are_left_alone_unless_overwrite() {
    let d = scratch("overwrite");
    let sc = scene(&d, "");
    let pattern = d.join("f_#.png");
    std::fs::write(d.join("f_2.png"), b"kept").unwrap();
    let o = run(&[
        "render",
        "--device",
        "gpu",
        s(&sc),
        "--frames",
        "1-3",
        "-o",
        s(&pattern),
    ]);
    ok(&o);
    let err = stderr(&o);
    assert!(
        err.contains("frame 2: ") && err.contains("left alone"),
        "{err}"
    );
    assert!(
        err.contains("rendered 2 of 3 frames (1 left alone)"),
        "{err}"
    );
    assert_eq!(bytes(&d.join("f_2.png")), b"kept");
    let first = bytes(&d.join("f_1.png"));
    let o = run(&[
        "render",
        "--device",
        "gpu",
        s(&sc),
        "--frames",
        "1-3",
        "-o",
        s(&pattern),
        "--overwrite",
    ]);
    ok(&o);
    assert!(stderr(&o).contains("rendered 3 of 3 frames (0 left alone)"));
    assert_eq!(bytes(&d.join("f_1.png")), first);
    assert_eq!(pixels(&d.join("f_2.png")).len(), 24 * 16 * 3);
    // --overwrite means nothing without --frames: refused.
    let o = run(&[
        "render",
        "--device",
        "gpu",
        s(&sc),
        "-o",
        s(&d.join("x.png")),
        "--overwrite",
    ]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(!d.join("x.png").exists());
}

#[test]
fn bad_ranges_and_names_are_refused_before_any_work() {
    let d = scratch("bad");
    let sc = scene(&d, "");
    let out = |n: &str| d.join("out").join(n);
    std::fs::create_dir(d.join("out")).unwrap();
    let fixed = d.join("fixed");
    std::fs::create_dir(&fixed).unwrap();
    let fixed_scene = scene(&fixed, "shutter = [0.0, 0.5]");
    let cases: [(&Path, &str, PathBuf, &str); 7] = [
        (&sc, "3-1", out("f_#.png"), "--frames `3-1`"),
        (&sc, "1-3x0", out("f_#.png"), "A-BxS"),
        (&sc, "seven", out("f_#.png"), "--frames `seven`"),
        (&sc, "1-3", out("f.png"), "no `#`"),
        (&sc, "1-3", out("f_#_#.png"), "more than one run"),
        (&sc, "1-3", d.join("o#").join("f_#.png"), "not in a folder"),
        (&fixed_scene, "1-3", out("f_#.png"), "camera.shutter"),
    ];
    for (scene, frames, name, needle) in cases {
        let o = run(&[
            "render",
            "--device",
            "gpu",
            s(scene),
            "--frames",
            frames,
            "-o",
            s(&name),
        ]);
        let err = stderr(&o);
        assert_eq!(
            o.status.code(),
            Some(2),
            "{frames} {}: {err}",
            name.display()
        );
        assert!(err.contains(needle), "`{needle}` not in {err}");
        assert_eq!(err.trim().lines().count(), 1, "{err}");
        assert!(files(&d.join("out")).is_empty(), "{err}");
    }
}

#[test]
fn a_failing_frame_stops_with_its_number_and_keeps_the_frames_before() {
    let d = scratch("failing");
    let sc = scene(&d, "");
    // Frame 2's output name is taken by a folder that holds a file: its write fails.
    std::fs::create_dir(d.join("f_2.png")).unwrap();
    std::fs::write(d.join("f_2.png").join("x"), b"x").unwrap();
    let o = run(&[
        "render",
        "--device",
        "gpu",
        s(&sc),
        "--frames",
        "1-3",
        "-o",
        s(&d.join("f_#.png")),
    ]);
    let err = stderr(&o);
    assert_eq!(o.status.code(), Some(2), "{err}");
    assert!(err.contains("error: frame 2: "), "{err}");
    assert!(err.contains("frame 1: wrote"), "{err}");
    assert_eq!(pixels(&d.join("f_1.png")).len(), 24 * 16 * 3);
    assert!(!d.join("f_3.png").exists());
    assert_eq!(
        files(&d),
        ["f_1.png", "f_2.png", "scene.toml", "tri.obj"].map(String::from)
    );
}

/// A locked-off camera (the eye still, so every frame has the same render origin and the
/// range builds the static tree once) over a still floor and a triangle sliding 2 units
/// in 1 s: frame 3 alone is frame 3 of the range, on the GPU and on the CPU reference;
/// two frames differ, so the moving triangle is placed per frame.
#[test]
fn a_still_camera_over_a_moving_mesh_gives_each_frame_alone_as_in_the_range() {
    let d = scratch("still");
    std::fs::write(d.join("tri.obj"), "v -1 -1 0\nv 1 -1 0\nv 0 1 0\nf 1 2 3\n").unwrap();
    std::fs::write(
        d.join("floor.obj"),
        "v -4 -1 -4\nv 4 -1 -4\nv 4 -1 4\nv -4 -1 4\nf 1 2 3 4\n",
    )
    .unwrap();
    let key = |t: f64| {
        format!("[[camera.keys]]\ntime = {t}\neye = [0.0, 1.0, 8.0]\nlook = [0.0, 0.0, 0.0]\nup = [0.0, 1.0, 0.0]\nfov = 30.0\n")
    };
    let text = format!(
        "[image]\nwidth = 24\nheight = 16\nspp = 2\nseed = 5\n[camera]\n{}{}\
         [[mesh]]\npath = \"floor.obj\"\nalbedo = [0.8, 0.8, 0.8]\n\
         [[mesh]]\npath = \"tri.obj\"\nalbedo = [0.9, 0.3, 0.2]\n\
         [[mesh.keys]]\ntime = 0.0\ntranslate = [-1.0, 0.0, 0.0]\n\
         [[mesh.keys]]\ntime = 1.0\ntranslate = [1.0, 0.0, 0.0]\n\
         [sky]\nradiance = [0.2, 0.3, 0.4]\n",
        key(0.0),
        key(1.0)
    );
    let sc = d.join("scene.toml");
    std::fs::write(&sc, text).unwrap();
    for device in ["gpu", "cpu"] {
        let render = |frames: &str, out: &str| {
            ok(&run(&[
                "render",
                "--device",
                device,
                s(&sc),
                "--frames",
                frames,
                "-o",
                s(&d.join(out)),
            ]))
        };
        render("1-4", &format!("{device}_#.png"));
        render("3", &format!("{device}_alone.png"));
        assert_eq!(
            bytes(&d.join(format!("{device}_alone.png"))),
            bytes(&d.join(format!("{device}_3.png"))),
            "{device}"
        );
        assert_ne!(
            pixels(&d.join(format!("{device}_1.png"))),
            pixels(&d.join(format!("{device}_4.png"))),
            "{device}"
        );
    }
}
