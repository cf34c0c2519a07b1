//! The OBJ loader under fuzzing (issue 9): `assets/meshes/teapot.obj` mutated line-
//! and byte-wise (deleted, duplicated and swapped lines; vertex coordinates replaced by
//! NaN, inf, 1e308, garbage; face indices out of range, zero, negative; flipped bytes)
//! and written to a temporary folder must load as a mesh of finite vertices or fail
//! with a `RenderError::Mesh` naming that file — never panic.
//!
//! Inputs tried: [`CASES`] (2048, fixed seed; ~1 s in `cargo test --release`).

use std::path::{Path, PathBuf};

use proptest::prelude::*;
use proptest::test_runner::RngSeed;
use shutter_render::{load_obj_triangles, RenderError};

/// Mutated meshes loaded.
const CASES: u32 = 2048;

fn teapot() -> Vec<String> {
    let p = Path::new(env!("CARGO_MANIFEST_DIR")).join("assets/meshes/teapot.obj");
    std::fs::read_to_string(p)
        .unwrap()
        .lines()
        .map(str::to_string)
        .collect()
}

fn scratch_dir() -> PathBuf {
    let d = std::env::temp_dir().join(format!("shutter-fuzz-obj-{}", std::process::id()));
    std::fs::create_dir_all(&d).unwrap();
    d
}

#[derive(Clone, Debug)]
enum Edit {
    DeleteLine(usize),
    DuplicateLine(usize),
    SwapLines(usize, usize),
    /// Replace the `field`-th token of a line.
    Token(usize, usize, &'static str),
    FlipByte(usize, u8),
    Append(&'static str),
}

fn arb_edit() -> impl Strategy<Value = Edit> {
    let token = prop::sample::select(vec![
        "nan",
        "inf",
        "-inf",
        "1e308",
        "-1e308",
        "1e-320",
        "x",
        "",
        "0",
        "-1",
        "-99999",
        "4294967295",
        "99999999999999999999",
        "1/2/3",
        "//",
        "1//",
        "v",
        "f",
    ]);
    let line = prop::sample::select(vec![
        "f 1 2",
        "f 0 0 0",
        "f -1 -2 -3",
        "f 1 2 99999",
        "v 1 2",
        "v",
        "f",
        "vn 0 0 1",
        "vt 0.5",
        "o x",
        "g",
        "usemtl none",
        "mtllib none.mtl",
        "v nan 0 0",
        "f 1/1/1 2/2/2 3/3/3",
        "\u{0}",
        "s off",
    ]);
    prop_oneof![
        any::<usize>().prop_map(Edit::DeleteLine),
        any::<usize>().prop_map(Edit::DuplicateLine),
        (any::<usize>(), any::<usize>()).prop_map(|(a, b)| Edit::SwapLines(a, b)),
        (any::<usize>(), 0usize..5, token).prop_map(|(l, f, t)| Edit::Token(l, f, t)),
        (any::<usize>(), any::<u8>()).prop_map(|(i, b)| Edit::FlipByte(i, b)),
        line.prop_map(Edit::Append),
    ]
}

fn apply(lines: &[String], edits: &[Edit]) -> Vec<u8> {
    let mut l = lines.to_vec();
    for e in edits {
        let n = l.len().max(1);
        match e {
            Edit::DeleteLine(i) if !l.is_empty() => {
                l.remove(i % n);
            }
            Edit::DuplicateLine(i) if !l.is_empty() => {
                let c = l[i % n].clone();
                l.insert(i % n, c);
            }
            Edit::SwapLines(a, b) if !l.is_empty() => l.swap(a % n, b % n),
            Edit::Token(i, f, t) if !l.is_empty() => {
                let mut toks: Vec<String> = l[i % n].split(' ').map(str::to_string).collect();
                let k = f % toks.len();
                toks[k] = t.to_string();
                l[i % n] = toks.join(" ");
            }
            Edit::Append(s) => l.push(s.to_string()),
            _ => {}
        }
    }
    let mut bytes = l.join("\n").into_bytes();
    for e in edits {
        if let Edit::FlipByte(i, b) = e {
            if !bytes.is_empty() {
                let k = i % bytes.len();
                bytes[k] = *b;
            }
        }
    }
    bytes
}

proptest! {
    #![proptest_config(ProptestConfig {
        cases: CASES,
        failure_persistence: None,
        rng_seed: RngSeed::Fixed(9),
        ..ProptestConfig::default()
    })]
    #[test]
    fn mutated_teapots_load_or_name_the_file(
        edits in prop::collection::vec(arb_edit(), 1..6),
        id in any::<u64>(),
    ) {
        let lines = teapot();
        let path = scratch_dir().join(format!("teapot-{id:016x}.obj"));
        std::fs::write(&path, apply(&lines, &edits)).unwrap();
        let got = load_obj_triangles(&path);
        let _ = std::fs::remove_file(&path);
        match got {
            Ok(tris) => {
                prop_assert!(!tris.is_empty());
                for t in &tris {
                    prop_assert!(t.iter().all(|v| v.is_finite()), "non-finite vertex {t:?}");
                }
            }
            Err(RenderError::Mesh { path: p, .. }) => prop_assert_eq!(p, path),
            Err(e) => prop_assert!(false, "not a mesh error: {e}"),
        }
    }
}
