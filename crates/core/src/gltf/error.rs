//! glTF errors: what is wrong, in which file and which glTF object (`meshes[0]`,
//! `animations[0].samplers[2]`, `accessors[3]`), the way the glTF specification's own
//! JSON paths name them.

use std::path::PathBuf;

/// A glTF file that cannot be read as a Shutter shot: `file: object: message`.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{}: {object}: {message}", file.display())]
pub struct GltfError {
    /// The `.gltf` or `.glb` file.
    pub file: PathBuf,
    /// The glTF object at fault, as a JSON path (`nodes[2]`, `buffers[0]`), or `file`
    /// for the file as a whole.
    pub object: String,
    /// What is wrong and what was expected.
    pub message: String,
}

/// The error of one glTF object of one file, built where the object is read.
pub(super) fn at(
    file: &std::path::Path,
    object: impl Into<String>,
    message: impl Into<String>,
) -> GltfError {
    GltfError {
        file: file.to_path_buf(),
        object: object.into(),
        message: message.into(),
    }
}
