//! The node hierarchy: each node's local transform (TRS or matrix, glTF 2.0 §3.5.3) and
//! the nodes of the rendered scene in parent-before-child order, with each node's
//! parent. A node's world transform is parent_world · local (column vectors).

use glam::{DMat4, DQuat, DVec3, DVec4};

use super::document::Document;
use super::error::GltfError;

/// A node's local transform as the file gives it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(super) enum Local {
    /// translation, rotation (unit quaternion), scale: M = T·R·S.
    Trs {
        translation: DVec3,
        rotation: DQuat,
        scale: DVec3,
    },
    /// A column-major affine matrix.
    Matrix(DMat4),
}

/// `q` normalised, or `None` for a zero or non-finite quaternion.
pub(super) fn unit_quat(q: DQuat) -> Option<DQuat> {
    let l = q.length();
    (l.is_finite() && l > 0.0).then(|| q / l)
}

pub(super) use crate::animated::trs_matrix;

impl Local {
    /// The matrix.
    pub(super) fn matrix(&self) -> DMat4 {
        match *self {
            Local::Trs {
                translation,
                rotation,
                scale,
            } => trs_matrix(translation, rotation, scale),
            Local::Matrix(m) => m,
        }
    }
}

/// The nodes of the rendered scene.
pub(super) struct Hierarchy {
    /// Every node's local transform, by node index.
    pub(super) local: Vec<Local>,
    /// Every node's parent, by node index (`None` for a root).
    pub(super) parent: Vec<Option<usize>>,
    /// The nodes of the rendered scene, each after its parent.
    pub(super) order: Vec<usize>,
}

/// The local transform of `node`: its rotation normalised in f64 (glTF stores a unit
/// quaternion in f32), its matrix checked affine and finite.
fn local(doc: &Document, node: &gltf::Node<'_>) -> Result<Local, GltfError> {
    let object = format!("nodes[{}]", node.index());
    match node.transform() {
        gltf::scene::Transform::Matrix { matrix } => {
            let m = DMat4::from_cols_array_2d(&matrix.map(|c| c.map(f64::from)));
            if !m.is_finite() {
                return Err(doc.error(object, "`matrix` is not finite"));
            }
            if m.row(3) != DVec4::new(0.0, 0.0, 0.0, 1.0) {
                return Err(doc.error(
                    object,
                    format!(
                        "`matrix` is not affine: its last row is {:?}, expected [0, 0, 0, 1]",
                        m.row(3).to_array()
                    ),
                ));
            }
            Ok(Local::Matrix(m))
        }
        gltf::scene::Transform::Decomposed {
            translation,
            rotation,
            scale,
        } => {
            let t = DVec3::from_array(translation.map(f64::from));
            let q = DQuat::from_array(rotation.map(f64::from));
            let s = DVec3::from_array(scale.map(f64::from));
            if !(t.is_finite() && q.is_finite() && s.is_finite()) {
                return Err(doc.error(object, "translation, rotation or scale is not finite"));
            }
            let rotation = unit_quat(q)
                .ok_or_else(|| doc.error(&object, "`rotation` is the zero quaternion"))?;
            Ok(Local::Trs {
                translation: t,
                rotation,
                scale: s,
            })
        }
    }
}

impl Hierarchy {
    /// The nodes of the default scene (else `scenes[0]`; else every node that is no
    /// node's child), walked from the roots.
    ///
    /// # Errors
    /// A [`GltfError`] naming the node whose transform is not finite or not affine, or a
    /// node reached twice (a node with two parents, or a cycle: glTF requires a tree).
    pub(super) fn new(doc: &Document) -> Result<Hierarchy, GltfError> {
        let n = doc.doc.nodes().len();
        let mut local_of = Vec::with_capacity(n);
        let mut parent = vec![None; n];
        for node in doc.doc.nodes() {
            local_of.push(local(doc, &node)?);
            for child in node.children() {
                if parent[child.index()].is_some() || child.index() == node.index() {
                    return Err(doc.error(
                        format!("nodes[{}]", child.index()),
                        "has more than one parent: glTF nodes form a tree",
                    ));
                }
                parent[child.index()] = Some(node.index());
            }
        }
        let roots: Vec<usize> = match doc.doc.default_scene().or_else(|| doc.doc.scenes().next()) {
            Some(scene) => scene.nodes().map(|r| r.index()).collect(),
            None => (0..n).filter(|&i| parent[i].is_none()).collect(),
        };
        let nodes: Vec<gltf::Node<'_>> = doc.doc.nodes().collect();
        let mut order = Vec::new();
        let mut seen = vec![false; n];
        let mut stack: Vec<usize> = roots.into_iter().rev().collect();
        while let Some(i) = stack.pop() {
            if seen[i] || order.len() > n {
                return Err(doc.error(
                    format!("nodes[{i}]"),
                    "is reached twice from the scene's roots: glTF nodes form a tree",
                ));
            }
            seen[i] = true;
            order.push(i);
            let children: Vec<usize> = nodes[i].children().map(|c| c.index()).collect();
            stack.extend(children.into_iter().rev());
        }
        Ok(Hierarchy {
            local: local_of,
            parent,
            order,
        })
    }

    /// The static world transform of every node (by index; identity for nodes outside
    /// the scene): parent_world · local.
    pub(super) fn world(&self) -> Vec<DMat4> {
        let mut world = vec![DMat4::IDENTITY; self.local.len()];
        for &i in &self.order {
            let p = self.parent[i].map_or(DMat4::IDENTITY, |p| world[p]);
            world[i] = p * self.local[i].matrix();
        }
        world
    }

    /// The ancestors of `node`, nearest first.
    pub(super) fn ancestors(&self, node: usize) -> impl Iterator<Item = usize> + '_ {
        std::iter::successors(self.parent[node], move |&p| self.parent[p])
    }
}
