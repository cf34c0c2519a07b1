// Moving instances (issue 10): the top level over their motion boxes, a ray's entry into
// one (its matrices at the ray's time, the ray in object space), and a hit's surface.
// The CWBVH traversal itself is traverse.wgsl's `traverse`. CPU twins: crates/render/src/
// tlas.rs (the walk), instance.rs (the matrices), cpu.rs (closest_hit, any_hit, surface).

// True when a ray at warped shutter fraction x sees the instance: x in its window
// [window_start, window_end) (the last window's end is f32 max). CPU twin: instance.rs
// Window::contains.
fn in_window(inst: InstanceRecord, x: f32) -> bool {
    return inst.window_start <= x && x < inst.window_end;
}

// Where warped shutter fraction x falls in the instance's table: (entry, weight of the
// next entry), at the window's local fraction (x − x0)·scale (x itself in a one-window
// path: x0 = 0, scale 1). `nearest` takes entry floor(x·(N−1) + ½) with weight 0;
// `linear` the entry below and the fraction to the next. CPU twin:
// crates/render/src/instance.rs Instance::at.
fn table_position(inst: InstanceRecord, x_in: f32) -> vec2<f32> {
    let n = inst.entry_count;
    if n == 1u {
        return vec2<f32>(0.0, 0.0);
    }
    let local = (x_in - inst.window_start) * inst.window_scale;
    let scaled = clamp(local, 0.0, 1.0) * f32(n - 1u);
    if inst.lookup == LOOKUP_LINEAR {
        let i0 = min(u32(floor(scaled)), n - 2u);
        return vec2<f32>(f32(i0), scaled - f32(i0));
    }
    return vec2<f32>(f32(min(u32(floor(scaled + 0.5)), n - 1u)), 0.0);
}

// world_from_object at warped shutter fraction x: the entry (`nearest`) or the
// element-wise blend of the two neighbours (`linear`). Each caller reads only the
// matrix it needs: loading a whole InstanceEntry (both matrices) for one of them was
// part of the instance path's fixed cost on llvmpipe (the bench's objects section).
fn world_from_object_at(inst: InstanceRecord, x: f32) -> mat4x4<f32> {
    let p = table_position(inst, x);
    let i = inst.entry_base + u32(p.x);
    if inst.entry_count == 1u || inst.lookup != LOOKUP_LINEAR {
        return instance_entries[i].world_from_object;
    }
    return instance_entries[i].world_from_object * (1.0 - p.y) + instance_entries[i + 1u].world_from_object * p.y;
}

// object_from_world at warped shutter fraction x: the entry's inverse (taken in f64 on the
// host, `nearest`), or the blend's inverse (affine_inverse, `linear`).
fn object_from_world_at(inst: InstanceRecord, x: f32) -> mat4x4<f32> {
    if inst.entry_count == 1u || inst.lookup != LOOKUP_LINEAR {
        return instance_entries[inst.entry_base + u32(table_position(inst, x).x)].object_from_world;
    }
    return affine_inverse(world_from_object_at(inst, x));
}

// The inverse of an affine matrix by cofactors: rows (c1 × c2, c2 × c0, c0 × c1)/det of
// the linear part's columns, translation −L⁻¹·t. CPU twin: instance.rs affine_inverse.
fn affine_inverse(m: mat4x4<f32>) -> mat4x4<f32> {
    let c0 = m[0].xyz;
    let c1 = m[1].xyz;
    let c2 = m[2].xyz;
    let inv_det = 1.0 / dot(c0, cross(c1, c2));
    let r0 = cross(c1, c2) * inv_det;
    let r1 = cross(c2, c0) * inv_det;
    let r2 = cross(c0, c1) * inv_det;
    let l = transpose(mat3x3<f32>(r0, r1, r2));
    let t = -(l * m[3].xyz);
    return mat4x4<f32>(vec4<f32>(l[0], 0.0), vec4<f32>(l[1], 0.0), vec4<f32>(l[2], 0.0), vec4<f32>(t, 1.0));
}

// True when the ray meets the box [lo, hi] before tmax (a slab test on the ray's safe
// inverse direction; an inverted box would only swap its slabs, hence the check: the
// empty box of a scene without triangles is never met). CPU twin: tlas.rs box_hit_by.
fn hits_box(lo: vec3<f32>, hi: vec3<f32>, ray: TraversalRay, tmax: f32) -> bool {
    let t0 = (lo - ray.origin) * ray.inv_direction;
    let t1 = (hi - ray.origin) * ray.inv_direction;
    let near = min(t0, t1);
    let far = max(t0, t1);
    let enter = max(max(max(near.x, near.y), near.z), 0.0);
    let exit = min(min(min(far.x, far.y), far.z), tmax);
    return enter <= exit && all(lo <= hi);
}

