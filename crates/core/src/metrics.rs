//! Error metrics of a camera against a reference: ray angles over the image, screen
//! displacement of points at a depth, rigidity, and angular-speed uniformity.
//!
//! Image points are pixel corners, (px, py) ∈ [0, W] × [0, H], y down; a camera-space
//! ray through one is (x·aspect·tan(fov/2), y·tan(fov/2), −1) with x = 2px/W − 1,
//! y = 1 − 2py/H. Images larger than [`GRID_MAX`] corners a side are measured on a
//! lattice of [`GRID_MAX`] corners a side that keeps the four image corners and edges.

use glam::{DMat3, DMat4, DVec3};

use crate::decompose::decompose;
use crate::error::PathError;
use crate::linalg::frobenius3;
use crate::path::{CameraPath, CameraSample};
use crate::pixel_error::{camera_direction, ErrorBound, ARCSEC_PER_RAD};
use crate::slerp::angle_between as quat_angle;

/// Most pixel corners measured along one image axis.
pub const GRID_MAX: u32 = 129;

pub use crate::pixel_error::pixel_angle_at_centre;

/// Camera-space ray (not normalised, z = −1) through pixel corner (px, py):
/// [`camera_direction`] at x = 2px/W − 1, y = 1 − 2py/H.
pub fn camera_ray(fov_deg: f64, width: u32, height: u32, px: f64, py: f64) -> DVec3 {
    let t = (fov_deg.to_radians() / 2.0).tan();
    let aspect = width as f64 / height as f64;
    camera_direction(
        2.0 * px / width as f64 - 1.0,
        1.0 - 2.0 * py / height as f64,
        t,
        aspect,
    )
}

/// The world-space direction of the ray through pixel corner (px, py).
pub fn world_ray(c: &CameraSample, width: u32, height: u32, px: f64, py: f64) -> DVec3 {
    DMat3::from_mat4(c.world_from_camera) * camera_ray(c.fov_deg, width, height, px, py)
}

/// Angle between two vectors, atan2(|u × v|, u·v), accurate at 0 and π, with no check:
/// NaN when either is not finite, 0 when either is zero (for loops over rays
/// known finite); [`angle_between`] is the checked form.
pub fn angle_atan2(u: DVec3, v: DVec3) -> f64 {
    u.cross(v).length().atan2(u.dot(v))
}

/// Angle between two vectors, [`angle_atan2`] (accurate at 0 and π); π when either
/// is zero or not finite.
pub fn angle_between(u: DVec3, v: DVec3) -> f64 {
    let a = angle_atan2(u, v);
    if u.length_squared() > 0.0 && v.length_squared() > 0.0 && a.is_finite() {
        a
    } else {
        std::f64::consts::PI
    }
}

/// The pixel corners measured: all of them, or a lattice of [`GRID_MAX`] a side.
pub fn corner_grid(width: u32, height: u32) -> Vec<(f64, f64)> {
    let axis = |n: u32| -> Vec<f64> {
        let k = n.clamp(1, GRID_MAX - 1);
        (0..=k).map(|i| n as f64 * i as f64 / k as f64).collect()
    };
    let xs = axis(width);
    let ys = axis(height);
    ys.iter()
        .flat_map(|&y| xs.iter().map(move |&x| (x, y)))
        .collect()
}

/// The largest angle between the rays of `camera` and `reference` through the same
/// pixel corner, in arcseconds and in pixels of `reference`'s central pixel.
pub fn max_ray_angle(
    camera: &CameraSample,
    reference: &CameraSample,
    width: u32,
    height: u32,
) -> ErrorBound {
    let mut worst: f64 = 0.0;
    for (px, py) in corner_grid(width, height) {
        let a = world_ray(camera, width, height, px, py);
        let b = world_ray(reference, width, height, px, py);
        worst = worst.max(angle_between(a, b));
    }
    ErrorBound {
        max_angle_arcsec: worst.to_degrees() * 3600.0,
        max_error_px: worst / pixel_angle_at_centre(reference.fov_deg, height),
    }
}

