//! The CPU reference: the same camera ([`CameraTwin`]), samples and shading as the
//! shader, on obvhs's CPU traversal, rows in parallel on rayon. The twin of
//! `shaders/shade.wgsl` and `shaders/traverse.wgsl`'s triangle test.

use std::sync::atomic::{AtomicU64, Ordering};
use std::time::Duration;

use glam::{UVec2, Vec3, Vec3A};
use obvhs::cwbvh::CwBvh;
use obvhs::ray::Ray;
use rayon::prelude::*;

use crate::error::RenderError;
use crate::image::Image;
use crate::instance::Instance;
use crate::job::RenderJob;
use crate::layout::{
    AreaLight, RenderMode, TraceHit, TraceRay, Triangle, LIGHT_HIT_BIT, MATERIAL_INDEX_MASK, MISS,
    SINGLE_SIDED_BIT, TLAS_STATIC,
};
use crate::sampling::{sample_1d, sample_2d, DIM_LIGHT, DIM_PIXEL, DIM_TIME};
use crate::scene::Scene;
use crate::twin::{tan_half_fov, CameraTwin};

/// intersect_triangle of traverse.wgsl (Möller–Trumbore): t if 0 < t < tmax, else ∞.
/// A single-sided triangle ([`SINGLE_SIDED_BIT`]) seen from its back (det < 0: the ray
/// runs along e1 × e2) is not there.
#[inline]
pub(crate) fn intersect_triangle(tri: &Triangle, origin: Vec3, direction: Vec3, tmax: f32) -> f32 {
    let e1 = Vec3::from_array(tri.e1);
    let e2 = Vec3::from_array(tri.e2);
    let pvec = direction.cross(e2);
    let det = e1.dot(pvec);
    if det == 0.0 || (det < 0.0 && tri.material & SINGLE_SIDED_BIT != 0) {
        return f32::INFINITY;
    }
    let inv_det = 1.0 / det;
    let tvec = origin - Vec3::from_array(tri.v0);
    let u = tvec.dot(pvec) * inv_det;
    if !(0.0..=1.0).contains(&u) {
        return f32::INFINITY;
    }
    let qvec = tvec.cross(e1);
    let v = direction.dot(qvec) * inv_det;
    if v < 0.0 || u + v > 1.0 {
        return f32::INFINITY;
    }
    let t = e2.dot(qvec) * inv_det;
    if t > 0.0 && t < tmax {
        t
    } else {
        f32::INFINITY
    }
}

/// make_traversal_ray of traverse.wgsl: −0.0 components become +0.0.
#[inline]
fn clean_direction(d: Vec3) -> Vec3 {
    Vec3::new(
        if d.x == 0.0 { 0.0 } else { d.x },
        if d.y == 0.0 { 0.0 } else { d.y },
        if d.z == 0.0 { 0.0 } else { d.z },
    )
}

/// The obvhs ray of a query, as make_traversal_ray builds it; `None` for an empty tree.
#[inline(always)]
fn traversal_ray(bvh: &CwBvh, origin: Vec3, direction: Vec3, tmax: f32) -> Option<Ray> {
    if bvh.nodes.is_empty() {
        return None;
    }
    let d = clean_direction(direction);
    Some(Ray::new(Vec3A::from(origin), Vec3A::from(d), 0.0, tmax))
}

/// Closest hit in one tree: (t, slot) or (tmax, MISS). obvhs's `traverse!` written out
/// here (what `CwBvh::ray_traverse` does, step for step) so that it is inlined into
/// each [`row_tracer`] variant instead of being one baseline-compiled function.
#[inline(always)]
fn closest_in(
    bvh: &CwBvh,
    tris: &[Triangle],
    origin: Vec3,
    direction: Vec3,
    tmax: f32,
) -> (f32, u32) {
    let Some(mut ray) = traversal_ray(bvh, origin, direction, tmax) else {
        return (tmax, MISS);
    };
    let mut best = (tmax, MISS);
    let mut state = bvh.new_traversal(ray.direction);
    let mut node;
    obvhs::traverse!(
        bvh,
        node,
        state,
        node.intersect_ray(&ray, state.oct_inv4),
        {
            let t = intersect_triangle(
                &tris[state.primitive_id as usize],
                Vec3::from(ray.origin),
                Vec3::from(ray.direction),
                ray.tmax,
            );
            if t < ray.tmax {
                best = (t, state.primitive_id);
                ray.tmax = t;
            }
        }
    );
    best
}

