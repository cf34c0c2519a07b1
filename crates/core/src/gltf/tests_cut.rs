//! A camera cut keyed on a whole frame, Blender's way (at f32(k/fps)), against closed
//! forms written out here: the frame renders and sees the camera after the cut, held
//! still from the opening until the cut, under every shutter position; a cut at a
//! centred shutter's close holds the camera before it; any other cut inside a shutter
//! is refused as before.

use glam::{DMat4, DVec3};

use super::fixture::GltfWriter;
use super::tests::{dir, triangle, write, CAMERA};
use crate::cut::CutPlace;
use crate::film::{FilmClock, FilmShutter, ShutterPosition};
use crate::scene::{FrameTable, SceneDesc, TableSize};
use crate::{Lookup, PathError};

/// A shot whose camera node "Cam" (z = 5) steps x 0 → 1 at `cut` (STEP translation)
/// under a parent that rises y = t over [0, 2] s (LINEAR): the camera is at
/// (x(t), t, 5) with x(t) = 0 before the cut and 1 from it, by hand.
fn cut_shot(name: &str, cut: f32) -> SceneDesc {
    let mut w = GltfWriter::new();
    let (pos, idx) = triangle(&mut w);
    let step_t = w.floats(&[0.0, cut], "SCALAR", 1);
    let step_v = w.floats(&[0.0, 0.0, 5.0, 1.0, 0.0, 5.0], "VEC3", 3);
    let rise_t = w.floats(&[0.0, 2.0], "SCALAR", 1);
    let rise_v = w.floats(&[0.0, 0.0, 0.0, 0.0, 2.0, 0.0], "VEC3", 3);
    let members = format!(
        "\"scenes\": [{{\"nodes\": [0, 1]}}], \"nodes\": [{{\"children\": [2]}}, {{\"mesh\": 0}}, \
         {{\"name\": \"Cam\", \"camera\": 0, \"translation\": [0.0, 0.0, 5.0]}}], \
         \"meshes\": [{{\"primitives\": [{{\"attributes\": {{\"POSITION\": {pos}}}, \"indices\": {idx}}}]}}], \
         {CAMERA}, \"animations\": [{{\"samplers\": [\
           {{\"input\": {rise_t}, \"output\": {rise_v}, \"interpolation\": \"LINEAR\"}}, \
           {{\"input\": {step_t}, \"output\": {step_v}, \"interpolation\": \"STEP\"}}], \
           \"channels\": [{{\"sampler\": 0, \"target\": {{\"node\": 0, \"path\": \"translation\"}}}}, \
           {{\"sampler\": 1, \"target\": {{\"node\": 2, \"path\": \"translation\"}}}}]}}]"
    );
    let f = write(&dir("cut"), name, &w.glb(&members));
    crate::scene::load_scene(&f).unwrap()
}

/// The camera of [`cut_shot`] at (x, y, 5).
fn at(x: f64, y: f64) -> DMat4 {
    DMat4::from_translation(DVec3::new(x, y, 5.0))
}

/// `scene` at 24 fps, 180°, `position`, frame 0 at t = 0.
fn with_position(scene: &SceneDesc, position: ShutterPosition) -> SceneDesc {
    let mut s = scene.clone();
    s.film = Some(FilmClock {
        shutter: FilmShutter::new(24.0, 180.0, position).unwrap(),
        frame_offset: 0.0,
    });
    s
}

/// Frame `frame` of `scene` renders (fixed 9 entries and auto) and every sample over its
/// shutter, the tables' entries included (entry i at open·(1 − x) + close·x,
/// x = i/(N − 1)), is `want(t)`.
fn check_frame(scene: &SceneDesc, frame: u32, want: &dyn Fn(f64) -> DMat4, what: &str) {
    let cam = scene.at_frame(frame).unwrap().camera;
    let (open, close) = (cam.shutter.open, cam.shutter.close);
    let path = cam.frame_path().unwrap();
    for i in 0..=64 {
        let t = open + (close - open) * f64::from(i) / 64.0;
        assert_eq!(path.world_from_camera(t), want(t), "{what}: t = {t}");
    }
    for table in [TableSize::Fixed(9), TableSize::Auto] {
        let c = crate::scene::CameraDesc {
            table,
            lookup: Lookup::Linear,
            ..cam.clone()
        };
        let Ok(FrameTable::Table { table: t, .. }) = c.frame_table(64, 48) else {
            panic!("{what}: {:?}", c.frame_table(64, 48))
        };
        let n = t.len();
        for (i, e) in t.entries().iter().enumerate() {
            let x = if n == 1 {
                0.0
            } else {
                i as f64 / (n - 1) as f64
            };
            let time = open * (1.0 - x) + close * x;
            assert_eq!(e.world_from_camera, want(time), "{what}: entry {i} of {n}");
        }
    }
}

/// A cut keyed at f32(k/24) on frame k, for k = 1 (the f32 key 1.2e-9 s after k/24) and
/// k = 25 (4e-8 s before it): frame k renders under the centred, start and end shutters
/// and sees (1, max(t, τ), 5), the camera after the cut held at the cut before it (the
/// exact chain after it); frame k − 1 sees (0, max(t, 0), 5), the camera before the cut
/// (held before the first key).
#[test]
fn a_cut_on_a_whole_frame_belongs_to_that_frame() {
    for k in [1u32, 25] {
        let tau32 = (f64::from(k) / 24.0) as f32;
        let tau = f64::from(tau32);
        let shot = cut_shot(&format!("whole-{k}.glb"), tau32);
        for position in ShutterPosition::ALL {
            let scene = with_position(&shot, position);
            let what = format!("frame {k}, {position}");
            check_frame(&scene, k, &|t| at(1.0, t.max(tau)), &what);
            let held = scene.at_frame(k).unwrap().camera.held_cuts().unwrap();
            // Held where the shutter opens before τ: all but a start shutter with τ
            // below k/24.
            let opens_before = scene.at_frame(k).unwrap().camera.shutter.open < tau;
            assert_eq!(held.len(), usize::from(opens_before), "{what}: {held:?}");
            for h in &held {
                assert_eq!(
                    (h.time, h.sampler.as_str(), h.place),
                    (tau, "animations[0].samplers[1]", CutPlace::FrameTime),
                    "{what}"
                );
            }
            let before = format!("frame {}, {position}", k - 1);
            check_frame(&scene, k - 1, &|t| at(0.0, t.max(0.0)), &before);
        }
    }
}

