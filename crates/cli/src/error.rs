//! The CLI's two kinds of failure: bad input (exit code 2) and everything else (1).

use shutter_render::RenderError;

/// An error caused by the user's input: exit code 2.
#[derive(Debug)]
pub struct BadInput(pub anyhow::Error);

impl std::fmt::Display for BadInput {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{:#}", self.0)
    }
}

impl std::error::Error for BadInput {}

/// Wrap an error as bad input.
pub fn bad(e: impl Into<anyhow::Error>) -> anyhow::Error {
    anyhow::Error::new(BadInput(e.into()))
}

/// True for renderer errors caused by the user's input (exit code 2).
pub fn is_bad_input(e: &RenderError) -> bool {
    match e {
        RenderError::Mesh { .. }
        | RenderError::Scene(_)
        | RenderError::BvhTooDeep { .. }
        | RenderError::Output { .. }
        | RenderError::Camera(_)
        | RenderError::ExactUnsupported { .. }
        | RenderError::FrameSize { .. }
        | RenderError::Settings(_) => true,
        RenderError::NoAdapter(_) | RenderError::Gpu(_) => false,
    }
}

/// A renderer error, marked as bad input where it is the input's fault.
pub fn render_error(e: RenderError) -> anyhow::Error {
    if is_bad_input(&e) {
        bad(e)
    } else {
        anyhow::Error::new(e)
    }
}
