//! The scene as the tracers see it: render-space triangles in BVH leaf order, materials,
//! lights, sky, and one obvhs CWBVH over the triangles.

use std::borrow::Cow;
use std::path::Path;
use std::time::Duration;

use glam::{DVec3, Vec3A};
use obvhs::cwbvh::CwBvh;
use obvhs::BvhBuildParams;
use shutter_core::scene::{self, MeshSource, SceneDesc, Sun, WindowTable};
use shutter_core::{Aabb, PathError, TransformPath};

use crate::error::RenderError;
use crate::geometry::ShotGeometry;
use crate::instance::{Blas, Instance};
use crate::layout::{self, Triangle, STACK_SIZE};
use crate::tlas::Tlas;

/// A mesh material: diffuse albedo and emission, linear RGB.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Material {
    /// Diffuse albedo in [0, 1].
    pub albedo: DVec3,
    /// Emitted radiance.
    pub emission: DVec3,
}

/// The lights and the sky of a scene, in world space.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Lighting {
    /// Optional sun.
    pub sun: Option<Sun>,
    /// One-sided rectangular lights.
    pub area_lights: Vec<scene::AreaLight>,
    /// Radiance of rays that miss.
    pub sky: DVec3,
}

/// The BVH build preset: obvhs `fast_build`.
///
/// Measured with the throughput example on the 203k-triangle dragon (lavapipe, 2 shared
/// cores): builds take 0.11–0.16 s (`fastest`, `very_fast`, `fast`), 0.15–0.21 s
/// (`medium`) and 0.26–0.39 s (`slow`, with spatial splits), while GPU primary-ray
/// throughput was the same for all presets within the machine's run-to-run noise
/// (±30%); `fastest_build` makes one-triangle leaves and twice the nodes. `fast_build` is
/// the cheapest build with full 3-triangle leaves.
pub fn default_build_params() -> BvhBuildParams {
    BvhBuildParams::fast_build()
}

/// A scene ready to trace.
#[derive(Clone, Debug)]
pub struct Scene {
    origin: DVec3,
    pub(crate) bvh: CwBvh,
    pub(crate) triangles: Vec<Triangle>,
    /// Original index of the triangle in each slot.
    pub(crate) original: Vec<u32>,
    pub(crate) materials: Vec<layout::Material>,
    pub(crate) lights: Vec<layout::AreaLight>,
    pub(crate) sun: Option<(glam::Vec3, glam::Vec3)>,
    pub(crate) sky: glam::Vec3,
    /// Object-space trees of the moving meshes (one per mesh file).
    pub(crate) blases: Vec<Blas>,
    /// The moving meshes, one per window of each, in slot order (slots after the static
    /// triangles'; each window has its own).
    pub(crate) instances: Vec<Instance>,
    /// The top level: the static tree (when it has triangles), then a tree over the
    /// instances' motion boxes.
    pub(crate) tlas: Tlas,
    /// True when some triangle, static or moving, is single-sided
    /// ([`layout::SINGLE_SIDED_BIT`]).
    pub(crate) single_sided: bool,
    pub(crate) build_time: Duration,
}

impl Scene {
    /// Load every mesh of `desc` (OBJ through tobj, triangulated), transform each static
    /// mesh to world space, and build the BVH in the camera-world space of `desc.camera`
    /// (origin at the camera's eye at mid-shutter). Each moving mesh becomes an instance
    /// (module `instance`): an object-space BVH shared by every mesh of the same
    /// file, and its object table for a `desc.image` frame ([`CameraDesc::object_table`]).
    /// Input triangle indices ([`Scene::original_index`]) count every mesh's triangles in
    /// file order.
    ///
    /// A mesh that is not `double_sided` gets [`layout::SINGLE_SIDED_BIT`] on its
    /// triangles, which then exist only where the ray runs against e1 × e2: its
    /// object-space front (counter-clockwise winding, glTF 2.0 §3.7.2.1). A moving mesh's
    /// tree is traversed in object space, where that holds as stored, whatever the sign of
    /// det world_from_object (the ray's d·(e1 × e2) keeps its sign under M⁻¹ and the
    /// normal's cofactor transform). A static mesh is stored in world space, where a
    /// negative determinant reverses the winding (M·e1 × M·e2 = det M · M⁻ᵀ(e1 × e2)):
    /// its single-sided triangles are stored as (v0, v2, v1), front kept in front.
    ///
    /// [`CameraDesc::object_table`]: shutter_core::scene::CameraDesc::object_table
    ///
    /// # Errors
    /// `RenderError::Mesh` naming the file (and the line, for a non-finite vertex) when a
    /// file cannot be read or parsed, has no faces, or has NaN/inf vertices, and for a
    /// moving mesh under `lookup = "exact"` (objects are looked up in tables only);
    /// `RenderError::Camera` when an object table is refused.
    ///
    /// The frames of a shot take [`ShotGeometry::scene`] instead: the same scene, with
    /// the meshes read and the trees that do not depend on the frame built once.
    pub fn load(desc: &SceneDesc) -> Result<Scene, RenderError> {
        ShotGeometry::new().scene(desc)
    }

