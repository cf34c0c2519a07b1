//! A layout probe: for every struct that crosses to the GPU, a kernel reads element 1 of
//! a buffer filled with the words 0, 1, 2, … (as f32 bit patterns, so llvmpipe's
//! denormal flushing cannot touch them) and copies each field back in declaration order.
//! Each field must come back as the words at its Rust `offset_of!`, and element 1 checks
//! the array stride against `size_of`.

mod gpu_common;

use std::mem::{offset_of, size_of};

use gpu_common::gpu;
use shutter_render::layout::*;
use wgpu::util::DeviceExt;

/// (field, WGSL kind, offset in bytes): kind is f (f32), u (u32), v3/v4 (vecN<f32>), m4.
type Field = (&'static str, &'static str, usize);

fn words(kind: &str) -> usize {
    match kind {
        "f" | "u" => 1,
        "v3" => 3,
        "v4" => 4,
        "m4" => 16,
        _ => unreachable!(),
    }
}

fn put(kind: &str, expr: &str) -> String {
    match kind {
        "u" => format!("    probe_out[n] = {expr}; n += 1u;\n"),
        "f" => format!("    probe_out[n] = bitcast<u32>({expr}); n += 1u;\n"),
        "v3" => (0..3)
            .map(|i| format!("    probe_out[n] = bitcast<u32>({expr}[{i}]); n += 1u;\n"))
            .collect(),
        "v4" => (0..4)
            .map(|i| format!("    probe_out[n] = bitcast<u32>({expr}[{i}]); n += 1u;\n"))
            .collect(),
        "m4" => (0..16)
            .map(|i| {
                format!(
                    "    probe_out[n] = bitcast<u32>({expr}[{}][{}]); n += 1u;\n",
                    i / 4,
                    i % 4
                )
            })
            .collect(),
        _ => unreachable!(),
    }
}

fn probe(name: &str, size: usize, fields: &[Field]) {
    let (g, _) = gpu();
    let mut src: String = shutter_render::SHADER_SOURCE[0].to_string();
    src += &format!(
        "@group(0) @binding(8) var<storage, read> probe_in: array<{name}>;\n@group(0) @binding(9) var<storage, read_write> probe_out: array<u32>;\n@compute @workgroup_size(1) fn probe() {{\n    let x = probe_in[1];\n    var n = 0u;\n"
    );
    for (f, kind, _) in fields {
        src += &put(kind, &format!("x.{f}"));
    }
    src += "}\n";
    let module = g.device.create_shader_module(wgpu::ShaderModuleDescriptor {
        label: Some(name),
        source: wgpu::ShaderSource::Wgsl(src.into()),
    });
    let input: Vec<u32> = (0..2 * size / 4).map(|k| (k as f32).to_bits()).collect();
    let n_out: usize = fields.iter().map(|f| words(f.1)).sum();
    let inb = g
        .device
        .create_buffer_init(&wgpu::util::BufferInitDescriptor {
            label: None,
            contents: bytemuck::cast_slice(&input),
            usage: wgpu::BufferUsages::STORAGE,
        });
    let out = g.device.create_buffer(&wgpu::BufferDescriptor {
        label: None,
        size: (n_out * 4) as u64,
        usage: wgpu::BufferUsages::STORAGE | wgpu::BufferUsages::COPY_SRC,
        mapped_at_creation: false,
    });
    let read = g.device.create_buffer(&wgpu::BufferDescriptor {
        label: None,
        size: (n_out * 4) as u64,
        usage: wgpu::BufferUsages::MAP_READ | wgpu::BufferUsages::COPY_DST,
        mapped_at_creation: false,
    });
    let layout = g
        .device
        .create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: None,
            entries: &[8, 9].map(|b| wgpu::BindGroupLayoutEntry {
                binding: b,
                visibility: wgpu::ShaderStages::COMPUTE,
                ty: wgpu::BindingType::Buffer {
                    ty: wgpu::BufferBindingType::Storage { read_only: b == 8 },
                    has_dynamic_offset: false,
                    min_binding_size: None,
                },
                count: None,
            }),
        });
    let pl = g
        .device
        .create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
            label: None,
            bind_group_layouts: &[Some(&layout)],
            immediate_size: 0,
        });
    let pipeline = g
        .device
        .create_compute_pipeline(&wgpu::ComputePipelineDescriptor {
            label: None,
            layout: Some(&pl),
            module: &module,
            entry_point: Some("probe"),
            compilation_options: Default::default(),
            cache: None,
        });
    let bg = g.device.create_bind_group(&wgpu::BindGroupDescriptor {
        label: None,
        layout: &layout,
        entries: &[
            wgpu::BindGroupEntry {
                binding: 8,
                resource: inb.as_entire_binding(),
            },
            wgpu::BindGroupEntry {
                binding: 9,
                resource: out.as_entire_binding(),
            },
        ],
    });
    let mut enc = g.device.create_command_encoder(&Default::default());
    {
        let mut p = enc.begin_compute_pass(&Default::default());
        p.set_pipeline(&pipeline);
        p.set_bind_group(0, &bg, &[]);
        p.dispatch_workgroups(1, 1, 1);
    }
    enc.copy_buffer_to_buffer(&out, 0, &read, 0, (n_out * 4) as u64);
    g.queue.submit([enc.finish()]);
    read.map_async(wgpu::MapMode::Read, .., |r| r.unwrap());
    g.device.poll(wgpu::PollType::wait_indefinitely()).unwrap();
    let got: Vec<u32> = bytemuck::cast_slice(&read.get_mapped_range(..).unwrap()).to_vec();
    let mut at = 0;
    for (f, kind, offset) in fields {
        for j in 0..words(kind) {
            let word = size / 4 + offset / 4 + j;
            let expect = (word as f32).to_bits();
            assert_eq!(
                got[at],
                expect,
                "{name}.{f} word {j}: the shader read word {} where Rust puts word {word}",
                f32::from_bits(got[at])
            );
            at += 1;
        }
    }
}

