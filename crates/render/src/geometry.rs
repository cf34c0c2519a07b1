//! The geometry of a shot, kept across its frames ([`ShotGeometry`]): what a frame's
//! [`Scene`] needs that does not depend on the frame.
//!
//! A frame of a shot ([`SceneDesc::at_frame`]) changes the camera's shutter and the seed,
//! never the meshes. So the meshes' triangles are read from their files once; each moving
//! mesh's object-space tree ([`Blas`]), a function of its triangles alone, is built once;
//! and the static tree, a pure function of the static triangles in render space (each
//! vertex minus the render origin in f64, rounded to f32: [`render_triangles`]), is
//! built again only when those f32 triangles change. Each frame computes them for its
//! own origin and compares them, bit for bit, with the kept tree's: a locked-off or
//! panning camera (the eye still, its origin equal or a few f64 ulps away through the
//! path's interpolation) keeps one tree over the shot, a travelling eye moves every
//! vertex and builds one a frame. Everything
//! that depends on the frame (the origin, the lights relative to it, the object tables
//! and the instances' boxes, the top level) is made for each frame as [`Scene::load`]
//! makes it, so a frame is the same scene, bit for bit, whether it is made alone or after
//! others.
//!
//! [`SceneDesc::at_frame`]: shutter_core::scene::SceneDesc::at_frame

use std::time::Duration;

use glam::{DMat3, DVec3};
use shutter_core::scene::{MeshDesc, SceneDesc, WindowTable};
use shutter_core::{Aabb, PathError, TransformPath};

use crate::error::RenderError;
use crate::instance::{to_f32, Blas, Instance, Window};
use crate::layout;
use crate::scene::{
    default_build_params, material_word, mesh_triangles, render_triangles, tiles_the_shutter,
    Lighting, Material, Scene,
};
use crate::tlas::Tlas;

/// The meshes of a shot as read, with the trees that its frames share: call
/// [`ShotGeometry::scene`] for each frame instead of [`Scene::load`].
///
/// It keeps what it read for one list of meshes; a scene with other meshes (compared as
/// [`MeshDesc`] values: the same OBJ path, or the same in-memory triangles) starts it
/// afresh.
#[derive(Debug, Default)]
pub struct ShotGeometry {
    /// The meshes the rest was read for.
    meshes: Vec<MeshDesc>,
    /// The triangles as read (`None` until the first scene).
    read: Option<ReadMeshes>,
    /// The object-space tree of each moving mesh that owns one, by mesh index.
    blases: Vec<Option<Blas>>,
    /// The static tree of the last frame, with the render-space triangles it was built
    /// over.
    static_tree: Option<(Vec<obvhs::triangle::Triangle>, Blas)>,
    /// How many static trees have been built (for the tests of the reuse).
    static_builds: usize,
}

/// A mesh's triangles, f64.
type Triangles = Vec<[DVec3; 3]>;

/// The meshes' triangles as read from their sources: the static ones in world space.
#[derive(Debug)]
struct ReadMeshes {
    /// Every static mesh's triangles, world space, in mesh order.
    world: Vec<[DVec3; 3]>,
    /// The mesh (and material) index of each static triangle.
    material: Vec<u32>,
    /// The input index of each static triangle (inputs count every mesh's triangles in
    /// file order).
    input: Vec<u32>,
    /// Each moving mesh: its index, its first input index, and its object-space triangles
    /// until its tree is built (a mesh sharing another's source never builds one).
    moving: Vec<(usize, u32, Option<Triangles>)>,
    /// One material a mesh.
    materials: Vec<Material>,
    /// Whether each mesh is single-sided (not `double_sided`).
    single_sided: Vec<bool>,
}

impl ShotGeometry {
    /// An empty store: the first [`ShotGeometry::scene`] reads everything.
    pub fn new() -> ShotGeometry {
        ShotGeometry::default()
    }

