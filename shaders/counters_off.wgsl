// The divergence counters of every render: none. The benchmark's counting module
// replaces this file with counters.wgsl (pipelines.rs counting_source); these empty
// functions inline to nothing.

fn count_traversal(any_hit: bool) {}
fn count_step(any_hit: bool) {}
fn count_test(any_hit: bool) {}
fn counted() -> vec3<f32> {
    return vec3<f32>(0.0);
}
