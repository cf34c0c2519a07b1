//! The f32 twin of `shaders/camera.wgsl`: the camera of one frame packed exactly as it
//! is uploaded ([`CameraTwin::new`]), and evaluated on the host with the shader's
//! arithmetic in the shader's order (`warp_shutter`, `camera_at`, `generate_ray`).
//!
//! This is the one host copy of the shader camera: the CPU reference traces its rays,
//! and the benchmark's accuracy sweep measures its error, so the figures the README
//! quotes come from the code the GPU tests bind to the shader.
//!
//! The f64 → f32 step: key times relative to the shutter's open, translations (and LookAt
//! eye and look points) minus the render origin in f64, then rounded to f32; rotations
//! as f32 quaternions of the f64 polar decomposition, on one hemisphere key to key.

pub mod math;

use glam::{DMat4, DQuat, DVec3, Mat3, Mat4, Vec3, Vec4};
use shutter_core::rolling::RowDirection;
use shutter_core::{Lookup, Scheme, TimeWarp};

use crate::camera::FrameCamera;
use crate::layout::{CameraEntry, CameraLookup, CameraParams, ExactKey, WarpCode};
use math::{key_segment, look_at, quat_to_mat3, slerp, trs};

/// The camera of one frame as uploaded: parameters, table entries, exact keys.
#[derive(Clone, Debug)]
pub struct CameraTwin {
    params: CameraParams,
    /// The frame's height in rows (the shader's `frame.height`).
    height: u32,
    lookup: CameraLookup,
    warp: WarpCode,
    entries: Vec<CameraEntry>,
    /// Each entry's fov (the `camera_fovs` binding).
    fovs: Vec<f32>,
    keys: Vec<ExactKey>,
}

/// A camera ray in render space.
#[derive(Clone, Copy, Debug)]
pub struct CameraRay {
    /// The eye, render space.
    pub origin: Vec3,
    /// Unit direction.
    pub direction: Vec3,
}

fn mat4(c: &[[f32; 4]; 4]) -> Mat4 {
    Mat4::from_cols_array_2d(c)
}

/// `m` with its translation relative to `origin` (f64), rounded to f32.
fn relative(m: &DMat4, origin: DVec3) -> [[f32; 4]; 4] {
    let mut m = *m;
    m.w_axis = (m.w_axis.truncate() - origin).extend(1.0);
    m.as_mat4().to_cols_array_2d()
}

/// The shader's warp code and exponent of a time warp.
fn warp_code(warp: TimeWarp) -> (WarpCode, f32) {
    match warp {
        TimeWarp::Linear => (WarpCode::Linear, 1.0),
        TimeWarp::EaseIn => (WarpCode::EaseIn, 1.0),
        TimeWarp::EaseOut => (WarpCode::EaseOut, 1.0),
        TimeWarp::Smoothstep => (WarpCode::Smoothstep, 1.0),
        TimeWarp::Bias(b) => (WarpCode::Bias, shutter_core::warp::bias_exponent(b) as f32),
    }
}

/// The shader's lookup for a camera: the table's, or the scheme's exact evaluation.
fn lookup_code(camera: &FrameCamera) -> CameraLookup {
    match (camera.lookup(), camera.table()) {
        (Lookup::Nearest, Some(_)) => CameraLookup::Nearest,
        (Lookup::Linear, Some(_)) => CameraLookup::Linear,
        _ => match camera.path().scheme() {
            Scheme::LookAtLerp => CameraLookup::ExactLookAtLerp,
            Scheme::TrsSlerp => CameraLookup::ExactTrsSlerp,
            _ => CameraLookup::ExactMatrixLerp,
        },
    }
}

