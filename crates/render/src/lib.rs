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
//!
//! A render: [`Scene::load`] and [`FrameCamera::new`] from a `SceneDesc`, a [`RenderJob`]
//! that checks they fit the image settings, then [`GpuRenderer::render`] (or
//! [`render_cpu`]) and [`write_image`]. `docs/architecture.md` follows a scene from file
//! to pixel.

#![warn(missing_docs)]

mod camera;
mod cpu;
mod error;
mod geometry;
mod gpu;
mod image;
mod instance;
mod job;
pub mod layout;
mod output;
pub mod sampling;
mod scene;
mod tlas;
pub mod twin;

pub use camera::{FrameCamera, EXACT_SCHEMES};
pub use cpu::{render_cpu, render_cpu_pixel, trace_rays_cpu};
pub use error::RenderError;
pub use geometry::ShotGeometry;
pub use gpu::{
    no_adapter_error, Gpu, GpuRenderer, KernelOptions, PipelineKey, PreparedScene, Profile, Tile,
    TilePlan, DRIVER_HINT, MAX_TILE_PIXELS, SAMPLES_PER_SUBMIT, SHADER_SOURCE, TRACE_WORKGROUP,
    WORKGROUP_X, WORKGROUP_Y,
};
pub use image::{rmse, srgb8, Image};
pub use job::RenderJob;
pub use layout::RenderMode;
pub use output::{write_atomic, write_image};
pub use scene::{
    bvh_depth, default_build_params, load_obj_triangles, mesh_triangles, Lighting, Material, Scene,
};
pub use shutter_core;
pub use shutter_core::scene::ImageSettings;
