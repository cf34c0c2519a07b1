//! The device: opening the best adapter with its own limits, and describing it.

use crate::error::RenderError;

/// What to install when no adapter is found.
pub const DRIVER_HINT: &str = "Shutter needs a Vulkan driver; on Debian/Ubuntu install the package \
`mesa-vulkan-drivers` (lavapipe, a Vulkan implementation on the CPU), or render with the CPU reference";

/// The error for a missing adapter, naming the driver package.
pub fn no_adapter_error(detail: &str) -> RenderError {
    RenderError::NoAdapter(format!("{detail}. {DRIVER_HINT}"))
}

/// A device and queue on the best adapter.
pub struct Gpu {
    /// The device.
    pub device: wgpu::Device,
    /// Its queue.
    pub queue: wgpu::Queue,
    /// The adapter's description.
    pub adapter_info: wgpu::AdapterInfo,
}

impl Gpu {
    /// Open the first high-performance adapter of the primary backends (Vulkan, Metal,
    /// DX12; `WGPU_BACKEND` overrides), with the adapter's own limits.
    ///
    /// # Errors
    /// `RenderError::NoAdapter` (naming `mesa-vulkan-drivers`) when there is none;
    /// `RenderError::Gpu` when the device request fails.
    pub fn new() -> Result<Gpu, RenderError> {
        let mut desc = wgpu::InstanceDescriptor::new_without_display_handle();
        desc.backends = wgpu::Backends::PRIMARY;
        let instance = wgpu::Instance::new(desc.with_env());
        let adapter = pollster::block_on(instance.request_adapter(&wgpu::RequestAdapterOptions {
            power_preference: wgpu::PowerPreference::HighPerformance,
            force_fallback_adapter: false,
            compatible_surface: None,
            ..Default::default()
        }))
        .map_err(|e| no_adapter_error(&e.to_string()))?;
        let adapter_info = adapter.get_info();
        let (device, queue) = pollster::block_on(adapter.request_device(&wgpu::DeviceDescriptor {
            label: Some("shutter"),
            // Subgroup operations where the adapter has them: only the benchmark's
            // divergence counters use them (pipelines.rs COUNTERS_SOURCE).
            required_features: adapter.features() & wgpu::Features::SUBGROUP,
            required_limits: adapter.limits(),
            memory_hints: wgpu::MemoryHints::Performance,
            ..Default::default()
        }))
        .map_err(|e| RenderError::Gpu(format!("device request on {}: {e}", adapter_info.name)))?;
        Ok(Gpu {
            device,
            queue,
            adapter_info,
        })
    }

    /// True when the adapter emulates a GPU on the CPU (wgpu's `DeviceType::Cpu`:
    /// lavapipe, SwiftShader).
    pub fn runs_on_cpu(&self) -> bool {
        self.adapter_info.device_type == wgpu::DeviceType::Cpu
    }

    /// Adapter name, driver, backend and the limits that matter here.
    pub fn describe(&self) -> String {
        let i = &self.adapter_info;
        let l = self.device.limits();
        format!(
            "adapter: {} ({:?})\ndriver: {} {}\nbackend: {:?}\nmax storage buffer binding: {} MiB\nmax buffer size: {} MiB\nmax compute workgroup: {}×{}×{} ({} invocations)\nmax workgroups per dimension: {}",
            i.name,
            i.device_type,
            i.driver,
            i.driver_info,
            i.backend,
            l.max_storage_buffer_binding_size >> 20,
            l.max_buffer_size >> 20,
            l.max_compute_workgroup_size_x,
            l.max_compute_workgroup_size_y,
            l.max_compute_workgroup_size_z,
            l.max_compute_invocations_per_workgroup,
            l.max_compute_workgroups_per_dimension,
        )
    }
}
