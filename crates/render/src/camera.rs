//! The frame's camera: the table of precomputed matrices (or the keys of the exact
//! in-shader evaluation), the lookup, the shutter and its warp, and the camera-world
//! origin; plus the CPU twin of `shaders/camera.wgsl`.

use glam::{DMat3, DMat4, DQuat, DVec3, Mat3, Mat4, Vec3, Vec4};
use shutter_core::decompose::decompose;
use shutter_core::scene::{CameraDesc, TableSize};
use shutter_core::{CameraPath, CameraTable, ErrorBudget, Lookup, Scheme, Shutter, TimeWarp};

use crate::layout::{
    CameraEntry, CameraParams, ExactKey, EXACT_LOOKAT_LERP, EXACT_MATRIX_LERP, EXACT_TRS_SLERP,
    LOOKUP_LINEAR, LOOKUP_NEAREST, WARP_BIAS, WARP_EASE_IN, WARP_EASE_OUT, WARP_LINEAR,
    WARP_SMOOTHSTEP,
};
use crate::shader_math::{key_segment, look_at, quat_to_mat3, slerp, trs};
use crate::RenderError;

/// The schemes the shader evaluates exactly (`lookup = "exact"`).
pub const EXACT_SCHEMES: [Scheme; 3] = [Scheme::MatrixLerp, Scheme::LookAtLerp, Scheme::TrsSlerp];

/// Everything a frame needs from the camera.
#[derive(Clone, Debug)]
pub struct FrameCamera {
    path: CameraPath,
    shutter: Shutter,
    lookup: Lookup,
    table: Option<CameraTable>,
    error_bound_px: Option<f64>,
    origin: DVec3,
    /// Decomposed keys of the exact trs-slerp evaluation.
    trs_keys: Vec<(DVec3, DQuat, DMat3)>,
    width: u32,
    height: u32,
}

impl FrameCamera {
    /// The camera of a `width` × `height` frame.
    ///
    /// A static path (every key the same) becomes a one-entry table looked up by
    /// `nearest`, whatever the lookup asked. `TableSize::Auto` sizes the table from
    /// `camera.max_error_px`; `Fixed(n)` samples n entries uniformly.
    ///
    /// # Errors
    /// `RenderError::ExactUnsupported` when `lookup = exact` names a scheme the shader does
    /// not evaluate (see [`EXACT_SCHEMES`]); `RenderError::Camera` when the table cannot be
    /// built; `RenderError::Settings` for a zero-sized image or table.
    pub fn new(camera: &CameraDesc, width: u32, height: u32) -> Result<FrameCamera, RenderError> {
        if width == 0 || height == 0 {
            return Err(RenderError::Settings(format!(
                "image size {width}×{height}: both must be ≥ 1"
            )));
        }
        let path = camera.path.clone();
        let shutter = camera.shutter;
        let (open, close) = (shutter.open, shutter.close);
        let mid = 0.5 * (open + close);
        let origin = path.sample(mid).world_from_camera.w_axis.truncate();
        let mut lookup = camera.lookup;
        let (table, error_bound_px) = if path.is_static() {
            lookup = Lookup::Nearest;
            (Some(CameraTable::uniform(&path, open, close, 1)), Some(0.0))
        } else if lookup == Lookup::Exact {
            if !EXACT_SCHEMES.contains(&path.scheme()) {
                return Err(RenderError::ExactUnsupported {
                    scheme: path.scheme(),
                });
            }
            (None, None)
        } else {
            match camera.table {
                TableSize::Fixed(0) => {
                    return Err(RenderError::Settings(
                        "a camera table needs at least 1 entry".into(),
                    ));
                }
                TableSize::Fixed(n) => (Some(CameraTable::uniform(&path, open, close, n)), None),
                TableSize::Auto => {
                    let budget = ErrorBudget {
                        width,
                        height,
                        max_error_px: camera.max_error_px,
                    };
                    let (t, bound) = auto_table(&path, open, close, lookup, budget)?;
                    (Some(t), bound)
                }
            }
        };
        let trs_keys = if table.is_none() && path.scheme() == Scheme::TrsSlerp {
            path.key_matrices()
                .iter()
                .map(decompose_trs)
                .collect::<Result<Vec<_>, _>>()?
        } else {
            Vec::new()
        };
        Ok(FrameCamera {
            path,
            shutter,
            lookup,
            table,
            error_bound_px,
            origin,
            trs_keys,
            width,
            height,
        })
    }

