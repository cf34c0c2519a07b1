//! Motion beyond one LINEAR node, against closed forms written out here: STEP holds and
//! jumps where the file says, CUBICSPLINE follows the Hermite curve with the file's
//! tangents at non-uniform spacing, animated ancestors and a non-similarity parent
//! compose as hand-multiplied matrices, and so does a camera's chain; a camera's STEP
//! cut inside a frame's shutter is refused naming the sampler.

use glam::{DMat4, DQuat, DVec3};

use super::fixture::GltfWriter;
use super::read_gltf;
use super::tests::{dir, simple, triangle, write, CAMERA};
use crate::transform_path::{MotionPiece, TransformPath};

/// One sampler's JSON over new accessors: key times, values of `ty` (`n` components),
/// `interp`.
fn sampler(w: &mut GltfWriter, times: &[f32], values: &[f32], ty: &str, interp: &str) -> String {
    let n = if ty == "VEC4" { 4 } else { 3 };
    let t = w.floats(times, "SCALAR", 1);
    let v = w.floats(values, ty, n);
    format!("{{\"input\": {t}, \"output\": {v}, \"interpolation\": \"{interp}\"}}")
}

/// One animation of `channels` ((sampler JSON, node, path)).
fn animation(channels: &[(String, usize, &str)]) -> String {
    let samplers: Vec<&str> = channels.iter().map(|c| c.0.as_str()).collect();
    let chans: Vec<String> = channels
        .iter()
        .enumerate()
        .map(|(i, (_, node, path))| {
            format!("{{\"sampler\": {i}, \"target\": {{\"node\": {node}, \"path\": \"{path}\"}}}}")
        })
        .collect();
    format!(
        ", \"animations\": [{{\"samplers\": [{}], \"channels\": [{}]}}]",
        samplers.join(", "),
        chans.join(", ")
    )
}

/// The motion of the first mesh of `members`, read from a `.glb`.
fn motion_of(name: &str, w: &GltfWriter, members: &str) -> TransformPath {
    let f = write(&dir("anim"), name, &w.glb(members));
    let shot = read_gltf(&f, None).unwrap();
    shot.meshes[0].motion.clone().expect("a moving mesh")
}

fn translation(x: f64, y: f64, z: f64) -> DMat4 {
    DMat4::from_translation(DVec3::new(x, y, z))
}

fn assert_close(got: DMat4, want: DMat4, tol: f64, what: &str) {
    assert!(got.abs_diff_eq(want, tol), "{what}: {got:?}\nwant {want:?}");
}

/// STEP translation keys x = 0, 3, 3, 5 at t = 0, 1, 2, 3 with a LINEAR scale 1 → 3 over
/// [0, 2]: the value is held until the next key, the path jumps at 1 and 3 only (the key
/// at 2 repeats its value), each window's piece reaches its left limit at the jump, and
/// the pieces are exact trs-slerp paths.
#[test]
fn step_holds_each_key_and_jumps_where_the_file_says() {
    let mut w = GltfWriter::new();
    let step = sampler(
        &mut w,
        &[0.0, 1.0, 2.0, 3.0],
        &[0.0, 0.0, 0.0, 3.0, 0.0, 0.0, 3.0, 0.0, 0.0, 5.0, 0.0, 0.0],
        "VEC3",
        "STEP",
    );
    let scale = sampler(
        &mut w,
        &[0.0, 2.0],
        &[1.0, 1.0, 1.0, 3.0, 3.0, 3.0],
        "VEC3",
        "LINEAR",
    );
    let anim = animation(&[(step, 0, "translation"), (scale, 0, "scale")]);
    let members = simple(&mut w, "", "", &anim);
    let path = motion_of("step.glb", &w, &members);
    assert_eq!(path.jump_times().collect::<Vec<_>>(), vec![1.0, 3.0]);
    let want = |x: f64, t: f64| {
        let s = 1.0 + t.clamp(0.0, 2.0);
        translation(x, 0.0, 0.0) * DMat4::from_scale(DVec3::splat(s))
    };
    for (t, x) in [
        (-1.0, 0.0),
        (0.0, 0.0),
        (0.5, 0.0),
        (0.999, 0.0),
        (1.0, 3.0),
        (1.5, 3.0),
        (2.0, 3.0),
        (2.5, 3.0),
        (3.0, 5.0),
        (4.0, 5.0),
    ] {
        assert_close(
            path.world_from_object(t),
            want(x, t),
            1e-12,
            &format!("t = {t}"),
        );
    }
    assert_eq!(
        path.windows(0.5, 3.5),
        vec![(0.5, 1.0), (1.0, 3.0), (3.0, 3.5)]
    );
    assert_eq!(path.windows(1.0, 2.5), vec![(1.0, 2.5)]);
    let left = crate::TimeSampled::sample(path.piece_at(0.5), 1.0).world_from_camera;
    assert_close(left, want(0.0, 1.0), 1e-12, "left limit at 1");
    assert!(path
        .pieces()
        .all(|(_, p)| matches!(p, MotionPiece::Keyed(k) if k.scheme() == crate::Scheme::TrsSlerp)));
}

