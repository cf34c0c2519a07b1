//! Paths and an independent dense measurement shared by the table tests.

use glam::DVec3;

use super::{CameraTable, Lookup};
use crate::path::{CameraPath, CameraSample, Key};
use crate::scheme::Scheme;

/// Paths of every scheme with rotation, translation and fov change.
pub(super) fn test_paths() -> Vec<CameraPath> {
    let eye = DVec3::new(1.0, 1.0, 8.0);
    let roll = vec![
        Key::look_at(0.0, eye, DVec3::ZERO, DVec3::Y, 40.0),
        Key::look_at(1.0, eye, DVec3::ZERO, DVec3::X, 40.0),
    ];
    let orbit = vec![
        Key::look_at(0.0, DVec3::new(8.0, 1.0, 0.0), DVec3::ZERO, DVec3::Y, 50.0),
        Key::look_at(0.4, DVec3::new(0.0, 2.0, 8.0), DVec3::ZERO, DVec3::Y, 35.0),
        Key::look_at(
            1.0,
            DVec3::new(-8.0, 1.0, 1.0),
            DVec3::new(0.0, 1.0, 0.0),
            DVec3::new(0.2, 1.0, 0.0),
            45.0,
        ),
    ];
    let mut paths = Vec::new();
    for scheme in Scheme::ALL {
        paths.push(CameraPath::new(scheme, roll.clone()).unwrap());
        paths.push(CameraPath::new(scheme, orbit.clone()).unwrap());
    }
    paths
}

/// An independent dense measurement: angles by acos of normalised dot products over a
/// 33×33 lattice of pixel corners, at `times` times (far more than the bound's 5 per
/// piece).
pub(super) fn measured_angle(
    table: &CameraTable,
    path: &CameraPath,
    lookup: Lookup,
    w: u32,
    h: u32,
    times: usize,
) -> f64 {
    let mut worst: f64 = 0.0;
    for i in 0..=times {
        let t = table.open() + (table.close() - table.open()) * i as f64 / times as f64;
        let q = table.lookup(path, lookup, t);
        let p = path.sample(t);
        worst = worst.max(sample_angle(&q, &p, w, h));
    }
    worst
}

/// The largest angle between corresponding rays of two cameras over a 33×33 lattice
/// of pixel corners, by the chord form 2·asin(|â − b̂|/2).
pub(super) fn sample_angle(q: &CameraSample, p: &CameraSample, w: u32, h: u32) -> f64 {
    let mut worst: f64 = 0.0;
    for iy in 0..=32 {
        for ix in 0..=32 {
            let (px, py) = (w as f64 * ix as f64 / 32.0, h as f64 * iy as f64 / 32.0);
            let dir = |c: &CameraSample| {
                let tn = (c.fov_deg.to_radians() / 2.0).tan();
                let cam = DVec3::new(
                    (2.0 * px / w as f64 - 1.0) * tn * w as f64 / h as f64,
                    (1.0 - 2.0 * py / h as f64) * tn,
                    -1.0,
                );
                let m = c.world_from_camera;
                (m.x_axis.truncate() * cam.x
                    + m.y_axis.truncate() * cam.y
                    + m.z_axis.truncate() * cam.z)
                    .normalize()
            };
            let (a, b) = (dir(q), dir(p));
            worst = worst.max(2.0 * ((a - b).length() / 2.0).min(1.0).asin());
        }
    }
    worst
}
