//! The frame's camera: the table policy of shutter-core ([`CameraDesc::frame_table`])
//! for one image size, checked against what the shader can evaluate.

use glam::DVec3;
use shutter_core::decompose::Trs;
use shutter_core::rolling::RollingShutter;
use shutter_core::scene::{CameraDesc, FrameTable};
use shutter_core::{CameraPath, CameraTable, Lookup, Scheme, Shutter};

use crate::error::RenderError;

/// The schemes the shader evaluates exactly (`lookup = "exact"`).
///
/// `cubic` is evaluated through a table only: its segments need per-segment control data
/// (two tangents of T and of S, three rotation vectors and three quaternion exponentials
/// per ray) that the per-key `ExactKey` buffer does not carry, while a linear table meets
/// any pixel budget with the stated bound (`table/bound.rs`) at the cost of two entry
/// reads; `lookup = "exact"` with it is refused with `RenderError::ExactUnsupported`.
pub const EXACT_SCHEMES: [Scheme; 3] = [Scheme::MatrixLerp, Scheme::LookAtLerp, Scheme::TrsSlerp];

/// Everything a frame needs from the camera: the path, the shutter, the table (or the
/// exact evaluation) and the frame size it was made for.
#[derive(Clone, Debug)]
pub struct FrameCamera {
    path: CameraPath,
    shutter: Shutter,
    table: FrameTable,
    origin: DVec3,
    rolling: RollingShutter,
    /// Polar decompositions of the keys, for the exact trs-slerp evaluation.
    trs_keys: Vec<Trs>,
    width: u32,
    height: u32,
}

impl FrameCamera {
    /// The camera of a `width` × `height` frame, with the table that
    /// [`CameraDesc::frame_table`] decides (static → one entry, exact, fixed, auto).
    ///
    /// # Errors
    /// `RenderError::ExactUnsupported` when `lookup = exact` names a scheme the shader does
    /// not evaluate (see [`EXACT_SCHEMES`]); `RenderError::Camera` when the table cannot be
    /// built (a zero-sized frame or table included).
    pub fn new(camera: &CameraDesc, width: u32, height: u32) -> Result<FrameCamera, RenderError> {
        let table = camera.frame_table(width, height)?;
        let path = camera.path.clone();
        if matches!(table, FrameTable::Exact) && !EXACT_SCHEMES.contains(&path.scheme()) {
            return Err(RenderError::ExactUnsupported {
                scheme: path.scheme(),
            });
        }
        // The exact trs-slerp evaluation reads the decompositions the path already made.
        let trs_keys = match (&table, path.scheme(), path.key_trs()) {
            (FrameTable::Exact, Scheme::TrsSlerp, Some(trs)) => trs.to_vec(),
            _ => Vec::new(),
        };
        Ok(FrameCamera {
            origin: camera.render_origin(),
            path,
            shutter: camera.shutter,
            rolling: camera.rolling,
            table,
            trs_keys,
            width,
            height,
        })
    }

    /// The table, or `None` for the exact evaluation.
    pub fn table(&self) -> Option<&CameraTable> {
        match &self.table {
            FrameTable::Table { table, .. } => Some(table),
            FrameTable::Exact => None,
        }
    }

    /// Number of table entries (0 for the exact evaluation).
    pub fn table_len(&self) -> usize {
        self.table().map_or(0, CameraTable::len)
    }

    /// The table's bound on the ray error, pixels, when known (`TableSize::Auto`, static).
    pub fn error_bound_px(&self) -> Option<f64> {
        match self.table {
            FrameTable::Table { bound_px, .. } => bound_px,
            FrameTable::Exact => None,
        }
    }

    /// The camera's eye at mid-shutter: the origin of camera-world (render) space
    /// ([`CameraDesc::render_origin`]).
    pub fn origin(&self) -> DVec3 {
        self.origin
    }

    /// The lookup in effect (`nearest` for a static path).
    pub fn lookup(&self) -> Lookup {
        match self.table {
            FrameTable::Table { lookup, .. } => lookup,
            FrameTable::Exact => Lookup::Exact,
        }
    }

    /// The camera path.
    pub fn path(&self) -> &CameraPath {
        &self.path
    }

    /// The shutter.
    pub fn shutter(&self) -> Shutter {
        self.shutter
    }

    /// The rolling shutter (`RollingShutter::GLOBAL` for a global one).
    pub fn rolling(&self) -> RollingShutter {
        self.rolling
    }

    /// The key decompositions of the exact trs-slerp evaluation (empty otherwise).
    pub(crate) fn trs_keys(&self) -> &[Trs] {
        &self.trs_keys
    }

    /// Frame size the camera was made for: its aspect and its table's error budget.
    pub fn size(&self) -> (u32, u32) {
        (self.width, self.height)
    }
}
