// Direct lighting and the entry points. CPU twin: crates/render/src/cpu.rs.
//
// Radiance of a camera ray: the emission of the surface it hits, plus diffuse reflection
// (albedo/π) of the sun (one hard shadow ray) and of each area light (next-event
// estimation: one point on the rectangle, one shadow ray). A miss returns the sky.
// A camera ray that meets an area light's emitting face sees its emission; lights cast no
// shadows and are seen from the front only.

struct Radiance {
    rgb: vec3<f32>,
    t: f32,
    primitive: u32,
}

// Distance to a light's rectangle along the ray, or NO_HIT_DISTANCE (front side only).
fn intersect_light(light: AreaLight, ray: TraversalRay, tmax: f32) -> f32 {
    let denom = dot(light.normal.xyz, ray.direction);
    if denom >= 0.0 {
        return NO_HIT_DISTANCE;
    }
    let t = dot(light.corner - ray.origin, light.normal.xyz) / denom;
    if !(t > 0.0 && t < tmax) {
        return NO_HIT_DISTANCE;
    }
    let q = ray.origin + ray.direction * t - light.corner;
    let a = dot(q, light.edge_u.xyz) / dot(light.edge_u.xyz, light.edge_u.xyz);
    let b = dot(q, light.edge_v.xyz) / dot(light.edge_v.xyz, light.edge_v.xyz);
    if a < 0.0 || a > 1.0 || b < 0.0 || b > 1.0 {
        return NO_HIT_DISTANCE;
    }
    return t;
}

// Offset of a shadow ray's origin along the normal, relative to the point's magnitude.
fn shadow_offset(p: vec3<f32>) -> f32 {
    return 1e-4 * (1.0 + max(max(abs(p.x), abs(p.y)), abs(p.z)));
}

// The radiance along a camera ray. Every ray of the sample (the camera ray, then one
// shadow ray for the sun and one per area light) goes through one call site of
// `traverse`: llvmpipe inlines every call, and a second copy of the traversal loop
// halved the kernel's speed.
// `time` is the sample's warped shutter fraction: moving meshes are placed there, for the
// camera ray and its shadow rays alike.
fn radiance(origin: vec3<f32>, direction: vec3<f32>, pixel: u32, sample_index: u32, time: f32) -> Radiance {
    var ray = make_traversal_ray(origin, direction);
    let light_count = select(0u, frame.light_count, (SCENE_LIGHTS & 1u) != 0u);
    var tmax = NO_HIT_DISTANCE;
    var any_hit = false;
    // 0: the camera ray; 1: the sun's shadow ray; 2 + k: area light k's.
    var stage = 0u;
    var t = NO_HIT_DISTANCE;
    var primitive = MISS;
    var n = vec3<f32>(0.0);
    var p_shadow = vec3<f32>(0.0);
    var brdf = vec3<f32>(0.0);
    var rgb = vec3<f32>(0.0);
    // What the current shadow ray adds if nothing blocks it.
    var unoccluded = vec3<f32>(0.0);
    loop {
        var hit = Hit(tmax, MISS);
        if stage == 0u || (PROFILE & PROFILE_NO_SHADOW_TRACE) == 0u {
            hit = trace_scene(ray, tmax, any_hit, time);
        }
        if stage == 0u {
            t = hit.t;
            primitive = hit.primitive;
            var light_hit = MISS;
            for (var k = 0u; k < light_count; k += 1u) {
                let tl = intersect_light(lights[k], ray, t);
                if tl < t {
                    t = tl;
                    light_hit = k;
                }
            }
            if light_hit != MISS {
                return Radiance(lights[light_hit].emission.xyz, t, LIGHT_HIT_BIT | light_hit);
            }
            if primitive == MISS {
                return Radiance(frame.sky.xyz, NO_HIT_DISTANCE, MISS);
            }
            let surface = surface_at(primitive, time);
            let material = materials[surface.material];
            n = normalize(surface.normal);
            if dot(n, ray.direction) > 0.0 {
                n = -n;
            }
            if RENDER_MODE == MODE_PRIMARY {
                return Radiance(material.albedo.xyz * -dot(n, ray.direction), t, primitive);
            }
            let p = ray.origin + ray.direction * t;
            p_shadow = p + n * shadow_offset(p);
            brdf = material.albedo.xyz * (1.0 / PI);
            rgb = material.emission.xyz;
        } else if hit.primitive == MISS {
            rgb += unoccluded;
        }
        // The next shadow ray, if any light can contribute.
        var next = false;
        loop {
            stage += 1u;
            if stage == 1u {
                if (SCENE_LIGHTS & 2u) != 0u && frame.sun_enabled != 0u {
                    let cos_s = dot(n, frame.sun_direction.xyz);
                    if cos_s > 0.0 {
                        ray = make_traversal_ray(p_shadow, frame.sun_direction.xyz);
                        tmax = NO_HIT_DISTANCE;
                        unoccluded = brdf * frame.sun_irradiance.xyz * cos_s;
                        next = true;
                        break;
                    }
                }
                continue;
            }
            let k = stage - 2u;
            if k >= light_count {
                break;
            }
            let light = lights[k];
            let uv = sample_2d(pixel, sample_index, DIM_LIGHT + 2u * k, frame.seed);
            let q = light.corner + light.edge_u.xyz * uv.x + light.edge_v.xyz * uv.y;
            let w = q - p_shadow;
            let dist2 = dot(w, w);
            let dist = sqrt(dist2);
            let wi = w / dist;
            let cos_s = dot(n, wi);
            let cos_l = -dot(light.normal.xyz, wi);
            if cos_s > 0.0 && cos_l > 0.0 {
                ray = make_traversal_ray(p_shadow, wi);
                tmax = dist * (1.0 - 1e-4);
                unoccluded = brdf * light.emission.xyz * (cos_s * cos_l * light.area / dist2);
                next = true;
                break;
            }
        }
        if !next {
            break;
        }
        any_hit = true;
    }
    return Radiance(rgb, t, primitive);
}

