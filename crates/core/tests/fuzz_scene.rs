//! The scene parser under fuzzing (issue 9): the shipped scenes of `assets/scenes/`,
//! mutated byte-wise (flips, deletions, insertions, duplicated spans) and value-wise
//! (deleted keys; numbers replaced by NaN, ±inf, ±1e308, −1, 0, huge integers; values
//! of the wrong type; duplicated tables and array entries), must each parse to a
//! scene whose camera path samples finitely over its shutter, or to a located
//! `SceneError::At` — never a panic. Public API only.
//!
//! Inputs tried: [`BYTE_CASES`] + [`VALUE_CASES`] (8192 in all, fixed seeds; under 3 s in `cargo test --release`), each
//! on a shipped scene picked by the strategy.

use std::path::{Path, PathBuf};

use proptest::prelude::*;
use proptest::test_runner::RngSeed;
use shutter_core::scene::{parse_scene, SceneError};
use shutter_core::CameraTable;

/// Byte-mutation inputs.
const BYTE_CASES: u32 = 4096;
/// TOML-value-mutation inputs.
const VALUE_CASES: u32 = 4096;

fn scenes() -> Vec<(PathBuf, String)> {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../assets/scenes");
    let mut v: Vec<(PathBuf, String)> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "toml"))
        .map(|p| {
            let text = std::fs::read_to_string(&p).unwrap();
            (p, text)
        })
        .collect();
    v.sort();
    assert!(
        v.len() >= 5,
        "shipped scenes not found in {}",
        dir.display()
    );
    v
}

/// The contract: a valid scene samples finitely (path and a small table over the
/// shutter), an error is located inside the text.
fn check_outcome(file: &Path, text: &str) -> Result<(), TestCaseError> {
    match parse_scene(text, file) {
        Ok(desc) => {
            let cam = &desc.camera;
            let (open, close) = (cam.shutter.open, cam.shutter.close);
            prop_assert!(open.is_finite() && close.is_finite() && open <= close);
            for i in 0..=32 {
                let t = cam.shutter.time(i as f64 / 32.0);
                prop_assert!(t.is_finite(), "time {t}");
                let s = cam.path.sample(t);
                prop_assert!(
                    s.world_from_camera.is_finite() && s.fov_deg.is_finite(),
                    "non-finite sample at t = {t}: {s:?}"
                );
            }
            let table = CameraTable::uniform(&cam.path, open, close, 9);
            for e in table.entries() {
                prop_assert!(e.world_from_camera.is_finite());
            }
            prop_assert!(desc.image.width >= 1 && desc.image.height >= 1);
        }
        Err(SceneError::At {
            file: f, line, col, ..
        }) => {
            prop_assert_eq!(f.as_path(), file);
            prop_assert!(line >= 1 && col >= 1);
            prop_assert!(line <= text.lines().count() + 1, "line {line} past the end");
        }
        Err(e) => prop_assert!(false, "unlocated error: {e}"),
    }
    Ok(())
}

/// One byte-level edit at a position given as a fraction of the length.
#[derive(Clone, Debug)]
enum ByteEdit {
    Set(f64, u8),
    Delete(f64),
    Insert(f64, u8),
    /// Copy the span [a, a + len) to position b.
    Duplicate(f64, usize, f64),
}

fn arb_byte_edit() -> impl Strategy<Value = ByteEdit> {
    let byte = prop_oneof![
        any::<u8>(),
        prop::sample::select(b"[]{}=\"'.,-+0123456789eE\n#nai ".to_vec()),
    ];
    prop_oneof![
        (0.0..1.0f64, byte.clone()).prop_map(|(p, b)| ByteEdit::Set(p, b)),
        (0.0..1.0f64).prop_map(ByteEdit::Delete),
        (0.0..1.0f64, byte).prop_map(|(p, b)| ByteEdit::Insert(p, b)),
        (0.0..1.0f64, 1usize..80, 0.0..1.0f64).prop_map(|(a, l, b)| ByteEdit::Duplicate(a, l, b)),
    ]
}

fn apply_bytes(text: &str, edits: &[ByteEdit]) -> String {
    let mut b = text.as_bytes().to_vec();
    let at = |p: f64, n: usize| ((p * n as f64) as usize).min(n);
    for e in edits {
        let n = b.len();
        match *e {
            ByteEdit::Set(p, v) if n > 0 => {
                let i = at(p, n - 1);
                b[i] = v;
            }
            ByteEdit::Delete(p) if n > 0 => {
                b.remove(at(p, n - 1));
            }
            ByteEdit::Insert(p, v) => b.insert(at(p, n), v),
            ByteEdit::Duplicate(a, len, p) => {
                let s = at(a, n);
                let span: Vec<u8> = b[s..(s + len).min(n)].to_vec();
                let i = at(p, n);
                b.splice(i..i, span);
            }
            _ => {}
        }
    }
    String::from_utf8_lossy(&b).into_owned()
}

/// One TOML-value edit at the `which`-th node (modulo the node count).
#[derive(Clone, Debug)]
enum ValueEdit {
    Delete(usize),
    Replace(usize, toml::Value),
    /// Duplicate an array element (e.g. a `[[camera.keys]]` or `[[mesh]]` table) or,
    /// for a table, a copy of it under a new key.
    Duplicate(usize),
}

