//! Command-line arguments: clap derive, with typed value parsers so that `--help` lists
//! the schemes and lookups and a bad value is refused before any work.
// The `///` comments below are clap's help text, printed verbatim: `[camera].table`
// names a table of the scene file, not an item, and must stay unescaped.
#![allow(rustdoc::broken_intra_doc_links)]

use std::path::PathBuf;

use clap::builder::{PossibleValue, TypedValueParser};
use clap::{Args, Parser, Subcommand};
use shutter_core::scene::{TableSize, MAX_IMAGE_SIDE};
use shutter_core::table::TABLE_FIXED_MAX;
use shutter_core::{Lookup, Scheme};

use crate::device::DeviceChoice;
use crate::frames::{parse_frames, FrameRange};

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

/// A value parser over the names a type parses from (`FromStr`), which lists them as the
/// possible values in `--help` and keeps the type's own message for a bad one.
#[derive(Clone)]
pub struct Named<T: 'static> {
    names: Vec<&'static str>,
    _marker: std::marker::PhantomData<fn() -> T>,
}

impl<T> TypedValueParser for Named<T>
where
    T: std::str::FromStr + Clone + Send + Sync + 'static,
    T::Err: Into<Box<dyn std::error::Error + Send + Sync + 'static>>,
{
    type Value = T;

    fn parse_ref(
        &self,
        cmd: &clap::Command,
        arg: Option<&clap::Arg>,
        value: &std::ffi::OsStr,
    ) -> Result<T, clap::Error> {
        clap::builder::StringValueParser::new()
            .try_map(|s| s.parse::<T>())
            .parse_ref(cmd, arg, value)
    }

    fn possible_values(&self) -> Option<Box<dyn Iterator<Item = PossibleValue> + '_>> {
        Some(Box::new(self.names.iter().map(PossibleValue::new)))
    }
}

fn scheme_parser() -> Named<Scheme> {
    Named {
        names: Scheme::ALL.map(Scheme::name).to_vec(),
        _marker: std::marker::PhantomData,
    }
}

fn lookup_parser() -> Named<Lookup> {
    Named {
        names: [Lookup::Nearest, Lookup::Linear, Lookup::Exact]
            .map(Lookup::name)
            .to_vec(),
        _marker: std::marker::PhantomData,
    }
}

/// `--size WxH`, each side in 1..=MAX_IMAGE_SIDE.
fn parse_size(s: &str) -> Result<(u32, u32), String> {
    let parse = || -> Option<(u32, u32)> {
        let (w, h) = s.split_once(['x', 'X'])?;
        Some((w.trim().parse().ok()?, h.trim().parse().ok()?))
    };
    let max = MAX_IMAGE_SIDE;
    match parse() {
        Some((w, h)) if (1..=max).contains(&w) && (1..=max).contains(&h) => Ok((w, h)),
        _ => Err(format!(
            "--size `{s}`: expected WxH with each side in 1..={max}, e.g. 640x480"
        )),
    }
}

/// `--table auto` or a number of entries in 1..=TABLE_FIXED_MAX.
fn parse_table(t: &str) -> Result<TableSize, String> {
    match t {
        "auto" => Ok(TableSize::Auto),
        n => match n.parse::<usize>() {
            Ok(n) if (1..=TABLE_FIXED_MAX).contains(&n) => Ok(TableSize::Fixed(n)),
            _ => Err(format!(
                "--table `{t}`: expected `auto` or a number of entries in 1..={TABLE_FIXED_MAX}"
            )),
        },
    }
}

/// `--spp N` in 1..=MAX_SPP.
fn parse_spp(s: &str) -> Result<u32, String> {
    let max = shutter_core::scene::MAX_SPP;
    match s.parse::<u32>() {
        Ok(n) if (1..=max).contains(&n) => Ok(n),
        _ => Err(format!("--spp {s}: expected 1..={max}")),
    }
}

