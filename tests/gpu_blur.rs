//! Motion blur on lavapipe: a static camera is sharp; the lab's shift and roll smear a
//! small bright square along the path that each scheme predicts.
//!
//! The prediction projects the square's centre through `CameraPath::sample(t)` (shutter-core,
//! f64) at 400 times; every lit pixel must lie within a pixel (plus the square's own
//! half-diagonal and the pixel's) of that polyline, and the polyline must be covered.

mod gpu_common;

use glam::{DMat3, DVec2, DVec3};
use gpu_common::*;
use shutter_core::scene::TableSize;
use shutter_core::{CameraPath, Key, Lookup, Scheme, Shutter, TimeWarp};
use shutter_render::{FrameCamera, Image, Lighting, Material, Scene};

const W: u32 = 128;
const H: u32 = 96;
const SPP: u32 = 128;
/// The bright square's centre and half-size (world units; ≈ 0.8 px at the camera's distance).
const FEATURE: DVec3 = DVec3::new(1.5, 0.2, 4.0);
const HALF: f64 = 0.025;
/// A lit pixel has at least this much radiance (emission 4, so ≥ 1 sample in 128 counts).
const LIT: f32 = 0.02;
/// "Within a pixel": slack beyond the square's and the pixel's own half-diagonals.
const SLACK_PX: f64 = 1.0;

fn feature_scene(origin: DVec3) -> Scene {
    let tris = quad(
        FEATURE - DVec3::new(HALF, HALF, 0.0),
        DVec3::X * (2.0 * HALF),
        DVec3::Y * (2.0 * HALF),
    );
    let mats = vec![Material {
        albedo: DVec3::ZERO,
        emission: DVec3::splat(4.0),
    }];
    Scene::from_triangles(&tris, &[0, 0], &mats, &Lighting::default(), origin).unwrap()
}

/// Raster position of world point `p` seen by the camera at time t, as the renderer's
/// ray model defines it: direction normalize(M₃·d_camera) from the eye.
fn project(path: &CameraPath, t: f64, p: DVec3) -> Option<DVec2> {
    let s = path.sample(t);
    let m = s.world_from_camera;
    let eye = m.w_axis.truncate();
    let m3 = DMat3::from_mat4(m);
    let dc = m3.inverse() * (p - eye);
    if dc.z >= 0.0 {
        return None;
    }
    let tan_half = (s.fov_deg.to_radians() * 0.5).tan();
    let aspect = f64::from(W) / f64::from(H);
    let ndc = DVec2::new(-dc.x / dc.z, -dc.y / dc.z);
    Some(DVec2::new(
        (ndc.x / (tan_half * aspect) + 1.0) * f64::from(W) / 2.0,
        (1.0 - ndc.y / tan_half) * f64::from(H) / 2.0,
    ))
}

fn predicted(scheme: Scheme, keys: &[Key], (open, close): (f64, f64)) -> Vec<DVec2> {
    let path = CameraPath::new(scheme, keys.to_vec()).unwrap();
    (0..=400)
        .map(|i| {
            let x = f64::from(i) / 400.0;
            project(&path, open * (1.0 - x) + close * x, FEATURE)
                .expect("feature in front of the camera")
        })
        .collect()
}

fn distance_to_polyline(p: DVec2, line: &[DVec2]) -> f64 {
    line.windows(2)
        .map(|w| {
            let (a, b) = (w[0], w[1]);
            let ab = b - a;
            let t = if ab.length_squared() > 0.0 {
                ((p - a).dot(ab) / ab.length_squared()).clamp(0.0, 1.0)
            } else {
                0.0
            };
            (a + ab * t - p).length()
        })
        .fold(f64::INFINITY, f64::min)
}

fn lit_pixels(img: &Image) -> Vec<DVec2> {
    (0..img.rgb.len())
        .filter(|&i| img.rgb[i][0] >= LIT)
        .map(|i| {
            DVec2::new(
                (i % img.width as usize) as f64 + 0.5,
                (i / img.width as usize) as f64 + 0.5,
            )
        })
        .collect()
}

/// Half-size of the square in pixels at the feature's distance (≈ constant here).
fn half_px(keys: &[Key]) -> f64 {
    let path = CameraPath::new(Scheme::MatrixLerp, keys.to_vec()).unwrap();
    let a = project(&path, 0.0, FEATURE).unwrap();
    let b = project(&path, 0.0, FEATURE + DVec3::X * HALF).unwrap();
    (b - a).length()
}

