//! `shutter render --frames`: a shot, frame after frame on one device. Each frame is
//! [`SceneDesc::at_frame`] of the scene (its own shutter interval and seed), loaded and
//! tabled for that interval alone, so a frame rendered alone or inside a range is the
//! same picture bit for bit. The meshes are read once for the range, and the trees that
//! do not depend on the frame are built once ([`ShotGeometry`]). An output that exists is left alone unless `--overwrite`; a
//! failed frame stops the command with its number, and the frames before it stay written.

use std::path::{Path, PathBuf};
use std::time::Instant;

use anyhow::Result;
use shutter_core::cut::HeldCut;
use shutter_core::scene::SceneDesc;
use shutter_render::{write_image, FrameCamera, RenderJob, ShotGeometry};

use crate::args::RenderArgs;
use crate::commands::{apply_overrides, check_output, load, wrote_line};
use crate::device::{progress_bar, Device};
use crate::error::{bad, render_error, BadInput};
use crate::frames::{outputs, FrameRange};

/// Render every frame of `range` of `a.scene` to its output name.
pub fn render(a: &RenderArgs, range: FrameRange) -> Result<()> {
    let name = outputs(&a.output, range).map_err(|e| bad(anyhow::anyhow!(e)))?;
    check_output(&name(range.first), &["png", "exr"])?;
    let mut desc = load(&a.scene)?;
    apply_overrides(&mut desc, a.scheme, &a.overrides)?;
    if let Err(e) = desc.at_frame(range.first) {
        return Err(bad(anyhow::anyhow!("{}: {e}", a.scene.display())));
    }
    let todo: Vec<(u32, PathBuf)> = range
        .iter()
        .map(|f| (f, name(f)))
        .filter(|(f, out)| {
            let keep = a.overwrite || !out.is_file();
            if !keep {
                eprintln!(
                    "frame {f}: {} exists, left alone (--overwrite replaces it)",
                    out.display()
                );
            }
            keep
        })
        .collect();
    let start = Instant::now();
    if !todo.is_empty() {
        let device = Device::open(a.overrides.device(), desc.is_lit())?;
        render_all(&desc, &todo, range, &device)?;
    }
    eprintln!(
        "rendered {} of {} frames ({} left alone) in {:.2} s",
        todo.len(),
        range.len(),
        range.len() - todo.len() as u64,
        start.elapsed().as_secs_f64()
    );
    Ok(())
}

/// The frames of `todo` in order under one progress bar over them all.
fn render_all(
    desc: &SceneDesc,
    todo: &[(u32, PathBuf)],
    range: FrameRange,
    device: &Device,
) -> Result<()> {
    let frames = todo.len() as u64;
    let label = format!("frames {}-{}", range.first, range.last);
    let bar = progress_bar(&label, frames);
    let mut geometry = ShotGeometry::new();
    for (i, (f, out)) in todo.iter().enumerate() {
        // Every frame has the same samples: the bar spans them all, frame i from i·total.
        let mut progress = |done: u64, total: u64| {
            bar.set_length(total * frames);
            bar.set_position(total * i as u64 + done);
        };
        let (line, notices) = render_frame(desc, *f, out, device, &mut geometry, &mut progress)
            .map_err(|e| in_frame(*f, e))?;
        bar.suspend(|| {
            for n in notices {
                eprintln!("notice: frame {f}: {n}");
            }
            eprintln!("frame {f}: {line}");
        });
    }
    bar.finish_and_clear();
    Ok(())
}

/// Frame `frame` of `desc` written to `out`, its scene made from `geometry` (what the
/// frames before it read and built); its closing line and the camera cuts it rendered
/// by holding the camera (`CameraDesc::held_cuts`, one notice each).
fn render_frame(
    desc: &SceneDesc,
    frame: u32,
    out: &Path,
    device: &Device,
    geometry: &mut ShotGeometry,
    progress: &mut dyn FnMut(u64, u64),
) -> Result<(String, Vec<HeldCut>)> {
    let at = desc.at_frame(frame).map_err(bad)?;
    let t0 = Instant::now();
    let scene = geometry.scene(&at).map_err(render_error)?;
    let (w, h) = (at.image.width, at.image.height);
    let camera = FrameCamera::new(&at.camera, w, h).map_err(render_error)?;
    // The frame's table was made, so its cuts are known to be at its edges.
    let cuts = at.camera.held_cuts().unwrap_or_default();
    let job = RenderJob::new(&scene, &camera, &at.image).map_err(render_error)?;
    let setup = t0.elapsed().as_secs_f64();
    let t1 = Instant::now();
    let image = device.render_with(&job, progress)?;
    let seconds = t1.elapsed().as_secs_f64();
    write_image(&image, out).map_err(render_error)?;
    let line = format!(
        "{}; scene and tables in {setup:.3} s (trees {:.3} s)",
        wrote_line(out, &at, &camera, seconds, device),
        scene.build_time().as_secs_f64()
    );
    Ok((line, cuts))
}

/// `e` with the frame's number in front, bad input kept bad (exit 2).
fn in_frame(frame: u32, e: anyhow::Error) -> anyhow::Error {
    match e.downcast_ref::<BadInput>() {
        Some(b) => bad(anyhow::anyhow!("frame {frame}: {b}")),
        None => e.context(format!("frame {frame}")),
    }
}
