//! What one run measured: [`Results`], the input of the report.

use crate::config::Config;
use crate::{accuracy, gpu, objects, schemes, timing};

/// What the GPU sections measured (each `Err` holds why it failed).
#[derive(Default)]
pub struct GpuResults {
    /// Adapter name and driver.
    pub device: Option<(String, String)>,
    /// Lookup share of frame time.
    pub lookup: Option<Result<Vec<gpu::LookupCost>, String>>,
    /// Image RMSE.
    pub image: Option<Result<Vec<gpu::ImageError>, String>>,
    /// Exact against a fine table.
    pub exact_check: Option<Result<Vec<gpu::ExactCheck>, String>>,
    /// Triangle sweep.
    pub meshes: Option<Result<Vec<gpu::MeshScale>, String>>,
    /// Image-size and sample sweeps (mesh name, sizes, samples).
    pub frames: Option<Result<gpu::FrameSweeps, String>>,
    /// Why the GPU half did not run at all.
    pub not_run: Option<String>,
    /// The adapter runs on the CPU (lavapipe).
    pub cpu_adapter: bool,
    /// The triangle sweep's growth rates use CPU time instead of wall time: the adapter
    /// runs on the CPU and other processes used more than [`CONTENDED`] of the machine
    /// during the sweep.
    pub scale_cpu_basis: bool,
    /// The same for the image-size and sample sweeps.
    pub frames_cpu_basis: bool,
    /// The lookup costs are stated by the per-round ratios (other processes used more
    /// than [`CONTENDED`] of the machine meanwhile) rather than by the fastest frames.
    pub lookup_paired: bool,
}

/// Everything one run measured.
pub struct Results {
    /// The configuration.
    pub config: Config,
    /// Accuracy sweep.
    pub sweep: accuracy::Sweep,
    /// Between schemes.
    pub schemes: (Vec<schemes::SchemeRow>, Vec<schemes::Refusal>),
    /// CPU cost.
    pub cost: Vec<timing::CostRow>,
    /// GPU sections.
    pub gpu: GpuResults,
    /// Moving objects.
    pub objects: objects::ObjectResults,
    /// Wall time of each section, seconds.
    pub sections: Vec<Section>,
    /// Start time (UTC, ISO 8601).
    pub started: String,
    /// The command line.
    pub command: String,
}

/// Share of the machine's CPU time used by other processes above which a CPU
/// adapter's wall times are judged disturbed (one core of two busy elsewhere is 0.5).
pub const CONTENDED: f64 = 0.15;

/// One timed section of the run.
#[derive(Clone, Debug)]
pub struct Section {
    /// Its name.
    pub name: String,
    /// Wall time, seconds.
    pub seconds: f64,
    /// Share of the machine's CPU time that other processes used meanwhile (Linux),
    /// which disturbs every timing, lavapipe's most: it runs on the same cores.
    pub others_cpu: Option<f64>,
}
