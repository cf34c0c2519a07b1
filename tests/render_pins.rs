//! Renders pinned by hash: the `shutter` binary renders shipped scenes (small, few
//! samples) on the CPU reference and on the GPU, and each output file must hash to the
//! value recorded when the pin was set. A refactor that changes one bit of a render, a
//! camera path or the compare grid fails here; a change of sampling or shading must
//! update the pins in its own commit and say why.
//!
//! The CPU pins hold on any x86-64 Linux machine. The GPU pins are lavapipe's
//! (`llvmpipe`, Mesa 22.3.6 here and in CI): on another adapter the GPU renders are
//! checked against the CPU pins' agreement tests elsewhere (`gpu_render.rs`), and this
//! file says so and checks the CPU pins only. Without any adapter the GPU half fails.
//!
//! To print the current hashes (when a pin must move): `SHUTTER_PRINT_PINS=1 cargo test
//! --release --test render_pins -- --nocapture`.

use std::path::Path;
use std::process::Command;

mod bin_common;
use bin_common::{binary, root};

/// FNV-1a, 64 bits: a stable hash of the output bytes (no dependency, no seed).
fn fnv1a(bytes: &[u8]) -> u64 {
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    for &b in bytes {
        h ^= u64::from(b);
        h = h.wrapping_mul(0x0100_0000_01b3);
    }
    h
}

struct Pin {
    /// Arguments after `shutter`; `{out}` is replaced by the output path.
    args: &'static [&'static str],
    /// Output file name (its extension picks the format).
    out: &'static str,
    /// Hash on the CPU reference (`--device cpu` appended).
    cpu: u64,
    /// Hash on lavapipe.
    gpu: u64,
}

const SMALL: [&str; 4] = ["--size", "64x48", "--spp", "3"];

fn args_of(pin: &Pin, out: &Path, cpu: bool) -> Vec<String> {
    let mut a: Vec<String> = pin
        .args
        .iter()
        .map(|s| s.replace("{out}", &out.display().to_string()))
        .collect();
    if a[0] != "path" {
        a.extend(SMALL.iter().map(|s| s.to_string()));
        // The GPU pins are the adapter's renders: `--device auto` would take the CPU
        // reference for a lit scene on lavapipe.
        a.extend(
            if cpu {
                ["--device", "cpu"]
            } else {
                ["--device", "gpu"]
            }
            .map(String::from),
        );
    }
    a
}

fn pins() -> Vec<Pin> {
    vec![
        // trs-slerp, auto linear table, sun + area light + emitter.
        Pin {
            args: &["render", "assets/scenes/lab-roll.toml", "-o", "{out}"],
            out: "roll.exr",
            cpu: 0x33d4_42b6_4df3_5535,
            gpu: 0xb8cf_be7d_73f4_c1c3,
        },
        // lookat-lerp evaluated exactly in the shader.
        Pin {
            args: &[
                "render",
                "assets/scenes/lab-shift.toml",
                "--lookup",
                "exact",
                "-o",
                "{out}",
            ],
            out: "shift-exact.exr",
            cpu: 0xa24c_17ce_bdfc_790d,
            gpu: 0x35c5_63f8_b865_f5e7,
        },
        // trs-slerp exact through a full turn.
        Pin {
            args: &[
                "render",
                "assets/scenes/spin-360.toml",
                "--lookup",
                "exact",
                "-o",
                "{out}",
            ],
            out: "spin-exact.exr",
            cpu: 0x85aa_ac65_8422_9f8c,
            gpu: 0x364a_4c0d_91de_53e5,
        },
        // A fixed nearest table under another scheme.
        Pin {
            args: &[
                "render",
                "assets/scenes/orbit-90.toml",
                "--scheme",
                "screw",
                "--lookup",
                "nearest",
                "--table",
                "16",
                "-o",
                "{out}",
            ],
            out: "orbit-screw.exr",
            cpu: 0x73c8_8928_ca86_1f89,
            gpu: 0x0d37_8b8e_d78b_80f8,
        },
        // Far from the origin (render space), as PNG.
        Pin {
            args: &["render", "assets/scenes/far-origin.toml", "-o", "{out}"],
            out: "far.png",
            cpu: 0x240d_6538_818d_885a,
            gpu: 0x240d_6538_818d_885a,
        },
        // Moving meshes (a spinning teapot, a driving bunny) under a moving camera: the
        // instances and the top level. Pinned from the renderer before object windows
        // existed (62e2f31): a continuous path is one window and traces as before.
        Pin {
            args: &["render", "docs/pictures/moving.toml", "-o", "{out}"],
            out: "moving.exr",
            cpu: 0xaeb0_380e_42fb_cc6e,
            gpu: 0x7050_4b7b_a10d_c938,
        },
        // The compare grid of a path some schemes refuse.
        Pin {
            args: &["compare", "assets/scenes/look-down-z.toml", "-o", "{out}"],
            out: "compare-down-z.png",
            cpu: 0x8565_dc8f_2c50_4f41,
            gpu: 0x8892_5b50_edf7_ae3c,
        },
    ]
}

