//! The scene as the tracers see it: render-space triangles in BVH leaf order, materials,
//! lights, sky, and one obvhs CWBVH over the triangles.

use std::borrow::Cow;
use std::path::Path;
use std::time::Duration;

use glam::{DMat3, DVec3, Vec3A};
use obvhs::cwbvh::CwBvh;
use obvhs::BvhBuildParams;
use shutter_core::scene::{self, MeshSource, SceneDesc, Sun};
use shutter_core::Aabb;

use crate::error::RenderError;
use crate::instance::{to_f32, Blas, Instance};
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
    /// The moving meshes, in slot order (slots after the static triangles').
    pub(crate) instances: Vec<Instance>,
    /// The top level: the static tree (when it has triangles), then a tree over the
    /// instances' motion boxes.
    pub(crate) tlas: Tlas,
    /// True when some triangle, static or moving, is single-sided
    /// ([`layout::SINGLE_SIDED_BIT`]).
    single_sided: bool,
    build_time: Duration,
}

impl Scene {
    /// Load every mesh of `desc` (OBJ through tobj, triangulated), transform each static
    /// mesh to world space, and build the BVH in the camera-world space of `desc.camera`
    /// (origin at the camera's eye at mid-shutter). Each moving mesh becomes an instance
    /// (module [`crate::instance`]): an object-space BVH shared by every mesh of the same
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
    pub fn load(desc: &SceneDesc) -> Result<Scene, RenderError> {
        let origin = desc.camera.render_origin();
        let mut triangles = Vec::new();
        let mut triangle_material = Vec::new();
        let mut static_input = Vec::new();
        let mut materials = Vec::new();
        let mut single_sided = Vec::new();
        let mut moving = Vec::new();
        let mut input = 0u32;
        for (mi, mesh) in desc.meshes.iter().enumerate() {
            let tris = mesh_triangles(&mesh.source)?;
            materials.push(Material {
                albedo: mesh.albedo,
                emission: mesh.emission,
            });
            single_sided.push(!mesh.double_sided);
            if let Some(motion) = mesh.motion.as_ref().filter(|p| !p.is_static()) {
                let first = input;
                input += tris.len() as u32;
                moving.push((mi, motion, tris, first));
                continue;
            }
            let m = &mesh.world_from_object;
            let reversed = !mesh.double_sided && DMat3::from_mat4(*m).determinant() < 0.0;
            for &[a, b, c] in tris.iter() {
                let (b, c) = if reversed { (c, b) } else { (b, c) };
                let w = [
                    m.transform_point3(a),
                    m.transform_point3(b),
                    m.transform_point3(c),
                ];
                if w.iter().any(|p| !p.is_finite()) {
                    return Err(RenderError::Mesh {
                        path: mesh.source.name().to_path_buf(),
                        line: None,
                        message: "a vertex is not finite after world_from_object".into(),
                    });
                }
                triangles.push(w);
                triangle_material.push(mi as u32);
                static_input.push(input);
                input += 1;
            }
        }
        let lighting = Lighting {
            sun: desc.sun,
            area_lights: desc.area_lights.clone(),
            sky: desc.sky,
        };
        let mut scene = Scene::from_sided_triangles(
            &triangles,
            &triangle_material,
            &materials,
            &single_sided,
            &lighting,
            origin,
            default_build_params(),
        )?;
        if !moving.is_empty() {
            for slot in &mut scene.original {
                *slot = static_input[*slot as usize];
            }
            for (mi, motion, tris, first) in moving {
                scene.add_instance(desc, mi, motion, &tris, first)?;
            }
            let boxes: Vec<_> = scene
                .instances
                .iter()
                .map(|i| (i.bounds_min, i.bounds_max))
                .collect();
            scene.tlas = Tlas::build(&boxes, !scene.triangles.is_empty());
        }
        Ok(scene)
    }

    /// Add moving mesh `mi` of `desc` as an instance: its file's BLAS (built on first use),
    /// its object table and motion bounds; its triangles `tris` (object space) are
    /// inputs `first`, `first + 1`, ….
    fn add_instance(
        &mut self,
        desc: &SceneDesc,
        mi: usize,
        motion: &shutter_core::TransformPath,
        tris: &[[DVec3; 3]],
        first: u32,
    ) -> Result<(), RenderError> {
        let mesh = &desc.meshes[mi];
        // One tree per source and sidedness (the bit is in the tree's triangles).
        let shared = desc.meshes[..mi]
            .iter()
            .filter(|m| m.motion.as_ref().is_some_and(|p| !p.is_static()))
            .position(|m| m.source.same_data(&mesh.source) && m.double_sided == mesh.double_sided);
        let word = if mesh.double_sided {
            0
        } else {
            layout::SINGLE_SIDED_BIT
        };
        self.single_sided |= !mesh.double_sided;
        let blas = match shared {
            Some(k) => self.instances[k].blas,
            None => {
                let (blas, time) = Blas::build(&to_f32(tris), |_| word, default_build_params())?;
                self.build_time += time;
                self.blases.push(blas);
                self.blases.len() - 1
            }
        };
        let object = Aabb::of_points(self.blases[blas].triangles.iter().flat_map(|t| {
            let v0 = glam::Vec3::from_array(t.v0);
            [
                v0,
                v0 + glam::Vec3::from_array(t.e1),
                v0 + glam::Vec3::from_array(t.e2),
            ]
            .map(|v| v.as_dvec3())
        }));
        let (w, h) = (desc.image.width, desc.image.height);
        let table = desc.camera.object_table(motion, &object, w, h)?;
        let slot_base = self.original.len() as u32;
        let instance = Instance::new(blas, slot_base, mi as u32, &table, &object, self.origin)
            .ok_or_else(|| RenderError::Mesh {
                path: mesh.source.name().to_path_buf(),
                line: None,
                message: "a moving mesh cannot use lookup `exact`: object matrices are looked up in tables; use lookup `nearest` or `linear`".into(),
            })?;
        debug_assert_eq!(self.blases[blas].original.len(), tris.len());
        let original = &self.blases[blas].original;
        self.original.extend(original.iter().map(|&i| first + i));
        self.instances.push(instance);
        Ok(())
    }

    /// Build a scene from world-space triangles, each with an index into `materials`
    /// (every one double-sided), traced relative to `origin` (normally
    /// [`CameraDesc::render_origin`], which is also [`crate::FrameCamera::origin`]).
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
            if triangle_material[i] as usize >= materials.len() {
                return Err(RenderError::Scene(format!(
                    "triangle {i} uses material {} of {}",
                    triangle_material[i],
                    materials.len()
                )));
            }
        }
        // Render space: subtract the origin in f64, then round to f32.
        let render: Vec<obvhs::triangle::Triangle> = triangles
            .iter()
            .map(|t| obvhs::triangle::Triangle {
                v0: Vec3A::from((t[0] - origin).as_vec3()),
                v1: Vec3A::from((t[1] - origin).as_vec3()),
                v2: Vec3A::from((t[2] - origin).as_vec3()),
            })
            .collect();
        let word = |i: usize| {
            let k = triangle_material[i];
            if single_sided[k as usize] {
                k | layout::SINGLE_SIDED_BIT
            } else {
                k
            }
        };
        let (blas, build_time) = Blas::build(&render, word, params)?;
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
        Ok(Scene {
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
        })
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
}
