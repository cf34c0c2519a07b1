//! # shutter-render
//!
//! Shutter's renderer: one obvhs CWBVH over the scene's triangles, traced by a WGSL
//! compute kernel (`shaders/`), one invocation per pixel sample, each ray at its own
//! time in the shutter with the camera from a table of precomputed matrices (`nearest`,
//! `linear`) or evaluated exactly in the shader. A CPU reference traces the same samples
//! with obvhs's CPU traversal. Images are written as PNG or OpenEXR.
//!
//! Everything is traced in camera-world space (pbrt-v4): world coordinates minus the
//! camera's eye at mid-shutter, subtracted in f64 before the f32 conversion.

#![warn(missing_docs)]

mod camera;
mod cpu;
mod gpu;
pub mod layout;
mod output;
pub mod sampling;
mod scene;
pub mod shader_math;

use std::path::PathBuf;

pub use camera::{FrameCamera, EXACT_SCHEMES};
pub use cpu::{render_cpu, render_cpu_mode, render_cpu_pixel, trace_rays_cpu};
pub use gpu::{
    no_adapter_error, Gpu, GpuRenderer, PreparedScene, DRIVER_HINT, SHADER_SOURCE, TRACE_WORKGROUP,
    WORKGROUP_X, WORKGROUP_Y,
};
pub use output::write_image;
pub use scene::{default_build_params, load_obj_triangles, Lighting, Material, Scene};
pub use shutter_core;

/// Image size, samples per pixel and the sampler seed of one render.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct RenderSettings {
    /// Width in pixels (≥ 1).
    pub width: u32,
    /// Height in pixels (≥ 1).
    pub height: u32,
    /// Samples per pixel (≥ 1).
    pub spp: u32,
    /// Seed of the sample sequence.
    pub seed: u32,
}

/// A rendered image: linear RGB, row-major from the top-left pixel.
#[derive(Clone, Debug, PartialEq)]
pub struct Image {
    /// Width in pixels.
    pub width: u32,
    /// Height in pixels.
    pub height: u32,
    /// Linear RGB, the mean of the pixel's samples.
    pub rgb: Vec<[f32; 3]>,
    /// Camera distance of sample 0's hit; `f32::INFINITY` on a miss.
    pub depth: Vec<f32>,
    /// Input index of the triangle sample 0 hit ([`layout::MISS`] on a miss,
    /// [`layout::LIGHT_HIT_BIT`] | light for an area light).
    pub primitive: Vec<u32>,
}

/// Why a render could not be made or written.
#[derive(Debug, thiserror::Error)]
pub enum RenderError {
    /// No GPU adapter: the message names the driver package to install.
    #[error("no GPU adapter found: {0}")]
    NoAdapter(String),
    /// A mesh file that cannot be used.
    #[error("{}{}: {message}", path.display(), line.map(|l| format!(":{l}")).unwrap_or_default())]
    Mesh {
        /// The OBJ file.
        path: PathBuf,
        /// 1-based line, where known.
        line: Option<usize>,
        /// What is wrong.
        message: String,
    },
    /// An in-memory scene that cannot be used.
    #[error("scene: {0}")]
    Scene(String),
    /// An output file that cannot be written.
    #[error("{}: {message}", path.display())]
    Output {
        /// The output path.
        path: PathBuf,
        /// What went wrong.
        message: String,
    },
    /// The camera path refused a table or pose.
    #[error("camera: {0}")]
    Camera(#[from] shutter_core::PathError),
    /// `lookup = "exact"` with a scheme the shader does not evaluate.
    #[error("lookup `exact` is not available for scheme `{scheme}`: the shader evaluates matrix-lerp, lookat-lerp and trs-slerp exactly; use lookup `nearest` or `linear` with a table")]
    ExactUnsupported {
        /// The scheme asked for.
        scheme: shutter_core::Scheme,
    },
    /// Bad render settings.
    #[error("settings: {0}")]
    Settings(String),
    /// The GPU refused something (device request, validation, mapping).
    #[error("GPU: {0}")]
    Gpu(String),
}

pub(crate) fn check_settings(s: &RenderSettings) -> Result<(), RenderError> {
    if s.width == 0 || s.height == 0 {
        return Err(RenderError::Settings(format!(
            "image size {}×{}: both must be ≥ 1",
            s.width, s.height
        )));
    }
    if s.spp == 0 {
        return Err(RenderError::Settings("spp must be ≥ 1".into()));
    }
    if u64::from(s.width) * u64::from(s.height) > u64::from(u32::MAX / 2) {
        return Err(RenderError::Settings(format!(
            "image size {}×{} is too large",
            s.width, s.height
        )));
    }
    Ok(())
}
