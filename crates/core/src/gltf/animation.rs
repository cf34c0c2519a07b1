//! Animation samplers → each animated node's translation, rotation and scale tracks
//! (glTF 2.0 §3.11), and the object paths they become.
//!
//! ## What is exact
//! A `LINEAR` sampler lerps translation and scale and slerps rotation between its keys
//! (glTF 2.0 §3.11, Appendix C), taking the shorter arc between neighbouring keys (an
//! exporter normalises every key to w ≥ 0, so neighbours can sit on opposite
//! hemispheres: q₁ is negated when q₀·q₁ < 0, [`crate::slerp::slerp`]). A lerp or a
//! slerp restricted to a sub-interval is the same curve, so a node whose tracks are all
//! `LINEAR` moves exactly as Shutter's `trs-slerp` scheme through the union of its
//! tracks' key times (each key matrix T(t)·R(t)·S(t), whose polar decomposition is
//! T, R, diag(S) for positive scales). A static parent that is a similarity
//! (rotation, uniform scale, translation) keeps this exact: P·T·R·S has translation
//! P(T) (affine in T), rotation R_P·R (slerp is invariant under a fixed left rotation)
//! and stretch c·S. So such a node becomes a [`TransformPath`] of scheme `trs-slerp`
//! whose key matrices are P·T(tₖ)·R(tₖ)·S(tₖ), and its object table and proved motion
//! bounds are the ones of every `trs-slerp` path.
//!
//! ## What is refused (for now)
//! `STEP` and `CUBICSPLINE` samplers, an animated node under an animated ancestor, and an
//! animated node under a parent that is not a similarity: the existing `TransformPath`
//! cannot represent these exactly, and a sampled approximation would have no proved
//! bound. They are refused with an error naming the sampler or node; the gap is stated
//! in the README.

use glam::{DMat4, DQuat, DVec3};

use super::accessor::read_vectors;
use super::document::Document;
use super::error::GltfError;
use super::nodes::{trs_matrix, unit_quat, Hierarchy, Local};
use crate::slerp::slerp;

/// One track: key times (strictly increasing, finite) and a value per key.
#[derive(Clone, Debug, PartialEq)]
pub(super) struct Track<V> {
    pub(super) times: Vec<f64>,
    pub(super) values: Vec<V>,
}

impl<V: Copy> Track<V> {
    /// The value at `t`: the first key's before it, the last key's after it, else
    /// `mix(a, b, s)` on the segment around `t` with s its local parameter (exact at the
    /// keys).
    pub(super) fn sample(&self, t: f64, mix: impl Fn(V, V, f64) -> V) -> V {
        let n = self.times.len();
        if t <= self.times[0] {
            return self.values[0];
        }
        if t >= self.times[n - 1] {
            return self.values[n - 1];
        }
        let i = self.times.partition_point(|&k| k <= t) - 1;
        if self.times[i] == t {
            return self.values[i];
        }
        let s = (t - self.times[i]) / (self.times[i + 1] - self.times[i]);
        mix(self.values[i], self.values[i + 1], s)
    }
}

/// lerp a·(1 − s) + b·s.
pub(super) fn lerp(a: DVec3, b: DVec3, s: f64) -> DVec3 {
    a * (1.0 - s) + b * s
}

/// The animated channels of one node.
#[derive(Clone, Debug, Default, PartialEq)]
pub(super) struct NodeTracks {
    pub(super) translation: Option<Track<DVec3>>,
    pub(super) rotation: Option<Track<DQuat>>,
    pub(super) scale: Option<Track<DVec3>>,
}

impl NodeTracks {
    /// Every key time of the node's tracks, sorted, each once.
    pub(super) fn key_times(&self) -> Vec<f64> {
        let mut t: Vec<f64> = [
            self.translation.as_ref().map(|x| &x.times),
            self.rotation.as_ref().map(|x| &x.times),
            self.scale.as_ref().map(|x| &x.times),
        ]
        .into_iter()
        .flatten()
        .flatten()
        .copied()
        .collect();
        t.sort_by(f64::total_cmp);
        t.dedup();
        t
    }