/// [`max_ray_angle`] maximised over `times`, `camera(t)` against `reference(t)`, e.g. a
/// table lookup against the exact path.
pub fn max_ray_angle_over(
    times: impl IntoIterator<Item = f64>,
    camera: impl Fn(f64) -> CameraSample,
    reference: impl Fn(f64) -> CameraSample,
    width: u32,
    height: u32,
) -> ErrorBound {
    let mut worst = ErrorBound::ZERO;
    for t in times {
        let e = max_ray_angle(&camera(t), &reference(t), width, height);
        worst.max_angle_arcsec = worst.max_angle_arcsec.max(e.max_angle_arcsec);
        worst.max_error_px = worst.max_error_px.max(e.max_error_px);
    }
    worst
}

/// A fast ray-angle metric: a `side` × `side` grid of image points that includes the
/// four corners, the edge midpoints (for odd `side`) and the centre, as the benchmark
/// measures the error (its 7×7 grid sets the README's figures).
///
/// The error of a rotation or a fov change is largest on the image's border or at its
/// centre, so the grid finds [`max_ray_angle`]'s maximum over every pixel corner to
/// within a few percent (never above it: its points are pixel corners too) at a
/// fraction of the cost.
///
/// The arithmetic is the benchmark's, bit for bit: x = 2i/(side−1) − 1,
/// y = 1 − 2j/(side−1); the camera-space ray (x·tan(fov/2)·aspect, y·tan(fov/2), −1)
/// (tan(fov/2) before aspect, unlike [`camera_ray`]), normalised, turned by the 3×3 part
/// of world_from_camera and normalised again; the angle by [`angle_atan2`].
#[derive(Clone, Debug, PartialEq)]
pub struct RayGrid {
    height: u32,
    aspect: f64,
    /// (x, y) ∈ [−1, 1]², +y up, row by row from the top.
    ndc: Vec<[f64; 2]>,
}

impl RayGrid {
    /// The grid of `side` × `side` points (at least 2) of a `width` × `height` image.
    pub fn new(width: u32, height: u32, side: usize) -> RayGrid {
        let side = side.max(2);
        let mut ndc = Vec::with_capacity(side * side);
        for j in 0..side {
            for i in 0..side {
                let x = 2.0 * i as f64 / (side - 1) as f64 - 1.0;
                let y = 1.0 - 2.0 * j as f64 / (side - 1) as f64;
                ndc.push([x, y]);
            }
        }
        RayGrid {
            height,
            aspect: f64::from(width) / f64::from(height),
            ndc,
        }
    }

    /// The grid's points, (x, y) ∈ [−1, 1]² with +y up, row by row from the top.
    pub fn points(&self) -> &[[f64; 2]] {
        &self.ndc
    }

    /// World-space unit direction of the ray through grid point `p` of a camera whose
    /// 3×3 part is `m3`, with tan(fov/2) = `tan_half`.
    fn world_direction(&self, m3: &DMat3, tan_half: f64, p: &[f64; 2]) -> DVec3 {
        let d = DVec3::new(p[0] * tan_half * self.aspect, p[1] * tan_half, -1.0).normalize();
        (*m3 * d).normalize()
    }

    /// The largest angle, radians, between the rays of `camera` and `reference` through
    /// the same grid point (NaN angles, from a singular camera, are skipped, as the
    /// benchmark's fold does).
    pub fn max_angle_rad(&self, camera: &CameraSample, reference: &CameraSample) -> f64 {
        let (ma, mb) = (
            DMat3::from_mat4(camera.world_from_camera),
            DMat3::from_mat4(reference.world_from_camera),
        );
        let ta = (0.5 * camera.fov_deg.to_radians()).tan();
        let tb = (0.5 * reference.fov_deg.to_radians()).tan();
        self.ndc
            .iter()
            .map(|p| {
                angle_atan2(
                    self.world_direction(&ma, ta, p),
                    self.world_direction(&mb, tb, p),
                )
            })
            .fold(0.0, f64::max)
    }

    /// [`RayGrid::max_angle_rad`] in arcseconds (× [`ARCSEC_PER_RAD`]) and in pixels of
    /// `reference`'s central pixel ([`pixel_angle_at_centre`]).
    pub fn max_angle(&self, camera: &CameraSample, reference: &CameraSample) -> ErrorBound {
        let a = self.max_angle_rad(camera, reference);
        ErrorBound {
            max_angle_arcsec: a * ARCSEC_PER_RAD,
            max_error_px: a / pixel_angle_at_centre(reference.fov_deg, self.height),
        }
    }
}

