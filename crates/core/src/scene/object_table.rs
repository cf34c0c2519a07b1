//! The table policy of a moving mesh for one frame: the camera's lookup and table size,
//! and for `auto` the camera's pixel budget through the object's distance and size.

use glam::DVec3;

use super::{CameraDesc, FrameTable};
use crate::error::PathError;
use crate::motion::{Aabb, MotionBounds};
use crate::sampled::TimeSampled;
use crate::table::object::ObjectBudget;
use crate::table::CameraTable;
use crate::transform_path::{MotionPiece, TransformPath};

/// Samples of the camera's eye and of the object's path for the distance between them.
const DISTANCE_SAMPLES: usize = 256;

/// The distance between two boxes (0 when they overlap).
fn box_distance(a: &Aabb, b: &Aabb) -> f64 {
    let gap = (a.min - b.max).max(b.min - a.max).max(DVec3::ZERO);
    gap.length()
}

impl CameraDesc {
    /// The box of the eye over the shutter: the eye at `DISTANCE_SAMPLES` + 1 uniform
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
    /// through a fine table of `DISTANCE_SAMPLES` + 1 entries grown by a tenth of that
    /// box's diagonal, the fov the smallest of the camera's keys. This is the one-window
    /// case of [`CameraDesc::object_tables`].
    ///
    /// # Errors
    /// [`PathError::EmptyFrame`], [`PathError::EmptyTable`]; [`PathError::JumpInShutter`]
    /// when the path jumps inside the shutter (one table would blend across the jump:
    /// take [`CameraDesc::object_tables`]).
    pub fn object_table(
        &self,
        motion: &TransformPath,
        object: &Aabb,
        width: u32,
        height: u32,
    ) -> Result<FrameTable, PathError> {
        let (open, close) = (self.shutter.open, self.shutter.close);
        if let Some(time) = motion.jump_times().find(|&j| j > open && j < close) {
            return Err(PathError::JumpInShutter { time });
        }
        let piece = motion.piece_at(open);
        self.window_table(
            piece,
            (open, close),
            motion.is_static(),
            object,
            width,
            height,
        )
    }

    /// The table policy of `piece` over `window` (the one a frame's camera has,
    /// [`CameraDesc::frame_table`]), `auto` against the piece's budget there.
    fn window_table(
        &self,
        piece: &MotionPiece,
        window: (f64, f64),
        is_static: bool,
        object: &Aabb,
        width: u32,
        height: u32,
    ) -> Result<FrameTable, PathError> {
        self.table_policy(piece, window, is_static, width, height, || {
            let budget = self.window_budget(piece, window, object, width, height);
            Ok(CameraTable::auto_object(
                piece,
                window.0,
                window.1,
                self.lookup,
                object,
                budget,
            ))
        })
    }

    /// One table a window of the shutter ([`TransformPath::windows`]): each covers only
    /// its window [open_w, close_w] and samples the piece that holds there
    /// ([`TransformPath::piece_at`]`(open_w)`, up to its left limit at close_w), by the
    /// policy of [`CameraDesc::object_table`] on that window — one `nearest` entry when
    /// the motion is static in the window, `auto` sized from the pixel budget of the
    /// piece over the window. A path continuous over the shutter gives one window whose
    /// table is [`CameraDesc::object_table`]'s, bit for bit.
    ///
    /// # Errors
    /// [`PathError::EmptyFrame`], [`PathError::EmptyTable`].
    pub fn object_tables(
        &self,
        motion: &TransformPath,
        object: &Aabb,
        width: u32,
        height: u32,
    ) -> Result<Vec<WindowTable>, PathError> {
        let windows = motion.windows(self.shutter.open, self.shutter.close);
        if let [(open, close)] = windows[..] {
            let table = self.object_table(motion, object, width, height)?;
            return Ok(vec![WindowTable { open, close, table }]);
        }
        windows
            .into_iter()
            .map(|(open, close)| {
                let piece = motion.piece_at(open);
                let is_static = piece.is_static_within(open, close);
                let table =
                    self.window_table(piece, (open, close), is_static, object, width, height)?;
                Ok(WindowTable { open, close, table })
            })
            .collect()
    }

