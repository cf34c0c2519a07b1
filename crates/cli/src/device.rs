//! Where a render runs (`--device gpu|cpu|auto`): the GPU (any Vulkan adapter, lavapipe
//! included), or the CPU reference when asked to, when no adapter exists, or (`auto`) when
//! the only adapter emulates a GPU on the CPU and the CPU reference is faster for the
//! scene; with a progress bar on a terminal.

use std::io::IsTerminal;

use anyhow::Result;
use clap::ValueEnum;
use indicatif::{ProgressBar, ProgressStyle};
use shutter_render::{render_cpu, Gpu, GpuRenderer, Image, RenderError, RenderJob};

use crate::error::{bad, render_error};
#[cfg(doc)]
use shutter_core::scene::SceneDesc;

/// The device `--device` asks for.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, ValueEnum)]
pub enum DeviceChoice {
    /// The GPU, except where the CPU reference is faster: no adapter, or a CPU-emulated
    /// adapter (lavapipe, SwiftShader) with a lit scene ([`cpu_is_faster`]).
    #[default]
    Auto,
    /// The GPU; no adapter is an error.
    Gpu,
    /// The CPU reference tracer.
    Cpu,
}

/// The rule of `--device auto`: the CPU reference where the adapter runs on the CPU
/// (`adapter_on_cpu`, [`Gpu::runs_on_cpu`]: lavapipe, SwiftShader) and the
/// scene is lit (area lights or a sun, i.e. shadow rays). `shutter bench`'s throughput
/// section measures why. On lavapipe (2 cores, Mesa 22.3.6), in one run, the lit kernel
/// ran at 0.77× the CPU reference on the lit box and 0.87× on the peer scene; primary
/// rays ran at 1.10–1.52× (`docs/bench/throughput.md`, "Where the lit kernel's time
/// goes").
pub fn cpu_is_faster(adapter_on_cpu: bool, lit: bool) -> bool {
    adapter_on_cpu && lit
}

/// The device a render runs on.
pub enum Device {
    /// A wgpu device with the compiled kernels.
    Gpu {
        /// The device and queue.
        gpu: Box<Gpu>,
        /// The kernels.
        renderer: Box<GpuRenderer>,
    },
    /// The CPU reference tracer.
    Cpu,
}

impl Device {
    /// The device `choice` picks for a scene that is `lit` ([`SceneDesc::is_lit`]): `cpu` the CPU reference; `gpu` the adapter
    /// (none is bad input, exit 2); `auto` the adapter, or the CPU reference with a
    /// one-line notice when there is none or when [`cpu_is_faster`] for this scene.
    pub fn open(choice: DeviceChoice, lit: bool) -> Result<Device> {
        if choice == DeviceChoice::Cpu {
            return Ok(Device::Cpu);
        }
        match Gpu::new() {
            Ok(gpu) => {
                let info = &gpu.adapter_info;
                if choice == DeviceChoice::Auto && cpu_is_faster(gpu.runs_on_cpu(), lit) {
                    eprintln!(
                        "notice: the only GPU adapter, {}, runs on the CPU, where the CPU reference tracer is faster for a lit scene: rendering on it (--device gpu to use the adapter).",
                        info.name
                    );
                    return Ok(Device::Cpu);
                }
                let renderer = GpuRenderer::new(&gpu.device).map_err(render_error)?;
                Ok(Device::Gpu {
                    gpu: Box::new(gpu),
                    renderer: Box::new(renderer),
                })
            }
            Err(RenderError::NoAdapter(msg)) if choice == DeviceChoice::Gpu => Err(bad(
                anyhow::anyhow!("--device gpu: no Vulkan adapter: {msg}"),
            )),
            Err(RenderError::NoAdapter(msg)) => {
                // The message names the driver package to install (mesa-vulkan-drivers).
                eprintln!(
                    "notice: no Vulkan adapter: {msg}. Rendering on the CPU reference tracer instead."
                );
                Ok(Device::Cpu)
            }
            Err(e) => Err(render_error(e)),
        }
    }

    /// The device as the closing line names it.
    pub fn name(&self) -> String {
        match self {
            Device::Gpu { gpu, .. } => {
                format!("{} ({:?})", gpu.adapter_info.name, gpu.adapter_info.backend)
            }
            Device::Cpu => format!(
                "CPU reference tracer, {} threads",
                std::thread::available_parallelism().map_or(1, |n| n.get())
            ),
        }
    }

    /// Render `job`, with a progress bar labelled `label` on a terminal.
    pub fn render(&self, job: &RenderJob, label: &str) -> Result<Image> {
        let bar = progress_bar(label, job.total_samples());
        let mut progress = |done: u64, total: u64| {
            bar.set_length(total);
            bar.set_position(done);
        };
        let image = self.render_with(job, &mut progress)?;
        bar.finish_and_clear();
        Ok(image)
    }

    /// Render `job`, reporting (samples done, samples in all) to `progress`.
    pub fn render_with(
        &self,
        job: &RenderJob,
        progress: &mut dyn FnMut(u64, u64),
    ) -> Result<Image> {
        Ok(match self {
            Device::Gpu { gpu, renderer } => renderer
                .render(&gpu.device, &gpu.queue, job, progress)
                .map_err(render_error)?,
            Device::Cpu => render_cpu(job, progress),
        })
    }
}

/// A progress bar of `len` steps labelled `label` on a terminal; hidden elsewhere.
pub fn progress_bar(label: &str, len: u64) -> ProgressBar {
    if !std::io::stderr().is_terminal() {
        return ProgressBar::hidden();
    }
    let bar = ProgressBar::new(len);
    bar.set_style(
        ProgressStyle::with_template("{msg} [{bar:40}] {percent:>3}% {elapsed_precise} eta {eta}")
            .unwrap_or_else(|_| ProgressStyle::default_bar())
            .progress_chars("=> "),
    );
    bar.set_message(label.to_string());
    bar
}
