//! Moving meshes on the GPU (lavapipe), issue 10: every primary ray's hit against the
//! brute-force f64 oracle at the ray's time, the GPU image against the CPU reference
//! within the tolerances of `gpu_render.rs`, with nearest and linear object tables.

mod gpu_common;
mod moving_common;

use gpu_common::{assert_images_close, render_cpu, render_gpu, same_primitive_fraction};
use moving_common::{oracle, scene, THREE_MOVERS};
use shutter_render::{FrameCamera, Scene};

/// The GPU's sample-0 hits equal the oracle's for ≥ 99.9% of the pixels on a scene with
/// a translating, a spinning (360° in four keys) and a scaling teapot sharing one tree.
#[test]
fn gpu_primary_hits_match_a_brute_force_oracle_at_each_rays_time() {
    let desc = scene(THREE_MOVERS);
    let s = &desc.image;
    let scene = Scene::load(&desc).unwrap();
    let camera = FrameCamera::new(&desc.camera, s.width, s.height).unwrap();
    let image = render_gpu(&scene, &camera, s);
    let v = oracle(&desc, &scene, &camera, &image, 3 * 992);
    let fraction = v.same as f64 / v.pixels as f64;
    let control = v.same_at_open as f64 / v.pixels as f64;
    eprintln!(
        "GPU: same primitive {} of {} ({fraction:.5}); {} on movers; {control:.5} with the meshes at the opening",
        v.same, v.pixels, v.moving_hits
    );
    assert!(v.moving_hits > v.pixels / 20, "the movers cover too little");
    assert!(fraction >= 0.999, "{fraction}");
    assert!(control < 0.99, "{control}");
}

/// The GPU render of moving meshes (shaded: sun shadows at the ray's time, normals of
/// the moving triangles) equals the CPU reference, for both table lookups.
#[test]
fn gpu_equals_cpu_for_moving_meshes() {
    for lookup in ["nearest", "linear"] {
        let text = THREE_MOVERS.replace("spp = 1", "spp = 4").replace(
            "shutter = [0.0, 1.0]",
            &format!("shutter = [0.0, 1.0]\nlookup = \"{lookup}\"\ntable = 5"),
        );
        let desc = scene(&text);
        let s = &desc.image;
        let scene = Scene::load(&desc).unwrap();
        let camera = FrameCamera::new(&desc.camera, s.width, s.height).unwrap();
        let gpu = render_gpu(&scene, &camera, s);
        let cpu = render_cpu(&scene, &camera, s);
        let same = same_primitive_fraction(&gpu, &cpu);
        eprintln!("{lookup}: same primitive {same:.5}");
        assert!(same >= 0.999, "{lookup}: {same}");
        assert_images_close(
            &format!("gpu-vs-cpu-moving-{lookup}"),
            &gpu,
            &cpu,
            2e-3,
            0.01,
            0.005,
        );
    }
}