/// Any hit before tmax in one tree: the first hit the traversal finds ends it (what
/// `CwBvh::ray_traverse_miss` does, written out like [`closest_in`]).
#[inline(always)]
fn any_in(bvh: &CwBvh, tris: &[Triangle], origin: Vec3, direction: Vec3, tmax: f32) -> (f32, u32) {
    let Some(ray) = traversal_ray(bvh, origin, direction, tmax) else {
        return (tmax, MISS);
    };
    let mut result = (tmax, MISS);
    let mut state = bvh.new_traversal(ray.direction);
    let mut node;
    'search: {
        obvhs::traverse!(
            bvh,
            node,
            state,
            node.intersect_ray(&ray, state.oct_inv4),
            {
                let t = intersect_triangle(
                    &tris[state.primitive_id as usize],
                    Vec3::from(ray.origin),
                    Vec3::from(ray.direction),
                    ray.tmax,
                );
                if t < ray.tmax {
                    result = (t, state.primitive_id);
                    break 'search;
                }
            }
        );
    }
    result
}

/// The ray in `inst`'s object space at shutter fraction `time` ([`crate::instance`]):
/// origin and direction by object_from_world, not renormalised.
#[inline(always)]
fn object_ray(inst: &Instance, origin: Vec3, direction: Vec3, time: f32) -> (Vec3, Vec3) {
    let (_, object_from_world) = inst.at(time);
    (
        object_from_world.transform_point3(origin),
        object_from_world.transform_vector3(direction),
    )
}

/// The hit in one leaf of the top level ([`crate::tlas`]): the static tree, or instance
/// `item` with the ray in its object space (none when `time` is outside the instance's
/// window); `any` for any hit rather than the closest.
#[inline(always)]
fn hit_in_leaf(
    scene: &Scene,
    item: u32,
    (origin, direction): (Vec3, Vec3),
    tmax: f32,
    time: f32,
    any: bool,
) -> (f32, u32) {
    let within = if any { any_in } else { closest_in };
    if item == TLAS_STATIC {
        return within(&scene.bvh, &scene.triangles, origin, direction, tmax);
    }
    let inst = &scene.instances[item as usize];
    if !inst.window.contains(time) {
        return (tmax, MISS);
    }
    let (o, d) = object_ray(inst, origin, direction, time);
    let blas = &scene.blases[inst.blas];
    let (t, slot) = within(&blas.bvh, &blas.triangles, o, d, tmax);
    (
        t,
        if slot == MISS {
            MISS
        } else {
            inst.slot_base + slot
        },
    )
}

/// Closest hit at shutter fraction `time`: (t, slot) or (tmax, MISS). The top level's
/// leaves in its walk's order (the static tree first); a nearer hit replaces the best
/// only when strictly nearer, so exact ties keep the earlier leaf's.
#[inline(always)]
pub(crate) fn closest_hit(
    scene: &Scene,
    origin: Vec3,
    direction: Vec3,
    tmax: f32,
    time: f32,
) -> (f32, u32) {
    let mut best = (tmax, MISS);
    let mut at = 0;
    while let Some(item) = scene.tlas.next_leaf(&mut at, origin, direction, best.0) {
        let hit = hit_in_leaf(scene, item, (origin, direction), best.0, time, false);
        if hit.1 != MISS {
            best = hit;
        }
    }
    best
}

/// Any hit before tmax at shutter fraction `time`.
#[inline(always)]
pub(crate) fn any_hit(
    scene: &Scene,
    origin: Vec3,
    direction: Vec3,
    tmax: f32,
    time: f32,
) -> (f32, u32) {
    let mut at = 0;
    while let Some(item) = scene.tlas.next_leaf(&mut at, origin, direction, tmax) {
        let found = hit_in_leaf(scene, item, (origin, direction), tmax, time, true);
        if found.1 != MISS {
            return found;
        }
    }
    (tmax, MISS)
}

