//! Scene descriptions: the image, the camera, meshes and lights, as read from a scene
//! file (TOML). Parsing lands in this module; the types are the contract the renderer
//! consumes.

use std::borrow::Cow;
use std::path::PathBuf;
use std::sync::Arc;

use glam::{DMat4, DVec3};

use crate::cut::{frame_cuts, CutHold, FrameCuts, HeldCut};
use crate::error::PathError;
use crate::film::FilmClock;
use crate::path::CameraPath;
use crate::rolling::RollingShutter;
use crate::sampled::TimeSampled;
use crate::table::{CameraTable, ErrorBudget, Lookup};
use crate::transform_path::TransformPath;
use crate::warp::Shutter;

/// Image size, samples per pixel and the sampler seed: the one settings type of a frame,
/// read from `[image]` and taken by the renderers.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ImageSettings {
    /// Width in pixels (≥ 1).
    pub width: u32,
    /// Height in pixels (≥ 1).
    pub height: u32,
    /// Samples per pixel (≥ 1).
    pub spp: u32,
    /// Seed of the sample sequence.
    pub seed: u32,
}

/// How many table entries the renderer uses.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum TableSize {
    /// Chosen from the error budget (`max_error_px`).
    Auto,
    /// A fixed number of entries (≥ 1).
    Fixed(usize),
}

/// The camera of a scene: its path, the shutter, and how rays get their matrix.
#[derive(Clone, Debug)]
pub struct CameraDesc {
    /// The validated path.
    pub path: CameraPath,
    /// Shutter interval and warp.
    pub shutter: Shutter,
    /// Table size.
    pub table: TableSize,
    /// Lookup mode.
    pub lookup: Lookup,
    /// Error budget of `TableSize::Auto`, pixels.
    pub max_error_px: f64,
    /// The rolling shutter ([`RollingShutter::GLOBAL`] for a global shutter).
    pub rolling: RollingShutter,
    /// The frame's own time f/fps ([`FilmClock::time`]) when the shutter is a film
    /// frame's, `None` for an explicit `camera.shutter`: a camera cut on it belongs to
    /// this frame ([`crate::cut`]).
    pub frame_time: Option<f64>,
}

/// The error budget of `TableSize::Auto` when a scene file gives none, pixels.
pub const DEFAULT_MAX_ERROR_PX: f64 = 0.05;

impl CameraDesc {
    /// A camera over `shutter`, with the default error budget
    /// ([`DEFAULT_MAX_ERROR_PX`]) for `TableSize::Auto`.
    #[must_use]
    pub fn new(path: CameraPath, shutter: Shutter, table: TableSize, lookup: Lookup) -> Self {
        CameraDesc {
            path,
            shutter,
            table,
            lookup,
            max_error_px: DEFAULT_MAX_ERROR_PX,
            rolling: RollingShutter::GLOBAL,
            frame_time: None,
        }
    }

    /// The origin of render (camera-world) space: the eye at mid-shutter, ½(open + close),
    /// as the frame sees it ([`CameraDesc::frame_path`]; the path itself where the
    /// frame is refused). Scenes and cameras of one frame are placed relative to it
    /// (pbrt-v4's camera-world space), so that f32 coordinates are finest where the
    /// camera looks from.
    #[must_use]
    pub fn render_origin(&self) -> DVec3 {
        let mid = 0.5 * (self.shutter.open + self.shutter.close);
        let path = self.frame_path().unwrap_or(Cow::Borrowed(&self.path));
        path.sample(mid).world_from_camera.w_axis.truncate()
    }

    /// The cuts of the exact motion in this shutter, sorted by [`crate::cut`]'s rules.
    fn cuts(&self) -> Result<FrameCuts, PathError> {
        match self.path.chain() {
            None => Ok(FrameCuts::default()),
            Some(c) => frame_cuts(
                &c.jumps,
                self.shutter.open,
                self.shutter.close,
                self.frame_time,
            ),
        }
    }

