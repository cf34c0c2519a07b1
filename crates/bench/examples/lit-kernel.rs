//! The lit kernel's breakdown alone (the lit box and the peer scene, GPU against the CPU
//! reference, interleaved): `cargo run --release -p shutter-bench --example lit-kernel
//! [--quick]`, about a minute on 2 cores with lavapipe. The whole benchmark prints the
//! same tables in `throughput.md`.

use std::path::Path;

use shutter_bench::{lit_kernel_breakdowns, GpuBench, ThroughputConfig};

fn main() -> anyhow::Result<()> {
    let quick = std::env::args().any(|a| a == "--quick");
    let cfg = if quick {
        ThroughputConfig::quick()
    } else {
        ThroughputConfig::full()
    };
    let g = GpuBench::open()?;
    let mut md = String::new();
    lit_kernel_breakdowns(&g, Path::new("assets"), &cfg, &mut md)?;
    println!("{md}");
    Ok(())
}