fn check_streak(name: &str, scheme: Scheme, lookup: Lookup, keys: Vec<Key>, shutter: (f64, f64)) {
    let mut desc = camera_desc(scheme, keys.clone(), lookup, TableSize::Fixed(256));
    desc.shutter.open = shutter.0;
    desc.shutter.close = shutter.1;
    let camera = FrameCamera::new(&desc, W, H).unwrap();
    let scene = feature_scene(camera.origin());
    let img = render_gpu(&scene, &camera, &settings(W, H, SPP));
    let line = predicted(scheme, &keys, shutter);
    let lit = lit_pixels(&img);
    let tol =
        half_px(&keys) * std::f64::consts::SQRT_2 + std::f64::consts::FRAC_1_SQRT_2 + SLACK_PX;
    let fail = |why: String| -> ! {
        let d = output_dir();
        shutter_render::write_image(&img, &d.join(format!("{name}-actual.png"))).unwrap();
        let mut expected = img.clone();
        expected.rgb.iter_mut().for_each(|p| *p = [0.0; 3]);
        for p in &line {
            let (x, y) = (p.x.floor() as i64, p.y.floor() as i64);
            if (0..i64::from(W)).contains(&x) && (0..i64::from(H)).contains(&y) {
                expected.rgb[(y * i64::from(W) + x) as usize] = [1.0; 3];
            }
        }
        shutter_render::write_image(&expected, &d.join(format!("{name}-expected.png"))).unwrap();
        let diff = Image {
            rgb: img
                .rgb
                .iter()
                .zip(&expected.rgb)
                .map(|(a, b)| [a[0].min(1.0), b[0], 0.0])
                .collect(),
            ..img.clone()
        };
        shutter_render::write_image(&diff, &d.join(format!("{name}-difference.png"))).unwrap();
        panic!("{name}: {why} (artefacts in {})", d.display());
    };
    let length: f64 = line.windows(2).map(|w| (w[1] - w[0]).length()).sum();
    eprintln!(
        "{name}: streak {length:.1} px from {} to {}, {} lit pixels",
        line[0],
        line[400],
        lit.len()
    );
    if lit.len() < 3 {
        fail(format!("only {} lit pixels", lit.len()));
    }
    // Every lit pixel is on the predicted streak.
    for p in &lit {
        let d = distance_to_polyline(*p, &line);
        if d > tol {
            fail(format!(
                "lit pixel {p} is {d:.2} px from the predicted path (tolerance {tol:.2})"
            ));
        }
    }
    // The predicted streak is covered: a lit pixel within a pixel of every predicted point.
    for (i, q) in line.iter().enumerate() {
        let d = lit
            .iter()
            .map(|p| (*p - *q).length())
            .fold(f64::INFINITY, f64::min);
        if d > 1.5 {
            fail(format!(
                "predicted point {i}/400 at {q} has no lit pixel within 1.5 px (nearest {d:.2})"
            ));
        }
    }
    // The test discriminates: where another scheme's streak runs elsewhere (its polyline,
    // as a set, is more than 1.5 px from this one's somewhere: timing alone does not
    // count), the image's radiance lies closer to this scheme's path than to
    // the other's (radiance-weighted mean distance), and where it runs far elsewhere
    // (3 tolerances), some lit pixel is off the other's path.
    let weighted_mean = |line: &[DVec2]| {
        let (mut sum, mut weight) = (0.0, 0.0);
        for (i, p) in img.rgb.iter().enumerate() {
            if p[0] >= LIT {
                let c = DVec2::new((i % W as usize) as f64 + 0.5, (i / W as usize) as f64 + 0.5);
                sum += f64::from(p[0]) * distance_to_polyline(c, line);
                weight += f64::from(p[0]);
            }
        }
        sum / weight
    };
    let own = weighted_mean(&line);
    for other in Scheme::ALL {
        let o = predicted(other, &keys, shutter);
        let dev = o
            .iter()
            .map(|q| distance_to_polyline(*q, &line))
            .fold(0.0, f64::max);
        if dev > 1.5 {
            let theirs = weighted_mean(&o);
            eprintln!("{name}: {other} deviates up to {dev:.2} px; mean distance {own:.3} px to own path, {theirs:.3} px to {other}'s");
            if own.is_nan() || own >= theirs {
                fail(format!("the streak is as close to {other}'s path ({theirs:.3} px) as to {scheme}'s ({own:.3} px)"));
            }
        }
        if dev > 3.0 * tol {
            let off = lit
                .iter()
                .map(|p| distance_to_polyline(*p, &o))
                .fold(0.0, f64::max);
            assert!(off > tol, "{name}: the streak also fits {other}'s path");
        }
    }
}

macro_rules! streak_tests {
    ($($test:ident: $scheme:expr, $lookup:expr, $keys:expr $(, $shutter:expr)?;)*) => {$(
        #[test]
        fn $test() {
            #[allow(unused_mut, unused_assignments)]
            let mut shutter = (0.0, 1.0);
            $(shutter = $shutter;)?
            check_streak(stringify!($test), $scheme, $lookup, $keys, shutter);
        }
    )*};
}

