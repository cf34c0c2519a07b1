//! Ray-angle errors and their size in pixels: the camera-ray convention shared by the
//! table bound ([`crate::table`]) and the metrics ([`crate::metrics`]).
//!
//! A camera looks down −z with +y up. The ray through normalised image point (x, y),
//! x, y ∈ [−1, 1] (x = 2px/W − 1, y = 1 − 2py/H for pixel coordinates (px, py), y
//! down), has the camera-space direction (x·aspect·tan(fov/2), y·tan(fov/2), −1),
//! aspect = W/H (pbrt-v4's `PerspectiveCamera` with the screen window
//! [−aspect, aspect] × [−1, 1]).

use std::fmt;

use glam::DVec3;

/// Arcseconds per radian, 180·3600/π.
pub const ARCSEC_PER_RAD: f64 = 180.0 * 3600.0 / std::f64::consts::PI;

/// Camera-space ray direction (not normalised, z = −1) through normalised image point
/// (x, y) ∈ [−1, 1]²: (x·aspect·tan_half_fov, y·tan_half_fov, −1).
///
/// The products are taken left to right, x·aspect first, so every caller gets the same
/// bits for the same point.
pub fn camera_direction(x: f64, y: f64, tan_half_fov: f64, aspect: f64) -> DVec3 {
    DVec3::new(x * aspect * tan_half_fov, y * tan_half_fov, -1.0)
}

/// Angular size of the central pixel, 2·atan(tan(fov/2)/height), radians.
pub fn pixel_angle_at_centre(fov_deg: f64, height: u32) -> f64 {
    2.0 * ((fov_deg.to_radians() / 2.0).tan() / height as f64).atan()
}

/// The error a table guarantees for one lookup and image: the largest angle between a
/// table ray and the exact path's ray through the same image point, at any time of the
/// shutter.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ErrorBound {
    /// The angle, arcseconds.
    pub max_angle_arcsec: f64,
    /// The angle in pixels: divided by the central pixel's angle at the smallest fov.
    pub max_error_px: f64,
}

impl ErrorBound {
    /// No error.
    pub const ZERO: ErrorBound = ErrorBound {
        max_angle_arcsec: 0.0,
        max_error_px: 0.0,
    };
}

impl fmt::Display for ErrorBound {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "{:.4}″ ({:.4} px)",
            self.max_angle_arcsec, self.max_error_px
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn display_and_conventions() {
        assert_eq!(
            format!(
                "{}",
                ErrorBound {
                    max_angle_arcsec: 1.5,
                    max_error_px: 0.25
                }
            ),
            "1.5000″ (0.2500 px)"
        );
        let t = 20f64.to_radians().tan();
        assert_eq!(
            camera_direction(1.0, -1.0, t, 4.0 / 3.0),
            DVec3::new(4.0 / 3.0 * t, -t, -1.0)
        );
        assert_eq!(pixel_angle_at_centre(90.0, 2), 2.0 * 0.5f64.atan());
    }
}