/// Screen-space displacement, pixels: the point at camera-space depth `depth` on
/// `camera`'s ray through each pixel corner, projected by `reference`; the largest
/// distance from that corner. +∞ when such a point is at or behind `reference`'s eye
/// plane (or does not project finitely).
pub fn screen_displacement_px(
    camera: &CameraSample,
    reference: &CameraSample,
    width: u32,
    height: u32,
    depth: f64,
) -> f64 {
    let camera_from_world = reference.world_from_camera.inverse();
    let t = (reference.fov_deg.to_radians() / 2.0).tan();
    let aspect = width as f64 / height as f64;
    let mut worst: f64 = 0.0;
    for (px, py) in corner_grid(width, height) {
        let p = camera
            .world_from_camera
            .transform_point3(camera_ray(camera.fov_deg, width, height, px, py) * depth);
        let c = camera_from_world.transform_point3(p);
        if !(c.z < 0.0) || !c.is_finite() {
            return f64::INFINITY;
        }
        let x = c.x / -c.z / (aspect * t);
        let y = c.y / -c.z / t;
        let qx = (x + 1.0) * width as f64 / 2.0;
        let qy = (1.0 - y) * height as f64 / 2.0;
        worst = worst.max((qx - px).hypot(qy - py));
    }
    worst
}

/// How far a matrix's 3×3 part R is from a rotation.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Rigidity {
    /// ‖RᵀR − I‖_F (0 for a rotation).
    pub orthogonality: f64,
    /// det R (1 for a rotation).
    pub det: f64,
}

/// ‖RᵀR − I‖_F and det R of the 3×3 part.
pub fn rigidity(m: &DMat4) -> Rigidity {
    let r = DMat3::from_mat4(*m);
    Rigidity {
        orthogonality: frobenius3(&(r.transpose() * r - glam::DMat3::IDENTITY)),
        det: r.determinant(),
    }
}

/// Angular speed of a path over time, from the rotation (polar factor) at `steps + 1`
/// evenly spaced times.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct AngularSpeed {
    /// Mean angular speed, radians per unit time.
    pub mean: f64,
    /// Slowest step.
    pub min: f64,
    /// Fastest step.
    pub max: f64,
    /// (max − min) / mean: 0 for constant speed (and for a still camera).
    pub nonuniformity: f64,
}

/// Rotation angle between two rotation quaternions, 2·min(θ₄, π − θ₄).
fn rotation_angle(q0: glam::DQuat, q1: glam::DQuat) -> f64 {
    let a = quat_angle(q0, q1);
    2.0 * a.min(std::f64::consts::PI - a)
}