    /// The path as this frame's shutter sees it: the path itself, or, when a camera cut
    /// lies at the shutter's opening, on the frame's time or at its close
    /// ([`crate::cut`]), the path with the camera held still from the opening to that
    /// cut (the pose after it) or from it to the close (the pose before it). Tables,
    /// their sizing and bound, and the render origin all sample this path.
    ///
    /// # Errors
    /// [`PathError::CameraJumpInShutter`] for a cut strictly inside the shutter on none
    /// of those times.
    pub fn frame_path(&self) -> Result<Cow<'_, CameraPath>, PathError> {
        let cuts = self.cuts()?;
        let (open, close) = (self.shutter.open, self.shutter.close);
        Ok(match self.path.chain() {
            Some(c) => match CutHold::new(c, &cuts, open, close) {
                Some(hold) => Cow::Owned(self.path.held(hold)),
                None => Cow::Borrowed(&self.path),
            },
            None => Cow::Borrowed(&self.path),
        })
    }

    /// The camera cuts that this frame renders by holding the camera
    /// ([`CameraDesc::frame_path`]), in time order: what a renderer tells its user once
    /// a frame (each [`HeldCut`] displays as the notice).
    ///
    /// # Errors
    /// As [`CameraDesc::frame_path`].
    pub fn held_cuts(&self) -> Result<Vec<HeldCut>, PathError> {
        Ok(self.cuts()?.held)
    }

    /// How rays of a `width` × `height` frame get their camera: the table policy.
    ///
    /// - A static path (every key the same) is one entry looked up by `nearest`, whatever
    ///   the lookup asked, with a bound of 0 px: a static scene pays nothing for motion.
    /// - `lookup = exact` on a moving path evaluates the path per ray
    ///   ([`FrameTable::Exact`]); whether a renderer can is its own concern.
    /// - `TableSize::Fixed(n)` samples n entries uniformly over the shutter (no bound is
    ///   computed).
    /// - `TableSize::Auto` takes the fewest entries whose bound
    ///   ([`CameraTable::auto`]) meets `max_error_px` at this frame size.
    ///
    /// - A path with an exact motion ([`CameraPath::chain`]) is sampled as the frame sees
    ///   it ([`CameraDesc::frame_path`]: held around a cut at the shutter's edges or on
    ///   the frame's time), refuses any other jump inside the shutter, and refuses
    ///   `lookup = exact` when it moves (no scheme re-evaluates the chain).
    ///
    /// # Errors
    /// [`PathError::EmptyFrame`] for a zero-sized frame, [`PathError::EmptyTable`] for a
    /// fixed size of 0 entries; [`PathError::CameraJumpInShutter`] for a jump of the
    /// exact motion in (open, close] that [`CameraDesc::frame_path`] refuses;
    /// [`PathError::ExactChain`] for `lookup = exact` on a moving exact motion; the
    /// errors of [`CameraTable::auto`].
    pub fn frame_table(&self, width: u32, height: u32) -> Result<FrameTable, PathError> {
        let shutter = (self.shutter.open, self.shutter.close);
        let path = self.frame_path()?;
        if let Some(c) = self.path.chain() {
            if self.lookup == Lookup::Exact && !self.path.is_static() {
                return Err(PathError::ExactChain {
                    camera: c.name.clone(),
                });
            }
        }
        self.table_policy(
            path.as_ref(),
            shutter,
            self.path.is_static(),
            width,
            height,
            || {
                let budget = ErrorBudget {
                    width,
                    height,
                    max_error_px: self.max_error_px,
                };
                let (open, close) = (self.shutter.open, self.shutter.close);
                let (table, bound) = CameraTable::auto(&path, open, close, self.lookup, budget)?;
                Ok((table, bound.max_error_px))
            },
        )
    }

    /// The policy that the camera's and every moving mesh's tables share: static over the
    /// shutter → one `nearest` entry with a bound of 0; `exact` → [`FrameTable::Exact`];
    /// `Fixed(n)` → n uniform entries (no bound); `Auto` → `auto()`'s table and bound.
    /// `[open, close]` is the span the table covers: the shutter, or one window of it.
    pub(crate) fn table_policy<P: TimeSampled + ?Sized>(
        &self,
        path: &P,
        (open, close): (f64, f64),
        is_static: bool,
        width: u32,
        height: u32,
        auto: impl FnOnce() -> Result<(CameraTable, f64), PathError>,
    ) -> Result<FrameTable, PathError> {
        if width == 0 || height == 0 {
            return Err(PathError::EmptyFrame { width, height });
        }
        if is_static {
            return Ok(FrameTable::Table {
                table: CameraTable::uniform(path, open, close, 1),
                lookup: Lookup::Nearest,
                bound_px: Some(0.0),
            });
        }
        if self.lookup == Lookup::Exact {
            return Ok(FrameTable::Exact);
        }
        match self.table {
            TableSize::Fixed(0) => Err(PathError::EmptyTable),
            TableSize::Fixed(n) => Ok(FrameTable::Table {
                table: CameraTable::uniform(path, open, close, n),
                lookup: self.lookup,
                bound_px: None,
            }),
            TableSize::Auto => {
                let (table, bound_px) = auto()?;
                Ok(FrameTable::Table {
                    table,
                    lookup: self.lookup,
                    bound_px: Some(bound_px),
                })
            }
        }
    }
}

/// How the rays of one frame get their camera ([`CameraDesc::frame_table`]).
#[derive(Clone, Debug)]
pub enum FrameTable {
    /// Precomputed matrices over the shutter, looked up by ray time.
    Table {
        /// The entries.
        table: CameraTable,
        /// `Nearest` or `Linear` (`Nearest` for a static path).
        lookup: Lookup,
        /// The bound on the ray error in pixels, where one was computed (`auto`, static).
        bound_px: Option<f64>,
    },
    /// The path evaluated per ray.
    Exact,
}