/// The material index and the (unnormalised) world-space geometric normal of the
/// triangle in `slot`, at shutter fraction `time` for a moving instance.
#[inline(always)]
fn surface(scene: &Scene, slot: u32, time: f32) -> (u32, Vec3) {
    if let Some(tri) = scene.triangles.get(slot as usize) {
        return (
            tri.material & MATERIAL_INDEX_MASK,
            Vec3::from_array(tri.e1).cross(Vec3::from_array(tri.e2)),
        );
    }
    let inst = scene.instance_of(slot);
    let tri = &scene.blases[inst.blas].triangles[(slot - inst.slot_base) as usize];
    let (world_from_object, _) = inst.at(time);
    let e1 = world_from_object.transform_vector3(Vec3::from_array(tri.e1));
    let e2 = world_from_object.transform_vector3(Vec3::from_array(tri.e2));
    (inst.material, e1.cross(e2))
}

#[inline(always)]
fn intersect_light(l: &AreaLight, origin: Vec3, d: Vec3, tmax: f32) -> f32 {
    let n = Vec3::from_slice(&l.normal[..3]);
    let denom = n.dot(d);
    if denom >= 0.0 {
        return f32::INFINITY;
    }
    let corner = Vec3::from_array(l.corner);
    let t = (corner - origin).dot(n) / denom;
    if !(t > 0.0 && t < tmax) {
        return f32::INFINITY;
    }
    let q = origin + d * t - corner;
    let eu = Vec3::from_slice(&l.edge_u[..3]);
    let ev = Vec3::from_slice(&l.edge_v[..3]);
    let a = q.dot(eu) / eu.dot(eu);
    let b = q.dot(ev) / ev.dot(ev);
    if !(0.0..=1.0).contains(&a) || !(0.0..=1.0).contains(&b) {
        return f32::INFINITY;
    }
    t
}

fn shadow_offset(p: Vec3) -> f32 {
    1e-4 * (1.0 + p.abs().max_element())
}

/// The ray of one pixel sample: render-space origin and direction, and the warped
/// shutter fraction at which moving meshes are placed.
#[derive(Clone, Copy, Debug)]
pub(crate) struct SampleRay {
    /// Render-space origin.
    pub origin: Vec3,
    /// Direction.
    pub direction: Vec3,
    /// Shutter fraction in [0, 1] (the camera's lookup fraction).
    pub time: f32,
}

/// radiance of shade.wgsl: (rgb, t, primitive slot). Shadow rays share the ray's time.
#[inline(always)]
pub(crate) fn radiance(
    scene: &Scene,
    mode: RenderMode,
    seed: u32,
    ray: SampleRay,
    pixel: u32,
    index: u32,
) -> ([f32; 3], f32, u32) {
    let SampleRay {
        origin,
        direction,
        time,
    } = ray;
    let d = clean_direction(direction);
    let (mut t, primitive) = closest_hit(scene, origin, d, f32::INFINITY, time);
    let mut light_hit = MISS;
    for (k, l) in scene.lights.iter().enumerate() {
        let tl = intersect_light(l, origin, d, t);
        if tl < t {
            t = tl;
            light_hit = k as u32;
        }
    }
    if light_hit != MISS {
        let e = scene.lights[light_hit as usize].emission;
        return ([e[0], e[1], e[2]], t, LIGHT_HIT_BIT | light_hit);
    }
    if primitive == MISS {
        return (scene.sky.to_array(), f32::INFINITY, MISS);
    }
    let (material, n) = surface(scene, primitive, time);
    let material = &scene.materials[material as usize];
    let albedo = Vec3::from_slice(&material.albedo[..3]);
    let mut n = n.normalize();
    if n.dot(d) > 0.0 {
        n = -n;
    }
    if mode == RenderMode::Primary {
        return ((albedo * -n.dot(d)).to_array(), t, primitive);
    }
    let p = origin + d * t;
    let p_shadow = p + n * shadow_offset(p);
    let brdf = albedo * (1.0 / std::f32::consts::PI);
    let mut rgb = Vec3::from_slice(&material.emission[..3]);
    if let Some((sun_dir, irr)) = scene.sun {
        let cos_s = n.dot(sun_dir);
        if cos_s > 0.0 && any_hit(scene, p_shadow, sun_dir, f32::INFINITY, time).1 == MISS {
            rgb += brdf * irr * cos_s;
        }
    }
    for (k, l) in scene.lights.iter().enumerate() {
        let uv = sample_2d(pixel, index, DIM_LIGHT + 2 * k as u32, seed);
        let q = Vec3::from_array(l.corner)
            + Vec3::from_slice(&l.edge_u[..3]) * uv[0]
            + Vec3::from_slice(&l.edge_v[..3]) * uv[1];
        let w = q - p_shadow;
        let dist2 = w.dot(w);
        let dist = dist2.sqrt();
        let wi = w / dist;
        let cos_s = n.dot(wi);
        let cos_l = -Vec3::from_slice(&l.normal[..3]).dot(wi);
        if cos_s > 0.0
            && cos_l > 0.0
            && any_hit(scene, p_shadow, wi, dist * (1.0 - 1e-4), time).1 == MISS
        {
            rgb += brdf * Vec3::from_slice(&l.emission[..3]) * (cos_s * cos_l * l.area / dist2);
        }
    }
    (rgb.to_array(), t, primitive)
}