    /// [`Scene::load`] with the windows and object tables of each moving mesh from
    /// `windows(mesh index, path, object-space box)` instead of
    /// [`CameraDesc::object_tables`]: one instance per window, all sharing the mesh's
    /// BLAS, each with its own slots (so a hit's slot names its window) and the motion
    /// bounds of its own table. For tests and measurements of other table policies.
    ///
    /// [`CameraDesc::object_tables`]: shutter_core::scene::CameraDesc::object_tables
    ///
    /// # Errors
    /// As [`Scene::load`]; `RenderError::Mesh` naming the mesh when its windows do not
    /// tile the shutter in time order.
    pub fn load_with_windows(
        desc: &SceneDesc,
        windows: impl FnMut(usize, &TransformPath, &Aabb) -> Result<Vec<WindowTable>, PathError>,
    ) -> Result<Scene, RenderError> {
        ShotGeometry::new().scene_with_windows(desc, windows)
    }

    /// Build a scene from world-space triangles, each with an index into `materials`
    /// (every one double-sided), traced relative to `origin` (normally [`CameraDesc::render_origin`], which is also
    /// [`crate::FrameCamera::origin`]).
    ///
    /// [`CameraDesc::render_origin`]: shutter_core::scene::CameraDesc::render_origin
    ///
    /// # Errors
    /// `RenderError::Scene` for a non-finite vertex or a material index out of range;
    /// `RenderError::BvhTooDeep` for a tree deeper than the shader's traversal stack.
    pub fn from_triangles(
        triangles: &[[DVec3; 3]],
        triangle_material: &[u32],
        materials: &[Material],
        lighting: &Lighting,
        origin: DVec3,
    ) -> Result<Scene, RenderError> {
        Scene::from_triangles_with(
            triangles,
            triangle_material,
            materials,
            lighting,
            origin,
            default_build_params(),
        )
    }

    /// [`Scene::from_triangles`] with an explicit BVH build preset (for benchmarks).
    ///
    /// # Errors
    /// As [`Scene::from_triangles`].
    pub fn from_triangles_with(
        triangles: &[[DVec3; 3]],
        triangle_material: &[u32],
        materials: &[Material],
        lighting: &Lighting,
        origin: DVec3,
        params: BvhBuildParams,
    ) -> Result<Scene, RenderError> {
        Scene::from_sided_triangles(
            triangles,
            triangle_material,
            materials,
            &vec![false; materials.len()],
            lighting,
            origin,
            params,
        )
    }

    /// [`Scene::from_triangles_with`] where material k is single-sided when
    /// `single_sided[k]`: its triangles get [`layout::SINGLE_SIDED_BIT`] and exist only
    /// where the ray runs against e1 × e2 of the triangle as given.
    ///
    /// # Errors
    /// As [`Scene::from_triangles`].
    pub(crate) fn from_sided_triangles(
        triangles: &[[DVec3; 3]],
        triangle_material: &[u32],
        materials: &[Material],
        single_sided: &[bool],
        lighting: &Lighting,
        origin: DVec3,
        params: BvhBuildParams,
    ) -> Result<Scene, RenderError> {
        debug_assert_eq!(materials.len(), single_sided.len());
        let render = render_triangles(triangles, triangle_material, materials.len(), origin)?;
        let (blas, build_time) = Blas::build(
            &render,
            |i| material_word(triangle_material[i], single_sided),
            params,
        )?;
        Ok(Scene::with_static_tree(
            blas, build_time, materials, lighting, origin,
        ))
    }