// The next leaf of the top level at or after node `*at` whose box the ray meets before
// tmax (TLAS_STATIC is met without a test), `*at` moved past it; MISS at the end. The
// nodes are depth-first with escape indices: a met inner node goes on to its first
// child (the next node), anything else to `skip`.
fn next_leaf(at: ptr<function, u32>, ray: TraversalRay, tmax: f32) -> u32 {
    let count = arrayLength(&tlas);
    while *at < count {
        let node = tlas[*at];
        let met = node.item == TLAS_STATIC || hits_box(node.bounds_min, node.bounds_max, ray, tmax);
        if met && node.item == TLAS_INNER {
            *at += 1u;
            continue;
        }
        *at = node.skip;
        if met {
            return node.item;
        }
    }
    return MISS;
}

// The scene's closest (or any) hit at warped shutter fraction `time`: the top level's
// leaves in its walk's order (the static tree first, when it has triangles), each
// instance whose window holds `time`, its ray in object space (origin and direction by
// object_from_world, not renormalised, so t carries over). A leaf's hit replaces the
// best only when strictly nearer (traverse's tmax is the best t), so exact ties keep the
// earlier leaf's. Each kernel has one live call site of `traverse` (see radiance): the
// override keeps one of the two. Primitive: the global slot.
fn trace_scene(ray: TraversalRay, tmax: f32, any_hit: bool, time: f32) -> Hit {
    if SCENE_INSTANCES == 0u {
        // The static kernel: the override folds the walk below away, so this is its only
        // live call site (one copy of the traversal, as before instances existed).
        return traverse(ray, tmax, any_hit, 0u, 0u);
    }
    var hit = Hit(tmax, MISS);
    var at = 0u;
    loop {
        let leaf = next_leaf(&at, ray, hit.t);
        if leaf == MISS {
            break;
        }
        var level_ray = ray;
        var node_base = 0u;
        var triangle_base = 0u;
        var slot_base = 0u;
        if leaf != TLAS_STATIC {
            let inst = instances[leaf];
            if !in_window(inst, time) {
                // Another window of the same mesh holds this time.
                continue;
            }
            let m = object_from_world_at(inst, time);
            level_ray = make_traversal_ray((m * vec4<f32>(ray.origin, 1.0)).xyz, (m * vec4<f32>(ray.direction, 0.0)).xyz);
            node_base = inst.node_base;
            triangle_base = inst.triangle_base;
            slot_base = inst.slot_base;
        }
        let h = traverse(level_ray, hit.t, any_hit, node_base, triangle_base);
        if h.primitive != MISS {
            hit = Hit(h.t, slot_base + h.primitive);
            if any_hit {
                break;
            }
        }
    }
    return hit;
}

// A hit surface: its material index and its unnormalised world-space geometric normal.
struct Surface {
    material: u32,
    normal: vec3<f32>,
}

// The surface of global slot `primitive` at shutter fraction `time`: a static triangle's
// e1 × e2, or a moving instance's (M·e1) × (M·e2) with M its world_from_object then.
// CPU twin: cpu.rs surface.
fn surface_at(primitive: u32, time: f32) -> Surface {
    if SCENE_INSTANCES != 0u && primitive >= instances[0].slot_base {
        // The last instance whose first slot is ≤ primitive (slot_base grows with the
        // index): a binary search, log₂ N reads.
        var lo = 0u;
        var hi = arrayLength(&instances);
        while hi - lo > 1u {
            let mid = (lo + hi) / 2u;
            if instances[mid].slot_base <= primitive {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        let inst = instances[lo];
        let tri = triangle_at(inst.triangle_base + primitive - inst.slot_base);
        let m = world_from_object_at(inst, time);
        let e1 = (m * vec4<f32>(tri.e1, 0.0)).xyz;
        let e2 = (m * vec4<f32>(tri.e2, 0.0)).xyz;
        return Surface(inst.material, cross(e1, e2));
    }
    let tri = triangle_at(primitive);
    return Surface(tri.material & MATERIAL_INDEX_MASK, cross(tri.e1, tri.e2));
}