/// The last field of view's [`tan_half_fov`], by its bits: a pixel's samples mostly
/// share them (a table's fov blend rounds back to the key's fov for ~99% of fractions),
/// and `tanf` is a tenth of a camera ray's cost. Same input bits, same output bits.
#[derive(Clone, Copy, Default)]
struct TanMemo(Option<(u32, f32)>);

impl TanMemo {
    #[inline(always)]
    fn get(&mut self, fov_deg: f32) -> f32 {
        match self.0 {
            Some((bits, tan)) if bits == fov_deg.to_bits() => tan,
            _ => {
                let tan = tan_half_fov(fov_deg);
                self.0 = Some((fov_deg.to_bits(), tan));
                tan
            }
        }
    }
}

/// One pixel sample, as the `render` kernel computes it.
#[inline(always)]
fn pixel_sample(
    job: &RenderJob,
    cam: &CameraTwin,
    tan: &mut TanMemo,
    x: u32,
    y: u32,
    s: u32,
) -> ([f32; 3], f32, u32) {
    let settings = job.settings();
    let pixel = y.wrapping_mul(settings.width).wrapping_add(x);
    let jitter = sample_2d(pixel, s, DIM_PIXEL, settings.seed);
    let u = sample_1d(pixel, s, DIM_TIME, settings.seed);
    let time = cam.row_fraction(y, cam.warp(u));
    let (m, fov_deg) = cam.sample_row(u, y);
    let ray = cam.generate_ray_tan(
        [x as f32 + jitter[0], y as f32 + jitter[1]],
        m,
        tan.get(fov_deg),
        settings.width,
        settings.height,
    );
    radiance(
        job.scene(),
        job.mode(),
        settings.seed,
        SampleRay {
            origin: ray.origin,
            direction: ray.direction,
            time,
        },
        pixel,
        s,
    )
}

/// One pixel: (sum of the samples' rgb, sample 0's distance, sample 0's BVH slot). The
/// samples are summed in index order, as the GPU accumulates them.
#[inline(always)]
fn pixel(job: &RenderJob, cam: &CameraTwin, x: u32, y: u32) -> ([f32; 3], f32, u32) {
    let mut sum = [0.0f32; 3];
    let (mut depth, mut primitive) = (f32::INFINITY, MISS);
    let mut tan = TanMemo::default();
    for s in 0..job.settings().spp {
        let (c, t, p) = pixel_sample(job, cam, &mut tan, x, y, s);
        if s == 0 {
            sum = c;
            depth = t;
            primitive = p;
        } else {
            sum = [sum[0] + c[0], sum[1] + c[1], sum[2] + c[2]];
        }
    }
    (sum, depth, primitive)
}

/// One pixel of an image row: [`pixel`]'s (rgb sum, depth, slot).
type RowPixel = ([f32; 3], f32, u32);

/// Traces image row `y` into `row`, pixel by pixel. Inlined into each of
/// [`row_tracer`]'s variants so that the whole path below it (camera, traversal,
/// shading) is compiled for that variant's instruction set.
#[inline(always)]
fn trace_row(job: &RenderJob, cam: &CameraTwin, y: u32, row: &mut [RowPixel]) {
    for (x, out) in row.iter_mut().enumerate() {
        *out = pixel(job, cam, x as u32, y);
    }
}

/// [`trace_row`] compiled for x86-64-v3 (AVX2, FMA, BMI, LZCNT, POPCNT): the CWBVH
/// traversal's `count_ones` and `leading_zeros` become single instructions and the
/// SSE code gets VEX three-operand forms. The arithmetic is the same IEEE operations
/// in the same order (Rust never contracts a multiply and an add into an FMA), so
/// every pixel is bit-identical to the baseline build's.
///
/// # Safety
/// The CPU must support those features ([`row_tracer`] checks at run time).
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx,avx2,fma,bmi1,bmi2,lzcnt,popcnt")]
unsafe fn trace_row_x86_64_v3(job: &RenderJob, cam: &CameraTwin, y: u32, row: &mut [RowPixel]) {
    trace_row(job, cam, y, row);
}

