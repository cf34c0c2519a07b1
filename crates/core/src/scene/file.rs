//! Scene files (TOML) → [`SceneDesc`], with errors that name the file, the line, the
//! column and the field.
//!
//! The format is documented field by field in the repository's README. Parsing runs in
//! two steps: serde reads the raw tables (rejecting unknown fields and wrong types, with
//! the span toml reports), then each value is checked for its meaning (ranges, finite
//! numbers, a key with exactly one pose form, increasing key times), again with the span
//! of the offending value.
//!
//! This file holds the entry points and the limits; the steps live beside it: [`raw`]
//! (serde's tables), [`check`] (single values), [`camera`](super::camera) (the camera
//! table), [`world`] (image, meshes, lights, sky) and [`error`] (locations).
//!
//! [`raw`]: super::raw
//! [`check`]: super::check
//! [`world`]: super::world
//! [`error`]: super::error

use std::path::Path;

use super::camera::camera;
use super::error::{locate, toml_error};
use super::raw::{RawCameraOnly, RawGltfScene, RawScene};
use super::shot::{glb_scene, parse_gltf_scene};
use super::world::scene;
use super::{CameraDesc, SceneDesc};

pub use super::error::SceneError;

/// Largest image side accepted, pixels: 16384 covers 16K renders; beyond it a typo is
/// far likelier than intent.
pub const MAX_IMAGE_SIDE: u32 = 16_384;
/// Largest samples per pixel accepted.
pub const MAX_SPP: u32 = 1 << 16;

/// Parse scene text. `file` names the file in errors and its folder resolves relative
/// mesh paths.
///
/// # Errors
/// [`SceneError::At`] with the line and column of the first problem: malformed TOML, an
/// unknown or mistyped field, a value out of range, a key with both pose forms or
/// neither, key times not strictly increasing, or a path the scheme cannot take.
pub fn parse_scene(text: &str, file: &Path) -> Result<SceneDesc, SceneError> {
    parse_scene_with_warnings(text, file).map(|(scene, _)| scene)
}

/// [`parse_scene`], with the warnings of what was read but ignored (a `[gltf]` table's
/// textures, skipped lights, …; none for a scene without one).
///
/// A scene with a `[gltf]` table reads its glTF file (relative to `file`'s folder): see
/// the README's glTF section for what it takes from each.
///
/// # Errors
/// As [`parse_scene`]; [`SceneError::Gltf`] naming the glTF file and object.
pub fn parse_scene_with_warnings(
    text: &str,
    file: &Path,
) -> Result<(SceneDesc, Vec<String>), SceneError> {
    if has_gltf(text) {
        let raw: RawGltfScene = toml::from_str(text).map_err(|e| toml_error(file, text, e))?;
        return parse_gltf_scene(&raw, text, file);
    }
    let raw: RawScene = toml::from_str(text).map_err(|e| toml_error(file, text, e))?;
    let dir = file.parent().unwrap_or(Path::new("."));
    let scene = scene(&raw, dir).map_err(|e| locate(file, text, e))?;
    Ok((scene, Vec::new()))
}

/// Parse only the `[camera]` table of scene text (other tables are not checked), or,
/// for a scene with a `[gltf]` table, the camera of the whole scene (the glTF camera with
/// the `[camera]` overrides, or its own keys).
///
/// # Errors
/// As [`parse_scene`], for the camera table; for a `[gltf]` scene, as
/// [`parse_scene`].
pub fn parse_camera(text: &str, file: &Path) -> Result<CameraDesc, SceneError> {
    if has_gltf(text) {
        return parse_scene(text, file).map(|s| s.camera);
    }
    let raw: RawCameraOnly = toml::from_str(text).map_err(|e| toml_error(file, text, e))?;
    camera(&raw.camera)
        .map(|(camera, _)| camera)
        .map_err(|e| locate(file, text, e))
}

/// Whether scene text has a `[gltf]` table (text that is not TOML has none: serde then
/// reports the error).
fn has_gltf(text: &str) -> bool {
    toml::from_str::<toml::Table>(text).is_ok_and(|t| t.contains_key("gltf"))
}

fn read(file: &Path) -> Result<String, SceneError> {
    std::fs::read_to_string(file).map_err(|e| SceneError::Io {
        file: file.to_path_buf(),
        message: e.to_string(),
    })
}