/// The keys of the exact evaluation, encoded as `ExactKey` in common.wgsl says.
fn exact_keys(camera: &FrameCamera, lookup: CameraLookup, origin: DVec3) -> Vec<ExactKey> {
    let path = camera.path();
    let open = camera.shutter().open;
    let mut previous: Option<DQuat> = None;
    let mut keys = Vec::with_capacity(path.keys().len());
    for (i, (key, m)) in path.keys().iter().zip(path.key_matrices()).enumerate() {
        let mut k = ExactKey {
            time: (key.time - open) as f32,
            fov_deg: key.fov_deg as f32,
            ..Default::default()
        };
        match lookup {
            CameraLookup::ExactLookAtLerp => {
                // The key's own LookAt (its look point), as shutter-core lerps it.
                let l = path.key_lookats()[i];
                k.m = [
                    (l.eye - origin).as_vec3().extend(0.0).to_array(),
                    (l.look - origin).as_vec3().extend(0.0).to_array(),
                    l.up.as_vec3().extend(0.0).to_array(),
                    [0.0, 0.0, 0.0, 1.0],
                ];
            }
            CameraLookup::ExactTrsSlerp => {
                let d = &camera.trs_keys()[i];
                let (t, s) = (d.translation, d.stretch);
                // Neighbouring keys on one hemisphere: slerp takes the shorter arc.
                let mut r = d.rotation;
                if previous.is_some_and(|p| p.dot(r) < 0.0) {
                    r = -r;
                }
                previous = Some(r);
                k.m = [
                    s.x_axis.as_vec3().extend(0.0).to_array(),
                    s.y_axis.as_vec3().extend(0.0).to_array(),
                    s.z_axis.as_vec3().extend(0.0).to_array(),
                    (t - origin).as_vec3().extend(1.0).to_array(),
                ];
                k.rotation = r.as_quat().to_array();
            }
            _ => k.m = relative(m, origin),
        }
        keys.push(k);
    }
    keys
}

impl CameraTwin {
    /// The camera as uploaded, relative to `render_origin` (subtracted in f64), with key
    /// times relative to the shutter's opening.
    pub fn new(camera: &FrameCamera, render_origin: DVec3) -> CameraTwin {
        let shutter = camera.shutter();
        let rolling = camera.rolling();
        let (warp, warp_exponent) = warp_code(shutter.warp);
        let lookup = lookup_code(camera);
        let (entries, fovs, keys) = match camera.table() {
            Some(table) => (
                table
                    .entries()
                    .iter()
                    .map(|e| {
                        CameraEntry::from_matrix(&relative(&e.world_from_camera, render_origin))
                    })
                    .collect(),
                table.entries().iter().map(|e| e.fov_deg as f32).collect(),
                Vec::new(),
            ),
            None => (
                Vec::new(),
                Vec::new(),
                exact_keys(camera, lookup, render_origin),
            ),
        };
        let (width, height) = camera.size();
        let params = CameraParams {
            lookup: lookup as u32,
            entry_count: entries.len() as u32,
            key_count: keys.len() as u32,
            warp: warp as u32,
            warp_exponent,
            open: 0.0,
            close: (shutter.close - shutter.open) as f32,
            aspect: (f64::from(width) / f64::from(height)) as f32,
            row_delay: (rolling.readout / f64::from(height)) as f32,
            exposure: (1.0 - rolling.readout) as f32,
            rows_bottom_up: u32::from(rolling.direction == RowDirection::BottomUp),
            fov_deg: fovs.first().copied().unwrap_or(0.0),
        };
        CameraTwin {
            params,
            height,
            lookup,
            warp,
            entries,
            fovs,
            keys,
        }
    }

    /// The uniform `CameraParams`.
    pub fn params(&self) -> &CameraParams {
        &self.params
    }

    /// The lookup, which is also the render pipeline's `CAMERA_LOOKUP` constant.
    pub fn lookup(&self) -> CameraLookup {
        self.lookup
    }

    /// The table entries (empty for the exact evaluation).
    pub fn entries(&self) -> &[CameraEntry] {
        &self.entries
    }

    /// The table entries' fovs in degrees (empty for the exact evaluation).
    pub fn fovs(&self) -> &[f32] {
        &self.fovs
    }