    /// The scene of a static tree built over [`render_triangles`] for `origin`: materials and
    /// lights packed, lights relative to `origin`, and no instances.
    pub(crate) fn with_static_tree(
        blas: Blas,
        build_time: Duration,
        materials: &[Material],
        lighting: &Lighting,
        origin: DVec3,
    ) -> Scene {
        let Blas {
            bvh,
            triangles: gpu_triangles,
            original,
        } = blas;
        let gpu_materials = materials
            .iter()
            .map(|m| layout::Material {
                albedo: m.albedo.as_vec3().extend(0.0).to_array(),
                emission: m.emission.as_vec3().extend(0.0).to_array(),
            })
            .collect();
        let lights = lighting
            .area_lights
            .iter()
            .map(|l| {
                let n = l.edge_u.cross(l.edge_v);
                layout::AreaLight {
                    corner: (l.corner - origin).as_vec3().to_array(),
                    area: n.length() as f32,
                    edge_u: l.edge_u.as_vec3().extend(0.0).to_array(),
                    edge_v: l.edge_v.as_vec3().extend(0.0).to_array(),
                    normal: n.normalize_or_zero().as_vec3().extend(0.0).to_array(),
                    emission: l.emission.as_vec3().extend(0.0).to_array(),
                }
            })
            .collect();
        let sun = lighting.sun.map(|s| {
            (
                s.direction.normalize_or_zero().as_vec3(),
                s.irradiance.as_vec3(),
            )
        });
        let tlas = Tlas::build(&[], !gpu_triangles.is_empty());
        let single_sided = gpu_triangles
            .iter()
            .any(|t| t.material & layout::SINGLE_SIDED_BIT != 0);
        Scene {
            origin,
            bvh,
            triangles: gpu_triangles,
            original,
            materials: gpu_materials,
            lights,
            sun,
            sky: lighting.sky.as_vec3(),
            blases: Vec::new(),
            instances: Vec::new(),
            tlas,
            single_sided,
            build_time,
        }
    }

    /// Number of triangles (BVH slots; equal to the input count without spatial splits).
    pub fn triangle_count(&self) -> usize {
        self.triangles.len()
    }

    /// Number of moving meshes (instances over object-space BVHs).
    pub fn instance_count(&self) -> usize {
        self.instances.len()
    }

    /// Number of object-space BVHs (one per distinct moving mesh source: an OBJ file, or
    /// a glTF mesh's primitive however many nodes instance it).
    pub fn blas_count(&self) -> usize {
        self.blases.len()
    }

    /// True when some mesh moves during the shutter.
    pub fn has_moving_meshes(&self) -> bool {
        !self.instances.is_empty()
    }

    /// True when some triangle is single-sided (its mesh is not `double_sided`): the
    /// GPU kernel keeps its facing test only then (`SCENE_SINGLE_SIDED`).
    pub fn has_single_sided(&self) -> bool {
        self.single_sided
    }

    /// The instance owning global slot `slot` (≥ the static triangles' count).
    pub(crate) fn instance_of(&self, slot: u32) -> &Instance {
        let k = self.instances.partition_point(|i| i.slot_base <= slot);
        &self.instances[k - 1]
    }

    /// Number of BVH nodes.
    pub fn node_count(&self) -> usize {
        self.bvh.nodes.len()
    }

    /// Wall time of the BVH build.
    pub fn build_time(&self) -> Duration {
        self.build_time
    }

    /// The origin of render space (world coordinates).
    pub fn origin(&self) -> DVec3 {
        self.origin
    }

    /// The original (input) index of the triangle in BVH slot `slot`; passes MISS and
    /// light ids through.
    pub fn original_index(&self, slot: u32) -> u32 {
        if slot == layout::MISS || slot & layout::LIGHT_HIT_BIT != 0 {
            slot
        } else {
            self.original[slot as usize]
        }
    }

