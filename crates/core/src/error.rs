//! Typed errors of camera paths, keys, matrix functions and tables.

/// Why a camera path, key, matrix function or table was refused.
///
/// Problems of one key or one segment come wrapped in [`PathError::Key`] or
/// [`PathError::Segment`], which name the (0-based) index; [`PathError::problem`]
/// unwraps them.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum PathError {
    /// A free-form problem (kept for callers that build their own messages).
    #[error("{0}")]
    Invalid(String),
    /// A path with no keys.
    #[error("a camera path needs at least one key")]
    NoKeys,
    /// A frame with no pixels.
    #[error("image size {width}×{height}: both must be ≥ 1")]
    EmptyFrame {
        /// Width asked for.
        width: u32,
        /// Height asked for.
        height: u32,
    },
    /// An object path that jumps inside the shutter, asked for one table
    /// ([`crate::scene::CameraDesc::object_table`]; its windows each take one,
    /// [`crate::scene::CameraDesc::object_tables`]).
    #[error("the object's path jumps at t = {time} inside the shutter: one table would blend across the jump; take one table a window")]
    JumpInShutter {
        /// The first jump time inside the shutter.
        time: f64,
    },
    /// A glTF camera's `STEP` sampler changes the camera's pose inside the shutter, on
    /// none of the times a frame holds a cut at (its opening, its own time, its close:
    /// [`crate::cut`]): one table would blend across the cut.
    #[error("{sampler} makes the camera jump at t = {time} s, inside the shutter [{open}, {close}]: a cut belongs between frames (key it outside every frame's shutter)")]
    CameraJumpInShutter {
        /// The sampler, e.g. `animations[0].samplers[1]`.
        sampler: String,
        /// The time of the jump.
        time: f64,
        /// Shutter open.
        open: f64,
        /// Shutter close.
        close: f64,
    },
    /// `lookup = "exact"` on a camera whose path is a glTF node chain: the exact lookups
    /// re-evaluate a scheme from the keys, which does not reproduce the chain.
    #[error("{camera}: `lookup = \"exact\"` evaluates a scheme from the camera's keys, and this camera moves by STEP, CUBICSPLINE or an animated parent, which no scheme reproduces: use `linear` or `nearest` (the table samples the exact motion)")]
    ExactChain {
        /// The camera, e.g. `cameras[0] (node "Cam")`.
        camera: String,
    },
    /// A camera table of 0 entries.
    #[error("a camera table needs at least 1 entry")]
    EmptyTable,
    /// A problem of key `key` (0-based).
    #[error("key {key}: {problem}")]
    Key {
        /// Index of the key, 0-based.
        key: usize,
        /// What is wrong with it.
        problem: Box<PathError>,
    },
    /// A problem of segment `segment`, between keys `segment` and `segment + 1`.
    #[error("segment {segment} (from key {segment} to the next): {problem}")]
    Segment {
        /// Index of the segment (= index of its first key), 0-based.
        segment: usize,
        /// What is wrong with it.
        problem: Box<PathError>,
    },
    /// A value that must be finite is not.
    #[error("{what} is not finite")]
    NonFinite {
        /// Which value.
        what: &'static str,
    },
    /// Key times must increase strictly (keys out of order, or two at one time).
    #[error("time {time} is not after the previous key's time {previous}")]
    TimeNotIncreasing {
        /// The previous key's time.
        previous: f64,
        /// This key's time.
        time: f64,
    },
    /// Vertical field of view outside (0°, 180°).
    #[error("field of view {fov_deg}° is outside (0°, 180°)")]
    FovOutOfRange {
        /// The fov given, degrees.
        fov_deg: f64,
    },
    /// LookAt with eye = look (within [`crate::tolerance::EYE_LOOK_MIN_REL`]).
    #[error("eye equals look: the view direction is undefined")]
    EyeEqualsLook,
    /// LookAt with up ∥ view direction (within [`crate::tolerance::UP_VIEW_MIN_SIN`]),
    /// or a zero up vector.
    #[error("up is parallel to the view direction (sin of their angle {sin_angle:e})")]
    UpParallelToView {
        /// sin of the angle between up and the view direction.
        sin_angle: f64,
    },
    /// A key matrix whose bottom row is not exactly (0, 0, 0, 1).
    #[error("matrix is not affine: bottom row {row:?} is not [0, 0, 0, 1]")]
    NotAffine {
        /// The bottom row.
        row: [f64; 4],
    },
    /// A key whose 3×3 part is singular: it collapses camera rays.
    #[error("3×3 part is singular (det {det:e})")]
    Singular {
        /// Its determinant.
        det: f64,
    },
    /// A key whose 3×3 part is a reflection (det < 0): no rotation, no real log.
    #[error(
        "3×3 part is a reflection (det {det:e} < 0): it has no rotation and no real logarithm"
    )]
    Reflection {
        /// Its determinant.
        det: f64,
    },
    /// No real principal logarithm or square root (an eigenvalue on the closed negative
    /// real axis, e.g. a rotation of 180°).
    #[error("no real principal logarithm or square root: {reason}")]
    NoPrincipalLog {
        /// Which eigenvalue, or which step, failed.
        reason: String,
    },
    /// An iteration hit its cap.
    #[error("{what} did not converge in {iterations} iterations")]
    NotConverged {
        /// Which iteration.
        what: &'static str,
        /// Its cap.
        iterations: usize,
    },
    /// A result failed its residual check.
    #[error("{what}: relative residual {residual:e} exceeds {tolerance:e}")]
    Residual {
        /// Which computation.
        what: &'static str,
        /// The relative residual found.
        residual: f64,
        /// The tolerance.
        tolerance: f64,
    },
    /// A time-warp bias outside (0, 1).
    #[error("time-warp bias {0} is outside (0, 1)")]
    BadBias(f64),
    /// A shutter interval that is not finite with open ≤ close.
    #[error("shutter [{open}, {close}] is not a finite interval with open ≤ close")]
    BadShutter {
        /// Open time.
        open: f64,
        /// Close time.
        close: f64,
    },
    /// An error budget that is not a positive size and a positive finite pixel error.
    #[error(
        "error budget {width}×{height} px, {max_error_px} px is invalid (sizes ≥ 1, error > 0)"
    )]
    BadBudget {
        /// Width.
        width: u32,
        /// Height.
        height: u32,
        /// Pixel error.
        max_error_px: f64,
    },
    /// No table up to `cap` entries meets the budget.
    #[error("no table of up to {cap} entries meets {budget_px} px (it gives {best_px} px)")]
    BudgetUnreachable {
        /// The largest size tried.
        cap: usize,
        /// The budget, pixels.
        budget_px: f64,
        /// The bound of the largest table, pixels.
        best_px: f64,
    },
}

impl PathError {
    /// The innermost problem, with [`PathError::Key`] / [`PathError::Segment`] removed.
    pub fn problem(&self) -> &PathError {
        match self {
            PathError::Key { problem, .. } | PathError::Segment { problem, .. } => {
                problem.problem()
            }
            other => other,
        }
    }

    /// The key index this error names, if any.
    pub fn key(&self) -> Option<usize> {
        match self {
            PathError::Key { key, .. } => Some(*key),
            _ => None,
        }
    }

    /// The segment index this error names, if any.
    pub fn segment(&self) -> Option<usize> {
        match self {
            PathError::Segment { segment, .. } => Some(*segment),
            _ => None,
        }
    }

    /// Wrap as a problem of key `key`.
    pub fn at_key(self, key: usize) -> PathError {
        PathError::Key {
            key,
            problem: Box::new(self),
        }
    }

    /// Wrap as a problem of segment `segment`.
    pub fn at_segment(self, segment: usize) -> PathError {
        PathError::Segment {
            segment,
            problem: Box::new(self),
        }
    }
}