    /// Number of table entries (0 for the exact evaluation).
    pub fn table_len(&self) -> usize {
        self.table.as_ref().map_or(0, |t| t.entries().len())
    }

    /// The table's bound on the ray error, pixels, when known (`TableSize::Auto`, static).
    pub fn error_bound_px(&self) -> Option<f64> {
        self.error_bound_px
    }

    /// The camera's eye at mid-shutter: the origin of camera-world (render) space.
    pub fn origin(&self) -> DVec3 {
        self.origin
    }

    /// The lookup in effect (`nearest` for a static path).
    pub fn lookup(&self) -> Lookup {
        self.lookup
    }

    /// The camera path.
    pub fn path(&self) -> &CameraPath {
        &self.path
    }

    /// The shutter.
    pub fn shutter(&self) -> Shutter {
        self.shutter
    }

    /// Frame size the camera was made for.
    pub fn size(&self) -> (u32, u32) {
        (self.width, self.height)
    }

    /// The GPU form of the camera, relative to `render_origin` (subtracted in f64), with
    /// key times relative to the shutter's opening.
    pub(crate) fn gpu_data(&self, render_origin: DVec3) -> CameraGpu {
        let (open, close) = (self.shutter.open, self.shutter.close);
        let (warp, warp_exponent) = match self.shutter.warp {
            TimeWarp::Linear => (WARP_LINEAR, 1.0),
            TimeWarp::EaseIn => (WARP_EASE_IN, 1.0),
            TimeWarp::EaseOut => (WARP_EASE_OUT, 1.0),
            TimeWarp::Smoothstep => (WARP_SMOOTHSTEP, 1.0),
            TimeWarp::Bias(b) => (WARP_BIAS, shutter_core::warp::bias_exponent(b) as f32),
        };
        let relative = |m: &DMat4| {
            let mut m = *m;
            m.w_axis = (m.w_axis.truncate() - render_origin).extend(1.0);
            m.as_mat4().to_cols_array_2d()
        };
        let mut entries = Vec::new();
        let mut keys = Vec::new();
        let lookup = match (self.lookup, &self.table) {
            (Lookup::Nearest, Some(_)) => LOOKUP_NEAREST,
            (Lookup::Linear, Some(_)) => LOOKUP_LINEAR,
            _ => match self.path.scheme() {
                Scheme::LookAtLerp => EXACT_LOOKAT_LERP,
                Scheme::TrsSlerp => EXACT_TRS_SLERP,
                _ => EXACT_MATRIX_LERP,
            },
        };
        if let Some(table) = &self.table {
            entries = table
                .entries()
                .iter()
                .map(|e| CameraEntry {
                    world_from_camera: relative(&e.world_from_camera),
                    fov_deg: e.fov_deg as f32,
                    ..Default::default()
                })
                .collect();
        } else {
            let mut previous: Option<DQuat> = None;
            for (i, (key, m)) in self
                .path
                .keys()
                .iter()
                .zip(self.path.key_matrices())
                .enumerate()
            {
                let mut k = ExactKey {
                    time: (key.time - open) as f32,
                    fov_deg: key.fov_deg as f32,
                    ..Default::default()
                };
                match lookup {
                    EXACT_LOOKAT_LERP => {
                        // The key's own LookAt (its look point), as shutter-core lerps it.
                        let l = self.path.key_lookats()[i];
                        k.m = [
                            (l.eye - render_origin).as_vec3().extend(0.0).to_array(),
                            (l.look - render_origin).as_vec3().extend(0.0).to_array(),
                            l.up.as_vec3().extend(0.0).to_array(),
                            [0.0, 0.0, 0.0, 1.0],
                        ];
                    }
                    EXACT_TRS_SLERP => {
                        let (t, mut r, s) = self.trs_keys[i];
                        if let Some(p) = previous {
                            if p.dot(r) < 0.0 {
                                r = -r;
                            }
                        }
                        previous = Some(r);
                        k.m = [
                            s.x_axis.as_vec3().extend(0.0).to_array(),
                            s.y_axis.as_vec3().extend(0.0).to_array(),
                            s.z_axis.as_vec3().extend(0.0).to_array(),
                            (t - render_origin).as_vec3().extend(1.0).to_array(),
                        ];
                        k.rotation = r.as_quat().to_array();
                    }
                    _ => k.m = relative(m),
                }
                keys.push(k);
            }
        }
        let params = CameraParams {
            lookup,
            entry_count: entries.len() as u32,
            key_count: keys.len() as u32,
            warp,
            warp_exponent,
            open: 0.0,
            close: (close - open) as f32,
            aspect: (f64::from(self.width) / f64::from(self.height)) as f32,
        };
        CameraGpu {
            params,
            entries,
            keys,
        }
    }
}