    /// The local matrix at `t`: each animated channel from its track, the others from
    /// the node's own TRS (`base`).
    pub(super) fn local_at(&self, base: (DVec3, DQuat, DVec3), t: f64) -> DMat4 {
        let translation = self
            .translation
            .as_ref()
            .map_or(base.0, |x| x.sample(t, lerp));
        let rotation = self
            .rotation
            .as_ref()
            .map_or(base.1, |x| x.sample(t, slerp));
        let scale = self.scale.as_ref().map_or(base.2, |x| x.sample(t, lerp));
        trs_matrix(translation, rotation, scale)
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

/// The tracks of every animated node (by node index), from every animation's channels.
///
/// # Errors
/// A [`GltfError`] naming `animations[a].samplers[s]` for a sampler that is not
/// `LINEAR`, has non-finite or unordered key times, non-finite values, or a key count
/// that is not its input's; `animations[a].channels[c]` for a node channel animated
/// twice or a morph-target (`weights`) channel.
pub(super) fn tracks(doc: &Document) -> Result<Vec<NodeTracks>, GltfError> {
    let mut out = vec![NodeTracks::default(); doc.doc.nodes().len()];
    for anim in doc.doc.animations() {
        for channel in anim.channels() {
            let sampler = channel.sampler();
            let object = format!("animations[{}].samplers[{}]", anim.index(), sampler.index());
            let chan = format!("animations[{}].channels[{}]", anim.index(), channel.index());
            let interp = sampler.interpolation();
            if interp != gltf::animation::Interpolation::Linear {
                return Err(doc.error(
                    object,
                    format!("interpolation {interp:?} is not read yet: only LINEAR samplers become exact Shutter paths (see the README)"),
                ));
            }
            let t = times(doc, &object, &sampler.input())?;
            let output = sampler.output();
            let bad_count = |n: usize| {
                doc.error(
                    &object,
                    format!("output has {n} keys but input has {}", t.len()),
                )
            };
            let wrap =
                |e: GltfError| doc.error(&object, format!("output: {}: {}", e.object, e.message));
            let node = channel.target().node().index();
            let tracks = &mut out[node];
            use gltf::animation::Property;
            let taken = match channel.target().property() {
                Property::Translation | Property::Scale => {
                    let v: Vec<DVec3> = read_vectors::<3>(doc, &output, false)
                        .map_err(wrap)?
                        .into_iter()
                        .map(|x| DVec3::from_array(x.map(f64::from)))
                        .collect();
                    if v.len() != t.len() {
                        return Err(bad_count(v.len()));
                    }
                    let track = Track {
                        times: t,
                        values: v,
                    };
                    let slot = if channel.target().property() == Property::Translation {
                        &mut tracks.translation
                    } else {
                        &mut tracks.scale
                    };
                    slot.replace(track).is_some()
                }
                Property::Rotation => {
                    let mut v = Vec::with_capacity(t.len());
                    for (i, x) in read_vectors::<4>(doc, &output, true)
                        .map_err(wrap)?
                        .into_iter()
                        .enumerate()
                    {
                        let q =
                            unit_quat(DQuat::from_array(x.map(f64::from))).ok_or_else(|| {
                                doc.error(
                                    &object,
                                    format!("rotation key {i} is the zero quaternion"),
                                )
                            })?;
                        v.push(q);
                    }
                    if v.len() != t.len() {
                        return Err(bad_count(v.len()));
                    }
                    tracks
                        .rotation
                        .replace(Track {
                            times: t,
                            values: v,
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

/// Whether the 3×3 part of `m` is a similarity: orthogonal columns of one length, within
/// a relative 1e-6 (f32 data rounded to f64).
fn is_similarity(m: &DMat4) -> bool {
    let c = [
        m.x_axis.truncate(),
        m.y_axis.truncate(),
        m.z_axis.truncate(),
    ];
    let l = c.map(|v| v.length());
    let tol = 1e-6 * l[0];
    (l[1] - l[0]).abs() <= tol
        && (l[2] - l[0]).abs() <= tol
        && c[0].dot(c[1]).abs() <= tol * l[0]
        && c[1].dot(c[2]).abs() <= tol * l[0]
        && c[0].dot(c[2]).abs() <= tol * l[0]
}

/// The world key matrices of animated node `node` at its tracks' key times, or `None`
/// for a node without tracks.
///
/// # Errors
/// A [`GltfError`] naming the node when an ancestor is animated, its parent's world
/// transform is not a similarity, or its own transform is a matrix (glTF forbids
/// animating a node with a matrix).
pub(super) fn world_keys(
    doc: &Document,
    hierarchy: &Hierarchy,
    tracks: &[NodeTracks],
    world: &[DMat4],
    node: usize,
) -> Result<Option<Vec<(f64, DMat4)>>, GltfError> {
    let mine = &tracks[node];
    let times = mine.key_times();
    if let Some(a) = hierarchy
        .ancestors(node)
        .find(|&a| !tracks[a].key_times().is_empty())
    {
        return Err(doc.error(
            format!("nodes[{node}]"),
            format!("has an animated ancestor, nodes[{a}]: composed hierarchies are not read yet; animate the node itself (e.g. Blender's export with `Always Sample Animations` and no parented animation)"),
        ));
    }
    if times.is_empty() {
        return Ok(None);
    }
    let base = match hierarchy.local[node] {
        Local::Trs {
            translation,
            rotation,
            scale,
        } => (translation, rotation, scale),
        Local::Matrix(_) => {
            return Err(doc.error(
                format!("nodes[{node}]"),
                "is animated but has a `matrix`: glTF animates only TRS nodes",
            ));
        }
    };
    let parent = hierarchy.parent[node].map_or(DMat4::IDENTITY, |p| world[p]);
    if !is_similarity(&parent) {
        return Err(doc.error(
            format!("nodes[{node}]"),
            "is animated under a parent whose world transform scales unevenly or shears: not read yet (the product is no trs-slerp path)",
        ));
    }
    Ok(Some(
        times
            .iter()
            .map(|&t| (t, parent * mine.local_at(base, t)))
            .collect(),
    ))
}