/// The fastest [`trace_row`] this CPU runs (function multiversioning, chosen once a
/// render).
fn row_tracer() -> fn(&RenderJob, &CameraTwin, u32, &mut [RowPixel]) {
    #[cfg(target_arch = "x86_64")]
    {
        if std::arch::is_x86_feature_detected!("avx2")
            && std::arch::is_x86_feature_detected!("fma")
            && std::arch::is_x86_feature_detected!("bmi1")
            && std::arch::is_x86_feature_detected!("bmi2")
            && std::arch::is_x86_feature_detected!("lzcnt")
            && std::arch::is_x86_feature_detected!("popcnt")
        {
            return |job, cam, y, row| {
                // SAFETY: the features trace_row_x86_64_v3 is compiled for were
                // detected on this CPU just above.
                unsafe { trace_row_x86_64_v3(job, cam, y, row) }
            };
        }
    }
    |job, cam, y, row| trace_row(job, cam, y, row)
}

/// Render on the CPU: the oracle of the GPU path, and its fallback without an adapter.
/// Rows are traced in parallel on rayon's pool; a panicking row fails the render (it is
/// re-raised here) instead of leaving the progress loop waiting.
///
/// `progress(done, total)` counts pixel samples and runs on the caller's thread.
pub fn render_cpu(job: &RenderJob, progress: &mut dyn FnMut(u64, u64)) -> Image {
    let settings = *job.settings();
    let (w, h) = (settings.width as usize, settings.height as usize);
    let cam = CameraTwin::new(job.camera(), job.scene().origin());
    let total = job.total_samples();
    let done = AtomicU64::new(0);
    let mut pixels = vec![([0.0f32; 3], f32::INFINITY, MISS); w * h];
    std::thread::scope(|scope| {
        let worker = scope.spawn(|| {
            let trace = row_tracer();
            pixels.par_chunks_mut(w).enumerate().for_each(|(y, row)| {
                trace(job, &cam, y as u32, row);
                done.fetch_add(w as u64 * u64::from(settings.spp), Ordering::Relaxed);
            });
        });
        while !worker.is_finished() {
            progress(done.load(Ordering::Relaxed), total);
            std::thread::sleep(Duration::from_millis(20));
        }
        if let Err(panic) = worker.join() {
            std::panic::resume_unwind(panic);
        }
        progress(done.load(Ordering::Relaxed), total);
    });
    let inv = 1.0 / settings.spp as f32;
    let mut image = Image::empty(settings.width, settings.height);
    for (i, (sum, depth, primitive)) in pixels.into_iter().enumerate() {
        image.rgb[i] = [sum[0] * inv, sum[1] * inv, sum[2] * inv];
        image.depth[i] = depth;
        image.primitive[i] = job.scene().original_index(primitive);
    }
    image
}

/// The ray-list query on the CPU: closest (or any) hit of each render-space ray, moving
/// meshes placed at shutter fraction 0 (the ray list carries no time).
pub fn trace_rays_cpu(scene: &Scene, rays: &[TraceRay]) -> Vec<TraceHit> {
    rays.iter()
        .map(|r| {
            let o = Vec3::from_array(r.origin);
            let d = Vec3::from_array(r.direction);
            let (t, p) = if r.any_hit != 0 {
                any_hit(scene, o, d, r.tmax, 0.0)
            } else {
                closest_hit(scene, o, d, r.tmax, 0.0)
            };
            TraceHit {
                primitive: p,
                t,
                ..Default::default()
            }
        })
        .collect()
}

/// One pixel of [`render_cpu`]: (mean rgb, sample 0's distance, sample 0's input
/// triangle index), for spot checks of large GPU renders.
///
/// # Errors
/// `RenderError::Settings` for a pixel outside the image.
pub fn render_cpu_pixel(
    job: &RenderJob,
    x: u32,
    y: u32,
) -> Result<([f32; 3], f32, u32), RenderError> {
    let settings = job.settings();
    if x >= settings.width || y >= settings.height {
        return Err(RenderError::Settings(format!(
            "pixel ({x}, {y}) is outside {}×{}",
            settings.width, settings.height
        )));
    }
    let cam = CameraTwin::new(job.camera(), job.scene().origin());
    let (sum, depth, primitive) = pixel(job, &cam, x, y);
    let inv = 1.0 / settings.spp as f32;
    Ok((
        [sum[0] * inv, sum[1] * inv, sum[2] * inv],
        depth,
        job.scene().original_index(primitive),
    ))
}