    /// The scene of `desc`, bit for bit [`Scene::load`]`(desc)`, reusing what an earlier
    /// call read and built for the same meshes (module docs): the triangles as read, the
    /// moving meshes' object-space trees, and the static tree when the static triangles
    /// in the render space of `desc`'s origin ([`CameraDesc::render_origin`]) are the
    /// same f32 bits as the last call's.
    /// [`Scene::build_time`] counts the trees built by this call only.
    ///
    /// [`CameraDesc::render_origin`]: shutter_core::scene::CameraDesc::render_origin
    ///
    /// # Errors
    /// As [`Scene::load`].
    pub fn scene(&mut self, desc: &SceneDesc) -> Result<Scene, RenderError> {
        let (w, h) = (desc.image.width, desc.image.height);
        self.scene_with_windows(desc, |_, motion, object| {
            desc.camera.object_tables(motion, object, w, h)
        })
    }

    /// [`ShotGeometry::scene`] with each moving mesh's windows and object tables from
    /// `windows(mesh index, path, object-space box)` ([`Scene::load_with_windows`]).
    ///
    /// # Errors
    /// As [`Scene::load_with_windows`].
    pub fn scene_with_windows(
        &mut self,
        desc: &SceneDesc,
        mut windows: impl FnMut(usize, &TransformPath, &Aabb) -> Result<Vec<WindowTable>, PathError>,
    ) -> Result<Scene, RenderError> {
        if self.meshes != desc.meshes {
            *self = ShotGeometry {
                meshes: desc.meshes.clone(),
                blases: vec![None; desc.meshes.len()],
                ..ShotGeometry::default()
            };
        }
        let read = match &mut self.read {
            Some(read) => read,
            empty => empty.insert(read_meshes(&desc.meshes)?),
        };
        let origin = desc.camera.render_origin();
        let render = render_triangles(&read.world, &read.material, read.materials.len(), origin)?;
        let (tree, build_time) = match &self.static_tree {
            Some((kept, tree)) if same_bits(kept, &render) => (tree.clone(), Duration::ZERO),
            _ => {
                let (material, sided) = (&read.material, &read.single_sided);
                let (tree, time) = Blas::build(
                    &render,
                    |i| material_word(material[i], sided),
                    default_build_params(),
                )?;
                self.static_builds += 1;
                self.static_tree = Some((render, tree.clone()));
                (tree, time)
            }
        };
        let lighting = Lighting {
            sun: desc.sun,
            area_lights: desc.area_lights.clone(),
            sky: desc.sky,
        };
        let mut scene =
            Scene::with_static_tree(tree, build_time, &read.materials, &lighting, origin);
        if read.moving.is_empty() {
            return Ok(scene);
        }
        for slot in &mut scene.original {
            *slot = read.input[*slot as usize];
        }
        for (mi, first, tris) in &mut read.moving {
            let motion = desc.meshes[*mi]
                .motion
                .as_ref()
                .expect("a moving mesh has a path");
            let blas = shared_blas(&mut scene, desc, *mi, tris, &mut self.blases)?;
            let object = object_box(&scene.blases[blas]);
            let tables = windows(*mi, motion, &object)?;
            add_instances(&mut scene, desc, *mi, &tables, blas, *first)?;
        }
        let boxes: Vec<_> = scene
            .instances
            .iter()
            .map(|i| (i.bounds_min, i.bounds_max))
            .collect();
        scene.tlas = Tlas::build(&boxes, !scene.triangles.is_empty());
        Ok(scene)
    }

    /// How many static trees this store has built since it last started afresh.
    pub fn static_tree_builds(&self) -> usize {
        self.static_builds
    }
}