/// The table for `TableSize::Auto`: the fewest entries whose bound meets the budget
/// (`CameraTable::auto`), and that bound in pixels.
fn auto_table(
    path: &CameraPath,
    open: f64,
    close: f64,
    lookup: Lookup,
    budget: ErrorBudget,
) -> Result<(CameraTable, Option<f64>), RenderError> {
    let (table, bound) = CameraTable::auto(path, open, close, lookup, budget)?;
    Ok((table, Some(bound.max_error_px)))
}

/// T, R, S of world_from_camera = T·R·S (shutter-core's polar decomposition).
fn decompose_trs(m: &DMat4) -> Result<(DVec3, DQuat, DMat3), RenderError> {
    let trs = decompose(m)?;
    Ok((trs.translation, trs.rotation, trs.stretch))
}

/// The camera of one frame as uploaded: parameters, table entries, exact keys.
#[derive(Clone, Debug)]
pub(crate) struct CameraGpu {
    pub params: CameraParams,
    pub entries: Vec<CameraEntry>,
    pub keys: Vec<ExactKey>,
}

/// A camera ray in render space.
#[derive(Clone, Copy, Debug)]
pub(crate) struct CameraRay {
    pub origin: Vec3,
    pub direction: Vec3,
}

fn mat4(c: &[[f32; 4]; 4]) -> Mat4 {
    Mat4::from_cols_array_2d(c)
}

impl CameraGpu {
    /// warp_shutter of camera.wgsl.
    pub fn warp(&self, u: f32) -> f32 {
        match self.params.warp {
            WARP_EASE_IN => u * u,
            WARP_EASE_OUT => 1.0 - (1.0 - u) * (1.0 - u),
            WARP_SMOOTHSTEP => u * u * (3.0 - 2.0 * u),
            WARP_BIAS => {
                if u <= 0.0 {
                    0.0
                } else {
                    u.powf(self.params.warp_exponent)
                }
            }
            _ => u,
        }
    }

    fn entry(&self, i: usize) -> (Mat4, f32) {
        let e = &self.entries[i];
        (mat4(&e.world_from_camera), e.fov_deg)
    }

    /// camera_at of camera.wgsl: warped fraction x, key time t (relative to open).
    pub fn camera_at(&self, x: f32, t: f32) -> (Mat4, f32) {
        match self.params.lookup {
            LOOKUP_NEAREST => {
                let n = self.entries.len();
                let i = ((x * (n - 1) as f32 + 0.5).floor() as usize).min(n - 1);
                self.entry(i)
            }
            LOOKUP_LINEAR => {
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
        match self.params.lookup {
            EXACT_LOOKAT_LERP => (
                look_at(
                    m.x_axis.truncate(),
                    m.y_axis.truncate(),
                    m.z_axis.truncate(),
                ),
                a.fov_deg,
            ),
            EXACT_TRS_SLERP => {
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
        match self.params.lookup {
            EXACT_LOOKAT_LERP => {
                let eye = lerp3(ma.x_axis, mb.x_axis);
                let look = lerp3(ma.y_axis, mb.y_axis);
                let up = lerp3(ma.z_axis, mb.z_axis);
                (look_at(eye, look, up), fov)
            }
            EXACT_TRS_SLERP => {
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

    /// generate_ray of camera.wgsl.
    pub fn generate_ray(
        &self,
        raster: [f32; 2],
        cam: (Mat4, f32),
        width: u32,
        height: u32,
    ) -> CameraRay {
        let (m, fov_deg) = cam;
        let tan_half = (fov_deg * (std::f32::consts::PI / 180.0) * 0.5).tan();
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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn decompose_recovers_rotation_and_stretch() {
        let r = DQuat::from_euler(glam::EulerRot::YXZ, 0.3, -0.7, 1.1);
        let s = DMat3::from_diagonal(DVec3::new(1.0, 2.0, 0.5));
        let m = DMat4::from_mat3_translation(DMat3::from_quat(r) * s, DVec3::new(1.0, 2.0, 3.0));
        let (t, q, s2) = decompose_trs(&m).unwrap();
        assert!((t - DVec3::new(1.0, 2.0, 3.0)).length() < 1e-12);
        assert!(q.dot(r).abs() > 1.0 - 1e-12, "{q} vs {r}");
        assert!((s2 - s).to_cols_array().iter().all(|x| x.abs() < 1e-12));
    }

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
