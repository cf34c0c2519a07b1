//! Scene files (TOML) → [`SceneDesc`], with errors that name the file, the line, the
//! column and the field.
//!
//! The format is documented field by field in the repository's README. Parsing runs in
//! two steps: serde reads the raw tables (rejecting unknown fields and wrong types, with
//! the span toml reports), then each value is checked for its meaning (ranges, finite
//! numbers, a key with exactly one pose form, increasing key times), again with the span
//! of the offending value.

use std::fmt;
use std::ops::Range;
use std::path::{Path, PathBuf};

use glam::{DMat4, DVec3, DVec4};
use serde::Deserialize;
use toml::Spanned;

use super::{AreaLight, CameraDesc, ImageSettings, MeshDesc, SceneDesc, Sun, TableSize};
use crate::table::TABLE_FIXED_MAX;
use crate::{CameraPath, Key, LookAt, Lookup, Pose, Scheme, Shutter, TimeWarp};

/// Largest image side accepted, pixels: 16384 covers 16K renders; beyond it a typo is
/// far likelier than intent.
pub const MAX_IMAGE_SIDE: u32 = 16_384;
/// Largest samples per pixel accepted.
pub const MAX_SPP: u32 = 1 << 16;

/// A scene-file error: `file:line:col: message`.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum SceneError {
    /// The file could not be read.
    #[error("{}: cannot read scene file: {message}", file.display())]
    Io {
        /// The scene file.
        file: PathBuf,
        /// The OS error.
        message: String,
    },
    /// The file was read but its content is wrong at a location.
    #[error("{}:{line}:{col}: {message}", file.display())]
    At {
        /// The scene file.
        file: PathBuf,
        /// 1-based line.
        line: usize,
        /// 1-based column.
        col: usize,
        /// What is wrong and what was expected.
        message: String,
    },
}

/// Where in the text a problem is: a byte span.
struct Located {
    span: Range<usize>,
    message: String,
}

impl Located {
    fn new(span: Range<usize>, message: impl fmt::Display) -> Self {
        Self {
            span,
            message: message.to_string(),
        }
    }
}

fn line_col(text: &str, offset: usize) -> (usize, usize) {
    let offset = offset.min(text.len());
    let before = &text[..offset];
    let line = before.matches('\n').count() + 1;
    let col = before.rsplit('\n').next().map_or(0, |l| l.chars().count()) + 1;
    (line, col)
}

// ---------------------------------------------------------------------------------
// Raw tables, as serde reads them.

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawScene {
    image: Option<Spanned<RawImage>>,
    camera: Spanned<RawCamera>,
    #[serde(default)]
    mesh: Vec<Spanned<RawMesh>>,
    sun: Option<Spanned<RawSun>>,
    #[serde(default)]
    area_light: Vec<Spanned<RawAreaLight>>,
    sky: Option<Spanned<RawSky>>,
}

