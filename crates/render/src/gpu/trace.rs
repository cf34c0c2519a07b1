//! The ray-list kernel: closest or any hit of a list of render-space rays.

use super::bindings::{RayGroup, SceneGroup};
use super::pipelines::TRACE_WORKGROUP;
use super::readback::read_buffer;
use super::{GpuRenderer, PreparedScene};
use crate::error::RenderError;
use crate::layout::{TraceHit, TraceRay};

impl GpuRenderer {
    /// Trace a list of render-space rays: closest hit, or any hit where `any_hit ≠ 0`.
    /// The hit's `primitive` is the triangle's BVH slot (see
    /// [`crate::Scene::original_index`]).
    ///
    /// # Errors
    /// `RenderError::Gpu` on a device error. Moving meshes are placed at the shutter's
    /// opening (a `TraceRay` carries no time), as [`crate::trace_rays_cpu`] does.
    pub fn trace_rays(
        &self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        prepared: &PreparedScene,
        rays: &[TraceRay],
    ) -> Result<Vec<TraceHit>, RenderError> {
        if rays.is_empty() {
            return Ok(Vec::new());
        }
        let scope = device.push_error_scope(wgpu::ErrorFilter::Validation);
        let group = RayGroup::upload(device, rays);
        let size = (rays.len() * size_of::<TraceHit>()) as u64;
        let staging = device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("hits readback"),
            size,
            usage: wgpu::BufferUsages::MAP_READ | wgpu::BufferUsages::COPY_DST,
            mapped_at_creation: false,
        });
        let bind_group = group.bind(device, &self.layouts.rays);
        let mut encoder = device.create_command_encoder(&wgpu::CommandEncoderDescriptor {
            label: Some("trace rays"),
        });
        {
            let mut cpass = encoder.begin_compute_pass(&wgpu::ComputePassDescriptor {
                label: Some("trace rays"),
                timestamp_writes: None,
            });
            cpass.set_pipeline(&self.pipelines.trace);
            cpass.set_bind_group(SceneGroup::GROUP, &prepared.bind_group, &[]);
            cpass.set_bind_group(RayGroup::GROUP, &bind_group, &[]);
            cpass.dispatch_workgroups((rays.len() as u32).div_ceil(TRACE_WORKGROUP), 1, 1);
        }
        encoder.copy_buffer_to_buffer(&group.hits, 0, &staging, 0, size);
        queue.submit([encoder.finish()]);
        let bytes = read_buffer(device, &staging, size)?;
        if let Some(e) = pollster::block_on(scope.pop()) {
            return Err(RenderError::Gpu(e.to_string()));
        }
        Ok(bytemuck::cast_slice(&bytes).to_vec())
    }
}
