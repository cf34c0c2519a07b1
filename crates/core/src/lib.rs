//! # shutter-core
//!
//! Camera paths for motion blur (f64, no GPU code): every interpolation scheme of the
//! pbrt lab (Exercise 6.1) done properly, time warps of the shutter, precomputed matrix
//! tables with a stated error bound, and error metrics against a reference path.
//!
//! Conventions: right-handed world; a camera looks down its −z axis with +y up; a
//! camera-to-world matrix (`world_from_camera`) maps camera-space column vectors to world
//! space, its columns are right, up, −view direction, eye.
//!
//! ## Embedding: keys → path → table → matrices
//!
//! ```
//! use shutter_core::glam::DVec3;
//! use shutter_core::{CameraPath, CameraTable, ErrorBudget, Key, LookAt, Lookup, Pose, Scheme};
//!
//! let key = |time: f64, eye: DVec3, up: DVec3| Key {
//!     time,
//!     pose: Pose::LookAt(LookAt { eye, look: DVec3::ZERO, up }),
//!     fov_deg: 40.0,
//! };
//! // The lab's roll: up turns from +y to +x over the shutter.
//! let path = CameraPath::new(
//!     Scheme::TrsSlerp,
//!     vec![key(0.0, DVec3::new(1.0, 1.0, 8.0), DVec3::Y), key(1.0, DVec3::new(1.0, 1.0, 8.0), DVec3::X)],
//! )?;
//! let budget = ErrorBudget { width: 640, height: 480, max_error_px: 0.25 };
//! let (table, bound) = CameraTable::auto(&path, 0.0, 1.0, Lookup::Linear, budget)?;
//! assert!(bound.max_error_px <= 0.25);
//! // What a renderer uploads: one f32 camera-to-world matrix per entry.
//! let upload: Vec<[f32; 16]> = table.entries().iter().map(|e| e.world_from_camera.as_mat4().to_cols_array()).collect();
//! assert_eq!(upload.len(), table.len());
//! // And what a ray at time 0.3 sees.
//! let m = table.linear(0.3).world_from_camera;
//! assert!((m.w_axis.truncate() - DVec3::new(1.0, 1.0, 8.0)).length() < 1e-12);
//! # Ok::<(), shutter_core::PathError>(())
//! ```
#![warn(missing_docs)]
// `!(x > tol)` is deliberate throughout: it refuses NaN along with the small values.
#![allow(clippy::neg_cmp_op_on_partial_ord)]

pub use glam;

pub mod animated;
pub mod cut;
pub mod decompose;
pub mod dual_quat;
pub mod error;
pub mod film;
pub mod gltf;
pub mod linalg;
pub mod lookat;
pub mod matrix_exp;
pub mod matrix_log;
pub mod matrix_sqrt;
pub mod metrics;
pub mod motion;
pub mod path;
pub mod pixel_error;
pub mod rolling;
pub(crate) mod rotation_stretch;
pub mod sampled;
pub mod scene;
pub mod scheme;
pub mod slerp;
pub mod table;
#[cfg(test)]
mod test_support;
pub mod tolerance;
pub mod transform_path;
pub mod warp;

pub use decompose::Trs;
pub use error::PathError;
pub use lookat::LookAt;
pub use motion::{Aabb, MotionBounds};
pub use path::{CameraChain, CameraPath, CameraSample, Key, Pose};
pub use pixel_error::ErrorBound;
pub use sampled::TimeSampled;
pub use scheme::Scheme;
pub use table::{CameraTable, ErrorBudget, Lookup};
pub use transform_path::{TransformKey, TransformPath};
pub use warp::{Shutter, TimeWarp};