/// `path --json` of every shipped scene under every scheme it accepts is device-free.
const PATH_PIN: u64 = 0xf26b_d377_65b4_0502;

fn run(args: &[String]) -> (std::process::Output, String) {
    let o = Command::new(binary())
        .args(args)
        .current_dir(root())
        .env_remove("XDG_RUNTIME_DIR")
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&o.stderr).into_owned();
    assert!(
        o.status.success(),
        "shutter {}: exit {:?}\n{err}",
        args.join(" "),
        o.status.code()
    );
    (o, err)
}

fn scratch() -> std::path::PathBuf {
    let d = root().join("target/test-output/pins");
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn check(device: &str, got: &[(String, u64, u64)]) {
    let print = std::env::var_os("SHUTTER_PRINT_PINS").is_some();
    let mut wrong = Vec::new();
    for (name, want, have) in got {
        if print {
            eprintln!("{device} {name}: 0x{have:016x}");
        }
        if want != have {
            wrong.push(format!("{name}: pinned 0x{want:016x}, now 0x{have:016x}"));
        }
    }
    assert!(
        wrong.is_empty(),
        "{device} renders changed:\n{}",
        wrong.join("\n")
    );
}

#[test]
fn cpu_renders_match_their_pins() {
    let dir = scratch();
    let mut got = Vec::new();
    for pin in pins() {
        let out = dir.join(format!("cpu-{}", pin.out));
        let _ = std::fs::remove_file(&out);
        run(&args_of(&pin, &out, true));
        got.push((
            pin.out.to_string(),
            pin.cpu,
            fnv1a(&std::fs::read(&out).unwrap()),
        ));
    }
    check("CPU", &got);
}

#[test]
fn gpu_renders_match_their_pins() {
    let dir = scratch();
    let mut got = Vec::new();
    let mut adapter = String::new();
    for pin in pins() {
        let out = dir.join(format!("gpu-{}", pin.out));
        let _ = std::fs::remove_file(&out);
        let (_, err) = run(&args_of(&pin, &out, false));
        assert!(
            !err.contains("no Vulkan adapter"),
            "the GPU pins need a Vulkan adapter (lavapipe): {err}"
        );
        if err.contains("llvmpipe") {
            adapter = "llvmpipe".into();
        }
        got.push((
            pin.out.to_string(),
            pin.gpu,
            fnv1a(&std::fs::read(&out).unwrap()),
        ));
    }
    if adapter != "llvmpipe" {
        eprintln!("notice: the GPU pins are lavapipe's; this adapter is another, so only the CPU pins apply");
        return;
    }
    check("GPU (llvmpipe)", &got);
}

/// The path relative to the repository root, so messages do not name the clone's folder.
fn rel(p: &Path) -> String {
    p.strip_prefix(root()).unwrap_or(p).display().to_string()
}

#[test]
fn camera_paths_match_their_pin() {
    let mut all = Vec::new();
    let mut scenes: Vec<_> = std::fs::read_dir(root().join("assets/scenes"))
        .unwrap()
        .map(|e| e.unwrap().path())
        .collect();
    scenes.sort();
    for scene in scenes {
        for scheme in [
            "matrix-lerp",
            "lookat-lerp",
            "trs-slerp",
            "alexa",
            "alexa-local",
            "screw",
        ] {
            let o = Command::new(binary())
                .args(["path", &rel(&scene), "--scheme", scheme])
                .args(["--times", "-0.25,0,0.125,0.3,0.5,0.77,1,1.5", "--json"])
                .current_dir(root())
                .output()
                .unwrap();
            // A refusal (exit 2) is pinned by its message.
            all.extend_from_slice(&o.stdout);
            all.extend_from_slice(&o.stderr);
            all.push(o.status.code().unwrap_or(-1) as u8);
        }
    }
    check(
        "path",
        &[("path --json".to_string(), PATH_PIN, fnv1a(&all))],
    );
}
