//! The shader's camera as the benchmark measures it: the renderer's f32 twin of
//! `camera.wgsl` ([`CameraTwin`]), built for a path over the unit shutter exactly as a
//! frame uploads it ([`FrameCamera`]: table or exact keys relative to the render origin),
//! evaluated with the shader's arithmetic and widened back to world space in f64.

use glam::{DMat4, DVec3, Mat4};
use shutter_core::scene::{CameraDesc, TableSize};
use shutter_core::{CameraPath, ErrorBudget, Lookup, Shutter};
use shutter_render::twin::CameraTwin;
use shutter_render::{FrameCamera, RenderError};

/// A path's camera as the shader evaluates it, with the render origin it is relative to.
#[derive(Clone, Debug)]
pub struct ShaderCamera {
    twin: CameraTwin,
    origin: DVec3,
    entries: usize,
    bound_px: Option<f64>,
}

impl ShaderCamera {
    fn of(camera: &FrameCamera) -> ShaderCamera {
        ShaderCamera {
            twin: CameraTwin::new(camera, camera.origin()),
            origin: camera.origin(),
            entries: camera.table_len(),
            bound_px: camera.error_bound_px(),
        }
    }

    fn frame(
        path: &CameraPath,
        table: TableSize,
        lookup: Lookup,
        budget: ErrorBudget,
    ) -> Result<ShaderCamera, RenderError> {
        let desc = CameraDesc {
            max_error_px: budget.max_error_px,
            ..CameraDesc::new(path.clone(), Shutter::UNIT, table, lookup)
        };
        Ok(Self::of(&FrameCamera::new(
            &desc,
            budget.width,
            budget.height,
        )?))
    }

    /// `exact` in the shader; `None` for a scheme the shader does not evaluate.
    pub fn exact(path: &CameraPath) -> Option<ShaderCamera> {
        let budget = ErrorBudget {
            width: 1,
            height: 1,
            max_error_px: 1.0,
        };
        Self::frame(path, TableSize::Auto, Lookup::Exact, budget).ok()
    }

    /// A uniform table of `n` entries looked up by `lookup` (`nearest` or `linear`).
    pub fn table(path: &CameraPath, n: usize, lookup: Lookup) -> ShaderCamera {
        let budget = ErrorBudget {
            width: 1,
            height: 1,
            max_error_px: 1.0,
        };
        Self::frame(path, TableSize::Fixed(n), lookup, budget).expect("a table of n ≥ 1 entries")
    }

    /// The table `CameraTable::auto` sizes for `budget`, as a frame of that size gets it.
    ///
    /// # Errors
    /// Why the table could not be sized (the path's own words).
    pub fn auto(
        path: &CameraPath,
        lookup: Lookup,
        budget: ErrorBudget,
    ) -> Result<ShaderCamera, String> {
        Self::frame(path, TableSize::Auto, lookup, budget).map_err(|e| match e {
            RenderError::Camera(e) => e.to_string(),
            e => e.to_string(),
        })
    }

    /// Table entries (0 for `exact`).
    pub fn entries(&self) -> usize {
        self.entries
    }

    /// The table's stated bound, pixels (for `auto`).
    pub fn bound_px(&self) -> Option<f64> {
        self.bound_px
    }

    /// The shader's render-space camera at shutter fraction `u` (`warp_shutter`, then
    /// `camera_at`).
    pub fn eval_f32(&self, u: f32) -> Mat4 {
        self.twin.sample(u).0
    }

    /// The camera at shutter fraction `x` in world space: the shader's f32 values
    /// widened, the render origin added back in f64.
    pub fn eval(&self, x: f64) -> (DMat4, f64) {
        let (m, fov) = self.twin.sample(x as f32);
        let mut m = m.as_dmat4();
        m.w_axis = (m.w_axis.truncate() + self.origin).extend(1.0);
        (m, f64::from(fov))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::paths;
    use shutter_core::{CameraTable, Scheme};

    fn close(a: &DMat4, b: &DMat4, tol: f64) -> bool {
        a.to_cols_array()
            .iter()
            .zip(b.to_cols_array())
            .all(|(x, y)| (x - y).abs() <= tol)
    }

    /// The shader's f32 evaluation agrees with the f64 path to f32 precision (relative
    /// to the render origin) at every benchmark path's keys and between them.
    #[test]
    fn exact_f32_follows_the_f64_path() {
        for p in paths::all() {
            for scheme in shutter_render::EXACT_SCHEMES {
                let Ok(path) = CameraPath::new(scheme, p.keys.clone()) else {
                    continue;
                };
                let ex = ShaderCamera::exact(&path).expect("a shader scheme");
                for i in 0..=16 {
                    let t = i as f64 / 16.0;
                    let (m, fov) = ex.eval(t);
                    let r = path.sample(t);
                    // matrix-lerp through the 179° turn is nearly singular mid-way: its
                    // f32 rounding is amplified, so it gets a looser tolerance.
                    let tol = if p.name == "turn-179" { 1e-4 } else { 2e-5 };
                    let scale = 1.0 + ex.origin.length() * 1e-2;
                    assert!(
                        close(&m, &r.world_from_camera, tol * scale),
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
            ShaderCamera::exact(&path).is_none(),
            "alexa is not in the shader"
        );
    }

    /// The f32 lookups pick the same entries and weights as shutter-core's f64 ones.
    #[test]
    fn f32_table_matches_core_lookups() {
        let p = &paths::all()[2];
        let path = CameraPath::new(Scheme::TrsSlerp, p.keys.clone()).unwrap();
        for n in [2, 3, 17, 64] {
            let table = CameraTable::uniform(&path, 0.0, 1.0, n);
            let nearest = ShaderCamera::table(&path, n, Lookup::Nearest);
            let linear = ShaderCamera::table(&path, n, Lookup::Linear);
            for i in 0..=40 {
                let x = i as f64 / 40.0;
                let (a, _) = nearest.eval(x);
                let (b, _) = linear.eval(x);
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
