//! The error measures of the benchmark, written for speed: the largest angle between
//! corresponding camera rays over an image, the size of a pixel, rigidity and the
//! image's angular speed.
//!
//! The ray-angle error is taken over a [`GRID_SIDE`]² grid of raster positions that
//! includes the four corners, the edge midpoints and the centre: the error of a
//! rotation or a fov change is largest on the image's border or at its centre, so the
//! grid finds the maximum over the image to within a few percent at a fraction of the
//! cost of every pixel.

use glam::{DMat3, DMat4, DVec3};

/// Raster positions per side of the grid on which the ray-angle error is taken.
pub const GRID_SIDE: usize = 7;

/// Arcseconds per radian.
pub const ARCSEC_PER_RAD: f64 = 180.0 * 3600.0 / std::f64::consts::PI;

/// An image size and the raster positions at which rays are compared.
#[derive(Clone, Debug)]
pub struct ImageGrid {
    /// Width, pixels.
    pub width: u32,
    /// Height, pixels.
    pub height: u32,
    aspect: f64,
    /// (x, y) in [−1, 1]², +y up: the screen-space position of each ray.
    ndc: Vec<[f64; 2]>,
}

impl ImageGrid {
    /// The grid of a `width` × `height` image.
    pub fn new(width: u32, height: u32) -> ImageGrid {
        let mut ndc = Vec::with_capacity(GRID_SIDE * GRID_SIDE);
        for j in 0..GRID_SIDE {
            for i in 0..GRID_SIDE {
                let x = 2.0 * i as f64 / (GRID_SIDE - 1) as f64 - 1.0;
                let y = 1.0 - 2.0 * j as f64 / (GRID_SIDE - 1) as f64;
                ndc.push([x, y]);
            }
        }
        ImageGrid {
            width,
            height,
            aspect: f64::from(width) / f64::from(height),
            ndc,
        }
    }

    /// The label `WxH`.
    pub fn label(&self) -> String {
        format!("{}x{}", self.width, self.height)
    }

    /// Camera-space unit directions of the grid's rays for a vertical fov.
    pub fn camera_directions(&self, fov_deg: f64, out: &mut Vec<DVec3>) {
        let tan_half = (0.5 * fov_deg.to_radians()).tan();
        out.clear();
        out.extend(
            self.ndc.iter().map(|p| {
                DVec3::new(p[0] * tan_half * self.aspect, p[1] * tan_half, -1.0).normalize()
            }),
        );
    }

    /// The angle one pixel subtends at the image centre for a vertical fov, radians:
    /// 2·atan(tan(fov/2) / height).
    pub fn pixel_angle(&self, fov_deg: f64) -> f64 {
        shutter_core::metrics::pixel_angle_at_centre(fov_deg, self.height)
    }
}

/// World-space unit directions of the grid's rays for a camera.
pub fn world_directions(
    grid: &ImageGrid,
    m: &DMat4,
    fov_deg: f64,
    scratch: &mut Vec<DVec3>,
    out: &mut Vec<DVec3>,
) {
    grid.camera_directions(fov_deg, scratch);
    let m3 = DMat3::from_mat4(*m);
    out.clear();
    out.extend(scratch.iter().map(|d| (m3 * *d).normalize()));
}

/// The angle between two unit vectors, radians, accurate at small angles.
pub fn angle_between(a: DVec3, b: DVec3) -> f64 {
    a.cross(b).length().atan2(a.dot(b))
}

/// The largest angle between corresponding directions of two ray sets, radians.
pub fn max_angle(a: &[DVec3], b: &[DVec3]) -> f64 {
    a.iter()
        .zip(b)
        .map(|(x, y)| angle_between(*x, *y))
        .fold(0.0, f64::max)
}

/// A reusable buffer set for [`RayComparer::max_angle`].
#[derive(Default)]
pub struct RayComparer {
    scratch: Vec<DVec3>,
    a: Vec<DVec3>,
    b: Vec<DVec3>,
}

impl RayComparer {
    /// The largest angle (radians) between the rays of two cameras over the grid.
    pub fn max_angle(&mut self, grid: &ImageGrid, a: (&DMat4, f64), b: (&DMat4, f64)) -> f64 {
        world_directions(grid, a.0, a.1, &mut self.scratch, &mut self.a);
        world_directions(grid, b.0, b.1, &mut self.scratch, &mut self.b);
        max_angle(&self.a, &self.b)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::paths;
    use shutter_core::metrics::max_ray_angle;
    use shutter_core::{CameraPath, CameraTable, Scheme};

    /// The 7×7 grid finds shutter-core's maximum over every pixel corner (129² lattice)
    /// to within 3%, for table errors on every benchmark path.
    #[test]
    fn grid_matches_the_full_corner_lattice() {
        let grid = ImageGrid::new(640, 480);
        let mut cmp = RayComparer::default();
        for p in paths::all() {
            for scheme in [Scheme::TrsSlerp, Scheme::MatrixLerp, Scheme::LookAtLerp] {
                let Ok(path) = CameraPath::new(scheme, p.keys.clone()) else {
                    continue;
                };
                let table = CameraTable::uniform(&path, 0.0, 1.0, 5);
                for i in 0..20 {
                    let t = (i as f64 + 0.37) / 20.0;
                    let (a, b) = (table.linear(t), path.sample(t));
                    let full = max_ray_angle(&a, &b, 640, 480).max_angle_arcsec / ARCSEC_PER_RAD;
                    let ours = cmp.max_angle(
                        &grid,
                        (&a.world_from_camera, a.fov_deg),
                        (&b.world_from_camera, b.fov_deg),
                    );
                    assert!(
                        ours <= full * (1.0 + 1e-9) + 1e-15,
                        "{} {scheme} t={t}: {ours} > {full}",
                        p.name
                    );
                    assert!(
                        ours >= full * 0.97 - 1e-13,
                        "{} {scheme} t={t}: grid {ours} vs lattice {full}",
                        p.name
                    );
                }
            }
        }
    }
}