    /// A world point in render space (f64 subtraction, then f32).
    pub fn to_render_space(&self, p: DVec3) -> glam::Vec3 {
        (p - self.origin).as_vec3()
    }
}

/// The `Triangle::material` word of a triangle of material `k`: `k`, with
/// [`layout::SINGLE_SIDED_BIT`] when `single_sided[k]`.
pub(crate) fn material_word(k: u32, single_sided: &[bool]) -> u32 {
    if single_sided[k as usize] {
        k | layout::SINGLE_SIDED_BIT
    } else {
        k
    }
}

/// True when `windows` tile [open, close]: at least one, the first opening at `open`,
/// each closing where the next opens, none backwards, the last closing at `close`.
pub(crate) fn tiles_the_shutter(windows: &[WindowTable], (open, close): (f64, f64)) -> bool {
    let (Some(first), Some(last)) = (windows.first(), windows.last()) else {
        return false;
    };
    first.open == open
        && last.close == close
        && windows.iter().all(|w| w.open <= w.close)
        && windows.windows(2).all(|p| p[0].close == p[1].open)
}

/// World-space `triangles` (each with an index into `material_count` materials) in the
/// render space of `origin`: each vertex minus `origin` in f64, rounded to f32. The
/// static tree is [`Blas::build`] over them, a pure function of these f32 triangles (and
/// the materials and build preset), so a tree built once serves every frame whose
/// render-space triangles are the same bits ([`crate::ShotGeometry`]).
///
/// # Errors
/// As [`Scene::from_triangles`], for the triangles and their materials.
pub(crate) fn render_triangles(
    triangles: &[[DVec3; 3]],
    triangle_material: &[u32],
    material_count: usize,
    origin: DVec3,
) -> Result<Vec<obvhs::triangle::Triangle>, RenderError> {
    if triangles.len() != triangle_material.len() {
        return Err(RenderError::Scene(format!(
            "{} triangles but {} material indices",
            triangles.len(),
            triangle_material.len()
        )));
    }
    if triangles.len() >= (u32::MAX / 2) as usize {
        return Err(RenderError::Scene(format!(
            "{} triangles: too many",
            triangles.len()
        )));
    }
    for (i, t) in triangles.iter().enumerate() {
        if t.iter().any(|p| !p.is_finite()) {
            return Err(RenderError::Scene(format!(
                "triangle {i} has a non-finite vertex: {t:?}"
            )));
        }
        if triangle_material[i] as usize >= material_count {
            return Err(RenderError::Scene(format!(
                "triangle {i} uses material {} of {}",
                triangle_material[i], material_count
            )));
        }
    }
    // Render space: subtract the origin in f64, then round to f32.
    Ok(triangles
        .iter()
        .map(|t| obvhs::triangle::Triangle {
            v0: Vec3A::from((t[0] - origin).as_vec3()),
            v1: Vec3A::from((t[1] - origin).as_vec3()),
            v2: Vec3A::from((t[2] - origin).as_vec3()),
        })
        .collect())
}

/// Levels below the root of a CWBVH (0 for a single node or an empty tree): the most
/// node groups the shader's traversal stack holds at once. Iterative, so a degenerate
/// tree cannot overflow the host's stack either.
pub fn bvh_depth(bvh: &CwBvh) -> u32 {
    if bvh.nodes.is_empty() {
        return 0;
    }
    let mut deepest = 0;
    let mut todo = vec![(0u32, 0u32)];
    while let Some((index, depth)) = todo.pop() {
        deepest = deepest.max(depth);
        let node = &bvh.nodes[index as usize];
        for child in 0..8 {
            if !node.is_child_empty(child) && !node.is_leaf(child) {
                todo.push((node.child_node_index(child), depth + 1));
            }
        }
    }
    deepest
}