    /// Whether the table's entries differ in fov (the `CAMERA_FOV_VARIES` constant:
    /// otherwise the kernel takes `CameraParams::fov_deg` and reads no fov a ray).
    pub fn fov_varies(&self) -> bool {
        self.fovs
            .iter()
            .any(|f| f.to_bits() != self.params.fov_deg.to_bits())
    }

    /// The exact evaluation's keys (empty for a table).
    pub fn keys(&self) -> &[ExactKey] {
        &self.keys
    }

    /// `warp_shutter` of camera.wgsl: the warped shutter fraction of u ∈ [0, 1].
    pub fn warp(&self, u: f32) -> f32 {
        match self.warp {
            WarpCode::EaseIn => u * u,
            WarpCode::EaseOut => 1.0 - (1.0 - u) * (1.0 - u),
            WarpCode::Smoothstep => u * u * (3.0 - 2.0 * u),
            WarpCode::Bias => {
                if u <= 0.0 {
                    0.0
                } else {
                    u.powf(self.params.warp_exponent)
                }
            }
            WarpCode::Linear => u,
        }
    }

    /// The render kernel's camera at shutter fraction u for image row 0 (the top row):
    /// [`CameraTwin::sample_row`]`(u, 0)`; with a global shutter, any row's.
    pub fn sample(&self, u: f32) -> (Mat4, f32) {
        self.sample_row(u, 0)
    }

    /// `row_fraction` of camera.wgsl: the shutter fraction k·row_delay + exposure·w at
    /// which image row `y` (sensor row k) sees warped fraction w.
    pub fn row_fraction(&self, y: u32, w: f32) -> f32 {
        let p = &self.params;
        let k = if p.rows_bottom_up != 0 {
            self.height - 1 - y
        } else {
            y
        };
        k as f32 * p.row_delay + p.exposure * w
    }

    /// The render kernel's camera at shutter fraction u in image row `y`: warp,
    /// [`CameraTwin::row_fraction`], key time open·(1 − w) + close·w (relative to open),
    /// then [`CameraTwin::camera_at`].
    pub fn sample_row(&self, u: f32, y: u32) -> (Mat4, f32) {
        let w = self.row_fraction(y, self.warp(u));
        let time = self.params.open * (1.0 - w) + self.params.close * w;
        self.camera_at(w, time)
    }

    fn entry(&self, i: usize) -> (Mat4, f32) {
        (mat4(&self.entries[i].matrix()), self.fovs[i])
    }

    /// `camera_at` of camera.wgsl: warped fraction x, key time t (relative to open);
    /// render-space camera-to-world and fov in degrees.
    pub fn camera_at(&self, x: f32, t: f32) -> (Mat4, f32) {
        match self.lookup {
            CameraLookup::Nearest => {
                let n = self.entries.len();
                let i = ((x * (n - 1) as f32 + 0.5).floor() as usize).min(n - 1);
                self.entry(i)
            }
            CameraLookup::Linear => {
                let n = self.entries.len();
                if n == 1 {
                    return self.entry(0);
                }
                let f = x * (n - 1) as f32;
                let i0 = (f.floor() as usize).min(n - 2);
                let w = f - i0 as f32;
                let (a, fa) = self.entry(i0);
                let (b, fb) = self.entry(i0 + 1);
                (a * (1.0 - w) + b * w, fa * (1.0 - w) + fb * w)
            }
            _ => self.camera_exact(t),
        }
    }

    fn key_pose(&self, a: &ExactKey) -> (Mat4, f32) {
        let m = mat4(&a.m);
        match self.lookup {
            CameraLookup::ExactLookAtLerp => (
                look_at(
                    m.x_axis.truncate(),
                    m.y_axis.truncate(),
                    m.z_axis.truncate(),
                ),
                a.fov_deg,
            ),
            CameraLookup::ExactTrsSlerp => {
                let rs = quat_to_mat3(Vec4::from_array(a.rotation)) * Mat3::from_mat4(m);
                (trs(rs, m.w_axis.truncate()), a.fov_deg)
            }
            _ => (m, a.fov_deg),
        }
    }