/// Read every mesh of `meshes`: each static mesh's triangles to world space (refusing a
/// vertex that is not finite there), each moving mesh's kept in object space.
fn read_meshes(meshes: &[MeshDesc]) -> Result<ReadMeshes, RenderError> {
    let mut read = ReadMeshes {
        world: Vec::new(),
        material: Vec::new(),
        input: Vec::new(),
        moving: Vec::new(),
        materials: Vec::new(),
        single_sided: Vec::new(),
    };
    let mut input = 0u32;
    for (mi, mesh) in meshes.iter().enumerate() {
        let tris = mesh_triangles(&mesh.source)?;
        read.materials.push(Material {
            albedo: mesh.albedo,
            emission: mesh.emission,
        });
        read.single_sided.push(!mesh.double_sided);
        if is_moving(mesh) {
            read.moving.push((mi, input, Some(tris.to_vec())));
            input += tris.len() as u32;
            continue;
        }
        // A mirror reverses the winding in world space: a single-sided triangle is
        // stored as (v0, v2, v1) there so that its front stays in front (Scene::load).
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
            read.world.push(w);
            read.material.push(mi as u32);
            read.input.push(input);
            input += 1;
        }
    }
    Ok(read)
}

/// Whether two lists of f32 triangles are the same bits (so `-0.0` and `0.0` differ, as
/// they may in a tree's bounds).
fn same_bits(a: &[obvhs::triangle::Triangle], b: &[obvhs::triangle::Triangle]) -> bool {
    let bits =
        |t: &obvhs::triangle::Triangle| [t.v0, t.v1, t.v2].map(|v| v.to_array().map(f32::to_bits));
    a.len() == b.len() && a.iter().zip(b).all(|(x, y)| bits(x) == bits(y))
}

/// Whether a mesh moves during the shutter (keys that are not all the same).
fn is_moving(mesh: &MeshDesc) -> bool {
    mesh.motion.as_ref().is_some_and(|p| !p.is_static())
}

/// The index in `scene.blases` of moving mesh `mi`'s tree: an earlier moving mesh's of
/// the same source, else its own, built from `tris` on first use and kept in `store`.
fn shared_blas(
    scene: &mut Scene,
    desc: &SceneDesc,
    mi: usize,
    tris: &mut Option<Triangles>,
    store: &mut [Option<Blas>],
) -> Result<usize, RenderError> {
    let mesh = &desc.meshes[mi];
    // One tree per source and sidedness (the bit is in the tree's triangles).
    let shared = desc.meshes[..mi]
        .iter()
        .position(|m| {
            is_moving(m) && m.source.same_data(&mesh.source) && m.double_sided == mesh.double_sided
        })
        // An instance's material is its mesh's index.
        .and_then(|k| scene.instances.iter().find(|i| i.material == k as u32));
    scene.single_sided |= !mesh.double_sided;
    if let Some(instance) = shared {
        return Ok(instance.blas);
    }
    let word = if mesh.double_sided {
        0
    } else {
        layout::SINGLE_SIDED_BIT
    };
    let blas = match (&store[mi], tris.take()) {
        (Some(blas), _) => blas.clone(),
        (None, Some(tris)) => {
            let (blas, time) = Blas::build(&to_f32(&tris), |_| word, default_build_params())?;
            scene.build_time += time;
            store[mi] = Some(blas.clone());
            blas
        }
        (None, None) => unreachable!("a moving mesh's triangles are kept until its tree"),
    };
    scene.blases.push(blas);
    Ok(scene.blases.len() - 1)
}

/// The object-space box of a tree's triangles.
fn object_box(blas: &Blas) -> Aabb {
    Aabb::of_points(blas.triangles.iter().flat_map(|t| {
        let v0 = glam::Vec3::from_array(t.v0);
        [
            v0,
            v0 + glam::Vec3::from_array(t.e1),
            v0 + glam::Vec3::from_array(t.e2),
        ]
        .map(|v| v.as_dvec3())
    }))
}