/// Refuse a tree the shader's traversal stack cannot hold (obvhs's own traversal has the
/// same limit and asserts it in `CwBvh::validate`).
pub(crate) fn check_bvh_depth(bvh: &CwBvh) -> Result<(), RenderError> {
    let depth = bvh_depth(bvh);
    if depth >= STACK_SIZE {
        return Err(RenderError::BvhTooDeep {
            depth,
            max: STACK_SIZE - 1,
        });
    }
    Ok(())
}

/// The object-space triangles of a mesh source: an OBJ file read by
/// [`load_obj_triangles`], or the in-memory triangles borrowed as they are.
///
/// # Errors
/// As [`load_obj_triangles`] for an OBJ source; `RenderError::Mesh` naming the mesh
/// when in-memory triangles are empty.
pub fn mesh_triangles(source: &MeshSource) -> Result<Cow<'_, [[DVec3; 3]]>, RenderError> {
    match source {
        MeshSource::Obj(path) => Ok(Cow::Owned(load_obj_triangles(path)?)),
        MeshSource::Triangles { name, triangles } if triangles.is_empty() => {
            Err(RenderError::Mesh {
                path: name.clone(),
                line: None,
                message: "no triangles".into(),
            })
        }
        MeshSource::Triangles { triangles, .. } => Ok(Cow::Borrowed(triangles)),
    }
}

/// Triangles of an OBJ file in object space (tobj, triangulated).
///
/// # Errors
/// `RenderError::Mesh` naming the file (and the line of a non-finite vertex) when the
/// file cannot be read or parsed or has no faces.
pub fn load_obj_triangles(path: &Path) -> Result<Vec<[DVec3; 3]>, RenderError> {
    let err = |line: Option<usize>, message: String| RenderError::Mesh {
        path: path.to_path_buf(),
        line,
        message,
    };
    let text = std::fs::read_to_string(path).map_err(|e| err(None, format!("cannot read: {e}")))?;
    let options = tobj::LoadOptions {
        triangulate: true,
        single_index: false,
        ignore_points: true,
        ignore_lines: true,
    };
    let (models, _materials) = tobj::load_obj_buf(&mut text.as_bytes(), &options, |_| {
        Err(tobj::LoadError::OpenFileFailed)
    })
    .map_err(|e| err(None, format!("not a valid OBJ file: {e}")))?;
    let mut out = Vec::new();
    let mut vertex_base = 0usize;
    for model in &models {
        let m = &model.mesh;
        let positions: Vec<DVec3> = m
            .positions
            .chunks_exact(3)
            .map(|p| DVec3::new(f64::from(p[0]), f64::from(p[1]), f64::from(p[2])))
            .collect();
        if let Some(bad) = positions.iter().position(|p| !p.is_finite()) {
            let line = vertex_line(&text, vertex_base + bad);
            return Err(err(
                line,
                format!(
                    "vertex {} is not finite: {:?}",
                    vertex_base + bad + 1,
                    positions[bad]
                ),
            ));
        }
        for f in m.indices.chunks_exact(3) {
            out.push([
                positions[f[0] as usize],
                positions[f[1] as usize],
                positions[f[2] as usize],
            ]);
        }
        vertex_base += positions.len();
    }
    if out.is_empty() {
        return Err(err(None, "the file has no faces".into()));
    }
    Ok(out)
}