streak_tests! {
    shift_matrix_lerp_linear: Scheme::MatrixLerp, Lookup::Linear, shift_keys();
    shift_matrix_lerp_exact: Scheme::MatrixLerp, Lookup::Exact, shift_keys();
    shift_lookat_lerp_linear: Scheme::LookAtLerp, Lookup::Linear, shift_keys();
    shift_lookat_lerp_exact: Scheme::LookAtLerp, Lookup::Exact, shift_keys();
    shift_trs_slerp_linear: Scheme::TrsSlerp, Lookup::Linear, shift_keys();
    shift_trs_slerp_exact: Scheme::TrsSlerp, Lookup::Exact, shift_keys();
    shift_trs_slerp_nearest: Scheme::TrsSlerp, Lookup::Nearest, shift_keys();
    shift_alexa_linear: Scheme::Alexa, Lookup::Linear, shift_keys();
    shift_alexa_local_linear: Scheme::AlexaLocal, Lookup::Linear, shift_keys();
    shift_screw_linear: Scheme::Screw, Lookup::Linear, shift_keys();
    roll_matrix_lerp_linear: Scheme::MatrixLerp, Lookup::Linear, roll_keys();
    roll_matrix_lerp_exact: Scheme::MatrixLerp, Lookup::Exact, roll_keys();
    roll_lookat_lerp_linear: Scheme::LookAtLerp, Lookup::Linear, roll_keys();
    roll_lookat_lerp_exact: Scheme::LookAtLerp, Lookup::Exact, roll_keys();
    roll_trs_slerp_linear: Scheme::TrsSlerp, Lookup::Linear, roll_keys();
    roll_trs_slerp_exact: Scheme::TrsSlerp, Lookup::Exact, roll_keys();
    roll_alexa_linear: Scheme::Alexa, Lookup::Linear, roll_keys();
    roll_alexa_local_linear: Scheme::AlexaLocal, Lookup::Linear, roll_keys();
    roll_screw_linear: Scheme::Screw, Lookup::Linear, roll_keys();
    // Part of the shutter: the schemes' different timing along the shift becomes a
    // different place.
    shift_part_matrix_lerp_exact: Scheme::MatrixLerp, Lookup::Exact, shift_keys(), (0.3, 0.45);
    shift_part_lookat_lerp_exact: Scheme::LookAtLerp, Lookup::Exact, shift_keys(), (0.3, 0.45);
    shift_part_trs_slerp_exact: Scheme::TrsSlerp, Lookup::Exact, shift_keys(), (0.3, 0.45);
    shift_part_trs_slerp_linear: Scheme::TrsSlerp, Lookup::Linear, shift_keys(), (0.3, 0.45);
    shift_part_screw_linear: Scheme::Screw, Lookup::Linear, shift_keys(), (0.3, 0.45);
}

/// A static camera: the image over the whole shutter equals the image at one time, the
/// square stays a sharp ≈ 2 px spot where the keys put it, and a moving camera differs.
#[test]
fn static_camera_is_sharp() {
    let still = |eye: DVec3| {
        vec![
            key(0.0, eye, DVec3::ZERO, DVec3::Y, 40.0),
            key(1.0, eye, DVec3::ZERO, DVec3::Y, 40.0),
        ]
    };
    let keys = still(DVec3::new(1.0, 1.0, 8.0));
    let mut whole = camera_desc(
        Scheme::TrsSlerp,
        keys.clone(),
        Lookup::Exact,
        TableSize::Fixed(64),
    );
    let mut instant = whole.clone();
    instant.shutter = Shutter {
        open: 0.5,
        close: 0.5,
        warp: TimeWarp::Linear,
    };
    whole.shutter.warp = TimeWarp::Smoothstep;
    let cam_whole = FrameCamera::new(&whole, W, H).unwrap();
    let cam_instant = FrameCamera::new(&instant, W, H).unwrap();
    assert_eq!(cam_whole.table_len(), 1, "a static path needs one entry");
    let scene = feature_scene(cam_whole.origin());
    let s = settings(W, H, 32);
    let a = render_gpu(&scene, &cam_whole, &s);
    let b = render_gpu(&scene, &cam_instant, &s);
    if a.rgb != b.rgb {
        write_artefacts("static-camera", &a, &b);
        panic!("a static camera's image depends on the shutter");
    }
    let lit = lit_pixels(&a);
    let centre = project(cam_whole.path(), 0.0, FEATURE).unwrap();
    let tol = half_px(&keys) * std::f64::consts::SQRT_2 + std::f64::consts::FRAC_1_SQRT_2 + 0.01;
    assert!(
        !lit.is_empty() && lit.len() <= 9,
        "{} lit pixels",
        lit.len()
    );
    for p in &lit {
        assert!(
            (*p - centre).length() <= tol,
            "lit pixel {p} is {} px from {centre}",
            (*p - centre).length()
        );
    }
    let moving = FrameCamera::new(
        &camera_desc(
            Scheme::TrsSlerp,
            shift_keys(),
            Lookup::Exact,
            TableSize::Fixed(64),
        ),
        W,
        H,
    )
    .unwrap();
    let c = render_gpu(&feature_scene(moving.origin()), &moving, &s);
    assert!(
        lit_pixels(&c).len() > 3 * lit.len(),
        "the shift should smear the square"
    );
}
