//! Reading glTF 2.0 shots (`.gltf`, `.glb`) into Shutter's scene pieces: meshes with
//! their materials and motion, the camera and the sun.
//!
//! One concept a file: `document` (the JSON or `.glb` container and its buffers),
//! `accessor` (bounds-checked typed reads), `nodes` (the hierarchy and local
//! transforms), `meshes` (triangles), `materials`, `camera` (the camera and the
//! lights), `animation` (samplers → tracks → paths, and what is exact) and `error`.
//!
//! What is read and what is ignored is listed in the README's glTF section; the scene
//! files' `[gltf]` table and `shutter render shot.glb` build a
//! [`SceneDesc`](crate::scene::SceneDesc) from a [`GltfShot`] (`scene/gltf.rs`).

use std::path::Path;
use std::sync::Arc;

use crate::scene::{MeshDesc, MeshSource, Sun};

mod accessor;
mod animation;
mod camera;
mod document;
mod error;
pub mod fixture;
mod materials;
mod meshes;
mod nodes;

pub use camera::GltfCamera;
pub use error::GltfError;

use document::Document;

/// What a glTF file gives a Shutter scene.
#[derive(Clone, Debug)]
pub struct GltfShot {
    /// One mesh per primitive of every mesh node of the scene (parents before children),
    /// its triangles shared between nodes that instance the same glTF mesh.
    pub meshes: Vec<MeshDesc>,
    /// The camera asked for, or the first; `None` when the file has no camera.
    pub camera: Option<GltfCamera>,
    /// The first directional light (`KHR_lights_punctual`), as the sun.
    pub sun: Option<Sun>,
    /// The earliest key time of any animation (0 without animations): where a static
    /// camera's one key sits.
    pub start_time: f64,
    /// What was read but ignored or changed (textures, other lights, skins), one line
    /// each, for the caller to print.
    pub warnings: Vec<String>,
}

/// The extensions Shutter reads; a file that *requires* another (e.g.
/// `KHR_draco_mesh_compression`, `KHR_mesh_quantization`) is refused.
const KNOWN_EXTENSIONS: [&str; 2] = ["KHR_lights_punctual", "KHR_materials_emissive_strength"];

/// Read a glTF file: its default scene's meshes, materials, node motion, the camera of
/// the node named `camera_node` (or the first camera) and the sun.
///
/// # Errors
/// A [`GltfError`] naming the file and the glTF object: an unreadable, truncated or
/// invalid file, a missing or short buffer, an accessor out of range or holding NaN, a
/// primitive that is not triangles, a sampler that holds NaN or whose output count is
/// not its input's (3× for `CUBICSPLINE`), a camera animated by `STEP`/`CUBICSPLINE` or
/// under an animated ancestor, a named camera node absent or without camera, an
/// extension required but not read.
pub fn read_gltf(file: &Path, camera_node: Option<&str>) -> Result<GltfShot, GltfError> {
    let doc = Document::open(file)?;
    // The gltf crate refuses the extensions it does not know; this refuses those it
    // knows but Shutter does not read.
    if let Some(ext) = doc
        .doc
        .extensions_required()
        .find(|e| !KNOWN_EXTENSIONS.contains(e))
    {
        return Err(doc.error(
            "extensionsRequired",
            format!("`{ext}` is required by the file but not read by Shutter"),
        ));
    }
    let hierarchy = nodes::Hierarchy::new(&doc)?;
    let world = hierarchy.world();
    let tracks = animation::tracks(&doc)?;
    let start_time = tracks
        .iter()
        .filter_map(|t| t.key_times().first().copied())
        .reduce(f64::min)
        .unwrap_or(0.0);
    let (materials, mut warnings) = materials::materials(&doc.doc);
    let primitives = meshes::meshes(&doc)?;
    let nodes: Vec<gltf::Node<'_>> = doc.doc.nodes().collect();
    let mut out = Vec::new();
    for &i in &hierarchy.order {
        if nodes[i].skin().is_some() {
            warnings.push(format!(
                "nodes[{i}]: the skin is ignored (the mesh is rendered unposed)"
            ));
        }
        let Some(mesh) = nodes[i].mesh() else {
            continue;
        };
        let motion = animation::world_motion(&doc, &hierarchy, &tracks, i)?;
        let (world_from_object, motion) = match motion {
            Some(path) => match path.try_as_camera_path() {
                Some(p) if p.keys().len() < 2 => (p.key_matrices()[0], None),
                Some(p) => (p.key_matrices()[0], Some(path)),
                None => {
                    let t0 = path.key_times().next().unwrap_or(start_time);
                    (path.world_from_object(t0), Some(path))
                }
            },
            None => (world[i], None),
        };
        for p in &primitives[mesh.index()] {
            let m = p.material.map_or(materials::DEFAULT, |k| materials[k]);
            out.push(MeshDesc {
                source: MeshSource::Triangles {
                    name: p.name.clone(),
                    triangles: Arc::clone(&p.triangles),
                },
                world_from_object,
                motion: motion.clone(),
                albedo: m.albedo,
                emission: m.emission,
                double_sided: m.double_sided,
            });
        }
    }
    let camera = camera::camera(&doc, &hierarchy, &tracks, &world, camera_node, start_time)?;
    let (sun, skipped) = camera::lights(&doc, &hierarchy, &world, &tracks);
    warnings.extend(skipped);
    Ok(GltfShot {
        meshes: out,
        camera,
        sun,
        start_time,
        warnings,
    })
}

#[cfg(test)]
mod tests;
#[cfg(test)]
mod tests_anim;
#[cfg(test)]
mod tests_cut;
