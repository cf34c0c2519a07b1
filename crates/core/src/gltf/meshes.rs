//! Meshes: each primitive's triangles in object space (glTF 2.0 §3.7.2), indexed or
//! not. Only mode `TRIANGLES` (4) is read; points, lines, strips and fans are refused
//! naming `meshes[i].primitives[j]`.

use std::path::PathBuf;
use std::sync::Arc;

use glam::DVec3;

use super::accessor::{read_indices, read_vectors};
use super::document::Document;
use super::error::GltfError;

/// One primitive: its triangles and material index (`None`: glTF's default material).
pub(super) struct Primitive {
    /// What messages call it: `file: meshes[i].primitives[j]`.
    pub(super) name: PathBuf,
    /// Object-space triangles, shared by every node that instances the mesh.
    pub(super) triangles: Arc<[[DVec3; 3]]>,
    /// `materials[k]`, or `None` for the default material.
    pub(super) material: Option<usize>,
}

/// The triangles of `meshes[m].primitives[p]`.
fn primitive(
    doc: &Document,
    mesh: usize,
    prim: &gltf::Primitive<'_>,
) -> Result<Primitive, GltfError> {
    let object = format!("meshes[{mesh}].primitives[{}]", prim.index());
    if prim.mode() != gltf::mesh::Mode::Triangles {
        return Err(doc.error(
            object,
            format!(
                "mode {:?} is not read: only TRIANGLES (mode 4) primitives are",
                prim.mode()
            ),
        ));
    }
    let positions = prim
        .get(&gltf::Semantic::Positions)
        .ok_or_else(|| doc.error(&object, "has no POSITION attribute"))?;
    let vertices: Vec<DVec3> = read_vectors::<3>(doc, &positions, false)?
        .into_iter()
        .map(|p| DVec3::from_array(p.map(f64::from)))
        .collect();
    let indices = match prim.indices() {
        Some(acc) => {
            let idx = read_indices(doc, &acc)?;
            if let Some(&bad) = idx.iter().find(|&&i| i as usize >= vertices.len()) {
                return Err(doc.error(
                    format!("accessors[{}]", acc.index()),
                    format!(
                        "index {bad} is out of range of the {} vertices of {object}",
                        vertices.len()
                    ),
                ));
            }
            idx
        }
        None => (0..vertices.len() as u32).collect(),
    };
    if indices.len() % 3 != 0 {
        return Err(doc.error(
            object,
            format!(
                "{} {} is not a whole number of triangles",
                indices.len(),
                if prim.indices().is_some() {
                    "indices"
                } else {
                    "vertices"
                }
            ),
        ));
    }
    let triangles: Arc<[[DVec3; 3]]> = indices
        .chunks_exact(3)
        .map(|t| [0, 1, 2].map(|k| vertices[t[k] as usize]))
        .collect();
    Ok(Primitive {
        name: PathBuf::from(format!("{}: {object}", doc.file.display())),
        triangles,
        material: prim.material().index(),
    })
}

/// Every mesh's primitives, by mesh index.
///
/// # Errors
/// A [`GltfError`] naming the primitive (mode, missing POSITION, a partial triangle) or
/// the accessor (out of range, not finite, wrong type, an index past the vertices).
pub(super) fn meshes(doc: &Document) -> Result<Vec<Vec<Primitive>>, GltfError> {
    doc.doc
        .meshes()
        .map(|m| {
            m.primitives()
                .map(|p| primitive(doc, m.index(), &p))
                .collect()
        })
        .collect()
}
