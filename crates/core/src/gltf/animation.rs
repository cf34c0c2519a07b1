//! Animation samplers → each animated node's translation, rotation and scale channels
//! (glTF 2.0 §3.11), and the object paths they become.
//!
//! ## The samplers
//! `STEP` holds each key's value until the next key, `LINEAR` lerps translation and
//! scale and slerps rotation between its keys on the shorter arc (an exporter normalises
//! every key to w ≥ 0, so neighbours can sit on opposite hemispheres: q₁ is negated when
//! q₀·q₁ < 0, [`crate::slerp::slerp`]), `CUBICSPLINE` is the Hermite curve through each
//! key's in-tangent, value and out-tangent (Appendix C; rotation per component, then
//! normalised): [`crate::animated::Channel`].
//!
//! ## The paths
//! A node's world transform is the product root → node of each level's local matrix at
//! t ([`crate::animated::AnimatedTransform`]), exact at every t. It becomes a
//! [`TransformPath`] through [`TransformPath::from_chain`]: cut at the times where a
//! `STEP` value changes (jumps of the path), each piece with its `STEP` channels frozen.
//! A piece whose only moving level is the node itself, `LINEAR`, under a parent that is
//! a similarity (rotation, uniform scale, translation) is keyed as Shutter's `trs-slerp`
//! scheme through the union of its tracks' key times: a lerp or a slerp restricted to a
//! sub-interval is the same curve, each key matrix T(t)·R(t)·S(t) has the polar
//! decomposition T, R, diag(S) for positive scales, and P·T·R·S has translation P(T)
//! (affine in T), rotation R_P·R (slerp is invariant under a fixed left rotation) and
//! stretch c·S. Every other piece (`CUBICSPLINE`, an animated ancestor, a parent that
//! scales unevenly or shears) is the chain itself, which the tables sample exactly.
//!
//! ## The camera
//! A camera node `LINEAR` (or static) under a static similarity parent is keyed as the
//! `trs-slerp` keys above. Any other camera (`STEP`, `CUBICSPLINE`, an animated
//! ancestor, a parent that scales unevenly or shears) is its chain: a
//! [`crate::CameraChain`] keyed at the chain's key times and sampled through the chain
//! ([`crate::CameraPath::from_animated`]), with the jumps of its `STEP` samplers, which
//! a frame's shutter refuses ([`camera_motion`]).

use glam::{DMat4, DQuat, DVec3};

use super::accessor::read_vectors;
use super::document::Document;
use super::error::GltfError;
use super::nodes::{unit_quat, Hierarchy, Local};
use crate::animated::{AnimatedTransform, Channel, Level, Track, TrsChannels};
use crate::scheme::cubic::{HermiteKey, HermiteTrack};
use crate::transform_path::TransformPath;

/// One animated property: its channel and the sampler it came from
/// (`animations[a].samplers[s]`, for messages).
#[derive(Clone, Debug, PartialEq)]
pub(super) struct Animated<V> {
    pub(super) channel: Channel<V>,
    pub(super) sampler: String,
}

/// The animated channels of one node.
#[derive(Clone, Debug, Default, PartialEq)]
pub(super) struct NodeTracks {
    pub(super) translation: Option<Animated<DVec3>>,
    pub(super) rotation: Option<Animated<DQuat>>,
    pub(super) scale: Option<Animated<DVec3>>,
}

impl NodeTracks {
    /// Every key time of the node's tracks, sorted, each once.
    pub(super) fn key_times(&self) -> Vec<f64> {
        let mut t: Vec<f64> = [
            self.translation.as_ref().map(|x| x.channel.key_times()),
            self.rotation.as_ref().map(|x| x.channel.key_times()),
            self.scale.as_ref().map(|x| x.channel.key_times()),
        ]
        .into_iter()
        .flatten()
        .flatten()
        .collect();
        t.sort_by(f64::total_cmp);
        t.dedup();
        t
    }

    /// Where the node's `STEP` samplers change value, each time with its sampler.
    fn jumps(&self) -> Vec<(f64, String)> {
        fn of<V: crate::animated::ChannelValue>(a: &Animated<V>) -> Vec<(f64, String)> {
            let t = a.channel.jump_times();
            t.into_iter().map(|t| (t, a.sampler.clone())).collect()
        }
        let mut out = self.translation.as_ref().map_or(Vec::new(), of);
        out.extend(self.rotation.as_ref().map_or(Vec::new(), of));
        out.extend(self.scale.as_ref().map_or(Vec::new(), of));
        out
    }

    /// The node's channels: each animated one from its sampler, the others constant at
    /// the node's own TRS (`base`).
    fn channels(&self, base: (DVec3, DQuat, DVec3)) -> TrsChannels {
        TrsChannels {
            translation: self
                .translation
                .as_ref()
                .map_or(Channel::Constant(base.0), |a| a.channel.clone()),
            rotation: self
                .rotation
                .as_ref()
                .map_or(Channel::Constant(base.1), |a| a.channel.clone()),
            scale: self
                .scale
                .as_ref()
                .map_or(Channel::Constant(base.2), |a| a.channel.clone()),
        }
    }
}

