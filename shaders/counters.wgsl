// The divergence counters of the benchmark's breakdown (crates/bench/src/divergence.rs),
// in place of counters_off.wgsl in the counting module only: it needs the adapter's
// subgroup operations (wgpu Features::SUBGROUP). Each counter holds, for one pixel's
// samples: x what its own camera rays did, y what its own shadow rays did, z how many
// times its subgroup did it with at least one invocation active (added by the
// subgroup's first active invocation only, so the image's sum is the subgroups' total).
// A traversal is one call of `traverse`; a step one iteration of its loop (a node test
// and a stack operation); a test one triangle test. The kernel writes the counter
// PROFILE selects (PROFILE_COUNT_*) instead of the pixel's radiance.

var<private> traversals: vec3<u32>;
var<private> steps: vec3<u32>;
var<private> tests: vec3<u32>;

// 1 for the counter of the ray's kind, and 1 in z on the subgroup's first active
// invocation (`lane` is unique in the workgroup, so in the subgroup).
fn one_more(any_hit: bool) -> vec3<u32> {
    let first = subgroupBroadcastFirst(lane) == lane;
    return vec3<u32>(select(1u, 0u, any_hit), select(0u, 1u, any_hit), select(0u, 1u, first));
}

fn count_traversal(any_hit: bool) {
    traversals += one_more(any_hit);
}

fn count_step(any_hit: bool) {
    steps += one_more(any_hit);
}

fn count_test(any_hit: bool) {
    tests += one_more(any_hit);
}

fn counted() -> vec3<f32> {
    if (PROFILE & PROFILE_COUNT_STEPS) != 0u {
        return vec3<f32>(steps);
    }
    if (PROFILE & PROFILE_COUNT_TESTS) != 0u {
        return vec3<f32>(tests);
    }
    return vec3<f32>(traversals);
}
