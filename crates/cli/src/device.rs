//! Where a render runs: the GPU (any Vulkan adapter, lavapipe included), or the CPU
//! reference when asked to or when no adapter exists; with a progress bar on a terminal.

use std::io::IsTerminal;

use anyhow::Result;
use indicatif::{ProgressBar, ProgressStyle};
use shutter_render::{render_cpu, Gpu, GpuRenderer, Image, RenderError, RenderJob};

use crate::error::render_error;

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
    /// The GPU, or the CPU reference with a notice when there is no adapter (or when
    /// `force_cpu`).
    pub fn open(force_cpu: bool) -> Result<Device> {
        if force_cpu {
            return Ok(Device::Cpu);
        }
        match Gpu::new() {
            Ok(gpu) => {
                let renderer = GpuRenderer::new(&gpu.device).map_err(render_error)?;
                Ok(Device::Gpu {
                    gpu: Box::new(gpu),
                    renderer: Box::new(renderer),
                })
            }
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