/// Add moving mesh `mi` of `desc` as one instance of `scene.blases[blas]` per window of
/// its path (`tables`, which must tile the shutter in time order): each with its window,
/// its object table and the motion bounds of that table, and its own slots; its
/// triangles are inputs `first`, `first + 1`, … in every window's slots.
fn add_instances(
    scene: &mut Scene,
    desc: &SceneDesc,
    mi: usize,
    tables: &[WindowTable],
    blas: usize,
    first: u32,
) -> Result<(), RenderError> {
    let mesh = &desc.meshes[mi];
    let object = object_box(&scene.blases[blas]);
    let shutter = (desc.camera.shutter.open, desc.camera.shutter.close);
    let error = |message: String| RenderError::Mesh {
        path: mesh.source.name().to_path_buf(),
        line: None,
        message,
    };
    if !tiles_the_shutter(tables, shutter) {
        let spans: Vec<_> = tables.iter().map(|w| [w.open, w.close]).collect();
        return Err(error(format!(
            "its windows {spans:?} do not tile the shutter [{}, {}] in time order",
            shutter.0, shutter.1
        )));
    }
    let tri_count = scene.blases[blas].original.len();
    // Every window has its own slots: all of them must stay below LIGHT_HIT_BIT.
    let slots = scene.original.len() as u64 + (tables.len() * tri_count) as u64;
    if slots >= u64::from(layout::LIGHT_HIT_BIT) {
        return Err(error(format!(
            "{} windows of {tri_count} triangles: too many slots",
            tables.len()
        )));
    }
    for (k, w) in tables.iter().enumerate() {
        let window = Window::new(k, tables.len(), (w.open, w.close), shutter);
        let slot_base = scene.original.len() as u32;
        let instance = Instance::new(blas, slot_base, mi as u32, (&w.table, window), &object, scene.origin())
            .ok_or_else(|| error("a moving mesh cannot use lookup `exact`: object matrices are looked up in tables; use lookup `nearest` or `linear`".into()))?;
        let original = &scene.blases[blas].original;
        scene.original.extend(original.iter().map(|&i| first + i));
        scene.instances.push(instance);
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use std::path::PathBuf;

    use shutter_core::scene::parse_scene;

    use super::*;

    /// A scene in a fresh folder: a static floor quad and a triangle, a moving triangle
    /// (the same file twice: one tree), a camera whose keys are `keys`, 24 fps.
    fn shot(name: &str, keys: &str) -> SceneDesc {
        let dir = std::env::temp_dir().join(format!(
            "shutter-render-geometry-{}-{name}",
            std::process::id()
        ));
        std::fs::create_dir_all(&dir).unwrap();
        std::fs::write(
            dir.join("tri.obj"),
            "v -1 -1 0\nv 1 -1 0\nv 0 1 0\nf 1 2 3\n",
        )
        .unwrap();
        std::fs::write(
            dir.join("quad.obj"),
            "v -4 -1 -4\nv 4 -1 -4\nv 4 -1 4\nv -4 -1 4\nf 1 2 3 4\n",
        )
        .unwrap();
        let moving = "[[mesh]]\npath = \"tri.obj\"\nalbedo = [0.2, 0.9, 0.2]\n[[mesh.keys]]\ntime = 0.0\ntranslate = [-1.0, 0.0, 0.0]\n[[mesh.keys]]\ntime = 1.0\ntranslate = [1.0, 0.5, 0.0]\n";
        let text = format!(
            "[image]\nwidth = 32\nheight = 24\n[camera]\nfps = 24\n{keys}\
             [[mesh]]\npath = \"quad.obj\"\nalbedo = [0.8, 0.8, 0.8]\n\
             {moving}[[mesh]]\npath = \"tri.obj\"\nalbedo = [0.9, 0.1, 0.1]\ntranslate = [0.0, 0.0, -2.0]\n{moving}\
             [[area_light]]\ncorner = [-1.0, 3.0, -1.0]\nedge_u = [2.0, 0.0, 0.0]\nedge_v = [0.0, 0.0, 2.0]\nemission = [4.0, 4.0, 4.0]\n"
        );
        let file: PathBuf = dir.join("scene.toml");
        parse_scene(&text, &file).unwrap()
    }

    fn key(t: f64, eye: [f64; 3], look: [f64; 3]) -> String {
        format!("[[camera.keys]]\ntime = {t}\neye = {eye:?}\nlook = {look:?}\nup = [0.0, 1.0, 0.0]\nfov = 40.0\n")
    }

    /// Every field of a scene but the build's wall time, as text (Debug writes each f32
    /// and f64 so that distinct values read differently).
    fn fields(mut s: Scene) -> String {
        s.build_time = Duration::ZERO;
        format!("{s:?}")
    }

    /// Frames 1, 2, 3, then 2 again, each from the one store and from a fresh
    /// `Scene::load`: the same scene every time; the static trees built are `builds`.
    fn frames_match(desc: &SceneDesc, builds: usize) {
        let mut store = ShotGeometry::new();
        for f in [1, 2, 3, 2] {
            let at = desc.at_frame(f).unwrap();
            let kept = store.scene(&at).unwrap();
            let fresh = Scene::load(&at).unwrap();
            assert_eq!(kept.blas_count(), 1, "frame {f}");
            assert_eq!(kept.instance_count(), 2, "frame {f}");
            assert_eq!(fields(kept), fields(fresh), "frame {f}");
        }
        assert_eq!(store.static_tree_builds(), builds);
    }

    #[test]
    fn a_still_eye_builds_the_static_tree_once_and_each_frame_is_a_fresh_load() {
        // A pan: the eye holds, the view turns, so every frame's origin is the eye (to
        // the f64 rounding of the path's interpolation, far below the f32 triangles').
        let pan = format!(
            "{}{}",
            key(0.0, [0.5, 1.0, 6.0], [-1.0, 0.0, 0.0]),
            key(1.0, [0.5, 1.0, 6.0], [1.0, 0.0, 0.0])
        );
        frames_match(&shot("pan", &pan), 1);
    }

    #[test]
    fn a_travelling_eye_builds_the_static_tree_per_origin() {
        // Frames 1, 2, 3 have three origins; frame 2 again is the third origin change.
        let truck = format!(
            "{}{}",
            key(0.0, [-1.0, 1.0, 6.0], [0.0, 0.0, 0.0]),
            key(1.0, [1.0, 1.0, 6.0], [0.0, 0.0, 0.0])
        );
        frames_match(&shot("truck", &truck), 4);
    }

    /// The key is the render-space triangles, not the origin: an eye 1e-12 away (another
    /// origin, the same f32 vertices) keeps the tree, one 1e-3 away builds another; each
    /// scene equals its fresh load.
    #[test]
    fn an_origin_that_leaves_the_f32_triangles_alone_keeps_the_tree() {
        let mut store = ShotGeometry::new();
        for (x, builds) in [(0.5, 1), (0.5 + 1e-12, 1), (0.5 + 1e-3, 2)] {
            let desc = shot("nudge", &key(0.0, [x, 1.0, 6.0], [0.0, 0.0, 0.0]));
            assert_eq!(desc.camera.render_origin().x, x);
            let kept = store.scene(&desc).unwrap();
            assert_eq!(store.static_tree_builds(), builds, "eye x = {x}");
            assert_eq!(
                fields(kept),
                fields(Scene::load(&desc).unwrap()),
                "eye x = {x}"
            );
        }
    }

    #[test]
    fn other_meshes_start_afresh() {
        let pan = key(0.0, [0.5, 1.0, 6.0], [0.0, 0.0, 0.0]);
        let desc = shot("afresh", &pan);
        let mut store = ShotGeometry::new();
        store.scene(&desc).unwrap();
        store.scene(&desc).unwrap();
        assert_eq!(store.static_tree_builds(), 1);
        let mut fewer = desc.clone();
        fewer.meshes.remove(0);
        let kept = store.scene(&fewer).unwrap();
        assert_eq!(store.static_tree_builds(), 1, "a fresh store counts anew");
        assert_eq!(fields(kept), fields(Scene::load(&fewer).unwrap()));
        assert_eq!(Scene::load(&fewer).unwrap().triangle_count(), 1);
    }
}