/// Options shared by `render` and `compare`.
#[derive(Args, Debug, Clone)]
pub struct Overrides {
    /// Samples per pixel (overrides [image].spp).
    #[arg(long, value_parser = parse_spp)]
    pub spp: Option<u32>,
    /// Table entries: a number or `auto` (overrides [camera].table).
    #[arg(long, value_parser = parse_table)]
    pub table: Option<TableSize>,
    /// Camera lookup (overrides [camera].lookup).
    #[arg(long, value_parser = lookup_parser())]
    pub lookup: Option<Lookup>,
    /// Image size WxH (overrides [image].width and height).
    #[arg(long, value_name = "WxH", allow_hyphen_values = true, value_parser = parse_size)]
    pub size: Option<(u32, u32)>,
    /// Sampler seed (overrides [image].seed); by frame number, each frame's seed is
    /// mixed from it and the frame (see the README).
    #[arg(long)]
    pub seed: Option<u32>,
    /// Where to render: `auto` takes the GPU unless the CPU reference is faster here (no
    /// adapter, or a CPU-emulated one such as lavapipe with a lit scene).
    #[arg(long, value_enum, default_value_t = DeviceChoice::Auto)]
    pub device: DeviceChoice,
    /// Use the CPU reference tracer instead of the GPU (the same as `--device cpu`).
    #[arg(long, conflicts_with = "device")]
    pub cpu: bool,
}

impl Overrides {
    /// The device asked for, `--cpu` included.
    pub fn device(&self) -> DeviceChoice {
        if self.cpu {
            DeviceChoice::Cpu
        } else {
            self.device
        }
    }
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
    #[arg(long, value_parser = scheme_parser())]
    pub scheme: Option<Scheme>,
    /// Render frames by number: N, A-B or A-BxS (every S-th); a run of `#` in the output
    /// name becomes the zero-padded frame number (shot_####.exr).
    #[arg(long, value_parser = parse_frames)]
    pub frames: Option<FrameRange>,
    /// With --frames: replace frames already written (else they are left alone).
    #[arg(long, requires = "frames")]
    pub overwrite: bool,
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
    #[arg(long, value_parser = scheme_parser())]
    pub scheme: Option<Scheme>,
    /// Comma-separated key times (default: every key time and the midpoints between).
    #[arg(long, value_delimiter = ',', allow_hyphen_values = true, value_parser = parse_time)]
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
    /// Run only the moving-objects section (object-table error, instancing and
    /// motion-bound cost): its CSVs and `objects.md`, leaving the other outputs alone.
    #[arg(long)]
    pub objects_only: bool,
    /// Run only the renderer's throughput section (BVH presets, primary rays and lit
    /// samples a second beside the CPU reference, the lit kernel's breakdown, the lookup's
    /// cost): `throughput.md`, leaving the other outputs alone.
    #[arg(long, conflicts_with = "objects_only")]
    pub throughput_only: bool,
}

/// A finite key time.
fn parse_time(s: &str) -> Result<f64, String> {
    match s.trim().parse::<f64>() {
        Ok(t) if t.is_finite() => Ok(t),
        Ok(t) => Err(format!("--times: {t} is not a finite time")),
        Err(_) => Err(format!("--times: `{s}` is not a number")),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use clap::CommandFactory;

    #[test]
    fn help_lists_schemes_and_lookups() {
        let help = Cli::command()
            .find_subcommand_mut("render")
            .unwrap()
            .render_long_help()
            .to_string();
        let schemes = Scheme::ALL.map(Scheme::name);
        for name in schemes.iter().chain(&["nearest", "linear", "exact"]) {
            assert!(help.contains(name), "`{name}` missing from --help:\n{help}");
        }
    }

    #[test]
    fn value_parsers_refuse_with_the_flag_named() {
        assert_eq!(parse_size("640x480"), Ok((640, 480)));
        assert!(parse_size("0x3").unwrap_err().contains("--size"));
        assert_eq!(parse_table("auto"), Ok(TableSize::Auto));
        assert_eq!(parse_table("7"), Ok(TableSize::Fixed(7)));
        assert!(parse_table("0").unwrap_err().contains("--table"));
        assert!(parse_spp("0").unwrap_err().contains("--spp"));
        assert!(parse_time("inf").unwrap_err().contains("--times"));
    }
}