/// Where a mesh's object-space triangles come from.
#[derive(Clone, Debug, PartialEq)]
pub enum MeshSource {
    /// An OBJ file, resolved against the scene file's folder (read by the renderer).
    Obj(PathBuf),
    /// Triangles already read (from a glTF file's mesh), in object space.
    Triangles {
        /// What messages call the mesh: the file and the glTF object, e.g.
        /// `shot.glb: meshes[0]`.
        name: PathBuf,
        /// The triangles, shared by every node that instances the mesh.
        triangles: Arc<[[glam::DVec3; 3]]>,
    },
}

impl MeshSource {
    /// The name messages give the mesh: the OBJ path, or the glTF file and mesh.
    #[must_use]
    pub fn name(&self) -> &std::path::Path {
        match self {
            MeshSource::Obj(path) => path,
            MeshSource::Triangles { name, .. } => name,
        }
    }

    /// Whether two sources are the same data, so that moving instances may share one
    /// object-space tree: the same OBJ path, or the same in-memory triangles (one
    /// allocation, compared by pointer).
    #[must_use]
    pub fn same_data(&self, other: &MeshSource) -> bool {
        match (self, other) {
            (MeshSource::Obj(a), MeshSource::Obj(b)) => a == b,
            (
                MeshSource::Triangles { triangles: a, .. },
                MeshSource::Triangles { triangles: b, .. },
            ) => Arc::ptr_eq(a, b),
            _ => false,
        }
    }
}

/// One triangle mesh: its triangles' source, transform, motion and material.
#[derive(Clone, Debug, PartialEq)]
pub struct MeshDesc {
    /// Where the triangles come from.
    pub source: MeshSource,
    /// Object-to-world transform (of a moving mesh: its first key's).
    pub world_from_object: DMat4,
    /// The path of a moving mesh (`[[mesh.keys]]`, two or more keys), on the camera's
    /// time axis; `None` for a static mesh (no keys, or one).
    pub motion: Option<TransformPath>,
    /// Diffuse albedo, linear RGB in [0, 1].
    pub albedo: DVec3,
    /// Emitted radiance, linear RGB.
    pub emission: DVec3,
    /// Whether both sides of each triangle are surfaces (true: every TOML mesh unless
    /// `double_sided = false`, and glTF's `doubleSided: true`). A single-sided triangle
    /// (glTF 2.0 §3.9.5 `doubleSided: false`, the glTF default) exists only seen from
    /// its front, the side its counter-clockwise winding faces (§3.7.2.1: e1 × e2 in
    /// object space; a world_from_object of negative determinant reverses the winding in
    /// world space): from the back, camera and shadow rays pass through it and it emits
    /// nothing.
    pub double_sided: bool,
}

/// A directional light with hard shadows.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Sun {
    /// Unit direction from the scene toward the sun.
    pub direction: DVec3,
    /// Irradiance on a surface facing the sun, linear RGB.
    pub irradiance: DVec3,
}

/// A one-sided rectangular area light: the points corner + a·edge_u + b·edge_v,
/// a, b ∈ [0, 1], emitting toward normalize(edge_u × edge_v).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct AreaLight {
    /// One corner.
    pub corner: DVec3,
    /// First edge.
    pub edge_u: DVec3,
    /// Second edge.
    pub edge_v: DVec3,
    /// Emitted radiance, linear RGB.
    pub emission: DVec3,
}

/// A whole scene.
#[derive(Clone, Debug)]
pub struct SceneDesc {
    /// Image settings.
    pub image: ImageSettings,
    /// Camera.
    pub camera: CameraDesc,
    /// Meshes.
    pub meshes: Vec<MeshDesc>,
    /// Optional sun.
    pub sun: Option<Sun>,
    /// Area lights.
    pub area_lights: Vec<AreaLight>,
    /// Radiance of rays that miss, linear RGB.
    pub sky: DVec3,
    /// How frame numbers map to shutter intervals ([`SceneDesc::at_frame`]): the scene's
    /// film shutter, [`FilmClock::DEFAULT`] where it names none, `None` where it fixes
    /// one interval (`camera.shutter`) and so has no frames.
    pub film: Option<FilmClock>,
    /// The aspect ratio every image of the scene must keep: a glTF camera's
    /// `aspectRatio` ([`CameraAspect`]); `None` for any size.
    pub aspect: Option<CameraAspect>,
}

impl SceneDesc {
    /// True when the scene traces shadow rays: it has an area light or a sun (emissive
    /// meshes are seen, not sampled).
    #[must_use]
    pub fn is_lit(&self) -> bool {
        !self.area_lights.is_empty() || self.sun.is_some()
    }
}

mod aspect;
mod camera;
mod check;
mod error;
mod file;
mod frame;
mod mesh;
mod object_table;
mod raw;
mod shot;
mod world;
pub use aspect::{AspectMismatch, CameraAspect};
pub use file::{
    load_camera, load_scene, load_scene_with_warnings, parse_camera, parse_scene,
    parse_scene_with_warnings, SceneError, MAX_IMAGE_SIDE, MAX_SPP,
};
pub use frame::{frame_seed, FrameError};
pub use object_table::WindowTable;
pub use shot::GLTF_DEFAULT_FPS;
