//! The image at which the benchmark states errors: its size and label, and the fast
//! ray-angle metric of shutter-core ([`RayGrid`], a [`GRID_SIDE`]² grid of image points
//! with the corners, edge midpoints and centre).

use glam::DMat4;
use shutter_core::metrics::{pixel_angle_at_centre, RayGrid};
use shutter_core::CameraSample;

pub use shutter_core::pixel_error::ARCSEC_PER_RAD;

/// Raster positions per side of the grid on which the ray-angle error is taken.
pub const GRID_SIDE: usize = 7;

/// An image size and the grid of rays compared on it.
#[derive(Clone, Debug)]
pub struct ImageGrid {
    /// Width, pixels.
    pub width: u32,
    /// Height, pixels.
    pub height: u32,
    rays: RayGrid,
}

impl ImageGrid {
    /// The grid of a `width` × `height` image.
    pub fn new(width: u32, height: u32) -> ImageGrid {
        ImageGrid {
            width,
            height,
            rays: RayGrid::new(width, height, GRID_SIDE),
        }
    }

    /// The label `WxH`.
    pub fn label(&self) -> String {
        format!("{}x{}", self.width, self.height)
    }

    /// The angle one pixel subtends at the image centre for a vertical fov, radians.
    pub fn pixel_angle(&self, fov_deg: f64) -> f64 {
        pixel_angle_at_centre(fov_deg, self.height)
    }

    /// The largest angle (radians) between the rays of two cameras (world_from_camera,
    /// fov in degrees) through the same grid point.
    pub fn max_angle(&self, a: (&DMat4, f64), b: (&DMat4, f64)) -> f64 {
        let sample = |(m, fov_deg): (&DMat4, f64)| CameraSample {
            world_from_camera: *m,
            fov_deg,
        };
        self.rays.max_angle_rad(&sample(a), &sample(b))
    }
}