    /// The pixel budget that [`CameraDesc::object_table`]'s `auto` meets for a moving
    /// mesh with object-space box `object` in a `width` × `height` frame (its distance
    /// and fov as described there), for measuring other tables against the same budget;
    /// for a path that jumps inside the shutter, the tightest of its windows' budgets.
    pub fn object_budget(
        &self,
        motion: &TransformPath,
        object: &Aabb,
        width: u32,
        height: u32,
    ) -> ObjectBudget {
        let windows = motion.windows(self.shutter.open, self.shutter.close);
        windows
            .iter()
            .map(|&w| self.window_budget(motion.piece_at(w.0), w, object, width, height))
            .min_by(|a, b| a.min_distance.total_cmp(&b.min_distance))
            .expect("windows are never empty")
    }

    /// The pixel budget of `piece` over `window`: the eye over the whole shutter, the
    /// object's motion bounds over the window.
    fn window_budget(
        &self,
        piece: &MotionPiece,
        (open, close): (f64, f64),
        object: &Aabb,
        width: u32,
        height: u32,
    ) -> ObjectBudget {
        let fine = CameraTable::uniform(piece, open, close, DISTANCE_SAMPLES + 1);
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

/// One window of the shutter and the table of a moving mesh over it
/// ([`CameraDesc::object_tables`]): a renderer uses `table` for the rays whose time lies
/// in [open, close) (the last window: [open, close]).
#[derive(Clone, Debug)]
pub struct WindowTable {
    /// Start of the window (the shutter's open, or a jump time).
    pub open: f64,
    /// End of the window (a jump time, or the shutter's close).
    pub close: f64,
    /// The table over [open, close].
    pub table: FrameTable,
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

    fn shift(time: f64, x: f64) -> TransformKey {
        TransformKey {
            time,
            world_from_object: DMat4::from_translation(DVec3::new(x, 0.0, -10.0)),
        }
    }

    /// The entries of `table` over [open, close], as world positions of the origin.
    fn origins(t: &WindowTable) -> Vec<(f64, DVec3)> {
        let FrameTable::Table { table, .. } = &t.table else {
            panic!("a table")
        };
        let n = table.len();
        table
            .entries()
            .iter()
            .enumerate()
            .map(|(i, e)| {
                let x = if n == 1 {
                    0.0
                } else {
                    i as f64 / (n - 1) as f64
                };
                (
                    t.open * (1.0 - x) + t.close * x,
                    e.world_from_camera.w_axis.truncate(),
                )
            })
            .collect()
    }

    /// A translation x = 2t that jumps by +4 at t = 0.5 (two keys at 0.5): one table a
    /// window, each covering only its window, every entry on the closed form (the first
    /// window's last entry the left limit x = 1), for fixed and auto sizes; the one-window
    /// case is `object_table`'s, and `object_table` refuses the jump.
    #[test]
    fn a_jump_splits_the_shutter_into_windows_on_the_closed_form() {
        let path = TransformPath::new(
            Scheme::TrsSlerp,
            &[
                shift(0.0, 0.0),
                shift(0.5, 1.0),
                shift(0.5, 5.0),
                shift(1.0, 6.0),
            ],
        )
        .unwrap();
        assert_eq!(path.windows(0.0, 1.0), vec![(0.0, 0.5), (0.5, 1.0)]);
        assert_eq!(path.windows(0.6, 0.9), vec![(0.6, 0.9)]);
        let unit = Aabb {
            min: DVec3::splat(-1.0),
            max: DVec3::ONE,
        };
        for table in [TableSize::Fixed(5), TableSize::Auto] {
            let cam = CameraDesc {
                table,
                ..camera(Lookup::Linear)
            };
            let tables = cam.object_tables(&path, &unit, 320, 240).unwrap();
            assert_eq!(tables.len(), 2);
            assert_eq!((tables[0].open, tables[0].close), (0.0, 0.5));
            assert_eq!((tables[1].open, tables[1].close), (0.5, 1.0));
            for (w, jump) in tables.iter().zip([0.0, 4.0]) {
                let entries = origins(w);
                assert!(entries.len() >= 2, "{table:?}");
                for (t, o) in entries {
                    let want = DVec3::new(2.0 * t + jump, 0.0, -10.0);
                    assert!((o - want).length() < 1e-12, "{table:?} t = {t}: {o}");
                }
            }
            assert_eq!(
                cam.object_table(&path, &unit, 320, 240).unwrap_err(),
                PathError::JumpInShutter { time: 0.5 }
            );
        }
        let cam = camera(Lookup::Linear);
        let late = CameraDesc {
            shutter: Shutter {
                open: 0.6,
                close: 0.9,
                warp: TimeWarp::Linear,
            },
            ..cam.clone()
        };
        let one = late.object_tables(&path, &unit, 320, 240).unwrap();
        let FrameTable::Table { table, .. } = late.object_table(&path, &unit, 320, 240).unwrap()
        else {
            panic!()
        };
        assert_eq!(one.len(), 1);
        assert_eq!(origins(&one[0]).len(), table.len());
    }

    /// A path constant before its jump gets one `nearest` entry on that window.
    #[test]
    fn a_window_where_the_path_is_constant_gets_one_entry() {
        let path = TransformPath::new(
            Scheme::TrsSlerp,
            &[
                shift(0.0, 1.0),
                shift(0.5, 1.0),
                shift(0.5, 5.0),
                shift(1.0, 6.0),
            ],
        )
        .unwrap();
        let unit = Aabb {
            min: DVec3::splat(-1.0),
            max: DVec3::ONE,
        };
        let tables = camera(Lookup::Linear)
            .object_tables(&path, &unit, 320, 240)
            .unwrap();
        let FrameTable::Table { table, lookup, .. } = &tables[0].table else {
            panic!()
        };
        assert_eq!((table.len(), *lookup), (1, Lookup::Nearest));
        assert_eq!(
            table.entries()[0].world_from_camera.w_axis.truncate(),
            DVec3::new(1.0, 0.0, -10.0)
        );
        assert!(origins(&tables[1]).len() >= 2);
    }

    /// A chain (a STEP translation under a parent that scales unevenly, with a LINEAR
    /// rotation) cut at its jump: each window's auto table meets the budget and its
    /// object bound covers the error measured against the exact product at dense times.
    #[test]
    fn chain_windows_are_bounded_against_the_exact_product() {
        use crate::animated::{AnimatedTransform, Channel, Level, Track, TrsChannels};
        let node = TrsChannels {
            translation: Channel::Step(
                Track::new(
                    vec![0.0, 0.5],
                    vec![DVec3::new(0.0, 0.0, -10.0), DVec3::new(3.0, 0.0, -10.0)],
                )
                .unwrap(),
            ),
            rotation: Channel::Linear(
                Track::new(
                    vec![0.0, 1.0],
                    vec![DQuat::IDENTITY, DQuat::from_rotation_z(2.0)],
                )
                .unwrap(),
            ),
            scale: Channel::Constant(DVec3::ONE),
        };
        let parent = DMat4::from_scale(DVec3::new(1.0, 2.0, 1.0));
        let chain = AnimatedTransform::new(vec![Level::Static(parent), Level::Animated(node)]);
        let path = TransformPath::from_chain(&chain).unwrap();
        let unit = Aabb {
            min: DVec3::splat(-1.0),
            max: DVec3::ONE,
        };
        let cam = camera(Lookup::Linear);
        let tables = cam.object_tables(&path, &unit, 320, 240).unwrap();
        assert_eq!(tables.len(), 2);
        for w in &tables {
            let FrameTable::Table {
                table, bound_px, ..
            } = &w.table
            else {
                panic!()
            };
            assert!(table.len() > 2 && bound_px.unwrap() <= cam.max_error_px);
            let piece = path.piece_at(w.open);
            let bound = table.object_error_bound(piece, Lookup::Linear, &unit);
            for j in 0..2000 {
                let t = w.open + (w.close - w.open) * j as f64 / 2000.0;
                let want = parent
                    * DMat4::from_rotation_translation(
                        DQuat::from_rotation_z(2.0 * t),
                        DVec3::new(if t < 0.5 { 0.0 } else { 3.0 }, 0.0, -10.0),
                    );
                let got = table.linear(t).world_from_camera;
                let e = unit
                    .corners()
                    .iter()
                    .map(|c| (got.transform_point3(*c) - want.transform_point3(*c)).length())
                    .fold(0.0, f64::max);
                assert!(e <= bound, "t = {t}: {e} > {bound}");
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
