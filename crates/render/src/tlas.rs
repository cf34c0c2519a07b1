//! The top level over the moving instances: a binary tree over their motion-bounded
//! boxes, so that a ray tests about log₂ N boxes rather than all N (issue 10).
//!
//! Built by median split: the boxes are sorted by centre along the longest axis of
//! their centres' box and halved, down to one instance a leaf (a build of N log N for N
//! instances, done once per scene). Stored depth-first with escape indices
//! ([`TlasNode`]), so the walk needs no stack: the CWBVH traversal below it owns the
//! workgroup stack. The static tree, when it has triangles, is a leaf before the
//! instances' tree ([`TLAS_STATIC`]), entered first and without a box test, so closest
//! hits resolve exact ties as before: the static tree wins, then instances in the walk's
//! (depth-first) order. The walk visits leaves in a fixed order, not front to back; a
//! hit only shortens the boxes tested after it.
//!
//! GPU twin: `trace_scene` in shaders/instances.wgsl walks the same nodes.

use glam::Vec3;

use crate::layout::{TlasNode, TLAS_INNER, TLAS_STATIC};

/// The top level: nodes depth-first (each with its escape index).
#[derive(Clone, Debug, Default)]
pub(crate) struct Tlas {
    /// The nodes, as the shader reads them.
    pub nodes: Vec<TlasNode>,
}

impl Tlas {
    /// The top level over instance boxes `boxes` (min, max; index = instance index),
    /// after a static leaf when `has_static`.
    pub fn build(boxes: &[(Vec3, Vec3)], has_static: bool) -> Tlas {
        let mut nodes = Vec::with_capacity(2 * boxes.len() + 1);
        if has_static {
            nodes.push(TlasNode {
                skip: 1,
                item: TLAS_STATIC,
                ..TlasNode::default()
            });
        }
        let mut items: Vec<u32> = (0..boxes.len() as u32).collect();
        if !items.is_empty() {
            build_subtree(boxes, &mut items, &mut nodes);
        }
        Tlas { nodes }
    }

    /// Walk the top level for a ray: `visit(item, tmax)` is called for each leaf whose box
    /// the ray meets before the current tmax ([`TLAS_STATIC`] or an instance index), in
    /// the shader's order; it returns the new tmax, or `None` to stop. (The tests' view
    /// of [`Tlas::next_leaf`]; the CPU reference loops over that directly.)
    #[cfg(test)]
    pub fn walk(
        &self,
        origin: Vec3,
        direction: Vec3,
        mut tmax: f32,
        mut visit: impl FnMut(u32, f32) -> Option<f32>,
    ) {
        let mut at = 0;
        while let Some(item) = self.next_leaf(&mut at, origin, direction, tmax) {
            match visit(item, tmax) {
                Some(t) => tmax = t,
                None => return,
            }
        }
    }

    /// The next leaf at or after node `*at` whose box the ray meets before `tmax`
    /// ([`TLAS_STATIC`] is met without a test), `*at` moved past it; `None` at the end.
    /// A met inner node goes on to its first child (the next node), anything else to its
    /// `skip`. The shader's twin: `next_leaf` in `instances.wgsl`.
    ///
    /// Inlined always, like [`box_hit_by`]: the CPU reference's callers loop over it
    /// without a closure, so its traversal compiles into the x86-64-v3 row loop
    /// (`cpu.rs` `row_tracer`) rather than into a baseline copy.
    #[inline(always)]
    pub fn next_leaf(
        &self,
        at: &mut usize,
        origin: Vec3,
        direction: Vec3,
        tmax: f32,
    ) -> Option<u32> {
        while let Some(n) = self.nodes.get(*at) {
            let min = Vec3::from_array(n.bounds_min);
            let max = Vec3::from_array(n.bounds_max);
            let met = n.item == TLAS_STATIC || box_hit_by(min, max, origin, direction, tmax);
            if met && n.item == TLAS_INNER {
                *at += 1;
                continue;
            }
            *at = n.skip as usize;
            if met {
                return Some(n.item);
            }
        }
        None
    }
}

/// Append the subtree over `items` (instance indices into `boxes`) depth-first.
fn build_subtree(boxes: &[(Vec3, Vec3)], items: &mut [u32], nodes: &mut Vec<TlasNode>) {
    let at = nodes.len();
    let (min, max) = items.iter().fold(
        (Vec3::splat(f32::INFINITY), Vec3::splat(f32::NEG_INFINITY)),
        |(lo, hi), &k| (lo.min(boxes[k as usize].0), hi.max(boxes[k as usize].1)),
    );
    nodes.push(TlasNode {
        bounds_min: min.to_array(),
        bounds_max: max.to_array(),
        item: TLAS_INNER,
        skip: 0,
    });
    if let [k] = items {
        nodes[at].item = *k;
    } else {
        let centre = |k: u32| boxes[k as usize].0 + boxes[k as usize].1;
        let (lo, hi) = items.iter().fold(
            (Vec3::splat(f32::INFINITY), Vec3::splat(f32::NEG_INFINITY)),
            |(lo, hi), &k| (lo.min(centre(k)), hi.max(centre(k))),
        );
        let axis = (hi - lo).max_position();
        // Ties broken by instance index: the same scene gives the same tree.
        items.sort_by(|&a, &b| centre(a)[axis].total_cmp(&centre(b)[axis]).then(a.cmp(&b)));
        let (left, right) = items.split_at_mut(items.len() / 2);
        build_subtree(boxes, left, nodes);
        build_subtree(boxes, right, nodes);
    }
    nodes[at].skip = nodes.len() as u32;
}

