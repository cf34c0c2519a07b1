//! The document and its buffers: the JSON (or the `.glb` container) parsed and validated
//! by the `gltf` crate, then every buffer read (the `.glb`'s BIN chunk, a file beside
//! the document, or a `data:` URI) and checked against its declared length.

use std::path::{Path, PathBuf};

use super::error::{at, GltfError};

/// A parsed glTF file with its buffers' bytes.
pub(super) struct Document {
    /// The file, for messages.
    pub(super) file: PathBuf,
    /// The validated document.
    pub(super) doc: gltf::Document,
    /// The bytes of `buffers[i]`, at least its declared length.
    pub(super) buffers: Vec<Vec<u8>>,
}

/// What is wrong with a `.glb` container (glTF 2.0 §4), in words.
fn glb_error(e: &gltf::binary::Error) -> String {
    use gltf::binary::Error as B;
    match e {
        B::Length {
            length,
            length_read,
        } => format!(
            "truncated .glb: its header declares {length} bytes but the file holds {length_read}"
        ),
        B::ChunkLength {
            ty,
            length,
            length_read,
        } => format!(
            "truncated .glb: its {ty:?} chunk declares {length} bytes but {length_read} remain"
        ),
        B::Magic(m) => format!("not a .glb: the file starts with {m:?}, not `glTF`"),
        B::Version(v) => format!("a .glb of version {v}: only glTF 2 is read"),
        other => format!("not a valid .glb (truncated or malformed): {other:?}"),
    }
}

/// The message of the `gltf` crate's error, with the glTF object it names where it
/// names one (a validation error carries its JSON path).
fn parse_error(file: &Path, e: gltf::Error) -> GltfError {
    match e {
        gltf::Error::Binary(b) => at(file, "file", glb_error(&b)),
        gltf::Error::Deserialize(j) => at(file, "file", format!("not valid glTF JSON: {j}")),
        gltf::Error::Validation(list) => match list.first() {
            Some((path, why)) => {
                // The crate writes `extensionsRequired[0] = "X"`: the object, then its value.
                let (object, value) = path
                    .as_str()
                    .split_once(" = ")
                    .unwrap_or((path.as_str(), ""));
                let value = if value.is_empty() {
                    String::new()
                } else {
                    format!(" {value}")
                };
                at(file, object, format!("{why}{value}"))
            }
            None => at(file, "file", "invalid glTF"),
        },
        other => at(file, "file", other.to_string()),
    }
}

impl Document {
    /// Read `file` (`.gltf` or `.glb`) and every buffer it names.
    ///
    /// # Errors
    /// [`GltfError`] naming `file` when it cannot be read or is not glTF (a truncated
    /// `.glb` included), the JSON path of the first object that fails the `gltf` crate's
    /// validation, and `buffers[i]` for a buffer that cannot be read (a missing file, a
    /// `.glb` without its BIN chunk) or is shorter than its `byteLength`.
    pub(super) fn open(file: &Path) -> Result<Document, GltfError> {
        let bytes = std::fs::read(file)
            .map_err(|e| at(file, "file", format!("cannot read glTF file: {e}")))?;
        let gltf::Gltf { document, blob } =
            gltf::Gltf::from_slice(&bytes).map_err(|e| parse_error(file, e))?;
        let base = file.parent().unwrap_or(Path::new("."));
        let mut blob = blob;
        let mut buffers = Vec::new();
        for buffer in document.buffers() {
            let object = format!("buffers[{}]", buffer.index());
            let data =
                gltf::buffer::Data::from_source_and_blob(buffer.source(), Some(base), &mut blob)
                    .map_err(|e| match (&e, buffer.source()) {
                        (gltf::Error::MissingBlob, _) => at(
                            file,
                            &object,
                            "refers to the .glb's BIN chunk, which the file lacks",
                        ),
                        (_, gltf::buffer::Source::Uri(uri)) if !uri.starts_with("data:") => at(
                            file,
                            &object,
                            format!("cannot read `{}`: {e}", base.join(uri).display()),
                        ),
                        _ => at(file, &object, format!("cannot read: {e}")),
                    })?;
            if data.0.len() < buffer.length() {
                return Err(at(
                    file,
                    &object,
                    format!(
                        "holds {} bytes but declares byteLength {}",
                        data.0.len(),
                        buffer.length()
                    ),
                ));
            }
            buffers.push(data.0);
        }
        Ok(Document {
            file: file.to_path_buf(),
            doc: document,
            buffers,
        })
    }

    /// The error of glTF object `object` of this file.
    pub(super) fn error(&self, object: impl Into<String>, message: impl Into<String>) -> GltfError {
        at(&self.file, object, message)
    }
}
