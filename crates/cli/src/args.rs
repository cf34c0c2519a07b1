//! Command-line arguments.

use std::path::PathBuf;

use clap::{Args, Parser, Subcommand};
use shutter_core::{Lookup, Scheme};

/// Shutter: camera motion blur done right, fast, and measured.
#[derive(Parser, Debug)]
#[command(name = "shutter", version, about)]
pub struct Cli {
    /// What to do.
    #[command(subcommand)]
    pub command: Command,
}

/// The subcommands.
#[derive(Subcommand, Debug)]
pub enum Command {
    /// Render a scene file to a PNG (8-bit sRGB) or OpenEXR (linear RGB + depth).
    Render(RenderArgs),
    /// Render the scene under every scheme, side by side, with differences against trs-slerp.
    Compare(CompareArgs),
    /// Evaluate the scene's camera path at given key times.
    Path(PathArgs),
    /// Show the Vulkan adapter, driver and limits that wgpu sees.
    Info,
    /// Measure speed against error: writes CSV, Markdown and SVG plots into a folder.
    Bench(BenchArgs),
}

/// Options shared by `render` and `compare`.
#[derive(Args, Debug, Clone)]
pub struct Overrides {
    /// Samples per pixel (overrides [image].spp).
    #[arg(long)]
    pub spp: Option<u32>,
    /// Table entries: a number or `auto` (overrides [camera].table).
    #[arg(long)]
    pub table: Option<String>,
    /// Camera lookup: nearest, linear or exact (overrides [camera].lookup).
    #[arg(long)]
    pub lookup: Option<Lookup>,
    /// Image size WxH (overrides [image].width and height).
    #[arg(long, allow_hyphen_values = true)]
    pub size: Option<String>,
    /// Use the CPU reference tracer instead of the GPU.
    #[arg(long)]
    pub cpu: bool,
}

/// `shutter render`.
#[derive(Args, Debug)]
pub struct RenderArgs {
    /// The scene file (TOML).
    pub scene: PathBuf,
    /// Output image: .png or .exr.
    #[arg(short, long, default_value = "out.png")]
    pub output: PathBuf,
    /// Interpolation scheme (overrides [camera].scheme).
    #[arg(long)]
    pub scheme: Option<Scheme>,
    /// Shared overrides.
    #[command(flatten)]
    pub overrides: Overrides,
}

/// `shutter compare`.
#[derive(Args, Debug)]
pub struct CompareArgs {
    /// The scene file (TOML).
    pub scene: PathBuf,
    /// Output grid image (.png).
    #[arg(short, long)]
    pub output: PathBuf,
    /// Shared overrides.
    #[command(flatten)]
    pub overrides: Overrides,
}

/// `shutter path`.
#[derive(Args, Debug)]
pub struct PathArgs {
    /// The scene file (only its [camera] table is read).
    pub scene: PathBuf,
    /// Interpolation scheme (overrides [camera].scheme).
    #[arg(long)]
    pub scheme: Option<Scheme>,
    /// Comma-separated key times (default: every key time and the midpoints between).
    #[arg(long, value_delimiter = ',', allow_hyphen_values = true)]
    pub times: Option<Vec<f64>>,
    /// Print JSON instead of a table.
    #[arg(long)]
    pub json: bool,
}

/// `shutter bench`.
#[derive(Args, Debug)]
pub struct BenchArgs {
    /// Folder for the CSV, Markdown and SVG outputs (created if missing). Default:
    /// `docs/bench` (the figures the README quotes), or `target/bench-quick` with
    /// `--quick`, so a smoke run never overwrites them.
    #[arg(short, long)]
    pub out: Option<PathBuf>,
    /// A smoke run (well under a minute): few paths, small tables, tiny frames. Its
    /// figures are not for quoting.
    #[arg(long)]
    pub quick: bool,
    /// Measure the CPU half only (no Vulkan adapter needed).
    #[arg(long)]
    pub skip_gpu: bool,
    /// The assets folder (scenes and meshes).
    #[arg(long, default_value = "assets")]
    pub assets: PathBuf,
}
