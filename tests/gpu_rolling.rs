//! The rolling shutter on lavapipe and on the CPU reference: under a horizontal truck a
//! vertical emissive bar renders slanted by the closed-form angle; a static camera is
//! unchanged by the readout; the GPU agrees with the CPU.
//!
//! Closed form. The camera at (x_c(t), 0, Z) looks down −z at a bar on x = 0, z = 0;
//! x_c(t) = −½ + t over the shutter [0, 1] (D = 1). With f = (H/2)/tan(fov/2) pixels, the
//! bar's raster x at time t is W/2 − f·x_c(t)/Z. Sensor row k is open over
//! [k·r/H, k·r/H + 1 − r] (readout r), so the bar's streak in that row is centred at its
//! mid-time t̄ₖ = k·r/H + (1 − r)/2: x̄ₖ = W/2 − f·(t̄ₖ − ½)/Z, a straight line whose slope
//! is −f·r/(Z·H) pixels per row, i.e. slanted by atan(f·r/(Z·H)) from the vertical.

mod gpu_common;

use glam::DVec3;
use gpu_common::*;
use shutter_core::rolling::{RollingShutter, RowDirection};
use shutter_core::scene::{CameraDesc, TableSize};
use shutter_core::{Lookup, Scheme};
use shutter_render::{FrameCamera, Image, Lighting, Material, Scene};

const W: u32 = 96;
const H: u32 = 96;
const SPP: u32 = 256;
const Z: f64 = 5.0;
const FOV: f64 = 40.0;

fn truck(rolling: RollingShutter) -> CameraDesc {
    let eye = |x: f64| DVec3::new(x, 0.0, Z);
    let keys = vec![
        key(0.0, eye(-0.5), eye(-0.5) - DVec3::Z, DVec3::Y, FOV),
        key(1.0, eye(0.5), eye(0.5) - DVec3::Z, DVec3::Y, FOV),
    ];
    CameraDesc {
        rolling,
        ..camera_desc(Scheme::TrsSlerp, keys, Lookup::Linear, TableSize::Auto)
    }
}

/// A bar 0.02 wide and 6 tall on x = 0 (taller than the view), emission 4.
fn bar_scene(origin: DVec3) -> Scene {
    let tris = quad(
        DVec3::new(-0.01, -3.0, 0.0),
        DVec3::X * 0.02,
        DVec3::Y * 6.0,
    );
    let mats = vec![Material {
        albedo: DVec3::ZERO,
        emission: DVec3::splat(4.0),
    }];
    Scene::from_triangles(&tris, &[0, 0], &mats, &Lighting::default(), origin).unwrap()
}

fn render(desc: &CameraDesc, gpu: bool) -> Image {
    let camera = FrameCamera::new(desc, W, H).unwrap();
    let scene = bar_scene(desc.render_origin());
    let s = settings(W, H, SPP);
    if gpu {
        render_gpu(&scene, &camera, &s)
    } else {
        render_cpu(&scene, &camera, &s)
    }
}

/// The radiance-weighted mean raster x (pixel centres) of each row.
fn centroids(img: &Image) -> Vec<f64> {
    (0..img.height)
        .map(|y| {
            let (mut sum, mut weight) = (0.0, 0.0);
            for x in 0..img.width {
                let v = f64::from(img.rgb[(y * img.width + x) as usize][0]);
                sum += (f64::from(x) + 0.5) * v;
                weight += v;
            }
            assert!(weight > 0.0, "row {y} sees no bar");
            sum / weight
        })
        .collect()
}

/// Least-squares slope of the centroids against the row.
fn slope(c: &[f64]) -> f64 {
    let n = c.len() as f64;
    let my = (n - 1.0) / 2.0;
    let mx = c.iter().sum::<f64>() / n;
    let (mut sxy, mut syy) = (0.0, 0.0);
    for (y, x) in c.iter().enumerate() {
        let dy = y as f64 - my;
        sxy += dy * (x - mx);
        syy += dy * dy;
    }
    sxy / syy
}

fn check_slant(readout: f64, direction: RowDirection, gpu: bool) {
    let desc = truck(RollingShutter::new(readout, direction).unwrap());
    let img = render(&desc, gpu);
    let c = centroids(&img);
    let f = f64::from(H) / 2.0 / (FOV.to_radians() / 2.0).tan();
    let rows = f64::from(H);
    let want = |y: usize| {
        let k = match direction {
            RowDirection::TopDown => y as f64,
            RowDirection::BottomUp => rows - 1.0 - y as f64,
        };
        let mid = k * readout / rows + (1.0 - readout) / 2.0;
        f64::from(W) / 2.0 - f * (mid - 0.5) / Z
    };
    let worst = (0..c.len())
        .map(|y| (c[y] - want(y)).abs())
        .fold(0.0, f64::max);
    let sign = if direction == RowDirection::TopDown {
        -1.0
    } else {
        1.0
    };
    let want_slope = sign * f * readout / (Z * rows);
    let got = slope(&c);
    eprintln!(
        "readout {readout} {direction} gpu={gpu}: slant {:.3}° (closed form {:.3}°), worst row {worst:.3} px",
        got.atan().to_degrees(),
        want_slope.atan().to_degrees()
    );
    // One row's centroid carries the sampling noise of its streak, (1 − r)·f/Z px long.
    let streak = (1.0 - readout) * f / Z;
    assert!(
        worst < 0.5 + 0.1 * streak,
        "a row's streak is {worst} px from the closed form"
    );
    // The slant: within a pixel over the image's height.
    assert!(
        (got - want_slope).abs() * rows < 1.0,
        "slope {got} px/row, closed form {want_slope}"
    );
}

#[test]
fn a_vertical_bar_slants_by_the_closed_form_angle() {
    check_slant(0.5, RowDirection::TopDown, false);
    check_slant(0.5, RowDirection::BottomUp, false);
    check_slant(0.0, RowDirection::TopDown, false);
    check_slant(0.8, RowDirection::TopDown, true);
}

/// A static camera: the readout changes nothing, bit for bit.
#[test]
fn a_static_camera_is_unchanged() {
    let eye = DVec3::new(0.3, 0.0, Z);
    let keys = vec![
        key(0.0, eye, DVec3::ZERO, DVec3::Y, FOV),
        key(1.0, eye, DVec3::ZERO, DVec3::Y, FOV),
    ];
    let global = camera_desc(Scheme::Cubic, keys, Lookup::Linear, TableSize::Auto);
    let rolling = CameraDesc {
        rolling: RollingShutter::new(0.6, RowDirection::BottomUp).unwrap(),
        ..global.clone()
    };
    for gpu in [false, true] {
        let (a, b) = (render(&global, gpu), render(&rolling, gpu));
        assert_eq!(a.rgb, b.rgb, "gpu={gpu}");
        assert_eq!(a.primitive, b.primitive, "gpu={gpu}");
    }
}

/// The GPU and the CPU reference agree under a rolling shutter.
#[test]
fn gpu_agrees_with_the_cpu_reference() {
    for direction in RowDirection::ALL {
        let desc = truck(RollingShutter::new(0.3, direction).unwrap());
        let (g, c) = (render(&desc, true), render(&desc, false));
        assert_images_close(&format!("rolling-{direction}"), &g, &c, 2e-3, 0.01, 0.005);
    }
}