macro_rules! probe_struct {
    ($test:ident, $t:ty, [$($f:ident: $k:literal),* $(,)?]) => {
        #[test]
        fn $test() {
            probe(stringify!($t), size_of::<$t>(), &[$((stringify!($f), $k, offset_of!($t, $f))),*]);
        }
    };
}

probe_struct!(triangle_layout, Triangle, [v0: "v3", material: "u", e1: "v3", _pad0: "u", e2: "v3", _pad1: "u"]);
probe_struct!(material_layout, Material, [albedo: "v4", emission: "v4"]);
probe_struct!(area_light_layout, AreaLight, [corner: "v3", area: "f", edge_u: "v4", edge_v: "v4", normal: "v4", emission: "v4"]);
probe_struct!(frame_params_layout, FrameParams, [width: "u", height: "u", seed: "u", mode: "u", node_count: "u", light_count: "u", sun_enabled: "u", _pad0: "u", sky: "v4", sun_direction: "v4", sun_irradiance: "v4"]);
probe_struct!(camera_params_layout, CameraParams, [lookup: "u", entry_count: "u", key_count: "u", warp: "u", warp_exponent: "f", open: "f", close: "f", aspect: "f", row_delay: "f", exposure: "f", rows_bottom_up: "u", fov_deg: "f"]);
probe_struct!(camera_entry_layout, CameraEntry, [packed0: "v4", packed1: "v4", packed2: "v4"]);
probe_struct!(exact_key_layout, ExactKey, [m: "m4", rotation: "v4", time: "f", fov_deg: "f", _pad0: "f", _pad1: "f"]);
probe_struct!(pass_params_layout, PassParams, [tile_x: "u", tile_y: "u", tile_width: "u", tile_height: "u", sample_index: "u", sample_count: "u", row_stride: "u", _pad2: "u"]);
probe_struct!(trace_ray_layout, TraceRay, [origin: "v3", tmax: "f", direction: "v3", any_hit: "u"]);
probe_struct!(trace_hit_layout, TraceHit, [primitive: "u", t: "f", _pad0: "u", _pad1: "u"]);
probe_struct!(instance_record_layout, InstanceRecord, [bounds_min: "v3", entry_base: "u", bounds_max: "v3", entry_count: "u", node_base: "u", triangle_base: "u", slot_base: "u", material: "u", lookup: "u", window_start: "f", window_end: "f", window_scale: "f"]);
probe_struct!(instance_entry_layout, InstanceEntry, [world_from_object: "m4", object_from_world: "m4"]);
probe_struct!(tlas_node_layout, TlasNode, [bounds_min: "v3", skip: "u", bounds_max: "v3", item: "u"]);