/// Only the `[camera]` table; every other table is ignored (for `shutter path`).
#[derive(Deserialize)]
struct RawCameraOnly {
    camera: Spanned<RawCamera>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawImage {
    width: Option<Spanned<i64>>,
    height: Option<Spanned<i64>>,
    spp: Option<Spanned<i64>>,
    seed: Option<Spanned<i64>>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawCamera {
    scheme: Option<Spanned<String>>,
    shutter: Option<Spanned<Vec<f64>>>,
    warp: Option<Spanned<RawWarp>>,
    table: Option<Spanned<RawTable>>,
    lookup: Option<Spanned<String>>,
    max_error_px: Option<Spanned<f64>>,
    keys: Spanned<Vec<Spanned<RawKey>>>,
}

#[derive(Deserialize)]
#[serde(untagged)]
enum RawWarp {
    Name(String),
    Bias { bias: f64 },
}

#[derive(Deserialize)]
#[serde(untagged)]
enum RawTable {
    Count(i64),
    Name(String),
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawKey {
    time: Spanned<f64>,
    eye: Option<Spanned<Vec<f64>>>,
    look: Option<Spanned<Vec<f64>>>,
    up: Option<Spanned<Vec<f64>>>,
    camera_to_world: Option<Spanned<Vec<Vec<f64>>>>,
    fov: Spanned<f64>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawMesh {
    path: Spanned<String>,
    albedo: Option<Spanned<Vec<f64>>>,
    emission: Option<Spanned<Vec<f64>>>,
    scale: Option<Spanned<RawScale>>,
    rotate: Option<Spanned<RawRotate>>,
    translate: Option<Spanned<Vec<f64>>>,
    object_to_world: Option<Spanned<Vec<Vec<f64>>>>,
}

#[derive(Deserialize)]
#[serde(untagged)]
enum RawScale {
    Uniform(f64),
    PerAxis(Vec<f64>),
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawRotate {
    axis: Vec<f64>,
    degrees: f64,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawSun {
    direction: Spanned<Vec<f64>>,
    irradiance: Spanned<Vec<f64>>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawAreaLight {
    corner: Spanned<Vec<f64>>,
    edge_u: Spanned<Vec<f64>>,
    edge_v: Spanned<Vec<f64>>,
    emission: Spanned<Vec<f64>>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawSky {
    radiance: Spanned<Vec<f64>>,
}

// ---------------------------------------------------------------------------------
// Checks of meaning.

fn vec3(field: &str, v: &Spanned<Vec<f64>>) -> Result<DVec3, Located> {
    let a = v.get_ref();
    if a.len() != 3 {
        return Err(Located::new(
            v.span(),
            format!("`{field}` must be 3 numbers [x, y, z], found {}", a.len()),
        ));
    }
    let out = DVec3::new(a[0], a[1], a[2]);
    if !out.is_finite() {
        return Err(Located::new(v.span(), format!("`{field}` must be finite")));
    }
    Ok(out)
}

fn colour(field: &str, v: &Spanned<Vec<f64>>) -> Result<DVec3, Located> {
    let c = vec3(field, v)?;
    if c.min_element() < 0.0 {
        return Err(Located::new(
            v.span(),
            format!("`{field}` must be non-negative linear RGB"),
        ));
    }
    Ok(c)
}

fn matrix_rows(field: &str, v: &Spanned<Vec<Vec<f64>>>) -> Result<DMat4, Located> {
    let rows = v.get_ref();
    if rows.len() != 4 || rows.iter().any(|r| r.len() != 4) {
        return Err(Located::new(
            v.span(),
            format!("`{field}` must be 4 rows of 4 numbers"),
        ));
    }
    if rows.iter().flatten().any(|x| !x.is_finite()) {
        return Err(Located::new(v.span(), format!("`{field}` must be finite")));
    }
    let m = DMat4::from_cols_array_2d(&[
        [rows[0][0], rows[1][0], rows[2][0], rows[3][0]],
        [rows[0][1], rows[1][1], rows[2][1], rows[3][1]],
        [rows[0][2], rows[1][2], rows[2][2], rows[3][2]],
        [rows[0][3], rows[1][3], rows[2][3], rows[3][3]],
    ]);
    if m.row(3) != DVec4::new(0.0, 0.0, 0.0, 1.0) {
        return Err(Located::new(
            v.span(),
            format!("`{field}` must be affine: its last row must be [0, 0, 0, 1]"),
        ));
    }
    Ok(m)
}

fn int_in(field: &str, v: &Spanned<i64>, lo: i64, hi: i64) -> Result<i64, Located> {
    let x = *v.get_ref();
    if x < lo || x > hi {
        return Err(Located::new(
            v.span(),
            format!("`{field}` must be an integer in {lo}..={hi}, found {x}"),
        ));
    }
    Ok(x)
}

fn image(raw: Option<&Spanned<RawImage>>) -> Result<ImageSettings, Located> {
    let mut out = ImageSettings {
        width: 640,
        height: 480,
        spp: 16,
        seed: 0,
    };
    let Some(raw) = raw else { return Ok(out) };
    let raw = raw.get_ref();
    let side = i64::from(MAX_IMAGE_SIDE);
    if let Some(w) = &raw.width {
        out.width = int_in("image.width", w, 1, side)? as u32;
    }
    if let Some(h) = &raw.height {
        out.height = int_in("image.height", h, 1, side)? as u32;
    }
    if let Some(s) = &raw.spp {
        out.spp = int_in("image.spp", s, 1, i64::from(MAX_SPP))? as u32;
    }
    if let Some(s) = &raw.seed {
        out.seed = int_in("image.seed", s, 0, i64::from(u32::MAX))? as u32;
    }
    Ok(out)
}

fn key(index: usize, raw: &Spanned<RawKey>) -> Result<Key, Located> {
    let span = raw.span();
    let k = raw.get_ref();
    let field = |f: &str| format!("camera.keys[{index}].{f}");
    let time = *k.time.get_ref();
    if !time.is_finite() {
        return Err(Located::new(
            k.time.span(),
            format!("`{}` must be finite", field("time")),
        ));
    }
    let fov_deg = *k.fov.get_ref();
    if !(fov_deg > 0.0 && fov_deg < 180.0) {
        return Err(Located::new(
            k.fov.span(),
            format!(
                "`{}` is the vertical field of view in degrees: expected 0 < fov < 180, found {fov_deg}",
                field("fov")
            ),
        ));
    }
    let lookat_fields = [&k.eye, &k.look, &k.up];
    let has_lookat = lookat_fields.iter().any(|f| f.is_some());
    let pose = match (&k.camera_to_world, has_lookat) {
        (Some(_), true) => {
            return Err(Located::new(
                span,
                format!(
                    "camera.keys[{index}] has both forms: give either eye/look/up or camera_to_world, not both"
                ),
            ))
        }
        (None, false) => {
            return Err(Located::new(
                span,
                format!(
                    "camera.keys[{index}] has no pose: expected eye, look and up, or camera_to_world"
                ),
            ))
        }
        (Some(m), false) => {
            let m = matrix_rows(&field("camera_to_world"), m)?;
            Pose::Matrix(m)
        }
        (None, true) => {
            let get = |name: &str, v: &Option<Spanned<Vec<f64>>>| match v {
                Some(v) => vec3(&field(name), v),
                None => Err(Located::new(
                    span.clone(),
                    format!(
                        "camera.keys[{index}] lacks `{name}`: the LookAt form needs eye, look and up"
                    ),
                )),
            };
            let l = LookAt {
                eye: get("eye", &k.eye)?,
                look: get("look", &k.look)?,
                up: get("up", &k.up)?,
            };
            if let Err(e) = l.world_from_camera() {
                return Err(Located::new(span, format!("camera.keys[{index}]: {e}")));
            }
            Pose::LookAt(l)
        }
    };
    Ok(Key {
        time,
        pose,
        fov_deg,
    })
}

fn camera(raw: &Spanned<RawCamera>) -> Result<CameraDesc, Located> {
    let c = raw.get_ref();
    let scheme = match &c.scheme {
        None => Scheme::TrsSlerp,
        Some(s) => s
            .get_ref()
            .parse::<Scheme>()
            .map_err(|e| Located::new(s.span(), format!("`camera.scheme`: {e}")))?,
    };
    let lookup = match &c.lookup {
        None => Lookup::Linear,
        Some(s) => s
            .get_ref()
            .parse::<Lookup>()
            .map_err(|e| Located::new(s.span(), format!("`camera.lookup`: {e}")))?,
    };
    let warp = match &c.warp {
        None => TimeWarp::Linear,
        Some(w) => match w.get_ref() {
            RawWarp::Name(n) => n
                .parse::<TimeWarp>()
                .map_err(|e| Located::new(w.span(), format!("`camera.warp`: {e}")))?,
            RawWarp::Bias { bias } => {
                if !(*bias > 0.0 && *bias < 1.0) {
                    return Err(Located::new(
                        w.span(),
                        format!("`camera.warp.bias` must be in (0, 1), found {bias}"),
                    ));
                }
                TimeWarp::Bias(*bias)
            }
        },
    };
    let max_error_px = match &c.max_error_px {
        None => 0.05,
        Some(e) => {
            let v = *e.get_ref();
            if !(v.is_finite() && v > 0.0) {
                return Err(Located::new(
                    e.span(),
                    format!("`camera.max_error_px` must be a positive number of pixels, found {v}"),
                ));
            }
            v
        }
    };
    let table = match &c.table {
        None => TableSize::Auto,
        Some(t) => match t.get_ref() {
            RawTable::Name(n) if n == "auto" => TableSize::Auto,
            RawTable::Count(n) if *n >= 1 && *n as u64 <= TABLE_FIXED_MAX as u64 => {
                TableSize::Fixed(*n as usize)
            }
            _ => {
                return Err(Located::new(
                    t.span(),
                    format!(
                        "`camera.table` must be \"auto\" or a number of entries in 1..={TABLE_FIXED_MAX}"
                    ),
                ))
            }
        },
    };

    let raw_keys = c.keys.get_ref();
    if raw_keys.is_empty() {
        return Err(Located::new(
            c.keys.span(),
            "`camera.keys` is empty: a camera needs at least one key",
        ));
    }
    let mut keys = Vec::with_capacity(raw_keys.len());
    for (i, rk) in raw_keys.iter().enumerate() {
        let k = key(i, rk)?;
        if let Some(prev) = keys.last().map(|p: &Key| p.time) {
            if k.time <= prev {
                return Err(Located::new(
                    rk.get_ref().time.span(),
                    format!(
                        "`camera.keys[{i}].time` = {} is not after the previous key's time {prev}: key times must strictly increase",
                        k.time
                    ),
                ));
            }
        }
        keys.push(k);
    }
    let (t_first, t_last) = (keys[0].time, keys[keys.len() - 1].time);
    let (open, close) = match &c.shutter {
        None => (t_first, t_last),
        Some(s) => {
            let v = s.get_ref();
            if v.len() != 2 || !v.iter().all(|x| x.is_finite()) || v[0] > v[1] {
                return Err(Located::new(
                    s.span(),
                    "`camera.shutter` must be [open, close] in key time with open <= close",
                ));
            }
            (v[0], v[1])
        }
    };
    let path = CameraPath::new(scheme, keys)
        .map_err(|e| Located::new(raw.span(), format!("camera path ({scheme}): {e}")))?;
    Ok(CameraDesc {
        path,
        shutter: Shutter { open, close, warp },
        table,
        lookup,
        max_error_px,
    })
}

fn mesh(index: usize, raw: &Spanned<RawMesh>, dir: &Path) -> Result<MeshDesc, Located> {
    let m = raw.get_ref();
    let field = |f: &str| format!("mesh[{index}].{f}");
    if m.path.get_ref().is_empty() {
        return Err(Located::new(
            m.path.span(),
            format!("`{}` is empty", field("path")),
        ));
    }
    let path = dir.join(m.path.get_ref());
    let albedo = match &m.albedo {
        None => DVec3::splat(0.8),
        Some(a) => {
            let a_v = colour(&field("albedo"), a)?;
            if a_v.max_element() > 1.0 {
                return Err(Located::new(
                    a.span(),
                    format!("`{}` must be in [0, 1]: a diffuse surface cannot reflect more than it receives", field("albedo")),
                ));
            }
            a_v
        }
    };
    let emission = match &m.emission {
        None => DVec3::ZERO,
        Some(e) => colour(&field("emission"), e)?,
    };
    let trs_given = m.scale.is_some() || m.rotate.is_some() || m.translate.is_some();
    let world_from_object = match (&m.object_to_world, trs_given) {
        (Some(_), true) => {
            return Err(Located::new(
                raw.span(),
                format!(
                    "mesh[{index}] has both `object_to_world` and scale/rotate/translate: give one"
                ),
            ))
        }
        (Some(mat), false) => matrix_rows(&field("object_to_world"), mat)?,
        (None, _) => {
            let s = match &m.scale {
                None => DVec3::ONE,
                Some(s) => {
                    let v = match s.get_ref() {
                        RawScale::Uniform(x) => DVec3::splat(*x),
                        RawScale::PerAxis(v) if v.len() == 3 => DVec3::new(v[0], v[1], v[2]),
                        RawScale::PerAxis(_) => DVec3::NAN,
                    };
                    if !v.is_finite() || v.min_element() <= 0.0 {
                        return Err(Located::new(
                            s.span(),
                            format!(
                                "`{}` must be a positive number or 3 positive numbers",
                                field("scale")
                            ),
                        ));
                    }
                    v
                }
            };
            let r = match &m.rotate {
                None => DMat4::IDENTITY,
                Some(r) => {
                    let rr = r.get_ref();
                    let axis = (rr.axis.len() == 3)
                        .then(|| DVec3::new(rr.axis[0], rr.axis[1], rr.axis[2]))
                        .and_then(|a| a.try_normalize());
                    match axis {
                        Some(a) if rr.degrees.is_finite() => {
                            DMat4::from_axis_angle(a, rr.degrees.to_radians())
                        }
                        _ => {
                            return Err(Located::new(
                                r.span(),
                                format!(
                                "`{}` must be {{ axis = [x, y, z] (non-zero), degrees = number }}",
                                field("rotate")
                            ),
                            ))
                        }
                    }
                }
            };
            let t = match &m.translate {
                None => DVec3::ZERO,
                Some(t) => vec3(&field("translate"), t)?,
            };
            DMat4::from_translation(t) * r * DMat4::from_scale(s)
        }
    };
    if world_from_object.determinant().abs() < 1e-300 || !world_from_object.is_finite() {
        return Err(Located::new(
            raw.span(),
            format!("mesh[{index}]: the object-to-world transform is singular"),
        ));
    }
    Ok(MeshDesc {
        path,
        world_from_object,
        albedo,
        emission,
    })
}

fn scene(raw: &RawScene, dir: &Path) -> Result<SceneDesc, Located> {
    let image = image(raw.image.as_ref())?;
    let camera = camera(&raw.camera)?;
    let meshes = raw
        .mesh
        .iter()
        .enumerate()
        .map(|(i, m)| mesh(i, m, dir))
        .collect::<Result<Vec<_>, _>>()?;
    let sun = match &raw.sun {
        None => None,
        Some(s) => {
            let r = s.get_ref();
            let d = vec3("sun.direction", &r.direction)?;
            let direction = d.try_normalize().ok_or_else(|| {
                Located::new(r.direction.span(), "`sun.direction` must be non-zero")
            })?;
            Some(Sun {
                direction,
                irradiance: colour("sun.irradiance", &r.irradiance)?,
            })
        }
    };
    let area_lights = raw
        .area_light
        .iter()
        .enumerate()
        .map(|(i, l)| {
            let r = l.get_ref();
            let f = |n: &str| format!("area_light[{i}].{n}");
            let light = AreaLight {
                corner: vec3(&f("corner"), &r.corner)?,
                edge_u: vec3(&f("edge_u"), &r.edge_u)?,
                edge_v: vec3(&f("edge_v"), &r.edge_v)?,
                emission: colour(&f("emission"), &r.emission)?,
            };
            if light.edge_u.cross(light.edge_v).length() <= 0.0 {
                return Err(Located::new(
                    l.span(),
                    format!(
                        "area_light[{i}]: edge_u and edge_v are parallel: the light has no area"
                    ),
                ));
            }
            Ok(light)
        })
        .collect::<Result<Vec<_>, _>>()?;
    let sky = match &raw.sky {
        None => DVec3::ZERO,
        Some(s) => colour("sky.radiance", &s.get_ref().radiance)?,
    };
    Ok(SceneDesc {
        image,
        camera,
        meshes,
        sun,
        area_lights,
        sky,
    })
}

fn locate(file: &Path, text: &str, e: Located) -> SceneError {
    let (line, col) = line_col(text, e.span.start);
    SceneError::At {
        file: file.to_path_buf(),
        line,
        col,
        message: e.message,
    }
}

fn toml_error(file: &Path, text: &str, e: toml::de::Error) -> SceneError {
    let (line, col) = e.span().map_or((1, 1), |s| line_col(text, s.start));
    SceneError::At {
        file: file.to_path_buf(),
        line,
        col,
        message: e
            .message()
            .lines()
            .map(str::trim)
            .filter(|l| !l.is_empty())
            .collect::<Vec<_>>()
            .join("; "),
    }
}

/// Parse scene text. `file` names the file in errors and its folder resolves relative
/// mesh paths.
///
/// # Errors
/// [`SceneError::At`] with the line and column of the first problem: malformed TOML, an
/// unknown or mistyped field, a value out of range, a key with both pose forms or
/// neither, key times not strictly increasing, or a path the scheme cannot take.
pub fn parse_scene(text: &str, file: &Path) -> Result<SceneDesc, SceneError> {
    let raw: RawScene = toml::from_str(text).map_err(|e| toml_error(file, text, e))?;
    let dir = file.parent().unwrap_or(Path::new("."));
    scene(&raw, dir).map_err(|e| locate(file, text, e))
}

/// Parse only the `[camera]` table of scene text (other tables are not checked).
///
/// # Errors
/// As [`parse_scene`], for the camera table.
pub fn parse_camera(text: &str, file: &Path) -> Result<CameraDesc, SceneError> {
    let raw: RawCameraOnly = toml::from_str(text).map_err(|e| toml_error(file, text, e))?;
    camera(&raw.camera).map_err(|e| locate(file, text, e))
}

fn read(file: &Path) -> Result<String, SceneError> {
    std::fs::read_to_string(file).map_err(|e| SceneError::Io {
        file: file.to_path_buf(),
        message: e.to_string(),
    })
}

/// Read and parse a scene file.
///
/// # Errors
/// [`SceneError::Io`] when the file cannot be read, else as [`parse_scene`].
pub fn load_scene(file: &Path) -> Result<SceneDesc, SceneError> {
    parse_scene(&read(file)?, file)
}

/// Read a scene file and parse only its `[camera]` table.
///
/// # Errors
/// [`SceneError::Io`] when the file cannot be read, else as [`parse_camera`].
pub fn load_camera(file: &Path) -> Result<CameraDesc, SceneError> {
    parse_camera(&read(file)?, file)
}

#[cfg(test)]
mod tests {
    use super::*;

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
        assert_eq!(s.meshes[0].path, Path::new("s/../meshes/bunny.obj"));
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

    #[test]
    fn line_col_counts_from_one() {
        assert_eq!(line_col("ab\ncd", 0), (1, 1));
        assert_eq!(line_col("ab\ncd", 4), (2, 2));
    }
}