// One invocation per pixel and pass: pixel (tile_x + gid.x, tile_y + gid.y), samples
// sample_index .. sample_index + sample_count in order, summed in a register and written
// once (the same f32 additions in the same order as one pass a sample); sample 0
// initialises the accumulator. Workgroup row r renders block row (r · row_stride) mod R
// of the tile's R block rows (row_stride coprime to R: a permutation), so any run of
// consecutive workgroups, such as the share of a dispatch one llvmpipe thread takes,
// spreads over the whole tile instead of one band of it; every pixel is the same.
@compute @workgroup_size(WORKGROUP_X, WORKGROUP_Y)
fn render(
    @builtin(workgroup_id) wg: vec3<u32>,
    @builtin(num_workgroups) groups: vec3<u32>,
    @builtin(local_invocation_id) lid: vec3<u32>,
    @builtin(local_invocation_index) li: u32,
) {
    lane = li;
    let block_row = (wg.y * pass_params.row_stride) % groups.y;
    let gid = vec2<u32>(wg.x * WORKGROUP_X + lid.x, block_row * WORKGROUP_Y + lid.y);
    if gid.x >= pass_params.tile_width || gid.y >= pass_params.tile_height {
        return;
    }
    let x = pass_params.tile_x + gid.x;
    let y = pass_params.tile_y + gid.y;
    let pixel = y * frame.width + x;
    let local = gid.y * pass_params.tile_width + gid.x;
    let first = pass_params.sample_index;
    let end = first + pass_params.sample_count;
    var sum = vec4<f32>(0.0);
    if first != 0u {
        sum = accum[local];
    }
    for (var s = first; s < end; s += 1u) {
        let jitter = sample_2d(pixel, s, DIM_PIXEL, frame.seed);
        let u = sample_1d(pixel, s, DIM_TIME, frame.seed);
        let w = row_fraction(y, warp_shutter(u));
        let time = camera.open * (1.0 - w) + camera.close * w;
        let cam = camera_at(w, time);
        let ray = generate_ray(vec2<f32>(f32(x) + jitter.x, f32(y) + jitter.y), cam);
        if (PROFILE & PROFILE_NO_TRACE) != 0u {
            // The breakdown's floor: sampling, camera and accumulation, no traversal.
            sum += vec4<f32>(ray.direction, 0.0);
            continue;
        }
        let r = radiance(ray.origin, ray.direction, pixel, s, w);
        if s == 0u {
            sum = vec4<f32>(r.rgb, r.t);
            first_hit[local] = r.primitive;
        } else {
            sum = vec4<f32>(sum.xyz + r.rgb, sum.w);
        }
    }
    if (PROFILE & PROFILE_COUNTS) != 0u {
        // The divergence counters instead of the radiance, summed over the passes.
        var before = vec3<f32>(0.0);
        if first != 0u {
            before = accum[local].xyz;
        }
        sum = vec4<f32>(before + counted(), sum.w);
    }
    accum[local] = sum;
}

// The ray-list kernel: closest or any hit of each ray (render space).
@compute @workgroup_size(TRACE_WORKGROUP)
fn trace_rays(@builtin(global_invocation_id) gid: vec3<u32>, @builtin(local_invocation_index) li: u32) {
    lane = li;
    let i = gid.x;
    if i >= arrayLength(&trace_rays_in) {
        return;
    }
    let r = trace_rays_in[i];
    let ray = make_traversal_ray(r.origin, r.direction);
    // The ray list carries no time: moving meshes at the shutter's opening.
    let hit = trace_scene(ray, r.tmax, r.any_hit != 0u, 0.0);
    trace_hits_out[i] = TraceHit(hit.primitive, hit.t, 0u, 0u);
}