/// The glTF 2.0 Appendix C Hermite, written out: p(s) = (2s³−3s²+1)p₀ + (s³−2s²+s)Δt·b₀
/// + (−2s³+3s²)p₁ + (s³−s²)Δt·a₁.
fn hermite_closed_form<V>(p0: V, b0: V, p1: V, a1: V, dt: f64, s: f64) -> V
where
    V: std::ops::Add<Output = V> + std::ops::Mul<f64, Output = V>,
{
    p0 * (2.0 * s.powi(3) - 3.0 * s * s + 1.0)
        + b0 * ((s.powi(3) - 2.0 * s * s + s) * dt)
        + p1 * (-2.0 * s.powi(3) + 3.0 * s * s)
        + a1 * ((s.powi(3) - s * s) * dt)
}

/// CUBICSPLINE translation and rotation at keys t = 0, 0.5, 2 (Δt = 0.5 then 1.5), each
/// key in-tangent, value, out-tangent: the path is the closed-form Hermite with the
/// file's tangents (rotation per component, then normalised), a chain piece.
#[test]
fn cubicspline_follows_the_hermite_curve_with_the_files_tangents() {
    let times = [0.0f32, 0.5, 2.0];
    // (a, v, b) per key, VEC3.
    let tr: [[f32; 3]; 9] = [
        [9.0, 9.0, 9.0],
        [0.0, 0.0, 0.0],
        [1.0, 0.5, 0.0],
        [2.0, 0.0, -1.0],
        [1.0, 1.0, 0.0],
        [-0.5, 0.25, 2.0],
        [0.0, 1.0, 0.0],
        [3.0, 0.0, 1.0],
        [7.0, 7.0, 7.0],
    ];
    let rot: [[f32; 4]; 9] = [
        [0.0; 4],
        [0.0, 0.0, 0.0, 1.0],
        [0.0, 0.5, 0.0, 0.0],
        [0.0, 0.25, 0.0, -0.125],
        [0.0, 0.6, 0.0, 0.8],
        [0.5, 0.0, 0.0, 0.0],
        [0.0, 0.0, 0.0, 0.5],
        [0.0, 0.0, 0.6, 0.8],
        [0.0; 4],
    ];
    let mut w = GltfWriter::new();
    let ts = sampler(&mut w, &times, tr.as_flattened(), "VEC3", "CUBICSPLINE");
    let rs = sampler(&mut w, &times, rot.as_flattened(), "VEC4", "CUBICSPLINE");
    let anim = animation(&[(ts, 0, "translation"), (rs, 0, "rotation")]);
    let members = simple(&mut w, "", "", &anim);
    let path = motion_of("cubic.glb", &w, &members);
    assert!(matches!(path.piece_at(1.0), MotionPiece::Chain(_)));
    let v3 = |k: usize| DVec3::from_array(tr[k].map(f64::from));
    let q4 = |k: usize| DQuat::from_array(rot[k].map(f64::from));
    for t in [0.0f64, 0.1, 0.25, 0.4, 0.5, 0.7, 1.0, 1.3, 1.9, 2.0, 2.5] {
        let (i, t0, t1) = if t < 0.5 {
            (0, 0.0, 0.5)
        } else {
            (1, 0.5, 2.0)
        };
        let (dt, s) = (t1 - t0, ((t - t0) / (t1 - t0)).min(1.0));
        let p = hermite_closed_form(
            v3(3 * i + 1),
            v3(3 * i + 2),
            v3(3 * i + 4),
            v3(3 * i + 3),
            dt,
            s,
        );
        let q = hermite_closed_form(
            q4(3 * i + 1).normalize(),
            q4(3 * i + 2),
            q4(3 * i + 4).normalize(),
            q4(3 * i + 3),
            dt,
            s,
        )
        .normalize();
        let want = DMat4::from_rotation_translation(q, p);
        assert_close(path.world_from_object(t), want, 1e-12, &format!("t = {t}"));
    }
}