/// Angular-speed uniformity of `path` over [t0, t1] in `steps` steps (≥ 1).
///
/// # Errors
/// As [`decompose`] when a sampled matrix has no rotation (singular or reflection, e.g.
/// `matrix-lerp` through a 180° turn).
pub fn angular_speed(
    path: &CameraPath,
    t0: f64,
    t1: f64,
    steps: usize,
) -> Result<AngularSpeed, PathError> {
    let steps = steps.max(1);
    let dt = (t1 - t0) / steps as f64;
    let mut prev = decompose(&path.world_from_camera(t0))?.rotation;
    let (mut lo, mut hi, mut sum) = (f64::INFINITY, 0.0f64, 0.0);
    for i in 1..=steps {
        let q =
            decompose(&path.world_from_camera(t0 + (t1 - t0) * i as f64 / steps as f64))?.rotation;
        let w = if dt != 0.0 {
            rotation_angle(prev, q) / dt.abs()
        } else {
            0.0
        };
        lo = lo.min(w);
        hi = hi.max(w);
        sum += w;
        prev = q;
    }
    let mean = sum / steps as f64;
    Ok(AngularSpeed {
        mean,
        min: lo,
        max: hi,
        nonuniformity: if mean > 0.0 { (hi - lo) / mean } else { 0.0 },
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::path::Key;
    use crate::scheme::Scheme;
    use glam::DMat3;

    fn cam(m: DMat4, fov_deg: f64) -> CameraSample {
        CameraSample {
            world_from_camera: m,
            fov_deg,
        }
    }

    #[test]
    fn pan_angle_is_the_pan() {
        let phi = 1e-3;
        let a = cam(DMat4::from_rotation_y(phi), 40.0);
        let b = cam(DMat4::IDENTITY, 40.0);
        let e = max_ray_angle(&a, &b, 640, 480);
        // Rays in the horizontal plane turn by exactly φ; others by less.
        assert!((e.max_angle_arcsec - phi.to_degrees() * 3600.0).abs() < 1e-9);
        let pix = 2.0 * (20f64.to_radians().tan() / 480.0).atan();
        assert!((e.max_error_px - phi / pix).abs() < 1e-9);
        assert_eq!(max_ray_angle(&b, &b, 64, 48), ErrorBound::ZERO);
        // A roll turns the corner rays most: by φ·sin(angle of the corner to the axis).
        let r = cam(DMat4::from_rotation_z(phi), 40.0);
        let corner = DVec3::new(
            20f64.to_radians().tan() * 640.0 / 480.0,
            20f64.to_radians().tan(),
            -1.0,
        )
        .normalize();
        let want = phi * corner.truncate().length();
        assert!(
            (max_ray_angle(&r, &b, 640, 480).max_angle_arcsec / 3600.0).to_radians() - want < 1e-9
        );
    }

    #[test]
    fn displacement_of_a_shifted_camera() {
        let (w, h, depth, d) = (640, 480, 10.0, 0.01);
        let a = cam(DMat4::from_translation(DVec3::new(d, 0.0, 0.0)), 40.0);
        let b = cam(DMat4::IDENTITY, 40.0);
        // A point shifted by d at depth z moves by (d/z)·(H/2)/tan(fov/2) pixels.
        let want = d / depth * 240.0 / 20f64.to_radians().tan();
        let got = screen_displacement_px(&a, &b, w, h, depth);
        assert!((got - want).abs() < 1e-9, "{got} vs {want}");
        let behind = cam(DMat4::from_translation(DVec3::new(0.0, 0.0, -20.0)), 40.0);
        assert_eq!(
            screen_displacement_px(&b, &behind, w, h, depth),
            f64::INFINITY
        );
    }

    #[test]
    fn rigidity_and_angular_speed() {
        let eye = DVec3::new(1.0, 1.0, 8.0);
        let k = |t, up| Key::look_at(t, eye, DVec3::ZERO, up, 40.0);
        let keys = vec![k(0.0, DVec3::Y), k(1.0, DVec3::X)];
        let ml = CameraPath::new(Scheme::MatrixLerp, keys.clone()).unwrap();
        let r = rigidity(&ml.world_from_camera(0.5));
        // (R_A + R_B)/2 = R_A(I + R_rel)/2 has det cos²(α/2), α the roll (≈ 90° here).
        assert!(r.orthogonality > 0.1 && r.det < 0.6, "{r:?}");
        let ts = CameraPath::new(Scheme::TrsSlerp, keys.clone()).unwrap();
        let r = rigidity(&ts.world_from_camera(0.5));
        assert!(r.orthogonality < 1e-14 && (r.det - 1.0).abs() < 1e-14);
        let s = angular_speed(&ts, 0.0, 1.0, 64).unwrap();
        assert!(s.nonuniformity < 1e-6, "{s:?}");
        // Mean speed = the angle between the keys, acos((tr(R_AᵀR_B) − 1)/2), per unit time.
        let (a, b) = (
            DMat3::from_mat4(ts.key_matrices()[0]),
            DMat3::from_mat4(ts.key_matrices()[1]),
        );
        let rel = a.transpose() * b;
        let total = ((rel.x_axis.x + rel.y_axis.y + rel.z_axis.z - 1.0) / 2.0).acos();
        assert!((s.mean - total).abs() < 1e-9, "{} vs {total}", s.mean);
        let ll = CameraPath::new(Scheme::LookAtLerp, keys).unwrap();
        assert!(angular_speed(&ll, 0.0, 1.0, 64).unwrap().nonuniformity > 0.05);
        let m = DMat4::from_mat3(DMat3::from_diagonal(DVec3::new(1.0, 1.0, -1.0)));
        assert_eq!(rigidity(&m).det, -1.0);
    }

    /// The benchmark's arithmetic as it is written there (buffers of camera-space and
    /// world-space directions), to hold [`RayGrid`] to it bit for bit.
    fn bench_max_angle(w: u32, h: u32, side: usize, a: &CameraSample, b: &CameraSample) -> f64 {
        let aspect = f64::from(w) / f64::from(h);
        let mut ndc = Vec::new();
        for j in 0..side {
            for i in 0..side {
                let x = 2.0 * i as f64 / (side - 1) as f64 - 1.0;
                let y = 1.0 - 2.0 * j as f64 / (side - 1) as f64;
                ndc.push([x, y]);
            }
        }
        let dirs = |c: &CameraSample| -> Vec<DVec3> {
            let tan_half = (0.5 * c.fov_deg.to_radians()).tan();
            let cam: Vec<DVec3> = ndc
                .iter()
                .map(|p| DVec3::new(p[0] * tan_half * aspect, p[1] * tan_half, -1.0).normalize())
                .collect();
            let m3 = DMat3::from_mat4(c.world_from_camera);
            cam.iter().map(|d| (m3 * *d).normalize()).collect()
        };
        let (da, db) = (dirs(a), dirs(b));
        da.iter()
            .zip(&db)
            .map(|(x, y)| x.cross(*y).length().atan2(x.dot(*y)))
            .fold(0.0, f64::max)
    }

    /// [`RayGrid`] against the full corner metric: the benchmark's numbers bit for bit;
    /// never above [`max_ray_angle`] where the grid's points are pixel corners of the
    /// lattice (120×96: every 20 and 16 pixels), and within 3% of it on rolls, pans and
    /// fov changes, there and at 640×480.
    #[test]
    fn ray_grid_is_the_benchmark_metric_and_close_to_the_full_one() {
        let eye = DVec3::new(1.0, 1.0, 8.0);
        let paths = [
            // A roll (largest at the corners), a pan, an orbit with a fov change.
            vec![
                Key::look_at(0.0, eye, DVec3::ZERO, DVec3::Y, 40.0),
                Key::look_at(1.0, eye, DVec3::ZERO, DVec3::X, 40.0),
            ],
            vec![
                Key::look_at(0.0, eye, DVec3::ZERO, DVec3::Y, 40.0),
                Key::look_at(1.0, eye, DVec3::new(6.0, 0.0, 0.0), DVec3::Y, 40.0),
            ],
            vec![
                Key::look_at(0.0, DVec3::new(8.0, 1.0, 0.0), DVec3::ZERO, DVec3::Y, 50.0),
                Key::look_at(1.0, DVec3::new(0.0, 2.0, 8.0), DVec3::ZERO, DVec3::Y, 30.0),
            ],
        ];
        for (w, h) in [(120, 96), (640, 480)] {
            let grid = RayGrid::new(w, h, 7);
            assert_eq!(grid.points().len(), 49);
            let on_lattice = (w, h) == (120, 96);
            for keys in &paths {
                for scheme in [Scheme::TrsSlerp, Scheme::MatrixLerp, Scheme::LookAtLerp] {
                    let path = CameraPath::new(scheme, keys.clone()).unwrap();
                    let table = crate::table::CameraTable::uniform(&path, 0.0, 1.0, 5);
                    for i in 0..20 {
                        let t = (i as f64 + 0.37) / 20.0;
                        let (a, b) = (table.linear(t), path.sample(t));
                        let ours = grid.max_angle_rad(&a, &b);
                        assert_eq!(ours.to_bits(), bench_max_angle(w, h, 7, &a, &b).to_bits());
                        let e = grid.max_angle(&a, &b);
                        assert_eq!(e.max_angle_arcsec, ours * ARCSEC_PER_RAD);
                        let full = max_ray_angle(&a, &b, w, h).max_angle_arcsec / ARCSEC_PER_RAD;
                        let above = if on_lattice { 1e-9 } else { 0.03 };
                        assert!(
                            ours <= full * (1.0 + above) + 1e-15,
                            "{w}x{h} {scheme} t={t}: {ours} > {full}"
                        );
                        assert!(
                            ours >= full * 0.97 - 1e-13,
                            "{w}x{h} {scheme} t={t}: grid {ours} vs lattice {full}"
                        );
                    }
                }
            }
        }
    }

    #[test]
    fn grid_keeps_corners_and_edges() {
        let g = corner_grid(1920, 1080);
        assert_eq!(g.len(), 129 * 129);
        assert!(
            g.contains(&(0.0, 0.0)) && g.contains(&(1920.0, 1080.0)) && g.contains(&(960.0, 540.0))
        );
        assert_eq!(corner_grid(4, 2).len(), 15);
        assert_eq!(angle_between(DVec3::ZERO, DVec3::X), std::f64::consts::PI);
    }
}
