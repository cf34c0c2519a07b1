//! The camera and the lights: a perspective camera's node becomes Shutter's camera keys
//! (glTF 2.0 §3.10: the camera looks down its node's −Z with +Y up, as Shutter's camera
//! space does), and `KHR_lights_punctual` directional lights the sun.

use glam::{DMat4, DVec3};

use super::animation::{camera_motion, CameraMotion, NodeTracks};
use super::document::Document;
use super::error::GltfError;
use super::nodes::Hierarchy;
use crate::path::{without_scale, CameraChain, Key, Pose};
use crate::scene::Sun;

/// The camera read from a glTF file.
#[derive(Clone, Debug, PartialEq)]
pub struct GltfCamera {
    /// The node that carries it (`nodes[i]`).
    pub node: usize,
    /// The camera as messages name it: `cameras[i]` and its node, e.g.
    /// `cameras[0] (node "Camera")` (`(nodes[2])` for a node without a name).
    pub object: String,
    /// Its keys: one (a static camera, at the shot's start time), or one per key time of
    /// the node's tracks (trs-slerp reproduces them exactly: `gltf/animation.rs`), or
    /// one per key time of its chain (with [`GltfCamera::chain`]).
    pub keys: Vec<Key>,
    /// The exact motion of a camera that trs-slerp does not reproduce (`STEP`,
    /// `CUBICSPLINE`, an animated parent, a parent that shears); its keys are the chain
    /// at its key times ([`crate::CameraPath::from_animated`]).
    pub chain: Option<CameraChain>,
    /// `aspectRatio` (width / height), when the file gives one.
    pub aspect_ratio: Option<f64>,
}

/// The camera of node `node` (perspective only).
fn camera_of(
    doc: &Document,
    hierarchy: &Hierarchy,
    tracks: &[NodeTracks],
    world: &[DMat4],
    node: &gltf::Node<'_>,
    start: f64,
) -> Result<GltfCamera, GltfError> {
    let cam = node.camera().expect("a camera node");
    let object = format!("cameras[{}]", cam.index());
    let gltf::camera::Projection::Perspective(p) = cam.projection() else {
        return Err(doc.error(
            object,
            "is orthographic: Shutter renders perspective cameras only",
        ));
    };
    let fov_deg = f64::from(p.yfov()).to_degrees();
    if !(fov_deg > 0.0 && fov_deg < 180.0) {
        return Err(doc.error(
            object,
            format!(
                "yfov {} rad is not in (0, π): no perspective camera",
                p.yfov()
            ),
        ));
    }
    let aspect_ratio = p.aspect_ratio().map(f64::from);
    if aspect_ratio.is_some_and(|a| !(a.is_finite() && a > 0.0)) {
        return Err(doc.error(object, "aspectRatio must be positive"));
    }
    let object = match node.name() {
        Some(name) => format!("{object} (node {name:?})"),
        None => format!("{object} (nodes[{}])", node.index()),
    };
    let key = |time: f64, m: DMat4| Key {
        time,
        pose: Pose::Matrix(m),
        fov_deg,
    };
    let (keys, chain) = match camera_motion(doc, hierarchy, tracks, node.index())? {
        None => (vec![key(start, without_scale(world[node.index()]))], None),
        Some(CameraMotion::Keys(poses)) => (
            poses
                .into_iter()
                .map(|(t, m)| key(t, without_scale(m)))
                .collect(),
            None,
        ),
        Some(CameraMotion::Chain(transform, jumps)) => {
            let chain = CameraChain {
                transform,
                name: object.clone(),
                jumps,
            };
            let keys = chain
                .transform
                .key_times()
                .into_iter()
                .map(|t| key(t, chain.world_from_camera(t)))
                .collect();
            (keys, Some(chain))
        }
    };
    Ok(GltfCamera {
        node: node.index(),
        object,
        keys,
        chain,
        aspect_ratio,
    })
}

/// The camera of node `name`, or of the first node in the scene (parents before
/// children, in file order) that has one; `Ok(None)` when no node has a camera and none
/// was named.
///
/// # Errors
/// A [`GltfError`] naming `nodes` when the named node is absent or has no camera, the
/// camera when it is orthographic or its `yfov`/`aspectRatio` is out of range, and the
/// node when its motion cannot be read ([`camera_motion`]).
pub(super) fn camera(
    doc: &Document,
    hierarchy: &Hierarchy,
    tracks: &[NodeTracks],
    world: &[DMat4],
    name: Option<&str>,
    start: f64,
) -> Result<Option<GltfCamera>, GltfError> {
    let nodes: Vec<gltf::Node<'_>> = doc.doc.nodes().collect();
    let pick = match name {
        Some(want) => {
            let named = hierarchy
                .order
                .iter()
                .map(|&i| &nodes[i])
                .find(|n| n.name() == Some(want));
            match named {
                None => {
                    return Err(doc.error(
                        "nodes",
                        format!(
                            "no node of the scene is named `{want}` (the camera node asked for)"
                        ),
                    ))
                }
                Some(n) if n.camera().is_none() => {
                    return Err(doc.error(
                        format!("nodes[{}]", n.index()),
                        format!("`{want}` has no camera"),
                    ))
                }
                Some(n) => n,
            }
        }
        None => match hierarchy
            .order
            .iter()
            .map(|&i| &nodes[i])
            .find(|n| n.camera().is_some())
        {
            Some(n) => n,
            None => return Ok(None),
        },
    };
    camera_of(doc, hierarchy, tracks, world, pick, start).map(Some)
}

/// The light type as glTF names it.
fn kind_name(kind: &gltf::khr_lights_punctual::Kind) -> &'static str {
    match kind {
        gltf::khr_lights_punctual::Kind::Directional => "directional",
        gltf::khr_lights_punctual::Kind::Point => "point",
        gltf::khr_lights_punctual::Kind::Spot { .. } => "spot",
    }
}

/// The sun from the first directional light of the scene (irradiance = colour ×
/// intensity, direction toward the light = the node's world +Z), and a warning for
/// every other light (point, spot, a second directional light) naming it.
pub(super) fn lights(
    doc: &Document,
    hierarchy: &Hierarchy,
    world: &[DMat4],
    tracks: &[NodeTracks],
) -> (Option<Sun>, Vec<String>) {
    let nodes: Vec<gltf::Node<'_>> = doc.doc.nodes().collect();
    let mut sun = None;
    let mut skipped = Vec::new();
    for &i in &hierarchy.order {
        let Some(light) = nodes[i].light() else {
            continue;
        };
        let name = format!("KHR_lights_punctual.lights[{}] (nodes[{i}])", light.index());
        let direction = world[i].z_axis.truncate().try_normalize();
        match (light.kind(), direction) {
            (gltf::khr_lights_punctual::Kind::Directional, Some(direction)) if sun.is_none() => {
                if !tracks[i].key_times().is_empty()
                    || hierarchy
                        .ancestors(i)
                        .any(|a| !tracks[a].key_times().is_empty())
                {
                    skipped.push(format!("{name} is animated: the sun keeps its rest pose"));
                }
                let c = DVec3::from_array(light.color().map(f64::from));
                sun = Some(Sun {
                    direction,
                    irradiance: c * f64::from(light.intensity()),
                });
            }
            (kind, _) => skipped.push(format!(
                "{name} ({}) is skipped: Shutter reads one directional light, as the sun",
                kind_name(&kind)
            )),
        }
    }
    (sun, skipped)
}