/// Three animated levels: grandparent LINEAR translation (0 → (2,0,0) over [0, 1]),
/// parent LINEAR rotation about z (0 → 90° over [0, 2]) with a static translation
/// (0, 0, −4), child CUBICSPLINE scale (1 → 2 over [0.5, 1.5], zero tangents: the
/// smoothstep 1 + 3u² − 2u³). World = T_g(t)·T(0,0,−4)·R_z(45°·t)·S(t), multiplied by
/// hand; its key times are the union of the levels' (0, 0.5, 1, 1.5, 2).
#[test]
fn three_animated_levels_compose_as_the_hand_multiplied_product() {
    let mut w = GltfWriter::new();
    let (pos, idx) = triangle(&mut w);
    let h = std::f32::consts::FRAC_1_SQRT_2;
    let g = sampler(
        &mut w,
        &[0.0, 1.0],
        &[0.0, 0.0, 0.0, 2.0, 0.0, 0.0],
        "VEC3",
        "LINEAR",
    );
    let p = sampler(
        &mut w,
        &[0.0, 2.0],
        &[0.0, 0.0, 0.0, 1.0, 0.0, 0.0, h, h],
        "VEC4",
        "LINEAR",
    );
    let cubic = [[0.0; 3], [1.0; 3], [0.0; 3], [0.0; 3], [2.0; 3], [0.0; 3]].concat();
    let c = sampler(&mut w, &[0.5, 1.5], &cubic, "VEC3", "CUBICSPLINE");
    let anim = animation(&[(g, 0, "translation"), (p, 1, "rotation"), (c, 2, "scale")]);
    let members = format!(
        "\"scenes\": [{{\"nodes\": [0, 3]}}], \"nodes\": [{{\"children\": [1]}}, \
         {{\"translation\": [0.0, 0.0, -4.0], \"children\": [2]}}, {{\"mesh\": 0}}, \
         {{\"camera\": 0, \"translation\": [0.0, 0.0, 5.0]}}], \
         \"meshes\": [{{\"primitives\": [{{\"attributes\": {{\"POSITION\": {pos}}}, \"indices\": {idx}}}]}}], \
         {CAMERA}{anim}"
    );
    let path = motion_of("three.glb", &w, &members);
    let MotionPiece::Chain(chain) = path.piece_at(0.0) else {
        panic!("a chain piece")
    };
    assert_eq!(chain.key_times(), vec![0.0, 0.5, 1.0, 1.5, 2.0]);
    assert_eq!(
        crate::TimeSampled::key_times_in(chain, 0.2, 1.2),
        vec![0.5, 1.0]
    );
    for t in [-0.5f64, 0.0, 0.3, 0.5, 0.8, 1.0, 1.25, 1.5, 1.8, 2.0, 3.0] {
        let tg = translation(2.0 * t.clamp(0.0, 1.0), 0.0, 0.0);
        let r = DMat4::from_rotation_z(std::f64::consts::FRAC_PI_4 * t.clamp(0.0, 2.0));
        let u: f64 = (t - 0.5).clamp(0.0, 1.0);
        let s = DMat4::from_scale(DVec3::splat(1.0 + 3.0 * u * u - 2.0 * u * u * u));
        let want = tg * translation(0.0, 0.0, -4.0) * r * s;
        assert_close(path.world_from_object(t), want, 1e-7, &format!("t = {t}"));
    }
}

