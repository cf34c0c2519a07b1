//! The camera lookup's cost alone (issue 13, goal 5: `linear` within 3% of a static
//! camera in lit frames): the lit box and the dragon's primary rays, the four camera
//! modes interleaved frame by frame, wall and CPU time:
//! `cargo run --release -p shutter-bench --example lookup-cost [--quick] [--rounds N]`,
//! about four minutes on 2 cores with lavapipe (25 rounds). The whole benchmark prints
//! the same tables at the end of `throughput.md`.

use std::path::Path;

use anyhow::Context;
use shutter_bench::{lookup_costs, GpuBench, ThroughputConfig};

fn main() -> anyhow::Result<()> {
    let args: Vec<String> = std::env::args().collect();
    let mut cfg = if args.iter().any(|a| a == "--quick") {
        ThroughputConfig::quick()
    } else {
        ThroughputConfig::full()
    };
    if let Some(i) = args.iter().position(|a| a == "--rounds") {
        let n = args.get(i + 1).context("--rounds needs a number")?;
        cfg.lookup_rounds = n
            .parse()
            .with_context(|| format!("--rounds: not a number of rounds: {n}"))?;
    }
    let g = GpuBench::open()?;
    let mut md = String::new();
    lookup_costs(&g, Path::new("assets"), &cfg, &mut md)?;
    println!("{md}");
    Ok(())
}