fn arb_value() -> impl Strategy<Value = toml::Value> {
    use toml::Value as V;
    prop_oneof![
        prop::sample::select(vec![
            f64::NAN,
            f64::INFINITY,
            f64::NEG_INFINITY,
            1e308,
            -1e308,
            -1.0,
            0.0,
            1e-320,
            5e-7,
            179.9999999,
            180.0,
        ])
        .prop_map(V::Float),
        prop::sample::select(vec![i64::MAX, i64::MIN, -1, 0, 1, 1 << 40]).prop_map(V::Integer),
        any::<f64>().prop_map(V::Float),
        prop::sample::select(vec![
            "",
            "alexa",
            "lookat-lerp",
            "auto",
            "bias",
            "nearest",
            "../meshes/none.obj"
        ])
        .prop_map(|s| V::String(s.to_string())),
        any::<bool>().prop_map(V::Boolean),
        Just(V::Array(vec![])),
        Just(V::Array(vec![
            V::Float(f64::NAN),
            V::Float(1.0),
            V::Float(2.0)
        ])),
        Just(V::Array(vec![V::Float(0.0), V::Float(0.0), V::Float(0.0)])),
        Just(V::Array(vec![
            V::Float(1e308),
            V::Float(-1e308),
            V::Float(1e-308)
        ])),
        Just(V::Table(Default::default())),
        (0.0..1.0f64).prop_map(|b| {
            let mut t = toml::map::Map::new();
            t.insert("bias".into(), V::Float(b * 1e-6));
            V::Table(t)
        }),
    ]
}

fn arb_value_edit() -> impl Strategy<Value = ValueEdit> {
    prop_oneof![
        any::<usize>().prop_map(ValueEdit::Delete),
        (any::<usize>(), arb_value()).prop_map(|(i, v)| ValueEdit::Replace(i, v)),
        any::<usize>().prop_map(ValueEdit::Duplicate),
    ]
}

/// Number of nodes below `v` (v itself not counted), depth-first.
fn count(v: &toml::Value) -> usize {
    match v {
        toml::Value::Table(t) => t.values().map(|c| 1 + count(c)).sum(),
        toml::Value::Array(a) => a.iter().map(|c| 1 + count(c)).sum(),
        _ => 0,
    }
}

/// Apply `edit` to the `k`-th node below `v` (depth-first); returns the remaining k.
fn edit_at(v: &mut toml::Value, k: &mut usize, edit: &ValueEdit) -> bool {
    match v {
        toml::Value::Table(t) => {
            let keys: Vec<String> = t.keys().cloned().collect();
            for key in keys {
                if *k == 0 {
                    match edit {
                        ValueEdit::Delete(_) => {
                            t.remove(&key);
                        }
                        ValueEdit::Replace(_, new) => {
                            t.insert(key, new.clone());
                        }
                        ValueEdit::Duplicate(_) => {
                            let copy = t[&key].clone();
                            t.insert(format!("{key}_copy"), copy);
                        }
                    }
                    return true;
                }
                *k -= 1;
                if edit_at(t.get_mut(&key).unwrap(), k, edit) {
                    return true;
                }
            }
            false
        }
        toml::Value::Array(a) => {
            for i in 0..a.len() {
                if *k == 0 {
                    match edit {
                        ValueEdit::Delete(_) => {
                            a.remove(i);
                        }
                        ValueEdit::Replace(_, new) => a[i] = new.clone(),
                        ValueEdit::Duplicate(_) => {
                            let copy = a[i].clone();
                            a.insert(i, copy);
                        }
                    }
                    return true;
                }
                *k -= 1;
                if edit_at(&mut a[i], k, edit) {
                    return true;
                }
            }
            false
        }
        _ => false,
    }
}

fn apply_values(text: &str, edits: &[ValueEdit]) -> String {
    let mut v: toml::Value = toml::from_str(text).unwrap();
    for e in edits {
        let n = count(&v);
        if n == 0 {
            break;
        }
        let which = match e {
            ValueEdit::Delete(i) | ValueEdit::Replace(i, _) | ValueEdit::Duplicate(i) => *i,
        };
        let mut k = which % n;
        edit_at(&mut v, &mut k, e);
    }
    toml::to_string(&v).unwrap_or_default()
}

#[test]
fn shipped_scenes_parse_and_sample() {
    for (p, text) in scenes() {
        parse_scene(&text, &p).unwrap_or_else(|e| panic!("{e}"));
        check_outcome(&p, &text).unwrap();
    }
}

proptest! {
    #![proptest_config(ProptestConfig {
        cases: BYTE_CASES,
        failure_persistence: None,
        rng_seed: RngSeed::Fixed(9),
        ..ProptestConfig::default()
    })]
    #[test]
    fn byte_mutations_parse_or_locate(
        which in any::<usize>(),
        edits in prop::collection::vec(arb_byte_edit(), 1..6),
    ) {
        let all = scenes();
        let (p, text) = &all[which % all.len()];
        check_outcome(p, &apply_bytes(text, &edits))?;
    }
}

proptest! {
    #![proptest_config(ProptestConfig {
        cases: VALUE_CASES,
        failure_persistence: None,
        rng_seed: RngSeed::Fixed(10),
        ..ProptestConfig::default()
    })]
    #[test]
    fn value_mutations_parse_or_locate(
        which in any::<usize>(),
        edits in prop::collection::vec(arb_value_edit(), 1..4),
    ) {
        let all = scenes();
        let (p, text) = &all[which % all.len()];
        check_outcome(p, &apply_values(text, &edits))?;
    }
}