/// A LINEAR node under a static parent that scales unevenly, S(1, 2, 1): the product
/// S·R_z(90°·t) is no trs-slerp path (its polar factor is not R_z), so it is a chain
/// piece, equal to the hand product at every t.
#[test]
fn a_non_similarity_parent_composes_exactly() {
    let mut w = GltfWriter::new();
    let (pos, idx) = triangle(&mut w);
    let h = std::f32::consts::FRAC_1_SQRT_2;
    let r = sampler(
        &mut w,
        &[0.0, 1.0],
        &[0.0, 0.0, 0.0, 1.0, 0.0, 0.0, h, h],
        "VEC4",
        "LINEAR",
    );
    let anim = animation(&[(r, 1, "rotation")]);
    let members = format!(
        "\"scenes\": [{{\"nodes\": [0, 2]}}], \"nodes\": [{{\"scale\": [1.0, 2.0, 1.0], \"children\": [1]}}, \
         {{\"mesh\": 0}}, {{\"camera\": 0, \"translation\": [0.0, 0.0, 5.0]}}], \
         \"meshes\": [{{\"primitives\": [{{\"attributes\": {{\"POSITION\": {pos}}}, \"indices\": {idx}}}]}}], \
         {CAMERA}{anim}"
    );
    let path = motion_of("shear.glb", &w, &members);
    assert!(matches!(path.piece_at(0.5), MotionPiece::Chain(_)));
    for t in [0.0, 0.25, 0.5, 0.75, 1.0] {
        let want = DMat4::from_scale(DVec3::new(1.0, 2.0, 1.0))
            * DMat4::from_rotation_z(std::f64::consts::FRAC_PI_2 * t);
        assert_close(path.world_from_object(t), want, 1e-7, &format!("t = {t}"));
    }
}

/// The Hermite value of glTF 2.0 Appendix C on [t₀, t₀ + h] at t, written out:
/// (2s³ − 3s² + 1)·v₀ + h·(s³ − 2s² + s)·b₀ + (−2s³ + 3s²)·v₁ + h·(s³ − s²)·a₁.
fn hermite(v0: DQuat, b0: DQuat, a1: DQuat, v1: DQuat, t0: f64, h: f64, t: f64) -> DQuat {
    let s = (t - t0) / h;
    let (s2, s3) = (s * s, s * s * s);
    v0 * (2.0 * s3 - 3.0 * s2 + 1.0)
        + b0 * (h * (s3 - 2.0 * s2 + s))
        + v1 * (-2.0 * s3 + 3.0 * s2)
        + a1 * (h * (s3 - s2))
}

/// A camera rig: the parent translates LINEAR x 0 → 2 over [0, 1], the camera node (at
/// z = 5 under it) rotates CUBICSPLINE about y over [0, 2] (keys identity and 90°, with
/// out-tangent b₀ and in-tangent a₁): the loaded scene's camera is T(2·min(t, 1), 0, 0)·
/// T(0, 0, 5)·R(q(t)/|q(t)|), q the Hermite sum by hand, at every t, held outside [0, 2].
#[test]
fn a_camera_rig_is_the_hand_multiplied_chain() {
    let mut w = GltfWriter::new();
    let (pos, idx) = triangle(&mut w);
    let tr = sampler(
        &mut w,
        &[0.0, 1.0],
        &[0.0, 0.0, 0.0, 2.0, 0.0, 0.0],
        "VEC3",
        "LINEAR",
    );
    let half = std::f32::consts::FRAC_1_SQRT_2;
    let rot = [
        [0.0, 0.0, 0.0, 0.0],
        [0.0, 0.0, 0.0, 1.0],
        [0.0, 0.6, 0.0, 0.0],
        [0.0, 0.4, 0.0, 0.0],
        [0.0, half, 0.0, half],
        [0.0, 0.0, 0.0, 0.0],
    ]
    .concat();
    let r = sampler(&mut w, &[0.0, 2.0], &rot, "VEC4", "CUBICSPLINE");
    let anim = animation(&[(tr, 0, "translation"), (r, 2, "rotation")]);
    let members = format!(
        "\"scenes\": [{{\"nodes\": [0, 1]}}], \"nodes\": [{{\"children\": [2]}}, {{\"mesh\": 0}}, \
         {{\"name\": \"Cam\", \"camera\": 0, \"translation\": [0.0, 0.0, 5.0]}}], \
         \"meshes\": [{{\"primitives\": [{{\"attributes\": {{\"POSITION\": {pos}}}, \"indices\": {idx}}}]}}], \
         {CAMERA}{anim}"
    );
    let f = write(&dir("anim-rig"), "rig.glb", &w.glb(&members));
    let scene = crate::scene::load_scene(&f).unwrap();
    let path = &scene.camera.path;
    assert!(path.chain().is_some());
    let h = f64::from(half);
    let (v0, v1) = (DQuat::IDENTITY, DQuat::from_xyzw(0.0, h, 0.0, h));
    let b0 = DQuat::from_xyzw(0.0, f64::from(0.6f32), 0.0, 0.0);
    let a1 = DQuat::from_xyzw(0.0, f64::from(0.4f32), 0.0, 0.0);
    let want = |t: f64| {
        let t = t.clamp(0.0, 2.0);
        let q = hermite(v0, b0, a1, v1, 0.0, 2.0, t);
        translation(2.0 * t.min(1.0), 0.0, 0.0)
            * translation(0.0, 0.0, 5.0)
            * DMat4::from_quat(q / q.length())
    };
    for t in [-1.0, 0.0, 0.3, 0.5, 0.9, 1.0, 1.4, 1.75, 2.0, 3.0] {
        assert_close(
            path.world_from_camera(t),
            want(t),
            1e-6,
            &format!("t = {t}"),
        );
    }
    let times: Vec<f64> = path.keys().iter().map(|k| k.time).collect();
    assert_eq!(times, [0.0, 1.0, 2.0]);
    assert!(!path.is_static());
    // The keyed trs-slerp between the keys is not the chain: at t = 1.4 the rotation's
    // Hermite sum is off the slerp, so the chain is what is sampled.
    let slerp = crate::CameraPath::new(crate::Scheme::TrsSlerp, path.keys().to_vec()).unwrap();
    assert!(!slerp.world_from_camera(1.4).abs_diff_eq(want(1.4), 1e-4));
    // Equality sees the chain; `--scheme trs-slerp` keeps it, another scheme drops it.
    assert!(slerp != *path);
    assert!(path.with_scheme(crate::Scheme::TrsSlerp).unwrap() == *path);
    let screw = path.with_scheme(crate::Scheme::Screw).unwrap();
    assert!(screw.chain().is_none() && screw.scheme() == crate::Scheme::Screw);
}