/// 1-based line of the `index`-th (0-based) `v` statement.
fn vertex_line(text: &str, index: usize) -> Option<usize> {
    text.lines()
        .enumerate()
        .filter(|(_, l)| {
            let l = l.trim_start();
            l.starts_with("v ") || l.starts_with("v\t")
        })
        .nth(index)
        .map(|(i, _)| i + 1)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn write(name: &str, text: &str) -> std::path::PathBuf {
        let dir = std::env::temp_dir().join(format!("shutter-render-scene-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let p = dir.join(name);
        std::fs::write(&p, text).unwrap();
        p
    }

    #[test]
    fn nan_vertex_names_file_and_line() {
        let p = write("nan.obj", "# a\nv 0 0 0\nv 1 0 0\nv nan 1 0\nf 1 2 3\n");
        match load_obj_triangles(&p) {
            Err(RenderError::Mesh {
                path,
                line,
                message,
            }) => {
                assert_eq!(path, p);
                assert_eq!(line, Some(4), "{message}");
            }
            other => panic!("expected a mesh error, got {other:?}"),
        }
    }

    #[test]
    fn no_faces_and_missing_file() {
        let p = write("empty.obj", "v 0 0 0\n");
        let e = load_obj_triangles(&p).unwrap_err().to_string();
        assert!(e.contains("no faces") && e.contains("empty.obj"), "{e}");
        let e = load_obj_triangles(Path::new("/nonexistent/x.obj"))
            .unwrap_err()
            .to_string();
        assert!(e.contains("/nonexistent/x.obj"), "{e}");
    }

    /// The depth walk against a closed form: a row of n boxes along x, one triangle
    /// each, builds a tree of ⌈log₈(n/3)⌉-ish levels; here only its bounds are known, so
    /// check it against a brute-force recursive walk and the shader's limit.
    #[test]
    fn bvh_depth_matches_a_recursive_walk_and_fits_the_stack() {
        fn walk(bvh: &CwBvh, i: u32) -> u32 {
            let n = &bvh.nodes[i as usize];
            (0..8)
                .filter(|&c| !n.is_child_empty(c) && !n.is_leaf(c))
                .map(|c| 1 + walk(bvh, n.child_node_index(c)))
                .max()
                .unwrap_or(0)
        }
        let m = [Material {
            albedo: DVec3::ONE,
            emission: DVec3::ZERO,
        }];
        for n in [1usize, 2, 9, 100, 5000] {
            let tris: Vec<[DVec3; 3]> = (0..n)
                .map(|i| {
                    let x = i as f64 * 1.5;
                    [
                        DVec3::new(x, 0.0, 0.0),
                        DVec3::new(x + 1.0, 0.0, 0.0),
                        DVec3::new(x, 1.0, 0.0),
                    ]
                })
                .collect();
            let s =
                Scene::from_triangles(&tris, &vec![0; n], &m, &Lighting::default(), DVec3::ZERO)
                    .unwrap();
            let depth = bvh_depth(&s.bvh);
            assert_eq!(depth, walk(&s.bvh, 0), "n = {n}");
            // An 8-wide tree over n leaves of ≤ 3 triangles has at least log₈(n/3) levels.
            let at_least = ((n as f64 / 3.0).ln() / 8f64.ln()).ceil().max(0.0) as u32;
            assert!(depth + 1 >= at_least, "n = {n}: depth {depth}");
            assert!(depth < STACK_SIZE);
        }
        assert_eq!(bvh_depth(&CwBvh::default()), 0);
    }

    /// A chain of nodes, each with one inner child in slot 0 (child_meta 24 + slot).
    fn chain(levels: u32) -> CwBvh {
        let mut bvh = CwBvh::default();
        for i in 0..=levels {
            let mut node = obvhs::cwbvh::node::CwBvhNode::default();
            if i < levels {
                node.imask = 1;
                node.child_meta[0] = 24;
                node.child_base_idx = i + 1;
            }
            bvh.nodes.push(node);
        }
        bvh
    }

    #[test]
    fn a_tree_deeper_than_the_stack_is_refused() {
        assert_eq!(bvh_depth(&chain(5)), 5);
        assert!(check_bvh_depth(&chain(STACK_SIZE - 1)).is_ok());
        match check_bvh_depth(&chain(STACK_SIZE)) {
            Err(RenderError::BvhTooDeep { depth, max }) => {
                assert_eq!((depth, max), (STACK_SIZE, STACK_SIZE - 1));
            }
            other => panic!("expected BvhTooDeep, got {other:?}"),
        }
    }

    #[test]
    fn quad_triangulates_and_leaves_index_slots() {
        let p = write(
            "quad.obj",
            "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nf 1 2 3 4\n",
        );
        let tris = load_obj_triangles(&p).unwrap();
        assert_eq!(tris.len(), 2);
        let m = [Material {
            albedo: DVec3::ONE,
            emission: DVec3::ZERO,
        }];
        let s =
            Scene::from_triangles(&tris, &[0, 0], &m, &Lighting::default(), DVec3::ZERO).unwrap();
        assert_eq!(s.triangle_count(), 2);
        let mut o = s.original.clone();
        o.sort();
        assert_eq!(o, vec![0, 1]);
    }

    /// A quad held at x = −5 over [0, ½) and at x = +5 over [½, 1] (two windows of
    /// static tables): two instances over one BLAS, each with its own slots (mapping to
    /// the same inputs) and the box of its own placement only; a ray down −y at x = ±5
    /// meets the quad only in its window, and at exactly ½ sees the later one.
    #[test]
    fn each_window_is_an_instance_with_its_own_slots_and_box() {
        use shutter_core::scene::{FrameTable, WindowTable};
        use shutter_core::{CameraTable, Lookup, Scheme, TransformKey};
        let obj = write(
            "window-quad.obj",
            "v -1 0 -1\nv 1 0 -1\nv 1 0 1\nv -1 0 1\nf 1 2 3 4\n",
        );
        let text = format!(
            "[camera]\nshutter = [0.0, 1.0]\n[[camera.keys]]\ntime = 0.0\neye = [0.0, 5.0, 0.0]\nlook = [0.0, 0.0, 0.0]\nup = [0.0, 0.0, -1.0]\nfov = 40.0\n[[mesh]]\npath = {:?}\n[[mesh.keys]]\ntime = 0.0\n[[mesh.keys]]\ntime = 1.0\ntranslate = [1.0, 0.0, 0.0]\n",
            obj.display().to_string()
        );
        let desc = scene::parse_scene(&text, Path::new("w.toml")).unwrap();
        let held = |x: f64, open: f64, close: f64| {
            let key = TransformKey {
                time: 0.0,
                world_from_object: glam::DMat4::from_translation(DVec3::new(x, 0.0, 0.0)),
            };
            let path = TransformPath::new(Scheme::MatrixLerp, &[key]).unwrap();
            WindowTable {
                open,
                close,
                table: FrameTable::Table {
                    table: CameraTable::uniform(path.as_camera_path(), open, close, 2),
                    lookup: Lookup::Linear,
                    bound_px: None,
                },
            }
        };
        let windows = || vec![held(-5.0, 0.0, 0.5), held(5.0, 0.5, 1.0)];
        let s = Scene::load_with_windows(&desc, |_, _, _| Ok(windows())).unwrap();
        assert_eq!((s.instance_count(), s.blas_count()), (2, 1));
        let (a, b) = (&s.instances[0], &s.instances[1]);
        assert_eq!((a.blas, a.slot_base, b.slot_base), (0, 0, 2));
        assert_eq!((a.window.start, a.window.end), (0.0, 0.5));
        assert_eq!(
            (b.window.start, b.window.end, b.window.scale),
            (0.5, f32::MAX, 2.0)
        );
        let mut inputs = s.original.clone();
        inputs.sort_unstable();
        assert_eq!(inputs, [0, 0, 1, 1]);
        // Render space is centred on the eye (0, 5, 0): the quads span x in [−6, −4] and
        // [4, 6], each box padded by 1e-5·(1 + its largest coordinate) only.
        for (inst, lo, hi) in [(a, -6.0f32, -4.0f32), (b, 4.0, 6.0)] {
            assert!((inst.bounds_min.x - lo).abs() < 1e-3 && (inst.bounds_max.x - hi).abs() < 1e-3);
        }
        let hit = |x: f32, time: f32| {
            let (_, slot) = crate::cpu::closest_hit(
                &s,
                glam::Vec3::new(x, 0.0, 0.0),
                -glam::Vec3::Y,
                f32::INFINITY,
                time,
            );
            (slot != layout::MISS).then(|| s.instance_of(slot).slot_base)
        };
        let before = f32::from_bits(0.5f32.to_bits() - 1);
        assert_eq!((hit(-5.0, before), hit(5.0, before)), (Some(0), None));
        assert_eq!((hit(-5.0, 0.5), hit(5.0, 0.5)), (None, Some(2)));
        assert_eq!((hit(-5.0, 1.0), hit(5.0, 1.0)), (None, Some(2)));
        assert_eq!((hit(-5.0, 0.0), hit(5.0, 0.0)), (Some(0), None));
    }
}
