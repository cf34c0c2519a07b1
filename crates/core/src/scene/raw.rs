//! The raw tables of a scene file as serde reads them: unknown fields and wrong types
//! are refused here, with the span toml reports; every value keeps its span
//! (`Spanned`) for the checks of meaning.

use serde::Deserialize;
use toml::Spanned;

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct RawScene {
    pub(super) image: Option<Spanned<RawImage>>,
    pub(super) camera: Spanned<RawCamera>,
    #[serde(default)]
    pub(super) mesh: Vec<Spanned<RawMesh>>,
    pub(super) sun: Option<Spanned<RawSun>>,
    #[serde(default)]
    pub(super) area_light: Vec<Spanned<RawAreaLight>>,
    pub(super) sky: Option<Spanned<RawSky>>,
}

/// Only the `[camera]` table; every other table is ignored (for `shutter path`).
#[derive(Deserialize)]
pub(super) struct RawCameraOnly {
    pub(super) camera: Spanned<RawCamera>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct RawImage {
    pub(super) width: Option<Spanned<i64>>,
    pub(super) height: Option<Spanned<i64>>,
    pub(super) spp: Option<Spanned<i64>>,
    pub(super) seed: Option<Spanned<i64>>,
}

/// `[[camera.keys]]` as serde reads them.
pub(super) type RawKeys = Spanned<Vec<Spanned<RawKey>>>;

/// `[camera]`; `K` is [`RawKeys`] in a scene file of its own, `Option<RawKeys>` beside a
/// `[gltf]` table (whose camera gives the keys unless the table does). As everywhere in
/// a scene file, `[[camera.keys]]` needs an explicit `[camera]` before it: toml cannot
/// span an implicit table.
#[derive(Clone, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct RawCamera<K = RawKeys> {
    pub(super) scheme: Option<Spanned<String>>,
    pub(super) shutter: Option<Spanned<Vec<f64>>>,
    pub(super) fps: Option<Spanned<f64>>,
    pub(super) shutter_angle: Option<Spanned<f64>>,
    pub(super) shutter_position: Option<Spanned<String>>,
    pub(super) frame: Option<Spanned<f64>>,
    pub(super) frame_offset: Option<Spanned<f64>>,
    pub(super) rolling_shutter: Option<Spanned<RawRolling>>,
    pub(super) warp: Option<Spanned<RawWarp>>,
    pub(super) table: Option<Spanned<RawTable>>,
    pub(super) lookup: Option<Spanned<String>>,
    pub(super) max_error_px: Option<Spanned<f64>>,
    pub(super) keys: K,
}

#[derive(Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct RawRolling {
    pub(super) readout: Spanned<f64>,
    pub(super) direction: Option<Spanned<String>>,
}

#[derive(Clone, Deserialize)]
#[serde(untagged)]
pub(super) enum RawWarp {
    Name(String),
    Bias { bias: f64 },
}

#[derive(Clone, Deserialize)]
#[serde(untagged)]
pub(super) enum RawTable {
    Count(i64),
    Name(String),
}

#[derive(Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct RawKey {
    pub(super) time: Spanned<f64>,
    pub(super) eye: Option<Spanned<Vec<f64>>>,
    pub(super) look: Option<Spanned<Vec<f64>>>,
    pub(super) up: Option<Spanned<Vec<f64>>>,
    pub(super) camera_to_world: Option<Spanned<Vec<Vec<f64>>>>,
    pub(super) fov: Spanned<f64>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct RawMesh {
    pub(super) path: Spanned<String>,
    pub(super) albedo: Option<Spanned<Vec<f64>>>,
    pub(super) emission: Option<Spanned<Vec<f64>>>,
    pub(super) double_sided: Option<bool>,
    pub(super) scale: Option<Spanned<RawScale>>,
    pub(super) rotate: Option<Spanned<RawRotate>>,
    pub(super) translate: Option<Spanned<Vec<f64>>>,
    pub(super) object_to_world: Option<Spanned<Vec<Vec<f64>>>>,
    pub(super) scheme: Option<Spanned<String>>,
    pub(super) keys: Option<Spanned<Vec<Spanned<RawMeshKey>>>>,
}

/// One `[[mesh.keys]]`: a time and the same transform forms as a fixed mesh.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct RawMeshKey {
    pub(super) time: Spanned<f64>,
    pub(super) scale: Option<Spanned<RawScale>>,
    pub(super) rotate: Option<Spanned<RawRotate>>,
    pub(super) translate: Option<Spanned<Vec<f64>>>,
    pub(super) object_to_world: Option<Spanned<Vec<Vec<f64>>>>,
}

#[derive(Deserialize)]
#[serde(untagged)]
pub(super) enum RawScale {
    Uniform(f64),
    PerAxis(Vec<f64>),
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct RawRotate {
    pub(super) axis: Vec<f64>,
    pub(super) degrees: f64,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct RawSun {
    pub(super) direction: Spanned<Vec<f64>>,
    pub(super) irradiance: Spanned<Vec<f64>>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct RawAreaLight {
    pub(super) corner: Spanned<Vec<f64>>,
    pub(super) edge_u: Spanned<Vec<f64>>,
    pub(super) edge_v: Spanned<Vec<f64>>,
    pub(super) emission: Spanned<Vec<f64>>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct RawSky {
    pub(super) radiance: Spanned<Vec<f64>>,
}

/// A scene file with a `[gltf]` table: the shot's meshes, camera and sun come from the
/// glTF file, beside Shutter's own image settings, camera overrides, meshes, lights
/// and sky.
#[derive(Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct RawGltfScene {
    pub(super) gltf: Option<Spanned<RawGltf>>,
    pub(super) image: Option<Spanned<RawImage>>,
    pub(super) camera: Option<Spanned<RawCamera<Option<RawKeys>>>>,
    #[serde(default)]
    pub(super) mesh: Vec<Spanned<RawMesh>>,
    pub(super) sun: Option<Spanned<RawSun>>,
    #[serde(default)]
    pub(super) area_light: Vec<Spanned<RawAreaLight>>,
    pub(super) sky: Option<Spanned<RawSky>>,
}

/// `[gltf]`: the file (relative to the scene file) and the camera node's name.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct RawGltf {
    pub(super) path: Spanned<String>,
    pub(super) camera: Option<Spanned<String>>,
}
