// Closest-hit and any-hit traversal of obvhs's compressed wide BVH8 (Ylitie et al. 2017,
// "Efficient incoherent ray traversal on GPUs through compressed wide BVHs"), following
// obvhs 0.4 cwbvh/traverse_macro.rs and CwBvhNode::intersect_ray step for step.
//
// A node is 80 bytes, read as 5 texels (vec4<u32>) of the node texture:
//   q0: p.xyz (f32 bits), w = e[0] | e[1] << 8 | e[2] << 16 | imask << 24
//   q1: child_base_idx, primitive_base_idx, child_meta[0..4], child_meta[4..8]
//   q2: child_min_x[0..4], child_min_x[4..8], child_max_x[0..4], child_max_x[4..8]
//   q3, q4: the same for y and z.

struct Hit {
    t: f32,
    primitive: u32,
}

// A ray with its precomputed inverse direction and octant.
struct TraversalRay {
    origin: vec3<f32>,
    direction: vec3<f32>,
    inv_direction: vec3<f32>,
    // ray_get_octant_inv4: 0x04040404 if x ≥ 0, | 0x02020202 if y ≥ 0, | 0x01010101 if z ≥ 0.
    oct_inv4: u32,
}

// obvhs safe_inverse, with the sign taken from the sign bit (WGSL's sign(0.0) is 0, Rust's
// signum(0.0) is 1). Callers pass directions whose zero components are +0.0.
fn safe_inverse(x: f32) -> f32 {
    if abs(x) <= INVERSE_EPSILON {
        return select(1.0, -1.0, (bitcast<u32>(x) & 0x80000000u) != 0u) / INVERSE_EPSILON;
    }
    return 1.0 / x;
}

fn make_traversal_ray(origin: vec3<f32>, direction: vec3<f32>) -> TraversalRay {
    // −0.0 → +0.0, so that the octant (d < 0) and the inverse's sign agree.
    let d = select(direction, vec3<f32>(0.0), direction == vec3<f32>(0.0));
    let inv = vec3<f32>(safe_inverse(d.x), safe_inverse(d.y), safe_inverse(d.z));
    let oct = select(0x04040404u, 0u, d.x < 0.0) | select(0x02020202u, 0u, d.y < 0.0)
        | select(0x01010101u, 0u, d.z < 0.0);
    return TraversalRay(origin, d, inv, oct);
}

// Four children of a node (one word of each byte array): their contribution to the hit
// mask. No dynamic indexing: llvmpipe turns dynamically indexed vectors into scratch memory.
fn intersect_children4(
    meta_word: u32, lo_x: u32, hi_x: u32, lo_y: u32, hi_y: u32, lo_z: u32, hi_z: u32,
    adj_inv: vec3<f32>, adj_origin: vec3<f32>, neg: vec3<bool>, oct: u32, tmax: f32,
) -> u32 {
    // Near and far planes per axis: swapped where the direction is negative.
    let nx = select(lo_x, hi_x, neg.x);
    let fx = select(hi_x, lo_x, neg.x);
    let ny = select(lo_y, hi_y, neg.y);
    let fy = select(hi_y, lo_y, neg.y);
    let nz = select(lo_z, hi_z, neg.z);
    let fz = select(hi_z, lo_z, neg.z);
    var mask = 0u;
    for (var b = 0u; b < 32u; b += 8u) {
        let meta_byte = (meta_word >> b) & 0xffu;
        let near = vec3<f32>(f32((nx >> b) & 0xffu), f32((ny >> b) & 0xffu), f32((nz >> b) & 0xffu));
        let far = vec3<f32>(f32((fx >> b) & 0xffu), f32((fy >> b) & 0xffu), f32((fz >> b) & 0xffu));
        let tmin3 = near * adj_inv + adj_origin;
        let tmax3 = far * adj_inv + adj_origin;
        let t_enter = max(max(max(tmin3.x, tmin3.y), tmin3.z), BOX_EPSILON);
        let t_exit = min(min(min(tmax3.x, tmax3.y), tmax3.z), tmax);
        let is_inner = (meta_byte & (meta_byte << 1u) & 0x10u) != 0u;
        let bit_index = (meta_byte ^ select(0u, oct, is_inner)) & 0x1fu;
        let child_bits = (meta_byte >> 5u) & 7u;
        // An empty slot (meta 0) has no child bits and adds nothing.
        mask |= select(0u, child_bits << bit_index, t_enter <= t_exit);
    }
    return mask;
}

