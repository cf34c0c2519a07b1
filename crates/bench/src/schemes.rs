//! Between schemes: how far each scheme's path departs from `trs-slerp` and from
//! `lookat-lerp`, with its rigidity and the uniformity of its angular speed.

use glam::DMat4;
use shutter_core::metrics::{angular_speed, rigidity, screen_displacement_px};
use shutter_core::{CameraPath, CameraSample, Scheme};

use super::metric::ImageGrid;
use super::paths::BenchPath;

/// One scheme on one path.
#[derive(Clone, Debug)]
pub struct SchemeRow {
    /// Path name.
    pub path: &'static str,
    /// Scheme.
    pub scheme: Scheme,
    /// Largest ray-angle departure from trs-slerp, pixels (None when trs-slerp refused).
    pub vs_trs_px: Option<f64>,
    /// Largest eye distance from trs-slerp's eye, scene units.
    pub vs_trs_eye: Option<f64>,
    /// Largest ray-angle departure from lookat-lerp, pixels.
    pub vs_lookat_px: Option<f64>,
    /// Largest eye distance from lookat-lerp's eye, scene units.
    pub vs_lookat_eye: Option<f64>,
    /// Largest screen displacement of points at the subject's depth against
    /// trs-slerp, pixels (`shutter_core::metrics::screen_displacement_px`).
    pub vs_trs_depth_px: Option<f64>,
    /// Largest ‖MᵀM − I‖_F of the 3×3 part over the shutter.
    pub rigidity_defect: f64,
    /// Smallest det of the 3×3 part over the shutter.
    pub min_det: f64,
    /// Angular speed of the rotation (polar factor): (max − min) / mean over the shutter
    /// (`shutter_core::metrics::angular_speed`), or why it has none.
    pub speed_nonuniformity: Result<f64, String>,
    /// Mean angular speed of the rotation, degrees per shutter.
    pub mean_speed_deg: Option<f64>,
}

/// A scheme, its path, and the path's camera at each shutter time.
type Sampled = (Scheme, CameraPath, Vec<(DMat4, f64)>);

/// A scheme that refused a path.
#[derive(Clone, Debug)]
pub struct Refusal {
    /// Path name.
    pub path: &'static str,
    /// Scheme.
    pub scheme: Scheme,
    /// The error.
    pub reason: String,
}

/// Compare every scheme on every path at `times` shutter times, in pixels of `grid`
/// (the screen displacement at `depth_times` of them, with the full pixel-corner grid
/// of shutter-core's metrics).
pub fn run(
    paths: &[BenchPath],
    grid: &ImageGrid,
    times: usize,
    depth_times: usize,
) -> (Vec<SchemeRow>, Vec<Refusal>) {
    let ts: Vec<f64> = (0..times).map(|i| i as f64 / (times - 1) as f64).collect();
    let mut rows = Vec::new();
    let mut refusals = Vec::new();
    for bp in paths {
        let mut sampled: Vec<Sampled> = Vec::new();
        for scheme in Scheme::ALL {
            match CameraPath::new(scheme, bp.keys.clone()) {
                Ok(p) => {
                    let samples = ts
                        .iter()
                        .map(|&t| {
                            let s = p.sample(t);
                            (s.world_from_camera, s.fov_deg)
                        })
                        .collect();
                    sampled.push((scheme, p, samples));
                }
                Err(e) => refusals.push(Refusal {
                    path: bp.name,
                    scheme,
                    reason: e.to_string(),
                }),
            }
        }
        let find = |s: Scheme| sampled.iter().find(|(k, _, _)| *k == s);
        let trs = find(Scheme::TrsSlerp);
        let lookat = find(Scheme::LookAtLerp).map(|x| &x.2);
        let departure = |a: &[(DMat4, f64)], b: &[(DMat4, f64)]| {
            let mut px: f64 = 0.0;
            let mut eye: f64 = 0.0;
            for (x, y) in a.iter().zip(b) {
                let angle = grid.max_angle((&x.0, x.1), (&y.0, y.1));
                px = px.max(angle / grid.pixel_angle(y.1));
                eye = eye.max((x.0.w_axis - y.0.w_axis).length());
            }
            (px, eye)
        };
        for (scheme, path, samples) in &sampled {
            let t = trs.map(|r| departure(samples, &r.2));
            let l = lookat.map(|r| departure(samples, r));
            let depth_px = trs.map(|(_, reference, _)| {
                (0..depth_times)
                    .map(|i| {
                        let x = i as f64 / (depth_times - 1) as f64;
                        let a: CameraSample = path.sample(x);
                        let b = reference.sample(x);
                        screen_displacement_px(&a, &b, grid.width, grid.height, bp.subject_distance)
                    })
                    .fold(0.0, f64::max)
            });
            let (mut defect, mut min_det): (f64, f64) = (0.0, f64::INFINITY);
            for (m, _) in samples {
                let r = rigidity(m);
                defect = defect.max(r.orthogonality);
                min_det = min_det.min(r.det);
            }
            let speed = angular_speed(path, 0.0, 1.0, times - 1);
            rows.push(SchemeRow {
                path: bp.name,
                scheme: *scheme,
                vs_trs_px: t.map(|x| x.0),
                vs_trs_eye: t.map(|x| x.1),
                vs_lookat_px: l.map(|x| x.0),
                vs_lookat_eye: l.map(|x| x.1),
                vs_trs_depth_px: depth_px,
                rigidity_defect: defect,
                min_det,
                speed_nonuniformity: speed
                    .as_ref()
                    .map(|s| s.nonuniformity)
                    .map_err(|e| e.to_string()),
                mean_speed_deg: speed.ok().map(|s| s.mean.to_degrees()),
            });
        }
    }
    (rows, refusals)
}