/// Key times of sampler input `accessor`: finite and strictly increasing.
fn times(
    doc: &Document,
    object: &str,
    accessor: &gltf::Accessor<'_>,
) -> Result<Vec<f64>, GltfError> {
    let t: Vec<f64> = read_vectors::<1>(doc, accessor, false)
        .map_err(|e| doc.error(object, format!("input: {}: {}", e.object, e.message)))?
        .into_iter()
        .map(|[x]| f64::from(x))
        .collect();
    if let Some(i) = t.windows(2).position(|w| w[1] <= w[0]) {
        return Err(doc.error(
            object,
            format!(
                "key times must strictly increase: key {} at {} follows {}",
                i + 1,
                t[i + 1],
                t[i]
            ),
        ));
    }
    Ok(t)
}

/// How a sampler's output is laid out: one value a key, or (`CUBICSPLINE`) in-tangent,
/// value and out-tangent a key.
#[derive(Clone, Copy, PartialEq)]
enum Sampler {
    Step,
    Linear,
    Cubic,
}

/// The channel of a sampler with key times `t` and output values `v` (three a key for
/// `CUBICSPLINE`), each value through `value` (a rotation key normalised; tangents as
/// given).
fn channel<V: crate::animated::ChannelValue>(
    doc: &Document,
    object: &str,
    kind: Sampler,
    t: Vec<f64>,
    v: Vec<V>,
    value: impl Fn(usize, V) -> Result<V, GltfError>,
) -> Result<Channel<V>, GltfError> {
    let per_key = if kind == Sampler::Cubic { 3 } else { 1 };
    if v.len() != per_key * t.len() {
        let what = if kind == Sampler::Cubic {
            format!(
                "CUBICSPLINE output has {} values but needs 3 × {} (in-tangent, value, out-tangent a key)",
                v.len(),
                t.len()
            )
        } else {
            format!("output has {} keys but input has {}", v.len(), t.len())
        };
        return Err(doc.error(object, what));
    }
    let bad = |e: crate::PathError| doc.error(object, e.to_string());
    Ok(match kind {
        Sampler::Step | Sampler::Linear => {
            let v = v
                .into_iter()
                .enumerate()
                .map(|(i, x)| value(i, x))
                .collect::<Result<Vec<V>, _>>()?;
            let track = Track::new(t, v).map_err(bad)?;
            if kind == Sampler::Step {
                Channel::Step(track)
            } else {
                Channel::Linear(track)
            }
        }
        Sampler::Cubic => {
            let mut keys = Vec::with_capacity(t.len());
            for (i, &time) in t.iter().enumerate() {
                keys.push(HermiteKey {
                    time,
                    in_tangent: v[3 * i],
                    value: value(i, v[3 * i + 1])?,
                    out_tangent: v[3 * i + 2],
                });
            }
            Channel::Cubic(HermiteTrack::new(keys).map_err(bad)?)
        }
    })
}

/// The tracks of every animated node (by node index), from every animation's channels.
///
/// # Errors
/// A [`GltfError`] naming `animations[a].samplers[s]` for a sampler with non-finite or
/// unordered key times, non-finite values, a zero rotation key, or a value count that is
/// not its input's (3× for `CUBICSPLINE`); `animations[a].channels[c]` for a node
/// channel animated twice or a morph-target (`weights`) channel.
pub(super) fn tracks(doc: &Document) -> Result<Vec<NodeTracks>, GltfError> {
    use gltf::animation::{Interpolation, Property};
    let mut out = vec![NodeTracks::default(); doc.doc.nodes().len()];
    for anim in doc.doc.animations() {
        for ch in anim.channels() {
            let sampler = ch.sampler();
            let object = format!("animations[{}].samplers[{}]", anim.index(), sampler.index());
            let chan = format!("animations[{}].channels[{}]", anim.index(), ch.index());
            let kind = match sampler.interpolation() {
                Interpolation::Step => Sampler::Step,
                Interpolation::Linear => Sampler::Linear,
                Interpolation::CubicSpline => Sampler::Cubic,
            };
            let t = times(doc, &object, &sampler.input())?;
            let output = sampler.output();
            let wrap =
                |e: GltfError| doc.error(&object, format!("output: {}: {}", e.object, e.message));
            let node = ch.target().node().index();
            let tracks = &mut out[node];
            let property = ch.target().property();
            let taken = match property {
                Property::Translation | Property::Scale => {
                    let v: Vec<DVec3> = read_vectors::<3>(doc, &output, false)
                        .map_err(wrap)?
                        .into_iter()
                        .map(|x| DVec3::from_array(x.map(f64::from)))
                        .collect();
                    let c = channel(doc, &object, kind, t, v, |_, x| Ok(x))?;
                    let slot = if property == Property::Translation {
                        &mut tracks.translation
                    } else {
                        &mut tracks.scale
                    };
                    slot.replace(Animated {
                        channel: c,
                        sampler: object.clone(),
                    })
                    .is_some()
                }
                Property::Rotation => {
                    let v: Vec<DQuat> = read_vectors::<4>(doc, &output, true)
                        .map_err(wrap)?
                        .into_iter()
                        .map(|x| DQuat::from_array(x.map(f64::from)))
                        .collect();
                    let unit = |i: usize, q: DQuat| {
                        unit_quat(q).ok_or_else(|| {
                            doc.error(&object, format!("rotation key {i} is the zero quaternion"))
                        })
                    };
                    let c = channel(doc, &object, kind, t, v, unit)?;
                    tracks
                        .rotation
                        .replace(Animated {
                            channel: c,
                            sampler: object.clone(),
                        })
                        .is_some()
                }
                Property::MorphTargetWeights => {
                    return Err(doc.error(
                        chan,
                        "morph-target weights are not read: Shutter moves whole meshes",
                    ));
                }
            };
            if taken {
                return Err(doc.error(
                    chan,
                    format!("animates a property of nodes[{node}] that another channel already animates"),
                ));
            }
        }
    }
    Ok(out)
}