#[cfg(test)]
mod tests {
    use std::sync::mpsc;
    use std::time::Duration;

    use glam::DVec3;
    use shutter_core::scene::{CameraDesc, ImageSettings, TableSize};
    use shutter_core::{CameraPath, Key, Lookup, Scheme, Shutter};

    use super::*;
    use crate::camera::FrameCamera;
    use crate::scene::{Lighting, Material};

    /// A bug inside a row (here: a scene whose materials were lost after validation)
    /// fails the render with the worker's panic; it does not leave the caller waiting.
    #[test]
    fn a_panicking_row_fails_the_render_instead_of_hanging() {
        let (tx, rx) = mpsc::channel();
        std::thread::spawn(move || {
            let tri = [[
                DVec3::new(-1.0, -1.0, -3.0),
                DVec3::new(1.0, -1.0, -3.0),
                DVec3::new(0.0, 1.0, -3.0),
            ]];
            let m = [Material {
                albedo: DVec3::ONE,
                emission: DVec3::ZERO,
            }];
            let mut scene =
                Scene::from_triangles(&tri, &[0], &m, &Lighting::default(), DVec3::ZERO).unwrap();
            scene.materials.clear();
            let key = Key::look_at(0.0, DVec3::ZERO, -DVec3::Z, DVec3::Y, 60.0);
            let path = CameraPath::new(Scheme::TrsSlerp, vec![key]).unwrap();
            let desc = CameraDesc::new(path, Shutter::UNIT, TableSize::Auto, Lookup::Linear);
            let camera = FrameCamera::new(&desc, 8, 8).unwrap();
            let settings = ImageSettings {
                width: 8,
                height: 8,
                spp: 1,
                seed: 0,
            };
            let job = RenderJob::new(&scene, &camera, &settings).unwrap();
            let outcome = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| {
                render_cpu(&job, &mut |_, _| {})
            }));
            let _ = tx.send(outcome.is_err());
        });
        let panicked = rx
            .recv_timeout(Duration::from_secs(60))
            .expect("render_cpu hung after a worker panicked");
        assert!(panicked, "the lost materials should have panicked");
    }

    /// Möller–Trumbore's facing test against closed forms: the triangle (0,0,0),
    /// (1,0,0), (0,1,0) (e1 × e2 = +z) is met at t = 2 from z = +2 looking down −z (its
    /// front) and from z = −2 looking up +z (its back) when double-sided; single-sided,
    /// whatever its material index, only from the front.
    #[test]
    fn a_single_sided_triangle_is_met_from_its_front_only() {
        let tri = |material| Triangle {
            v0: [0.0; 3],
            material,
            e1: [1.0, 0.0, 0.0],
            e2: [0.0, 1.0, 0.0],
            ..Default::default()
        };
        let p = Vec3::new(0.25, 0.5, 0.0);
        let inf = f32::INFINITY;
        for (material, from_back) in [
            (0, 2.0),
            (7, 2.0),
            (SINGLE_SIDED_BIT, inf),
            (7 | SINGLE_SIDED_BIT, inf),
        ] {
            let t = tri(material);
            let front = intersect_triangle(&t, p + 2.0 * Vec3::Z, -Vec3::Z, inf);
            let back = intersect_triangle(&t, p - 2.0 * Vec3::Z, Vec3::Z, inf);
            assert_eq!((front, back), (2.0, from_back), "material {material:#x}");
            // Oblique, through the same point from either side: t = |(1, 1, 2)| · 1.
            let d = Vec3::new(-1.0, -1.0, -2.0).normalize();
            let front = intersect_triangle(&t, p - 6f32.sqrt() * d, d, inf);
            let back = intersect_triangle(&t, p + 6f32.sqrt() * d, -d, inf);
            assert!((front - 6f32.sqrt()).abs() < 1e-5, "{front}");
            assert_eq!(
                back == inf,
                from_back == inf,
                "material {material:#x}: {back}"
            );
        }
    }

    /// Both of [`row_tracer`]'s variants give the same bits on every pixel (the
    /// x86-64-v3 build may not reorder or fuse the baseline's arithmetic): 3,000
    /// scattered triangles (a tree several levels deep), an area light and a sun, so
    /// camera, closest-hit and shadow traversal and shading all run in both.
    #[test]
    #[cfg(target_arch = "x86_64")]
    fn the_x86_64_v3_row_tracer_is_bit_identical_to_the_baseline() {
        if !std::arch::is_x86_feature_detected!("avx2") {
            panic!("this test needs an x86-64-v3 CPU to run the variant it checks");
        }
        let mut seed = 12345u64;
        let mut rnd = move || {
            seed = seed
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            (seed >> 40) as f64 / (1u64 << 24) as f64
        };
        let mut tris = Vec::new();
        for _ in 0..3000 {
            let c = DVec3::new(rnd() * 4.0 - 2.0, rnd() * 4.0 - 2.0, -2.0 - rnd() * 4.0);
            let mut v = || c + DVec3::new(rnd() - 0.5, rnd() - 0.5, rnd() - 0.5) * 0.6;
            tris.push([v(), v(), v()]);
        }
        let mats: Vec<u32> = (0..tris.len() as u32).map(|i| i % 2).collect();
        let m = [
            Material {
                albedo: DVec3::new(0.7, 0.5, 0.3),
                emission: DVec3::ZERO,
            },
            Material {
                albedo: DVec3::new(0.2, 0.6, 0.9),
                emission: DVec3::ZERO,
            },
        ];
        let lighting = Lighting {
            sun: Some(shutter_core::scene::Sun {
                direction: DVec3::new(0.3, 1.0, 0.5).normalize(),
                irradiance: DVec3::splat(2.0),
            }),
            area_lights: vec![shutter_core::scene::AreaLight {
                corner: DVec3::new(-1.0, 3.0, -4.0),
                edge_u: DVec3::new(2.0, 0.0, 0.0),
                edge_v: DVec3::new(0.0, 0.0, 2.0),
                emission: DVec3::new(5.0, 4.0, 3.0),
            }],
            sky: DVec3::splat(0.1),
        };
        // Material 1 single-sided: the facing test runs in both variants too.
        let scene = Scene::from_sided_triangles(
            &tris,
            &mats,
            &m,
            &[false, true],
            &lighting,
            DVec3::ZERO,
            crate::scene::default_build_params(),
        )
        .unwrap();
        assert!(scene.has_single_sided());
        let k0 = Key::look_at(
            0.0,
            DVec3::new(0.0, 0.5, 1.0),
            DVec3::new(0.0, 0.0, -4.0),
            DVec3::Y,
            60.0,
        );
        let k1 = Key::look_at(
            1.0,
            DVec3::new(0.4, 0.5, 1.0),
            DVec3::new(0.4, 0.0, -4.0),
            DVec3::Y,
            60.0,
        );
        let path = CameraPath::new(Scheme::LookAtLerp, vec![k0, k1]).unwrap();
        let desc = CameraDesc::new(path, Shutter::UNIT, TableSize::Auto, Lookup::Linear);
        let (w, h) = (48, 32);
        let camera = FrameCamera::new(&desc, w, h).unwrap();
        let settings = ImageSettings {
            width: w,
            height: h,
            spp: 4,
            seed: 7,
        };
        let job = RenderJob::new(&scene, &camera, &settings).unwrap();
        let cam = CameraTwin::new(job.camera(), scene.origin());
        let bits = |p: &RowPixel| (p.0.map(f32::to_bits), p.1.to_bits(), p.2);
        let mut lit = 0;
        for y in 0..h {
            let mut base = vec![([0.0f32; 3], 0.0f32, 0u32); w as usize];
            let mut v3 = base.clone();
            trace_row(&job, &cam, y, &mut base);
            // SAFETY: avx2 was detected above; row_tracer checks the rest the same way.
            unsafe { trace_row_x86_64_v3(&job, &cam, y, &mut v3) };
            for (a, b) in base.iter().zip(&v3) {
                assert_eq!(bits(a), bits(b), "row {y}");
                lit += usize::from(a.2 != MISS && a.0[0] > 0.0);
            }
        }
        assert!(
            lit > 100,
            "only {lit} lit pixels: the scene does not exercise shading"
        );
    }
}