/// Read and parse a scene file, or a `.gltf`/`.glb` shot on its own (warnings dropped:
/// [`load_scene_with_warnings`] returns them).
///
/// # Errors
/// [`SceneError::Io`] when the file cannot be read, else as [`parse_scene`].
pub fn load_scene(file: &Path) -> Result<SceneDesc, SceneError> {
    load_scene_with_warnings(file).map(|(scene, _)| scene)
}

/// Whether `file` is a glTF file by its extension (`.gltf` or `.glb`, any case).
fn is_gltf(file: &Path) -> bool {
    file.extension()
        .and_then(|e| e.to_str())
        .is_some_and(|e| e.eq_ignore_ascii_case("gltf") || e.eq_ignore_ascii_case("glb"))
}

/// Read a scene: a `.gltf`/`.glb` file on its own (every default of the README's glTF
/// section), or a scene file ([`parse_scene_with_warnings`]); with the warnings of what
/// was read but ignored, for the caller to print.
///
/// # Errors
/// [`SceneError::Io`] when a scene file cannot be read, [`SceneError::Gltf`] for a glTF
/// file that cannot be read as a shot, else as [`parse_scene`].
pub fn load_scene_with_warnings(file: &Path) -> Result<(SceneDesc, Vec<String>), SceneError> {
    if is_gltf(file) {
        return glb_scene(file);
    }
    parse_scene_with_warnings(&read(file)?, file)
}

