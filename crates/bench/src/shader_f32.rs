//! The shader's f32 camera arithmetic, emulated on the host.
//!
//! The GPU evaluates the camera in f32, relative to the camera's position at
//! mid-shutter (the render origin): `exact` for `matrix-lerp`, `lookat-lerp` and
//! `trs-slerp` (the schemes `shaders/camera.wgsl` implements), and the table lookups
//! `nearest` and `linear` over f32 entries. This module repeats that arithmetic with
//! glam's f32 types, in the same order as the WGSL, so the benchmark can measure the
//! shader's error against the f64 reference without reading back from the GPU. The
//! keys are converted exactly as the renderer uploads them: translations (and LookAt
//! eye and look points) minus the origin in f64, then rounded to f32; rotations as
//! f32 quaternions from an f64 polar decomposition.

use glam::{DMat4, DQuat, DVec3, Mat3, Mat4, Vec4};
use shutter_core::decompose::decompose;
use shutter_core::{CameraPath, CameraSample, Scheme};
use shutter_render::twin::math::{key_segment, look_at, quat_to_mat3, slerp, trs};

/// The schemes the shader evaluates per ray (`lookup = "exact"`).
pub const SHADER_EXACT: [Scheme; 3] = [Scheme::MatrixLerp, Scheme::LookAtLerp, Scheme::TrsSlerp];

/// A camera in render space (f32) plus the render origin (f64).
#[derive(Clone, Copy, Debug)]
pub struct F32Camera {
    /// world_from_camera with its translation relative to the origin.
    pub m: Mat4,
    /// Vertical fov, degrees.
    pub fov_deg: f32,
}

impl F32Camera {
    /// Back to world space in f64: the f32 values widened, the origin added back.
    pub fn to_world(self, origin: DVec3) -> (DMat4, f64) {
        let mut m = self.m.as_dmat4();
        m.w_axis = (m.w_axis.truncate() + origin).extend(1.0);
        (m, f64::from(self.fov_deg))
    }
}

fn relative(m: &DMat4, origin: DVec3) -> Mat4 {
    let mut m = *m;
    m.w_axis = (m.w_axis.truncate() - origin).extend(1.0);
    m.as_mat4()
}

/// The render origin of a path over a shutter: the eye at mid-shutter.
pub fn render_origin(path: &CameraPath, open: f64, close: f64) -> DVec3 {
    path.sample(0.5 * (open + close))
        .world_from_camera
        .w_axis
        .truncate()
}

/// A table of f32 entries, looked up as `camera.wgsl` does.
#[derive(Clone, Debug)]
pub struct F32Table {
    entries: Vec<F32Camera>,
}

impl F32Table {
    /// The f32 form of f64 table entries, relative to `origin`.
    pub fn new(entries: &[CameraSample], origin: DVec3) -> F32Table {
        F32Table {
            entries: entries
                .iter()
                .map(|e| F32Camera {
                    m: relative(&e.world_from_camera, origin),
                    fov_deg: e.fov_deg as f32,
                })
                .collect(),
        }
    }

    /// `lookup_nearest(x)`: entry ⌊x·(N−1) + ½⌋, x the warped shutter fraction.
    pub fn nearest(&self, x: f32) -> F32Camera {
        let n = self.entries.len();
        let i = ((x * (n - 1) as f32 + 0.5).floor().max(0.0) as usize).min(n - 1);
        self.entries[i]
    }

    /// `lookup_linear(x)`: mix of the two neighbouring entries.
    pub fn linear(&self, x: f32) -> F32Camera {
        let n = self.entries.len();
        if n == 1 {
            return self.entries[0];
        }
        let f = x * (n - 1) as f32;
        let i0 = (f.floor().max(0.0) as usize).min(n - 2);
        let w = f - i0 as f32;
        let (a, b) = (self.entries[i0], self.entries[i0 + 1]);
        F32Camera {
            m: a.m * (1.0 - w) + b.m * w,
            fov_deg: a.fov_deg * (1.0 - w) + b.fov_deg * w,
        }
    }
}

