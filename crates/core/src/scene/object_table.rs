//! The table policy of a moving mesh for one frame: the camera's lookup and table size,
//! and for `auto` the camera's pixel budget through the object's distance and size.

use glam::DVec3;

use super::{CameraDesc, FrameTable};
use crate::error::PathError;
use crate::motion::{Aabb, MotionBounds};
use crate::table::object::ObjectBudget;
use crate::table::CameraTable;
use crate::transform_path::TransformPath;

/// Samples of the camera's eye and of the object's path for the distance between them.
const DISTANCE_SAMPLES: usize = 256;

/// One window of a moving mesh's shutter: the scene times [`open`, `close`] over which
/// its path is continuous, and the object table covering only that window. A continuous
/// path is one window, the whole shutter; a path with jumps is one window between each
/// jump and the next, in time order, the windows tiling the shutter.
///
/// [`open`]: WindowTable::open
/// [`close`]: WindowTable::close
#[derive(Clone, Debug)]
pub struct WindowTable {
    /// The window's first scene time.
    pub open: f64,
    /// The window's last scene time (the next window's `open`).
    pub close: f64,
    /// The object table over [`open`, `close`] ([`CameraDesc::object_table`]'s policy).
    ///
    /// [`open`]: WindowTable::open
    /// [`close`]: WindowTable::close
    pub table: FrameTable,
}

/// The distance between two boxes (0 when they overlap).
fn box_distance(a: &Aabb, b: &Aabb) -> f64 {
    let gap = (a.min - b.max).max(b.min - a.max).max(DVec3::ZERO);
    gap.length()
}

impl CameraDesc {
    /// The box of the eye over the shutter: the eye at [`DISTANCE_SAMPLES`] + 1 uniform
    /// times and every key time inside, grown by the largest step between neighbours
    /// (so a path that bulges between two samples stays inside).
    pub fn eye_bounds(&self) -> Aabb {
        let (open, close) = (self.shutter.open, self.shutter.close);
        let mut times: Vec<f64> = (0..=DISTANCE_SAMPLES)
            .map(|j| {
                let x = j as f64 / DISTANCE_SAMPLES as f64;
                open * (1.0 - x) + close * x
            })
            .chain(self.path.key_times_in(open, close))
            .collect();
        times.sort_by(f64::total_cmp);
        let eyes: Vec<DVec3> = times
            .iter()
            .map(|&t| self.path.world_from_camera(t).w_axis.truncate())
            .collect();
        let step = eyes
            .windows(2)
            .map(|w| (w[1] - w[0]).length())
            .fold(0.0, f64::max);
        Aabb::of_points(eyes).grown(step)
    }

    /// How a moving mesh with object-space box `object` gets its matrix in a `width` ×
    /// `height` frame: as [`CameraDesc::frame_table`] with the camera's lookup and table
    /// size — one `nearest` entry when it is static over the shutter, [`FrameTable::Exact`]
    /// for `exact`, `Fixed(n)` uniform — and for `auto` the smallest table whose object
    /// bound ([`CameraTable::auto_object`]) meets `max_error_px` seen from the camera:
    /// d is the distance from [`CameraDesc::eye_bounds`] to the object's motion bounds
    /// through a fine table of [`DISTANCE_SAMPLES`] + 1 entries grown by a tenth of that
    /// box's diagonal, the fov the smallest of the camera's keys.
    ///
    /// # Errors
    /// [`PathError::EmptyFrame`], [`PathError::EmptyTable`].
    pub fn object_table(
        &self,
        motion: &TransformPath,
        object: &Aabb,
        width: u32,
        height: u32,
    ) -> Result<FrameTable, PathError> {
        let path = motion.as_camera_path();
        self.table_policy(path, motion.is_static(), width, height, || {
            let (open, close) = (self.shutter.open, self.shutter.close);
            let budget = self.object_budget(motion, object, width, height);
            Ok(CameraTable::auto_object(
                path,
                open,
                close,
                self.lookup,
                object,
                budget,
            ))
        })
    }

    /// The windows of a moving mesh's path over the shutter, each with its own object
    /// table ([`WindowTable`]). Stand-in until paths can jump: every path is continuous,
    /// so this is one window, the whole shutter, with [`CameraDesc::object_table`].
    ///
    /// # Errors
    /// As [`CameraDesc::object_table`].
    pub fn object_tables(
        &self,
        motion: &TransformPath,
        object: &Aabb,
        width: u32,
        height: u32,
    ) -> Result<Vec<WindowTable>, PathError> {
        Ok(vec![WindowTable {
            open: self.shutter.open,
            close: self.shutter.close,
            table: self.object_table(motion, object, width, height)?,
        }])
    }