/// Read a scene file and parse only its `[camera]` table ([`parse_camera`]), or the
/// camera of a `.gltf`/`.glb` shot on its own (as [`load_scene`] reads it).
///
/// # Errors
/// [`SceneError::Io`] when a scene file cannot be read, else as [`parse_camera`] or, for
/// a glTF file, [`load_scene`].
pub fn load_camera(file: &Path) -> Result<CameraDesc, SceneError> {
    if is_gltf(file) {
        return load_scene(file).map(|s| s.camera);
    }
    parse_camera(&read(file)?, file)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scheme::Scheme;
    use crate::warp::TimeWarp;
    use glam::DVec3;

    const EXAMPLE: &str = r#"
[image]
width = 64
height = 48
spp = 2

[camera]
scheme = "trs-slerp"
shutter = [0.0, 1.0]
warp = { bias = 0.7 }
table = "auto"
lookup = "linear"
max_error_px = 0.05

[[camera.keys]]
time = 0.0
eye = [1.0, 1.0, 8.0]
look = [0.0, 0.0, 0.0]
up = [0.0, 1.0, 0.0]
fov = 45.0

[[camera.keys]]
time = 2.0
camera_to_world = [[1.0, 0.0, 0.0, 5.0], [0.0, 1.0, 0.0, 1.0], [0.0, 0.0, 1.0, 8.0], [0.0, 0.0, 0.0, 1.0]]
fov = 40.0

[[mesh]]
path = "../meshes/bunny.obj"
albedo = [0.8, 0.7, 0.6]
scale = 2.0
translate = [0.0, -1.0, 0.0]

[sun]
direction = [0.0, 2.0, 0.0]
irradiance = [3.0, 3.0, 3.0]

[[area_light]]
corner = [-1.0, 4.0, -1.0]
edge_u = [0.0, 0.0, 2.0]
edge_v = [2.0, 0.0, 0.0]
emission = [10.0, 10.0, 10.0]

[sky]
radiance = [0.1, 0.2, 0.3]
"#;

    fn err(text: &str) -> (usize, usize, String) {
        match parse_scene(text, Path::new("s/scene.toml")) {
            Err(SceneError::At {
                line, col, message, ..
            }) => (line, col, message),
            Err(e) => panic!("unexpected error kind: {e}"),
            Ok(_) => panic!("accepted bad scene:\n{text}"),
        }
    }

    #[test]
    fn example_parses_with_every_field() {
        let s = parse_scene(EXAMPLE, Path::new("s/scene.toml")).unwrap();
        assert_eq!((s.image.width, s.image.height, s.image.spp), (64, 48, 2));
        assert_eq!(s.camera.path.keys().len(), 2);
        assert_eq!(s.camera.shutter.warp, TimeWarp::Bias(0.7));
        assert_eq!(s.camera.path.keys()[1].fov_deg, 40.0);
        // Rows in the file are rows of the matrix: the translation is the last column.
        let m = s.camera.path.key_matrices()[1];
        assert_eq!(m.w_axis.truncate(), DVec3::new(5.0, 1.0, 8.0));
        assert_eq!(
            s.meshes[0].source.name(),
            Path::new("s/../meshes/bunny.obj")
        );
        let p = s.meshes[0]
            .world_from_object
            .transform_point3(DVec3::new(1.0, 1.0, 1.0));
        assert_eq!(p, DVec3::new(2.0, 1.0, 2.0));
        assert_eq!(s.sun.unwrap().direction, DVec3::Y);
        assert_eq!(s.area_lights.len(), 1);
        assert_eq!(s.sky, DVec3::new(0.1, 0.2, 0.3));
    }

    #[test]
    fn malformed_toml_names_line() {
        let (line, _, msg) = err("[camera\nscheme = 1\n");
        assert_eq!(line, 1, "{msg}");
    }

    #[test]
    fn both_forms_named_at_the_key() {
        let text = EXAMPLE.replace("time = 2.0\n", "time = 2.0\neye = [0.0, 0.0, 1.0]\n");
        let (line, _, msg) = err(&text);
        assert!(msg.contains("both forms"), "{msg}");
        assert!(msg.contains("camera.keys[1]"), "{msg}");
        let key_line = text.lines().position(|l| l.contains("time = 2.0")).unwrap() + 1;
        assert!(
            line <= key_line && line >= key_line - 1,
            "line {line}, key at {key_line}: {msg}"
        );
    }

    #[test]
    fn neither_form() {
        let text = EXAMPLE.replace(
            "camera_to_world = [[1.0, 0.0, 0.0, 5.0], [0.0, 1.0, 0.0, 1.0], [0.0, 0.0, 1.0, 8.0], [0.0, 0.0, 0.0, 1.0]]\n",
            "",
        );
        let (_, _, msg) = err(&text);
        assert!(msg.contains("no pose"), "{msg}");
    }

    #[test]
    fn keys_out_of_order_and_at_one_time() {
        for t in ["time = -1.0", "time = 0.0"] {
            let text = EXAMPLE.replace("time = 2.0", t);
            let (line, col, msg) = err(&text);
            // The second key's time line: the last line that reads `t`.
            let want = text
                .lines()
                .collect::<Vec<_>>()
                .iter()
                .rposition(|l| *l == t)
                .unwrap()
                + 1;
            assert_eq!((line, col), (want, 8), "{msg}");
            assert!(msg.contains("strictly increase"), "{msg}");
        }
    }

    #[test]
    fn up_parallel_to_view() {
        let text = EXAMPLE.replace("up = [0.0, 1.0, 0.0]", "up = [-1.0, -1.0, -8.0]");
        let (_, _, msg) = err(&text);
        assert!(
            msg.contains("camera.keys[0]") && msg.contains("parallel"),
            "{msg}"
        );
    }

    #[test]
    fn sizes_out_of_range() {
        for (from, to) in [
            ("width = 64", "width = 0"),
            ("width = 64", "width = -3"),
            ("height = 48", "height = 100000000"),
            ("spp = 2", "spp = 0"),
        ] {
            let text = EXAMPLE.replace(from, to);
            let (line, _, msg) = err(&text);
            let want = text.lines().position(|l| l == to).unwrap() + 1;
            assert_eq!(line, want, "{msg}");
            assert!(msg.contains("image."), "{msg}");
        }
    }

    #[test]
    fn unknown_field_and_wrong_type() {
        let (line, _, msg) = err(&EXAMPLE.replace("spp = 2", "spp = 2\nspq = 3"));
        assert!(msg.contains("spq"), "{msg}");
        assert_eq!(line, 6);
        let (_, _, msg) = err(&EXAMPLE.replace("fov = 45.0", "fov = \"wide\""));
        assert!(
            msg.contains("invalid type") || msg.contains("expected"),
            "{msg}"
        );
        let (_, _, msg) = err(&EXAMPLE.replace("\"trs-slerp\"", "\"slurp\""));
        assert!(msg.contains("slurp") && msg.contains("trs-slerp"), "{msg}");
    }

    #[test]
    fn bad_values() {
        for (from, to, needle) in [
            ("fov = 45.0", "fov = 180.0", "fov"),
            ("warp = { bias = 0.7 }", "warp = { bias = 1.5 }", "bias"),
            ("warp = { bias = 0.7 }", "warp = \"wobbly\"", "wobbly"),
            ("table = \"auto\"", "table = 0", "camera.table"),
            ("max_error_px = 0.05", "max_error_px = -1.0", "max_error_px"),
            ("shutter = [0.0, 1.0]", "shutter = [1.0, 0.0]", "shutter"),
            (
                "albedo = [0.8, 0.7, 0.6]",
                "albedo = [1.8, 0.7, 0.6]",
                "albedo",
            ),
            ("scale = 2.0", "scale = 0.0", "scale"),
            (
                "edge_v = [2.0, 0.0, 0.0]",
                "edge_v = [0.0, 0.0, 4.0]",
                "parallel",
            ),
            (
                "direction = [0.0, 2.0, 0.0]",
                "direction = [0.0, 0.0]",
                "sun.direction",
            ),
        ] {
            let text = EXAMPLE.replace(from, to);
            assert_ne!(text, EXAMPLE, "{from}");
            let (_, _, msg) = err(&text);
            assert!(msg.contains(needle), "{to}: {msg}");
        }
    }

    #[test]
    fn unknown_warp_message() {
        let text = EXAMPLE.replace("warp = { bias = 0.7 }", "warp = \"wobbly\"");
        let (line, col, msg) = err(&text);
        let want = text.lines().position(|l| l == "warp = \"wobbly\"").unwrap() + 1;
        assert_eq!((line, col), (want, 8));
        assert_eq!(
            msg,
            "`camera.warp`: unknown warp `wobbly`: expected linear, ease-in, ease-out, smoothstep or { bias = b } with 0 < b < 1"
        );
        for name in ["linear", "ease-in", "ease-out", "smoothstep"] {
            let text = EXAMPLE.replace("warp = { bias = 0.7 }", &format!("warp = \"{name}\""));
            let s = parse_scene(&text, Path::new("s/scene.toml")).unwrap();
            assert_eq!(s.camera.shutter.warp.name(), name);
        }
    }

    /// The singular-transform check is relative (Hadamard's bound): a rank-deficient
    /// `object_to_world` is refused; a tiny but regular uniform scale is not.
    #[test]
    fn singular_mesh_transform() {
        let flat = "object_to_world = [[1.0, 0.0, 0.0, 0.0], [0.0, 0.0, 0.0, 0.0], [0.0, 0.0, 1.0, 0.0], [0.0, 0.0, 0.0, 1.0]]";
        let text = EXAMPLE.replace("scale = 2.0\ntranslate = [0.0, -1.0, 0.0]", flat);
        assert_ne!(text, EXAMPLE);
        let (_, _, msg) = err(&text);
        assert_eq!(msg, "mesh[0]: the object-to-world transform is singular");
        let tiny = EXAMPLE.replace("scale = 2.0", "scale = 1e-6");
        assert!(parse_scene(&tiny, Path::new("s/scene.toml")).is_ok());
    }

    #[test]
    fn missing_file_is_io_error() {
        let e = load_scene(Path::new("/nonexistent/scene.toml")).unwrap_err();
        assert!(matches!(e, SceneError::Io { .. }));
        assert!(e
            .to_string()
            .starts_with("/nonexistent/scene.toml: cannot read"));
    }

    #[test]
    fn camera_only_ignores_other_tables() {
        let text = "[camera]\nscheme = \"matrix-lerp\"\n[[camera.keys]]\ntime = 0.0\neye = [0.0, 0.0, 1.0]\nlook = [0.0, 0.0, 0.0]\nup = [0.0, 1.0, 0.0]\nfov = 30.0\n[whatever]\nx = 1\n";
        let c = parse_camera(text, Path::new("c.toml")).unwrap();
        assert_eq!(c.path.scheme(), Scheme::MatrixLerp);
        assert!(parse_scene(text, Path::new("c.toml")).is_err());
    }
}