/// True when the ray o + t·d meets the box [min, max] for some t in [0, tmax] (a slab
/// test, Kay and Kajiya 1986; an axis whose product is NaN does not constrain, so the
/// test errs toward a hit). A box that contains another is met whenever the other is:
/// each slab's entry can only be earlier and its exit later.
#[inline(always)]
pub(crate) fn box_hit_by(min: Vec3, max: Vec3, origin: Vec3, direction: Vec3, tmax: f32) -> bool {
    let inv = direction.recip();
    let t0 = (min - origin) * inv;
    let t1 = (max - origin) * inv;
    let near = t0.min(t1);
    let far = t0.max(t1);
    let enter = near.x.max(near.y).max(near.z).max(0.0);
    let exit = far.x.min(far.y).min(far.z).min(tmax);
    enter <= exit
}

#[cfg(test)]
mod tests {
    use super::*;

    /// `n` unit boxes along x at 0, 3, 6, ….
    fn row(n: usize) -> Vec<(Vec3, Vec3)> {
        (0..n)
            .map(|i| {
                let c = Vec3::new(3.0 * i as f32, 0.0, 0.0);
                (c - 0.5, c + 0.5)
            })
            .collect()
    }

    /// Every leaf the walk visits for a ray down −z at `x`, with no hit shortening it.
    fn visited(t: &Tlas, x: f32) -> Vec<u32> {
        let mut seen = Vec::new();
        t.walk(
            Vec3::new(x, 0.0, 5.0),
            -Vec3::Z,
            f32::INFINITY,
            |item, tmax| {
                seen.push(item);
                Some(tmax)
            },
        );
        seen
    }

    #[test]
    fn tree_shape_and_escape_indices() {
        let t = Tlas::build(&row(5), true);
        // A static leaf, then 5 leaves and 4 inner nodes.
        assert_eq!(t.nodes.len(), 10);
        assert_eq!(t.nodes[0].item, TLAS_STATIC);
        assert_eq!(t.nodes[1].skip, 10);
        let mut leaves: Vec<u32> = t
            .nodes
            .iter()
            .filter(|n| n.item < TLAS_STATIC)
            .map(|n| n.item)
            .collect();
        leaves.sort_unstable();
        assert_eq!(leaves, [0, 1, 2, 3, 4]);
        for (i, n) in t.nodes.iter().enumerate() {
            if n.item != TLAS_INNER {
                assert_eq!(n.skip as usize, i + 1, "a leaf's escape is the next node");
            }
        }
        assert!(Tlas::build(&[], false).nodes.is_empty());
    }

    #[test]
    fn walk_meets_exactly_the_boxes_on_the_ray() {
        let boxes = row(100);
        let t = Tlas::build(&boxes, false);
        // Down −z at x = 3k meets box k only; between boxes it meets none.
        for k in [0u32, 1, 37, 99] {
            assert_eq!(visited(&t, 3.0 * k as f32), [k]);
        }
        assert!(visited(&t, 1.5).is_empty());
        assert!(visited(&t, 400.0).is_empty());
        // Along +x from the left it meets all 100, each once; the walk stops on request.
        let mut seen = Vec::new();
        t.walk(
            Vec3::new(-5.0, 0.0, 0.0),
            Vec3::X,
            f32::INFINITY,
            |item, tmax| {
                seen.push(item);
                Some(tmax)
            },
        );
        seen.sort_unstable();
        assert_eq!(seen, (0..100).collect::<Vec<u32>>());
        let mut count = 0;
        t.walk(Vec3::new(-5.0, 0.0, 0.0), Vec3::X, f32::INFINITY, |_, _| {
            count += 1;
            None
        });
        assert_eq!(count, 1);
        // A shortened tmax culls the boxes beyond it. From x = −5 box k is entered at
        // t = 3k + 4.5; the first leaf depth-first is box 0 (the smallest centre), and
        // once it sets tmax = 10 only box 1 (entered at 7.5) is still met.
        let mut near = Vec::new();
        t.walk(
            Vec3::new(-5.0, 0.0, 0.0),
            Vec3::X,
            f32::INFINITY,
            |item, _| {
                near.push(item);
                Some(10.0)
            },
        );
        assert_eq!(near, [0, 1]);
    }

    #[test]
    fn static_leaf_is_visited_first_without_a_box() {
        let t = Tlas::build(&row(3), true);
        assert_eq!(visited(&t, 3.0), [TLAS_STATIC, 1]);
        assert_eq!(visited(&t, 100.0), [TLAS_STATIC]);
    }
}