/// The notice says the frame's time, the sampler and what the frame sees.
#[test]
fn the_notice_names_the_cut() {
    let shot = cut_shot("notice.glb", (25.0f64 / 24.0) as f32);
    let held = shot.at_frame(25).unwrap().camera.held_cuts().unwrap();
    assert_eq!(
        held[0].to_string(),
        "the camera cut at t = 1.0416666 s (animations[0].samplers[1]) is on the frame's time: \
         the frame sees the camera after the cut, held still from the opening until the cut"
    );
}

/// A cut at a centred shutter's close (frame f closes at (f + ¼)/24): keyed exactly
/// (0.46875 s, frame 11) or as f32((9 + ¼)/24), 1e-8 s before frame 9's close, it belongs
/// to the next frame; frame f sees (0, min(t, τ), 5), the camera before the cut held at
/// its left limit from the cut to the close, and frame f + 1 sees (1, t, 5).
#[test]
fn a_cut_at_a_centred_close_holds_the_camera_before_it() {
    for f in [9u32, 11] {
        let tau32 = ((f64::from(f) + 0.25) / 24.0) as f32;
        let tau = f64::from(tau32);
        let scene = cut_shot(&format!("close-{f}.glb"), tau32);
        let cam = scene.at_frame(f).unwrap().camera;
        assert!(
            tau <= cam.shutter.close && tau > cam.shutter.open,
            "frame {f}"
        );
        check_frame(&scene, f, &|t| at(0.0, t.min(tau)), &format!("frame {f}"));
        let held = cam.held_cuts().unwrap();
        assert_eq!(held.len(), 1, "{held:?}");
        assert_eq!((held[0].time, held[0].place), (tau, CutPlace::Close));
        check_frame(&scene, f + 1, &|t| at(1.0, t), &format!("frame {}", f + 1));
    }
}

/// A cut 0.3 of the way through frame 5's centred shutter is refused as before, with the
/// same error and text.
#[test]
fn a_cut_inside_a_shutter_is_still_refused() {
    let (open, close) = FilmClock::DEFAULT.interval(5.0).unwrap();
    let tau32 = (open + 0.3 * (close - open)) as f32;
    let scene = cut_shot("inside.glb", tau32);
    let cam = scene.at_frame(5).unwrap().camera;
    let want = PathError::CameraJumpInShutter {
        sampler: "animations[0].samplers[1]".to_string(),
        time: f64::from(tau32),
        open,
        close,
    };
    assert_eq!(cam.frame_table(64, 48).unwrap_err(), want);
    assert_eq!(cam.held_cuts().unwrap_err(), want);
    assert!(want
        .to_string()
        .ends_with("a cut belongs between frames (key it outside every frame's shutter)"));
}

/// Blender's constant camera: STEP alone, x 0 → 1 at f32(25/24), nothing else moving.
/// Held, frame 25's centred shutter (post-cut from the opening) and frame 9's start
/// shutter of 360° closing on a cut at f32(10/24) (pre-cut to the close) are still: the
/// auto table is one entry, bound 0, at (1, 0, 5) and (0, 0, 5) by hand.
#[test]
fn a_held_still_camera_is_one_entry() {
    let mut w = GltfWriter::new();
    let times = [0.0, (25.0f64 / 24.0) as f32, (10.0f64 / 24.0) as f32];
    for (name, cut, frame, position, angle, x) in [
        (
            "still-25.glb",
            times[1],
            25,
            ShutterPosition::Centre,
            180.0,
            1.0,
        ),
        (
            "still-9.glb",
            times[2],
            9,
            ShutterPosition::Start,
            360.0,
            0.0,
        ),
    ] {
        let t = w.floats(&[0.0, cut], "SCALAR", 1);
        let v = w.floats(&[0.0, 0.0, 5.0, 1.0, 0.0, 5.0], "VEC3", 3);
        let anim = format!(
            ", \"animations\": [{{\"samplers\": [{{\"input\": {t}, \"output\": {v}, \"interpolation\": \"STEP\"}}], \
             \"channels\": [{{\"sampler\": 0, \"target\": {{\"node\": 1, \"path\": \"translation\"}}}}]}}]"
        );
        let members = super::tests::simple(&mut w, "", "", &anim);
        let f = write(&dir("cut"), name, &w.glb(&members));
        let mut scene = crate::scene::load_scene(&f).unwrap();
        scene.film = Some(FilmClock {
            shutter: FilmShutter::new(24.0, angle, position).unwrap(),
            frame_offset: 0.0,
        });
        let cam = scene.at_frame(frame).unwrap().camera;
        assert_eq!(cam.held_cuts().unwrap().len(), 1, "{name}");
        match cam.frame_table(64, 48) {
            Ok(FrameTable::Table {
                table,
                bound_px: Some(b),
                ..
            }) => {
                assert_eq!((table.len(), b), (1, 0.0), "{name}");
                assert_eq!(table.entries()[0].world_from_camera, at(x, 0.0), "{name}");
            }
            other => panic!("{name}: {other:?}"),
        }
    }
}
