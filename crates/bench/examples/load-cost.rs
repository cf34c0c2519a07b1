//! What a memory read costs an invocation on this adapter, by how its index varies
//! across the subgroup (issue 13, goal 1): `cargo run --release -p shutter-bench
//! --example load-cost`, a few seconds on lavapipe.
//!
//! Each kernel runs 1024 iterations an invocation, 65536 invocations, one read an
//! iteration (of a 64 KiB buffer, so it stays in cache), and prints the best of five
//! dispatches' CPU time of this process (every thread) per iteration per invocation,
//! beside the loop alone. On a CPU adapter that is the work; on a GPU it is only the
//! host's wait, so the figures mean something on CPU adapters only.
//!
//! The questions it answers for the kernel: does a read at an index that every lane of a
//! subgroup shares (packet traversal's shared node, a loop over lights) cost less than a
//! divergent one, does a read in code that no lane runs cost anything, and is WGSL's
//! `max` dearer than a compare and select.

use wgpu::util::DeviceExt;

/// One kernel: its name, the element type of `buf`, and the loop body (`h`: a value
/// uniform across the dispatch, changing every iteration; `lid`: the invocation's index
/// in its workgroup; `acc`: a `vec4<u32>` written out at the end).
const KERNELS: [(&str, &str, &str); 10] = [
    ("loop alone", "u32", "acc ^= vec4<u32>(h);"),
    (
        "storage u32, divergent index",
        "u32",
        "let k = (h ^ (lid * 977u)) & 4095u; acc ^= vec4<u32>(buf[k]);",
    ),
    (
        "storage vec4, divergent index",
        "vec4<u32>",
        "let k = (h ^ (lid * 977u)) & 4095u; acc ^= buf[k];",
    ),
    (
        "storage vec4, index shared by every lane",
        "vec4<u32>",
        "let k = h & 4095u; acc ^= buf[k];",
    ),
    (
        "storage vec4, constant index",
        "vec4<u32>",
        "acc ^= buf[3u] + vec4<u32>(h);",
    ),
    (
        "storage vec4, subgroupBroadcastFirst index",
        "vec4<u32>",
        "let k = subgroupBroadcastFirst((h ^ (lid * 977u)) & 4095u); acc ^= buf[k];",
    ),
    (
        "uniform vec4, constant index",
        "vec4<u32>",
        "acc ^= ubo[3].v + vec4<u32>(h);",
    ),
    (
        "storage vec4 in an `if` no lane takes",
        "vec4<u32>",
        "let k = (h ^ (lid * 977u)) & 4095u; if (h & 0xffu) == 0xfffu + lid { acc ^= buf[k]; }",
    ),
    (
        "8 × max/min",
        "u32",
        "var f = bitcast<vec4<f32>>(acc); let g = vec4<f32>(f32(h)); \
         f = max(max(max(max(f, g), g * 2.0), g * 3.0), g * 4.0); \
         f = min(min(min(min(f, g), g * 2.0), g * 3.0), g * 4.0); acc = bitcast<vec4<u32>>(f);",
    ),
    (
        "8 × compare and select",
        "u32",
        "var f = bitcast<vec4<f32>>(acc); let g = vec4<f32>(f32(h)); \
         f = select(f, g, g > f); f = select(f, g * 2.0, g * 2.0 > f); \
         f = select(f, g * 3.0, g * 3.0 > f); f = select(f, g * 4.0, g * 4.0 > f); \
         f = select(f, g, g < f); f = select(f, g * 2.0, g * 2.0 < f); \
         f = select(f, g * 3.0, g * 3.0 < f); f = select(f, g * 4.0, g * 4.0 < f); \
         acc = bitcast<vec4<u32>>(f);",
    ),
];

const ITERATIONS: u32 = 1024;
const WORKGROUPS: u32 = 1024;
const WORKGROUP_SIZE: u32 = 64;

fn bytes(words: &[u32]) -> Vec<u8> {
    words.iter().flat_map(|w| w.to_ne_bytes()).collect()
}