/// The chain root → `node` of the node's levels (each static node its local matrix,
/// each animated node its channels), or `None` when neither the node nor an ancestor is
/// animated.
///
/// # Errors
/// A [`GltfError`] naming an animated node whose transform is a matrix (glTF forbids
/// animating a node with a matrix).
fn chain(
    doc: &Document,
    hierarchy: &Hierarchy,
    tracks: &[NodeTracks],
    node: usize,
) -> Result<Option<AnimatedTransform>, GltfError> {
    let mut path: Vec<usize> = hierarchy.ancestors(node).collect();
    path.reverse();
    path.push(node);
    if path.iter().all(|&j| tracks[j].key_times().is_empty()) {
        return Ok(None);
    }
    let mut levels = Vec::with_capacity(path.len());
    for j in path {
        let level = match (hierarchy.local[j], tracks[j].key_times().is_empty()) {
            (local, true) => Level::Static(local.matrix()),
            (
                Local::Trs {
                    translation,
                    rotation,
                    scale,
                },
                false,
            ) => Level::Animated(tracks[j].channels((translation, rotation, scale))),
            (Local::Matrix(_), false) => {
                return Err(doc.error(
                    format!("nodes[{j}]"),
                    "is animated but has a `matrix`: glTF animates only TRS nodes",
                ));
            }
        };
        levels.push(level);
    }
    Ok(Some(AnimatedTransform::new(levels)))
}

/// The motion of node `node`: `None` when neither it nor an ancestor is animated, else
/// its exact path ([`TransformPath::from_chain`]; module docs).
///
/// # Errors
/// A [`GltfError`] naming an animated node with a `matrix`, or the node when a keyed
/// piece is refused by `trs-slerp` (e.g. a key with a negative scale).
pub(super) fn world_motion(
    doc: &Document,
    hierarchy: &Hierarchy,
    tracks: &[NodeTracks],
    node: usize,
) -> Result<Option<TransformPath>, GltfError> {
    let Some(chain) = chain(doc, hierarchy, tracks, node)? else {
        return Ok(None);
    };
    TransformPath::from_chain(&chain).map(Some).map_err(|e| {
        doc.error(
            format!("nodes[{node}]"),
            format!("its motion is no trs-slerp path: {e}"),
        )
    })
}

/// How a camera node moves: exact `trs-slerp` keys, or its chain (module docs).
#[derive(Clone, Debug, PartialEq)]
pub(super) enum CameraMotion {
    /// The world key matrices at the node's key times, which `trs-slerp` reproduces.
    Keys(Vec<(f64, DMat4)>),
    /// The chain root → node, and where each `STEP` sampler of it jumps.
    Chain(AnimatedTransform, Vec<(f64, String)>),
}

/// The motion of camera node `node`: `None` when neither it nor an ancestor is animated;
/// [`CameraMotion::Keys`] for a node that is `LINEAR` (or static) under a static
/// similarity parent (the `trs-slerp` keys of the module docs, exact); else
/// [`CameraMotion::Chain`], the chain itself with the jumps of its `STEP` samplers.
///
/// # Errors
/// A [`GltfError`] naming an animated node of the chain whose transform is a matrix.
pub(super) fn camera_motion(
    doc: &Document,
    hierarchy: &Hierarchy,
    tracks: &[NodeTracks],
    node: usize,
) -> Result<Option<CameraMotion>, GltfError> {
    let Some(chain) = chain(doc, hierarchy, tracks, node)? else {
        return Ok(None);
    };
    if let Some(keys) = chain.trs_slerp_keys(f64::NEG_INFINITY, f64::INFINITY) {
        return Ok(Some(CameraMotion::Keys(keys)));
    }
    let mut jumps: Vec<(f64, String)> = hierarchy
        .ancestors(node)
        .chain([node])
        .flat_map(|j| tracks[j].jumps())
        .collect();
    jumps.sort_by(|a, b| a.0.total_cmp(&b.0));
    Ok(Some(CameraMotion::Chain(chain, jumps)))
}