/// One key as the shader holds it.
#[derive(Clone, Copy, Debug)]
struct F32Key {
    time: f32,
    fov_deg: f32,
    /// matrix-lerp: the matrix; lookat-lerp: columns eye, look, up; trs-slerp: S in
    /// the 3×3 part and T in the fourth column.
    m: Mat4,
    /// trs-slerp: R as a quaternion (x, y, z, w).
    rotation: Vec4,
}

/// The shader's `exact` evaluation of one path.
#[derive(Clone, Debug)]
pub struct F32Exact {
    scheme: Scheme,
    keys: Vec<F32Key>,
}

impl F32Exact {
    /// The shader's keys for `path`, relative to `origin`, times relative to `open`.
    /// `None` for a scheme the shader does not evaluate.
    pub fn new(path: &CameraPath, open: f64, origin: DVec3) -> Option<F32Exact> {
        let scheme = path.scheme();
        if !SHADER_EXACT.contains(&scheme) {
            return None;
        }
        let mut previous: Option<DQuat> = None;
        let keys = path
            .keys()
            .iter()
            .zip(path.key_matrices())
            .enumerate()
            .map(|(i, (key, m))| {
                let mut k = F32Key {
                    time: (key.time - open) as f32,
                    fov_deg: key.fov_deg as f32,
                    m: Mat4::IDENTITY,
                    rotation: Vec4::W,
                };
                match scheme {
                    Scheme::LookAtLerp => {
                        // The key's own LookAt (its look point), as shutter-core lerps it.
                        let l = path.key_lookats()[i];
                        k.m = Mat4::from_cols(
                            (l.eye - origin).as_vec3().extend(0.0),
                            (l.look - origin).as_vec3().extend(0.0),
                            l.up.as_vec3().extend(0.0),
                            Vec4::W,
                        );
                    }
                    Scheme::TrsSlerp => {
                        // shutter-core's polar decomposition; the path accepted the key, so
                        // it has one.
                        let trs = decompose(m).ok()?;
                        let mut r = trs.rotation;
                        if let Some(p) = previous {
                            if p.dot(r) < 0.0 {
                                r = -r;
                            }
                        }
                        previous = Some(r);
                        let st = trs.stretch;
                        k.m = Mat4::from_cols(
                            st.x_axis.as_vec3().extend(0.0),
                            st.y_axis.as_vec3().extend(0.0),
                            st.z_axis.as_vec3().extend(0.0),
                            (trs.translation - origin).as_vec3().extend(1.0),
                        );
                        k.rotation = Vec4::from_array(r.as_quat().to_array());
                    }
                    _ => k.m = relative(m, origin),
                }
                Some(k)
            })
            .collect::<Option<Vec<_>>>()?;
        Some(F32Exact { scheme, keys })
    }

    fn key_pose(&self, a: &F32Key) -> F32Camera {
        let m = match self.scheme {
            Scheme::LookAtLerp => look_at(
                a.m.x_axis.truncate(),
                a.m.y_axis.truncate(),
                a.m.z_axis.truncate(),
            ),
            Scheme::TrsSlerp => trs(
                quat_to_mat3(a.rotation) * Mat3::from_mat4(a.m),
                a.m.w_axis.truncate(),
            ),
            _ => a.m,
        };
        F32Camera {
            m,
            fov_deg: a.fov_deg,
        }
    }

