//! # shutter-core
//!
//! Camera paths for motion blur (f64, no GPU code): every interpolation scheme of the
//! pbrt lab (Exercise 6.1) done properly, time warps of the shutter, precomputed matrix
//! tables with a stated error bound, and error metrics against a reference path.
//!
//! Conventions: right-handed world; a camera looks down its −z axis with +y up; a
//! camera-to-world matrix (`world_from_camera`) maps camera-space column vectors to world
//! space, its columns are right, up, −view direction, eye.

pub mod path;
pub mod scheme;
pub mod lookat;
pub mod warp;
pub mod table;
pub mod error;
pub mod scene;

pub use error::PathError;
pub use lookat::LookAt;
pub use path::{CameraPath, CameraSample, Key, Pose};
pub use scheme::Scheme;
pub use table::{CameraTable, ErrorBudget, Lookup};
pub use warp::{Shutter, TimeWarp};