// Texel k of the node texture (common.wgsl `nodes`).
fn node_texel(k: u32) -> vec4<u32> {
    let row_mask = (1u << NODE_ROW_BITS) - 1u;
    return textureLoad(nodes, vec2<u32>(k & row_mask, k >> NODE_ROW_BITS), 0);
}

// CwBvhNode::intersect_ray: the hit mask of a node's children. High byte: internal
// children by traversal priority (bit 24 + (slot ^ octant)); low 24 bits: the leaves'
// primitives, unary-coded from their offsets. Returns (hit mask, child_base_idx,
// primitive_base_idx, imask).
fn intersect_node(index: u32, ray: TraversalRay, tmax: f32) -> vec4<u32> {
    let base = index * 5u;
    let q0 = node_texel(base + 0u);
    let q1 = node_texel(base + 1u);
    let q2 = node_texel(base + 2u);
    let q3 = node_texel(base + 3u);
    let q4 = node_texel(base + 4u);
    let p = bitcast<vec3<f32>>(q0.xyz);
    let extent = vec3<f32>(
        bitcast<f32>((q0.w & 0xffu) << 23u),
        bitcast<f32>(((q0.w >> 8u) & 0xffu) << 23u),
        bitcast<f32>(((q0.w >> 16u) & 0xffu) << 23u),
    );
    let adj_inv = extent * ray.inv_direction;
    let adj_origin = (p - ray.origin) * ray.inv_direction;
    let oct = ray.oct_inv4 & 0xffu;
    let neg = ray.direction < vec3<f32>(0.0);
    var hit_mask = 0u;
    for (var half = 0u; half < 2u; half += 1u) {
        let h = half == 1u;
        hit_mask |= intersect_children4(
            select(q1.z, q1.w, h), select(q2.x, q2.y, h), select(q2.z, q2.w, h), select(q3.x, q3.y, h),
            select(q3.z, q3.w, h), select(q4.x, q4.y, h), select(q4.z, q4.w, h), adj_inv, adj_origin, neg, oct, tmax);
    }
    return vec4<u32>(hit_mask, q1.x, q1.y, q0.w >> 24u);
}

// Global triangle i, from its chunk's binding (common.wgsl TRIANGLE_CHUNK).
fn triangle_at(i: u32) -> Triangle {
    if SPLIT_TRIANGLES == 0u {
        return triangles[i];
    }
    let j = i & (TRIANGLE_CHUNK - 1u);
    switch i >> TRIANGLE_CHUNK_BITS {
        case 0u: {
            return triangles[j];
        }
        case 1u: {
            return triangles_1[j];
        }
        case 2u: {
            return triangles_2[j];
        }
        default: {
            return triangles_3[j];
        }
    }
}

// Möller–Trumbore (1997); the distance if tmin < t < tmax, else NO_HIT_DISTANCE. A
// single-sided triangle seen from its back (det < 0: the ray runs along e1 × e2) is not
// there, for every ray. CPU twin: crates/render/src/cpu.rs intersect_triangle.
fn intersect_triangle(tri: Triangle, ray: TraversalRay, tmax: f32) -> f32 {
    let pvec = cross(ray.direction, tri.e2);
    let det = dot(tri.e1, pvec);
    if det == 0.0 {
        return NO_HIT_DISTANCE;
    }
    if SCENE_SINGLE_SIDED != 0u && det < 0.0 && (tri.material & SINGLE_SIDED_BIT) != 0u {
        return NO_HIT_DISTANCE;
    }
    let inv_det = 1.0 / det;
    let tvec = ray.origin - tri.v0;
    let u = dot(tvec, pvec) * inv_det;
    if u < 0.0 || u > 1.0 {
        return NO_HIT_DISTANCE;
    }
    let qvec = cross(tvec, tri.e1);
    let v = dot(ray.direction, qvec) * inv_det;
    if v < 0.0 || u + v > 1.0 {
        return NO_HIT_DISTANCE;
    }
    let t = dot(tri.e2, qvec) * inv_det;
    if t > 0.0 && t < tmax {
        return t;
    }
    return NO_HIT_DISTANCE;
}