fn main() -> anyhow::Result<()> {
    let gpu = shutter_render::Gpu::new()?;
    let device = &gpu.device;
    println!("{}\n", gpu.describe());
    let subgroups = device.features().contains(wgpu::Features::SUBGROUP);
    let data: Vec<u32> = (0..4096u32 * 4)
        .map(|i| i.wrapping_mul(2654435761))
        .collect();
    let init = |contents: &[u8], usage| {
        device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
            label: None,
            contents,
            usage,
        })
    };
    let storage = init(&bytes(&data), wgpu::BufferUsages::STORAGE);
    let uniform = init(&bytes(&data[..64]), wgpu::BufferUsages::UNIFORM);
    let out = device.create_buffer(&wgpu::BufferDescriptor {
        label: None,
        size: u64::from(WORKGROUPS * WORKGROUP_SIZE) * 16,
        usage: wgpu::BufferUsages::STORAGE,
        mapped_at_creation: false,
    });
    println!("| read | ns of CPU time an iteration an invocation | beyond the loop alone |");
    println!("|---|---:|---:|");
    let mut alone = None;
    for (name, ty, body) in KERNELS {
        if body.contains("subgroup") && !subgroups {
            println!("| {name} | — (no subgroup operations) | — |");
            continue;
        }
        let src = format!(
            "@group(0) @binding(0) var<storage, read> buf: array<{ty}>;
@group(0) @binding(1) var<storage, read_write> out: array<vec4<u32>>;
struct U {{ v: vec4<u32> }}
@group(0) @binding(2) var<uniform> ubo: array<U, 16>;
@compute @workgroup_size({WORKGROUP_SIZE})
fn main(@builtin(global_invocation_id) g: vec3<u32>, @builtin(local_invocation_index) lid: u32,
        @builtin(workgroup_id) wg: vec3<u32>) {{
    var acc = vec4<u32>(0u);
    var h = wg.x * 7919u;
    for (var i = 0u; i < {ITERATIONS}u; i++) {{
        h = h * 1664525u + 1013904223u;
        {body}
    }}
    out[g.x] = acc;
}}"
        );
        let module = device.create_shader_module(wgpu::ShaderModuleDescriptor {
            label: Some(name),
            source: wgpu::ShaderSource::Wgsl(src.into()),
        });
        let pipeline = device.create_compute_pipeline(&wgpu::ComputePipelineDescriptor {
            label: Some(name),
            layout: None,
            module: &module,
            entry_point: Some("main"),
            compilation_options: Default::default(),
            cache: None,
        });
        // The automatic layout holds only the bindings the kernel uses.
        let mut entries = vec![wgpu::BindGroupEntry {
            binding: 1,
            resource: out.as_entire_binding(),
        }];
        if body.contains("buf[") {
            entries.push(wgpu::BindGroupEntry {
                binding: 0,
                resource: storage.as_entire_binding(),
            });
        }
        if body.contains("ubo[") {
            entries.push(wgpu::BindGroupEntry {
                binding: 2,
                resource: uniform.as_entire_binding(),
            });
        }
        let bind_group = device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: None,
            layout: &pipeline.get_bind_group_layout(0),
            entries: &entries,
        });
        let mut best = f64::MAX;
        for _ in 0..5 {
            let mut encoder = device.create_command_encoder(&Default::default());
            {
                let mut pass = encoder.begin_compute_pass(&Default::default());
                pass.set_pipeline(&pipeline);
                pass.set_bind_group(0, &bind_group, &[]);
                pass.dispatch_workgroups(WORKGROUPS, 1, 1);
            }
            let t = cpu_time::ProcessTime::now();
            gpu.queue.submit([encoder.finish()]);
            device.poll(wgpu::PollType::wait_indefinitely())?;
            best = best.min(t.elapsed().as_secs_f64());
        }
        let ns = best * 1e9 / f64::from(ITERATIONS * WORKGROUPS * WORKGROUP_SIZE);
        let base = *alone.get_or_insert(ns);
        println!("| {name} | {ns:.2} | {:+.2} |", ns - base);
    }
    Ok(())
}