    /// The pixel budget that [`CameraDesc::object_table`]'s `auto` meets for a moving
    /// mesh with object-space box `object` in a `width` × `height` frame (its distance
    /// and fov as described there), for measuring other tables against the same budget.
    pub fn object_budget(
        &self,
        motion: &TransformPath,
        object: &Aabb,
        width: u32,
        height: u32,
    ) -> ObjectBudget {
        let path = motion.as_camera_path();
        let (open, close) = (self.shutter.open, self.shutter.close);
        let fine = CameraTable::uniform(path, open, close, DISTANCE_SAMPLES + 1);
        let matrices: Vec<_> = fine.entries().iter().map(|e| e.world_from_camera).collect();
        let moving = MotionBounds::from_table(&matrices, object);
        let moving = moving.grown(0.1 * (moving.max - moving.min).length());
        let min_fov_deg = self
            .path
            .keys()
            .iter()
            .map(|k| k.fov_deg)
            .fold(f64::INFINITY, f64::min);
        ObjectBudget {
            height,
            aspect: width as f64 / height.max(1) as f64,
            min_fov_deg,
            min_distance: box_distance(&self.eye_bounds(), &moving),
            max_error_px: self.max_error_px,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scene::TableSize;
    use crate::table::Lookup;

    use crate::path::{CameraPath, Key};
    use crate::scheme::Scheme;
    use crate::transform_path::TransformKey;
    use crate::warp::{Shutter, TimeWarp};
    use glam::{DMat4, DQuat};

    fn camera(lookup: Lookup) -> CameraDesc {
        let key = |t: f64| {
            Key::look_at(
                t,
                DVec3::new(t, 0.0, 0.0),
                DVec3::new(t, 0.0, -1.0),
                DVec3::Y,
                40.0,
            )
        };
        let path = CameraPath::new(Scheme::TrsSlerp, vec![key(0.0), key(1.0)]).unwrap();
        let shutter = Shutter {
            open: 0.0,
            close: 1.0,
            warp: TimeWarp::Linear,
        };
        CameraDesc::new(path, shutter, TableSize::Auto, lookup)
    }

    fn spinner(z: f64) -> TransformPath {
        let keys: Vec<TransformKey> = (0..3)
            .map(|i| TransformKey {
                time: i as f64 * 0.5,
                world_from_object: DMat4::from_rotation_translation(
                    DQuat::from_rotation_y(i as f64 * 2.0),
                    DVec3::new(0.0, 0.0, z),
                ),
            })
            .collect();
        TransformPath::new(Scheme::TrsSlerp, &keys).unwrap()
    }

    /// auto meets the budget, and a nearer object takes more entries; exact and static
    /// follow the camera's policy.
    #[test]
    fn object_table_follows_the_camera_policy() {
        let unit = Aabb {
            min: DVec3::splat(-1.0),
            max: DVec3::ONE,
        };
        let cam = camera(Lookup::Linear);
        let size = |z: f64| match cam.object_table(&spinner(z), &unit, 320, 240).unwrap() {
            FrameTable::Table {
                table,
                lookup,
                bound_px,
            } => {
                assert_eq!(lookup, Lookup::Linear);
                assert!(bound_px.unwrap() <= cam.max_error_px);
                table.len()
            }
            FrameTable::Exact => panic!("exact"),
        };
        assert!(size(-8.0) > size(-80.0));
        let exact = camera(Lookup::Exact);
        assert!(matches!(
            exact.object_table(&spinner(-8.0), &unit, 320, 240),
            Ok(FrameTable::Exact)
        ));
        let still = TransformPath::new(
            Scheme::TrsSlerp,
            &[TransformKey {
                time: 0.0,
                world_from_object: DMat4::IDENTITY,
            }],
        )
        .unwrap();
        let Ok(FrameTable::Table { table, lookup, .. }) =
            exact.object_table(&still, &unit, 320, 240)
        else {
            panic!()
        };
        assert_eq!((table.len(), lookup), (1, Lookup::Nearest));
        assert_eq!(
            cam.object_table(&still, &unit, 0, 240).unwrap_err(),
            PathError::EmptyFrame {
                width: 0,
                height: 240
            }
        );
    }

    /// A camera of one key and no `shutter` is a still frame at its key's time: the
    /// shutter is [t, t], not [0, 1], so a moving mesh sits where its path is at t (one
    /// entry), here x = 4·0.25 = 1 on a mesh translating from x = 0 at 0 to x = 4 at 1.
    #[test]
    fn one_camera_key_shutters_at_its_time() {
        let text = "[camera]\n[[camera.keys]]\ntime = 0.25\neye = [0.0, 0.0, 5.0]\nlook = [0.0, 0.0, 0.0]\nup = [0.0, 1.0, 0.0]\nfov = 40.0\n[[mesh]]\npath = \"m.obj\"\n[[mesh.keys]]\ntime = 0.0\ntranslate = [0.0, 0.0, 0.0]\n[[mesh.keys]]\ntime = 1.0\ntranslate = [4.0, 0.0, 0.0]\n";
        let desc = crate::scene::parse_scene(text, std::path::Path::new("s.toml")).unwrap();
        let cam = &desc.camera;
        assert_eq!((cam.shutter.open, cam.shutter.close), (0.25, 0.25));
        assert_eq!(cam.render_origin(), DVec3::new(0.0, 0.0, 5.0));
        let motion = desc.meshes[0].motion.as_ref().unwrap();
        let unit = Aabb {
            min: DVec3::splat(-1.0),
            max: DVec3::ONE,
        };
        for table in [TableSize::Auto, TableSize::Fixed(8)] {
            let cam = CameraDesc {
                table,
                ..cam.clone()
            };
            let Ok(FrameTable::Table { table, .. }) = cam.object_table(motion, &unit, 64, 48)
            else {
                panic!("a table")
            };
            for e in table.entries() {
                let x = e.world_from_camera.w_axis.truncate();
                assert!((x - DVec3::new(1.0, 0.0, 0.0)).length() < 1e-12, "{x}");
            }
        }
    }

    #[test]
    fn box_distance_is_the_gap() {
        let a = Aabb {
            min: DVec3::ZERO,
            max: DVec3::ONE,
        };
        let b = Aabb {
            min: DVec3::new(4.0, 5.0, 0.5),
            max: DVec3::splat(6.0),
        };
        assert_eq!(box_distance(&a, &b), 5.0);
        assert_eq!(box_distance(&a, &a), 0.0);
    }
}