    /// `camera_exact(t)`, t in key time relative to the shutter's opening.
    pub fn eval(&self, t: f32) -> F32Camera {
        let (i, s) = key_segment(self.keys.len(), |i| self.keys[i].time, t);
        let a = &self.keys[i];
        if self.keys.len() == 1 {
            return self.key_pose(a);
        }
        let b = &self.keys[i + 1];
        let fov_deg = a.fov_deg * (1.0 - s) + b.fov_deg * s;
        let lerp3 = |x: Vec4, y: Vec4| x.truncate() * (1.0 - s) + y.truncate() * s;
        let m = match self.scheme {
            Scheme::LookAtLerp => look_at(
                lerp3(a.m.x_axis, b.m.x_axis),
                lerp3(a.m.y_axis, b.m.y_axis),
                lerp3(a.m.z_axis, b.m.z_axis),
            ),
            Scheme::TrsSlerp => {
                let t = lerp3(a.m.w_axis, b.m.w_axis);
                let r = quat_to_mat3(slerp(s, a.rotation, b.rotation));
                let st = Mat3::from_mat4(a.m) * (1.0 - s) + Mat3::from_mat4(b.m) * s;
                trs(r * st, t)
            }
            _ => a.m * (1.0 - s) + b.m * s,
        };
        F32Camera { m, fov_deg }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::paths;
    use shutter_core::CameraTable;

    fn close(a: &DMat4, b: &DMat4, tol: f64) -> bool {
        a.to_cols_array()
            .iter()
            .zip(b.to_cols_array())
            .all(|(x, y)| (x - y).abs() <= tol)
    }

    /// The f32 evaluation agrees with the f64 path to f32 precision (relative to the
    /// render origin) at every benchmark path's keys and between them.
    #[test]
    fn exact_f32_follows_the_f64_path() {
        for p in paths::all() {
            for scheme in SHADER_EXACT {
                let Ok(path) = CameraPath::new(scheme, p.keys.clone()) else {
                    continue;
                };
                let origin = render_origin(&path, 0.0, 1.0);
                let ex = F32Exact::new(&path, 0.0, origin).expect("a shader scheme");
                for i in 0..=16 {
                    let t = i as f64 / 16.0;
                    let (m, fov) = ex.eval(t as f32).to_world(origin);
                    let r = path.sample(t);
                    // matrix-lerp through the 179° turn is nearly singular mid-way: its
                    // f32 rounding is amplified, so it gets a looser tolerance.
                    let tol = if p.name == "turn-179" { 1e-4 } else { 2e-5 };
                    assert!(
                        close(
                            &m,
                            &r.world_from_camera,
                            tol * (1.0 + origin.length() * 1e-2)
                        ),
                        "{} {scheme} t={t}:\n{m}\nvs\n{}",
                        p.name,
                        r.world_from_camera
                    );
                    assert!(
                        (fov - r.fov_deg).abs() < 1e-4,
                        "{} {scheme} t={t}: fov {fov}",
                        p.name
                    );
                }
            }
        }
        let path = CameraPath::new(Scheme::Alexa, paths::all()[0].keys.clone()).unwrap();
        assert!(
            F32Exact::new(&path, 0.0, DVec3::ZERO).is_none(),
            "alexa is not in the shader"
        );
    }

    /// The f32 lookups pick the same entries and weights as shutter-core's f64 ones.
    #[test]
    fn f32_table_matches_core_lookups() {
        let p = &paths::all()[2];
        let path = CameraPath::new(Scheme::TrsSlerp, p.keys.clone()).unwrap();
        let origin = render_origin(&path, 0.0, 1.0);
        for n in [2, 3, 17, 64] {
            let table = CameraTable::uniform(&path, 0.0, 1.0, n);
            let t32 = F32Table::new(table.entries(), origin);
            for i in 0..=40 {
                let x = i as f64 / 40.0;
                let (a, _) = t32.nearest(x as f32).to_world(origin);
                let (b, _) = t32.linear(x as f32).to_world(origin);
                assert!(
                    close(&a, &table.nearest(x).world_from_camera, 1e-5),
                    "nearest n={n} x={x}"
                );
                assert!(
                    close(&b, &table.linear(x).world_from_camera, 1e-5),
                    "linear n={n} x={x}"
                );
            }
        }
    }
}
