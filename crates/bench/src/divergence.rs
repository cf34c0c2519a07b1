//! How evenly the kernel's invocations share its work (issue 13, goal 1: divergence).
//! The whole kernel renders the frame again with the divergence counters
//! (`shaders/counters.wgsl`, `shutter_render::Profile::CountSteps` and its siblings):
//! per pixel, the traversals, traversal-loop steps and triangle tests of its camera rays
//! and of its shadow rays, and how many times its subgroup ran each with at least one
//! invocation active. Their quotient is the lanes' utilisation: the share of a
//! subgroup's lanes doing work when the subgroup does it. An invocation that waits in
//! a loop for the rest of its subgroup, or that left the loop early, costs a lane.
//!
//! Measured only where the adapter has subgroup operations (lavapipe has, with
//! subgroups of 8, one AVX2 vector); otherwise the table says so.

use std::fmt::Write as _;

use anyhow::Result;
use shutter_render::{
    FrameCamera, GpuRenderer, ImageSettings, KernelOptions, Profile, RenderJob, Scene,
};

use crate::gpu::GpuBench;

/// One counter summed over the image: camera rays', shadow rays', and the subgroups'.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub(crate) struct Count {
    /// By invocations tracing camera rays.
    pub camera: f64,
    /// By invocations tracing shadow rays.
    pub shadow: f64,
    /// Times a subgroup ran it (with any invocation active).
    pub subgroup: f64,
}

impl Count {
    /// The share of `lanes`-wide subgroups' lanes that did the work; `None` when the
    /// subgroup never ran it.
    pub fn utilisation(&self, lanes: u32) -> Option<f64> {
        (self.subgroup > 0.0)
            .then(|| (self.camera + self.shadow) / (self.subgroup * f64::from(lanes)))
    }
}

/// The counters of one frame.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Counts {
    /// Calls of `traverse` (one a ray in a static scene).
    pub traversals: Count,
    /// Iterations of the traversal loop (a node test and a stack operation each).
    pub steps: Count,
    /// Triangle tests.
    pub tests: Count,
}

/// The image of `profile`'s counter, summed: each pixel holds its samples' counts, read
/// back as their mean, so times spp and rounded to the integer it is.
fn count(
    g: &GpuBench,
    renderer: &mut GpuRenderer,
    job: &RenderJob,
    spp: u32,
    profile: Profile,
) -> Result<Count> {
    renderer.set_options(KernelOptions {
        profile,
        ..KernelOptions::default()
    });
    let image = renderer.render(&g.gpu.device, &g.gpu.queue, job, &mut |_, _| {})?;
    let mut sum = [0.0f64; 3];
    for p in &image.rgb {
        for (s, c) in sum.iter_mut().zip(p) {
            *s += (f64::from(*c) * f64::from(spp)).round();
        }
    }
    Ok(Count {
        camera: sum[0],
        shadow: sum[1],
        subgroup: sum[2],
    })
}

/// Render the frame with each counter; `None` when the device has no subgroup
/// operations.
///
/// # Errors
/// When the counting kernel fails to compile or a render fails.
pub(crate) fn counts(
    g: &GpuBench,
    scene: &Scene,
    camera: &FrameCamera,
    settings: &ImageSettings,
) -> Result<Option<Counts>> {
    if !g.gpu.device.features().contains(wgpu::Features::SUBGROUP) {
        return Ok(None);
    }
    let mut renderer = GpuRenderer::new(&g.gpu.device)?;
    let job = RenderJob::new(scene, camera, settings)?;
    let mut c = |p| count(g, &mut renderer, &job, settings.spp, p);
    Ok(Some(Counts {
        traversals: c(Profile::CountTraversals)?,
        steps: c(Profile::CountSteps)?,
        tests: c(Profile::CountTests)?,
    }))
}

/// The subgroup width, where the adapter has one width.
fn subgroup_lanes(g: &GpuBench) -> Option<u32> {
    let i = &g.gpu.adapter_info;
    (i.subgroup_min_size == i.subgroup_max_size && i.subgroup_min_size > 0)
        .then_some(i.subgroup_min_size)
}

/// The divergence table of one frame into `md`.
///
/// # Errors
/// When the counting kernel fails to compile or a render fails.
pub(crate) fn write(
    g: &GpuBench,
    md: &mut String,
    scene: &Scene,
    camera: &FrameCamera,
    settings: &ImageSettings,
) -> Result<()> {
    let Some(c) = counts(g, scene, camera, settings)? else {
        let _ = writeln!(
            md,
            "\nDivergence not measured: this adapter has no subgroup operations."
        );
        return Ok(());
    };
    let lanes = subgroup_lanes(g);
    let _ = writeln!(
        md,
        "\nDivergence (the whole kernel with the counters of `shaders/counters.wgsl`; {}):\n",
        lanes.map_or("subgroups of several widths".to_string(), |n| format!(
            "subgroups of {n} lanes"
        ))
    );
    let _ = writeln!(
        md,
        "| work | camera rays | shadow rays | a camera ray | a shadow ray | runs of a subgroup | lanes busy in a run |"
    );
    let _ = writeln!(md, "|---|---:|---:|---:|---:|---:|---:|");
    let t = c.traversals;
    let per = |x: f64, n: f64| if n > 0.0 { x / n } else { 0.0 };
    for (name, k) in [
        ("traversals", c.traversals),
        ("traversal-loop steps", c.steps),
        ("triangle tests", c.tests),
    ] {
        let busy = lanes
            .and_then(|n| k.utilisation(n))
            .map_or("—".to_string(), |u| format!("{:.0}%", 100.0 * u));
        let _ = writeln!(
            md,
            "| {name} | {:.0} | {:.0} | {:.2} | {:.2} | {:.0} | {busy} |",
            k.camera,
            k.shadow,
            per(k.camera, t.camera),
            per(k.shadow, t.shadow),
            k.subgroup
        );
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn utilisation_is_the_busy_share_of_the_lanes() {
        let c = Count {
            camera: 6.0,
            shadow: 2.0,
            subgroup: 2.0,
        };
        assert_eq!(c.utilisation(8), Some(0.5));
        assert_eq!(c.utilisation(4), Some(1.0));
        assert_eq!(Count::default().utilisation(8), None);
    }
}