    fn camera_exact(&self, t: f32) -> (Mat4, f32) {
        let (i, s) = key_segment(self.keys.len(), |i| self.keys[i].time, t);
        let a = &self.keys[i];
        if self.keys.len() == 1 {
            return self.key_pose(a);
        }
        let b = &self.keys[i + 1];
        let (ma, mb) = (mat4(&a.m), mat4(&b.m));
        let fov = a.fov_deg * (1.0 - s) + b.fov_deg * s;
        let lerp3 = |x: Vec4, y: Vec4| x.truncate() * (1.0 - s) + y.truncate() * s;
        match self.lookup {
            CameraLookup::ExactLookAtLerp => {
                let eye = lerp3(ma.x_axis, mb.x_axis);
                let look = lerp3(ma.y_axis, mb.y_axis);
                let up = lerp3(ma.z_axis, mb.z_axis);
                (look_at(eye, look, up), fov)
            }
            CameraLookup::ExactTrsSlerp => {
                let tr = lerp3(ma.w_axis, mb.w_axis);
                let r = quat_to_mat3(slerp(
                    s,
                    Vec4::from_array(a.rotation),
                    Vec4::from_array(b.rotation),
                ));
                let st = Mat3::from_mat4(ma) * (1.0 - s) + Mat3::from_mat4(mb) * s;
                (trs(r * st, tr), fov)
            }
            _ => (ma * (1.0 - s) + mb * s, fov),
        }
    }

    /// `generate_ray` of camera.wgsl: the ray through raster point (x, y) (pixels, y
    /// down) of a `width` × `height` image, for a camera from [`CameraTwin::camera_at`].
    pub fn generate_ray(
        &self,
        raster: [f32; 2],
        cam: (Mat4, f32),
        width: u32,
        height: u32,
    ) -> CameraRay {
        let (m, fov_deg) = cam;
        self.generate_ray_tan(raster, m, tan_half_fov(fov_deg), width, height)
    }

    /// [`CameraTwin::generate_ray`] with the camera's [`tan_half_fov`] already taken
    /// (the CPU reference reuses it while consecutive samples share the fov's bits).
    pub fn generate_ray_tan(
        &self,
        raster: [f32; 2],
        m: Mat4,
        tan_half: f32,
        width: u32,
        height: u32,
    ) -> CameraRay {
        let ndc_x = (2.0 * raster[0] / width as f32 - 1.0) * tan_half * self.params.aspect;
        let ndc_y = (1.0 - 2.0 * raster[1] / height as f32) * tan_half;
        let d_camera = Vec3::new(ndc_x, ndc_y, -1.0).normalize();
        let d_world = (m * d_camera.extend(0.0)).truncate().normalize();
        CameraRay {
            origin: m.w_axis.truncate(),
            direction: d_world,
        }
    }
}

/// tan(fov / 2) of a vertical field of view in degrees, as `generate_ray` of
/// camera.wgsl computes it.
pub fn tan_half_fov(fov_deg: f32) -> f32 {
    (fov_deg * (std::f32::consts::PI / 180.0) * 0.5).tan()
}

#[cfg(test)]
mod tests {
    use super::math::slerp;
    use glam::Vec4;

    #[test]
    fn slerp_endpoints_and_midpoint() {
        let q0 = Vec4::new(0.0, 0.0, 0.0, 1.0);
        let h = std::f32::consts::FRAC_PI_4;
        let q1 = Vec4::new(0.0, 0.0, h.sin(), h.cos()); // 90° about z
        assert!((slerp(0.0, q0, q1) - q0).length() < 1e-6);
        assert!((slerp(1.0, q0, q1) - q1).length() < 1e-6);
        let m = slerp(0.5, q0, q1);
        let e = std::f32::consts::FRAC_PI_8;
        assert!((m - Vec4::new(0.0, 0.0, e.sin(), e.cos())).length() < 1e-6);
        // Identical quaternions: no NaN.
        assert!(slerp(0.3, q1, q1).is_finite());
    }
}
