//! Scene descriptions: the image, the camera, meshes and lights, as read from a scene
//! file (TOML). Parsing lands in this module; the types are the contract the renderer
//! consumes.

use std::path::PathBuf;

use glam::{DMat4, DVec3};

use crate::{CameraPath, Lookup, Shutter};

/// Image size, samples per pixel and the sampler seed.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ImageSettings {
    /// Width in pixels (≥ 1).
    pub width: u32,
    /// Height in pixels (≥ 1).
    pub height: u32,
    /// Samples per pixel (≥ 1).
    pub spp: u32,
    /// Seed of the sample sequence.
    pub seed: u32,
}

/// How many table entries the renderer uses.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum TableSize {
    /// Chosen from the error budget (`max_error_px`).
    Auto,
    /// A fixed number of entries (≥ 1).
    Fixed(usize),
}

/// The camera of a scene: its path, the shutter, and how rays get their matrix.
#[derive(Clone, Debug)]
pub struct CameraDesc {
    /// The validated path.
    pub path: CameraPath,
    /// Shutter interval and warp.
    pub shutter: Shutter,
    /// Table size.
    pub table: TableSize,
    /// Lookup mode.
    pub lookup: Lookup,
    /// Error budget of `TableSize::Auto`, pixels.
    pub max_error_px: f64,
}

/// One triangle mesh from an OBJ file.
#[derive(Clone, Debug, PartialEq)]
pub struct MeshDesc {
    /// OBJ path, resolved against the scene file's folder.
    pub path: PathBuf,
    /// Object-to-world transform.
    pub world_from_object: DMat4,
    /// Diffuse albedo, linear RGB in [0, 1].
    pub albedo: DVec3,
    /// Emitted radiance, linear RGB.
    pub emission: DVec3,
}

/// A directional light with hard shadows.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Sun {
    /// Unit direction from the scene toward the sun.
    pub direction: DVec3,
    /// Irradiance on a surface facing the sun, linear RGB.
    pub irradiance: DVec3,
}

/// A one-sided rectangular area light: the points corner + a·edge_u + b·edge_v,
/// a, b ∈ [0, 1], emitting toward normalize(edge_u × edge_v).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct AreaLight {
    /// One corner.
    pub corner: DVec3,
    /// First edge.
    pub edge_u: DVec3,
    /// Second edge.
    pub edge_v: DVec3,
    /// Emitted radiance, linear RGB.
    pub emission: DVec3,
}

/// A whole scene.
#[derive(Clone, Debug)]
pub struct SceneDesc {
    /// Image settings.
    pub image: ImageSettings,
    /// Camera.
    pub camera: CameraDesc,
    /// Meshes.
    pub meshes: Vec<MeshDesc>,
    /// Optional sun.
    pub sun: Option<Sun>,
    /// Area lights.
    pub area_lights: Vec<AreaLight>,
    /// Radiance of rays that miss, linear RGB.
    pub sky: DVec3,
}

mod camera;
mod check;
mod error;
mod file;
mod raw;
mod world;
pub use file::{
    load_camera, load_scene, parse_camera, parse_scene, SceneError, MAX_IMAGE_SIDE, MAX_SPP,
};