/// STEP translation keys x = 0, 1, 2 at 0, 1.5/24 and 3.1/24 s on the camera node:
/// frames 1 and 2 (24 fps, 180°, centred: [(f − ¼)/24, (f + ¼)/24]) see x = 0 and 1
/// and table; frame 3 holds the jump at 3.1/24 and is refused naming the sampler; the
/// glTF camera's `lookup = exact` is refused naming the camera.
#[test]
fn a_step_camera_cuts_between_frames_only() {
    let mut w = GltfWriter::new();
    let (t1, t2) = (1.5f32 / 24.0, 3.1f32 / 24.0);
    let s = sampler(
        &mut w,
        &[0.0, t1, t2],
        &[0.0, 0.0, 5.0, 1.0, 0.0, 5.0, 2.0, 0.0, 5.0],
        "VEC3",
        "STEP",
    );
    let anim = animation(&[(s, 1, "translation")]);
    let members = simple(&mut w, "", "", &anim);
    let f = write(&dir("anim-step-camera"), "step.glb", &w.glb(&members));
    let scene = crate::scene::load_scene(&f).unwrap();
    for (frame, x) in [(1, 0.0), (2, 1.0)] {
        let at = scene.at_frame(frame).unwrap();
        let mid = 0.5 * (at.camera.shutter.open + at.camera.shutter.close);
        assert_close(
            at.camera.path.world_from_camera(mid),
            translation(x, 0.0, 5.0),
            0.0,
            &format!("frame {frame}"),
        );
        at.camera.frame_table(64, 48).unwrap();
    }
    let at = scene.at_frame(3).unwrap();
    match at.camera.frame_table(64, 48) {
        Err(crate::PathError::CameraJumpInShutter { sampler, time, .. }) => {
            assert_eq!(sampler, "animations[0].samplers[0]");
            assert_eq!(time, f64::from(t2));
        }
        other => panic!("frame 3: {other:?}"),
    }
    let mut exact = scene.at_frame(1).unwrap().camera;
    exact.lookup = crate::Lookup::Exact;
    match exact.frame_table(64, 48) {
        Err(e @ crate::PathError::ExactChain { .. }) => {
            assert!(e.to_string().contains("cameras[0] (node \"Cam\")"), "{e}");
        }
        other => panic!("exact: {other:?}"),
    }
}
