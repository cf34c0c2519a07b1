//! Scene-file errors: a problem located by a byte span while checking, and the
//! `file:line:col: message` error it becomes.

use std::fmt;
use std::ops::Range;
use std::path::{Path, PathBuf};

/// A scene-file error: `file:line:col: message`.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum SceneError {
    /// The file could not be read.
    #[error("{}: cannot read scene file: {message}", file.display())]
    Io {
        /// The scene file.
        file: PathBuf,
        /// The OS error.
        message: String,
    },
    /// A glTF file (of a `[gltf]` table, or given on its own) that cannot be read as a
    /// shot, naming the glTF object.
    #[error(transparent)]
    Gltf(#[from] crate::gltf::GltfError),
    /// The file was read but its content is wrong at a location.
    #[error("{}:{line}:{col}: {message}", file.display())]
    At {
        /// The scene file.
        file: PathBuf,
        /// 1-based line.
        line: usize,
        /// 1-based column.
        col: usize,
        /// What is wrong and what was expected.
        message: String,
    },
}

/// Where in the text a problem is: a byte span.
pub(super) struct Located {
    pub(super) span: Range<usize>,
    pub(super) message: String,
}

impl Located {
    pub(super) fn new(span: Range<usize>, message: impl fmt::Display) -> Self {
        Self {
            span,
            message: message.to_string(),
        }
    }
}

/// 1-based line and column (in chars) of byte `offset` in `text`.
pub(super) fn line_col(text: &str, offset: usize) -> (usize, usize) {
    let offset = offset.min(text.len());
    let before = &text[..offset];
    let line = before.matches('\n').count() + 1;
    let col = before.rsplit('\n').next().map_or(0, |l| l.chars().count()) + 1;
    (line, col)
}

/// The `file:line:col` error of a located problem in `text`.
pub(super) fn locate(file: &Path, text: &str, e: Located) -> SceneError {
    let (line, col) = line_col(text, e.span.start);
    SceneError::At {
        file: file.to_path_buf(),
        line,
        col,
        message: e.message,
    }
}

/// The `file:line:col` error of toml's own (syntax, unknown field, wrong type), its
/// message on one line.
pub(super) fn toml_error(file: &Path, text: &str, e: toml::de::Error) -> SceneError {
    let (line, col) = e.span().map_or((1, 1), |s| line_col(text, s.start));
    SceneError::At {
        file: file.to_path_buf(),
        line,
        col,
        message: e
            .message()
            .lines()
            .map(str::trim)
            .filter(|l| !l.is_empty())
            .collect::<Vec<_>>()
            .join("; "),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn line_col_counts_from_one() {
        assert_eq!(line_col("ab\ncd", 0), (1, 1));
        assert_eq!(line_col("ab\ncd", 4), (2, 2));
    }
}
