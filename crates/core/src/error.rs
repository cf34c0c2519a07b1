//! Typed errors of camera paths.

/// Why a camera path, key or scheme evaluation was refused.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum PathError {
    /// Placeholder: the real variants name the key and the problem.
    #[error("{0}")]
    Invalid(String),
}
