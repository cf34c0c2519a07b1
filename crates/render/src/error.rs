//! Why a render could not be made or written.

use std::path::PathBuf;

/// Why a render could not be made or written.
#[derive(Debug, thiserror::Error)]
pub enum RenderError {
    /// No GPU adapter: the message names the driver package to install.
    #[error("no GPU adapter found: {0}")]
    NoAdapter(String),
    /// A mesh file that cannot be used.
    #[error("{}{}: {message}", path.display(), line.map(|l| format!(":{l}")).unwrap_or_default())]
    Mesh {
        /// The OBJ file.
        path: PathBuf,
        /// 1-based line, where known.
        line: Option<usize>,
        /// What is wrong.
        message: String,
    },
    /// An in-memory scene that cannot be used.
    #[error("scene: {0}")]
    Scene(String),
    /// A BVH deeper than the shader's traversal stack (`STACK_SIZE`): refused on the host
    /// rather than traversed with nodes dropped.
    #[error(
        "scene: the BVH is {depth} levels deep, more than the shader's traversal stack of {max}"
    )]
    BvhTooDeep {
        /// Levels of the tree.
        depth: u32,
        /// The most the shader traverses (`layout::STACK_SIZE`).
        max: u32,
    },
    /// An output file that cannot be written.
    #[error("{}: {message}", path.display())]
    Output {
        /// The output path.
        path: PathBuf,
        /// What went wrong.
        message: String,
    },
    /// The camera path refused a table or pose (its message is part of this one, so it
    /// is not also given as the source: `{:#}` would print it twice).
    #[error("camera: {0}")]
    Camera(shutter_core::PathError),
    /// `lookup = "exact"` with a scheme the shader does not evaluate.
    #[error("lookup `exact` is not available for scheme `{scheme}`: the shader evaluates matrix-lerp, lookat-lerp and trs-slerp exactly; use lookup `nearest` or `linear` with a table")]
    ExactUnsupported {
        /// The scheme asked for.
        scheme: shutter_core::Scheme,
    },
    /// A camera made for one frame size rendered at another: its aspect and its table's
    /// error budget would be wrong, so the render is refused rather than stretched.
    #[error("settings: the camera was made for a {}×{} frame, the image is {}×{}", camera.0, camera.1, image.0, image.1)]
    FrameSize {
        /// The camera's frame size ([`crate::FrameCamera::size`]).
        camera: (u32, u32),
        /// The image settings' size.
        image: (u32, u32),
    },
    /// Bad render settings.
    #[error("settings: {0}")]
    Settings(String),
    /// The GPU refused something (device request, validation, mapping).
    #[error("GPU: {0}")]
    Gpu(String),
}

impl From<shutter_core::PathError> for RenderError {
    fn from(e: shutter_core::PathError) -> Self {
        RenderError::Camera(e)
    }
}