// Traverse for the closest hit (any_hit = false) or for any hit before tmax (any_hit = true).
// The traversal stacks of a workgroup (≤ MAX_WORKGROUP_INVOCATIONS invocations), one
// STACK_SIZE slice per invocation. On llvmpipe this is faster than a private array
// (PRIVATE_STACK = 1; `shutter bench`'s throughput breakdown measures both): private
// arrays with per-lane indices become scattered scratch accesses.
var<workgroup> wg_stack: array<vec2<u32>, WORKGROUP_STACK_ENTRIES>;
// The invocation's slice: local_invocation_index, set by each entry point.
var<private> lane: u32;

// `node_base` and `triangle_base` place one tree in the concatenated `nodes` and
// `triangles` (0 and 0 for the static tree); the hit's primitive is relative to the tree.
fn traverse(ray: TraversalRay, tmax_in: f32, any_hit: bool, node_base: u32, triangle_base: u32) -> Hit {
    // An empty scene is one all-zero node: no child is ever hit.
    var hit = Hit(tmax_in, MISS);
    count_traversal(any_hit);
    let stack_base = lane * STACK_SIZE;
    var private_stack: array<vec2<u32>, STACK_SIZE>;
    var stack_len = 0u;
    // The stack's top entry, kept in a register above the stack in memory (a one-entry
    // short stack in the manner of Horn et al. 2007, "Interactive k-D tree GPU
    // raytracing"): a pop that follows a push takes the entry from the register, and
    // memory sees only the pushes made while the register is full.
    var top = vec2<u32>(0u, 0u);
    var has_top = false;
    var current_group = vec2<u32>(0u, 0x80000000u);
    var primitive_group = vec2<u32>(0u, 0u);
    loop {
        count_step(any_hit);
        // While the primitive group is not empty
        while primitive_group.y != 0u {
            count_test(any_hit);
            let local = firstLeadingBit(primitive_group.y);
            primitive_group.y &= ~(1u << local);
            let id = primitive_group.x + local;
            let t = intersect_triangle(triangle_at(triangle_base + id), ray, hit.t);
            if t < hit.t {
                hit.t = t;
                hit.primitive = id;
                if any_hit {
                    return hit;
                }
            }
        }
        primitive_group = vec2<u32>(0u, 0u);

        // If there are remaining nodes in the current group to check
        if (current_group.y & 0xff000000u) != 0u {
            let hits_imask = current_group.y;
            let child_index_offset = firstLeadingBit(hits_imask);
            let child_index_base = current_group.x;
            current_group.y &= ~(1u << child_index_offset);
            // (obvhs trees are shallower than STACK_SIZE; the guard keeps a malformed one
            // from writing into the next invocation's stack.)
            if (current_group.y & 0xff000000u) != 0u && stack_len < STACK_SIZE {
                // The top entry stays in a register; the one below it goes to memory.
                if has_top {
                    if PRIVATE_STACK != 0u {
                        private_stack[stack_len] = top;
                    } else {
                        wg_stack[stack_base + stack_len] = top;
                    }
                    stack_len += 1u;
                }
                top = current_group;
                has_top = true;
            }
            let slot_index = (child_index_offset - 24u) ^ (ray.oct_inv4 & 0xffu);
            let relative_index = countOneBits(hits_imask & ~(0xffffffffu << slot_index));
            let child = child_index_base + relative_index;
            let node = intersect_node(node_base + child, ray, hit.t);
            current_group = vec2<u32>(node.y, (node.x & 0xff000000u) | node.w);
            primitive_group = vec2<u32>(node.z, node.x & 0x00ffffffu);
        } else {
            current_group = vec2<u32>(0u, 0u);
        }

        // Nothing left in the current group: pop; an empty stack ends traversal.
        if primitive_group.y == 0u && (current_group.y & 0xff000000u) == 0u {
            if has_top {
                current_group = top;
                has_top = false;
            } else {
                if stack_len == 0u {
                    break;
                }
                stack_len -= 1u;
                if PRIVATE_STACK != 0u {
                    current_group = private_stack[stack_len];
                } else {
                    current_group = wg_stack[stack_base + stack_len];
                }
            }
        }
    }
    return hit;
}
