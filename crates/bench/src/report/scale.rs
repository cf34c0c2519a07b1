//! Scale: render time and BVH build time against triangles, render time against image
//! size and samples, each with its fitted growth rate.

use std::fmt::Write as _;

use anyhow::Result;

use super::gpu::{gpu_section, GpuSection};
use super::plots::Curves;
use super::Ctx;
use crate::analysis;
use crate::gpu::{FrameSweeps, MeshScale, NODE_BYTES, TRIANGLE_BYTES};
use crate::stats::Stat;
use crate::table_out::{full, markdown, opt, sig, Table};

/// `## Scale`: the triangle sweep, then the image-size and sample sweeps; returns the
/// curves the plots draw.
pub(super) fn write(md: &mut String, failures: &mut Vec<String>, cx: &Ctx) -> Result<Curves> {
    let r = cx.r;
    let mut curves = Curves::default();
    gpu_section(
        md,
        failures,
        GpuSection::titled("triangle sweep", "## Scale"),
        &r.gpu.meshes,
        |md, v| triangles(md, cx, v, &mut curves),
    )?;
    gpu_section(
        md,
        failures,
        GpuSection {
            name: "pixel and sample sweeps",
            title: None,
            not_measured: None,
            failed: "**Pixel and sample sweeps failed**:",
        },
        &r.gpu.frames,
        |md, v| frame_sweeps(md, cx, v, &mut curves),
    )?;
    Ok(curves)
}

/// The triangle sweep's first paragraph: what was rendered and how it was timed.
fn triangles_intro(md: &mut String, cx: &Ctx) {
    let (r, dev) = (cx.r, &cx.dev);
    let c = &r.config.scale;
    let _ = writeln!(
        md,
        "### Render time and BVH build time against triangles\n\nOn **{dev}**: each mesh alone, framed by a static \
         camera; primary rays at {}×{}×{} spp and direct lighting (sun and sky) at {}×{}×{} spp, the fastest of {} \
         frames (the median in brackets){}. BVH: obvhs CWBVH with the renderer's preset, built on the CPU (this \
         machine's {} threads), the fastest of {} builds below a million triangles, of two above. Shipped meshes from \
         `assets/meshes`; procedural: a bumpy torus generated at each size.\n",
        c.primary.width,
        c.primary.height,
        c.primary.spp,
        c.shade.width,
        c.shade.height,
        c.shade.spp,
        c.repeats,
        if r.gpu.scale_cpu_basis {
            "; the least CPU time of lavapipe's threads beside it, which the growth rates and the plot use: \
             other processes took more than 15% of the machine during the sweeps, and they inflate wall time, \
             not the CPU time a frame needs"
        } else {
            ""
        },
        std::thread::available_parallelism().map_or(1, |n| n.get()),
        c.build_repeats
    );
}

/// `scale_triangles.csv`, its table and growth rates.
fn triangles(md: &mut String, cx: &Ctx, v: &[MeshScale], curves: &mut Curves) -> Result<()> {
    let (r, dir, dev) = (cx.r, cx.dir, &cx.dev);
    let c = &r.config.scale;
    let rays = f64::from(c.primary.width) * f64::from(c.primary.height) * f64::from(c.primary.spp);
    triangles_intro(md, cx);
    let mut t = Table::new(&[
        "device",
        "name",
        "kind",
        "triangles",
        "nodes",
        "build_ms",
        "build_ms_median",
        "upload_ms",
        "primary_ms",
        "primary_ms_median",
        "primary_mrays_per_s",
        "shade_ms",
        "shade_ms_median",
        "primary_cpu_ms",
        "primary_cpu_ms_median",
        "shade_cpu_ms",
        "shade_cpu_ms_median",
        "skipped",
    ]);
    let mut rows = Vec::new();
    let (mut grow_tri, mut grow_shade, mut grow_build) = (Vec::new(), Vec::new(), Vec::new());
    for x in v {
        let mrays = x.primary_ms.map(|ms| rays / (ms.min * 1e-3) / 1e6);
        t.push(vec![
            dev.clone(),
            x.name.clone(),
            x.kind.into(),
            x.triangles.to_string(),
            x.nodes.to_string(),
            full(x.build_ms.min),
            full(x.build_ms.median),
            opt(x.upload_ms),
            opt(x.primary_ms.map(|m| m.min)),
            opt(x.primary_ms.map(|m| m.median)),
            opt(mrays),
            opt(x.shade_ms.map(|m| m.min)),
            opt(x.shade_ms.map(|m| m.median)),
            opt(x.primary_cpu_ms.map(|m| m.min)),
            opt(x.primary_cpu_ms.map(|m| m.median)),
            opt(x.shade_cpu_ms.map(|m| m.min)),
            opt(x.shade_cpu_ms.map(|m| m.median)),
            x.skipped.clone().unwrap_or_default(),
        ]);
        let with_median = |m: &Stat| format!("{} ({})", sig(m.min), sig(m.median));
        let mib = (x.triangles as f64 * TRIANGLE_BYTES as f64 + x.nodes as f64 * NODE_BYTES as f64)
            / f64::from(1u32 << 20);
        let mut row = vec![
            x.name.clone(),
            x.triangles.to_string(),
            sig(mib),
            with_median(&x.build_ms),
            x.primary_ms.as_ref().map_or("—".into(), with_median),
            mrays.map_or("—".into(), sig),
            x.shade_ms.as_ref().map_or("—".into(), with_median),
        ];
        if r.gpu.scale_cpu_basis {
            row.push(x.primary_cpu_ms.as_ref().map_or("—".into(), with_median));
            row.push(x.shade_cpu_ms.as_ref().map_or("—".into(), with_median));
        }
        row.push(x.skipped.clone().unwrap_or_default());
        rows.push(row);
        let (primary, shade) = if r.gpu.scale_cpu_basis {
            (
                x.primary_cpu_ms.or(x.primary_ms),
                x.shade_cpu_ms.or(x.shade_ms),
            )
        } else {
            (x.primary_ms, x.shade_ms)
        };
        let n = x.triangles as f64;
        let procedural = x.kind == "procedural";
        let target = if procedural {
            &mut curves.procedural
        } else {
            &mut curves.shipped
        };
        if let Some(p) = primary {
            target.primary.push((n, p.min));
            if procedural {
                grow_tri.push((n, p));
            }
        }
        target.build.push((n, x.build_ms.min));
        if procedural {
            grow_build.push((n, x.build_ms));
        }
        if let Some(s) = shade {
            target.shade.push((n, s.min));
            if procedural {
                grow_shade.push((n, s));
            }
        }
    }
    t.write_csv(&dir.join("scale_triangles.csv"))?;
    let mut header: Vec<String> = [
        "mesh",
        "triangles",
        "triangles + nodes on the GPU, MiB",
        "BVH build, ms",
        "primary, wall ms",
        "Mrays/s (fastest)",
        "shade, wall ms",
    ]
    .iter()
    .map(|s| s.to_string())
    .collect();
    if r.gpu.scale_cpu_basis {
        header.push("primary, CPU ms".into());
        header.push("shade, CPU ms".into());
    }
    header.push("not rendered".into());
    md.push_str(&markdown(&header, &rows));
    md.push('\n');
    md.push_str(&growth(
        "Primary-ray frame time against triangles (procedural)",
        &grow_tri,
        (0.0, 0.25),
        "≈ log n: a small log–log slope; log₂ n grows by a factor of 1.6 from 10k to 2.5M triangles, a slope of 0.09",
    ));
    md.push_str(&growth(
        "Shaded frame time against triangles (procedural)",
        &grow_shade,
        (0.0, 0.25),
        "≈ log n, as for primary rays",
    ));
    md.push_str(&growth(
        "BVH build time against triangles (procedural)",
        &grow_build,
        (0.85, 1.25),
        "≈ n log n: a log–log slope a little above 1",
    ));
    md.push('\n');
    Ok(())
}

/// `scale_frames.csv`, its table and growth rates.
fn frame_sweeps(md: &mut String, cx: &Ctx, f: &FrameSweeps, curves: &mut Curves) -> Result<()> {
    let (r, dir, dev) = (cx.r, cx.dir, &cx.dev);
    let FrameSweeps {
        mesh: mesh_name,
        sizes,
        spps,
    } = f;
    let _ = writeln!(
        md,
        "### Render time against image size and samples\n\nOn **{dev}**. Image size: `{mesh_name}` alone, primary \
         rays, {} spp. Samples: the subject scene with direct lighting through the `orbit-90` path (64-entry linear \
         table) at {}×{}. The fastest of {} frames (the median in brackets){}.\n",
        r.config.scale.sizes_spp,
        r.config.scale.spp_size.0,
        r.config.scale.spp_size.1,
        r.config.scale.repeats,
        if r.gpu.frames_cpu_basis {
            "; the least CPU time of lavapipe's threads beside it, which the growth rates and the plot use: \
             other processes took more than 15% of the machine during the sweeps"
        } else {
            ""
        }
    );
    let mut t = Table::new(&[
        "device",
        "sweep",
        "kernel",
        "width",
        "height",
        "spp",
        "min_ms",
        "median_ms",
        "cpu_min_ms",
        "cpu_median_ms",
        "msamples_per_s",
    ]);
    let mut rows = Vec::new();
    let (mut grow_size, mut grow_spp) = (Vec::new(), Vec::new());
    for (sweep, list) in [("image size", sizes), ("samples", spps)] {
        for x in list {
            let rate = x.samples() / (x.ms.min * 1e-3) / 1e6;
            t.push(vec![
                dev.clone(),
                sweep.into(),
                x.kernel.into(),
                x.width.to_string(),
                x.height.to_string(),
                x.spp.to_string(),
                full(x.ms.min),
                full(x.ms.median),
                opt(x.cpu_ms.map(|m| m.min)),
                opt(x.cpu_ms.map(|m| m.median)),
                full(rate),
            ]);
            let mut row = vec![
                sweep.into(),
                format!("{}×{}", x.width, x.height),
                x.spp.to_string(),
                format!("{} ({})", sig(x.ms.min), sig(x.ms.median)),
                sig(rate),
            ];
            if r.gpu.frames_cpu_basis {
                row.push(x.cpu_ms.map_or("—".into(), |m| {
                    format!("{} ({})", sig(m.min), sig(m.median))
                }));
            }
            rows.push(row);
            let basis = if r.gpu.frames_cpu_basis {
                x.cpu_ms.unwrap_or(x.ms)
            } else {
                x.ms
            };
            if sweep == "image size" {
                curves.sizes.push((x.samples(), basis.min));
                grow_size.push((x.samples(), basis));
            } else {
                curves.spps.push((f64::from(x.spp), basis.min));
                grow_spp.push((f64::from(x.spp), basis));
            }
        }
    }
    t.write_csv(&dir.join("scale_frames.csv"))?;
    let mut header: Vec<String> = ["sweep", "image", "spp", "wall ms", "M samples/s (fastest)"]
        .iter()
        .map(|s| s.to_string())
        .collect();
    if r.gpu.frames_cpu_basis {
        header.push("CPU ms".into());
    }
    md.push_str(&markdown(&header, &rows));
    md.push('\n');
    md.push_str(&growth(
        "Frame time against pixels",
        &grow_size,
        (0.85, 1.15),
        "≈ pixels: a log–log slope of 1",
    ));
    md.push_str(&growth(
        "Frame time against samples per pixel",
        &grow_spp,
        (0.85, 1.15),
        "≈ samples: a log–log slope of 1",
    ));
    md.push('\n');
    Ok(())
}

/// A paragraph on a growth rate (see [`analysis::growth`]): the fitted exponent, the
/// slope of each step, and the steps outside `expected` beyond the timing noise.
fn growth(title: &str, points: &[(f64, Stat)], expected: (f64, f64), what: &str) -> String {
    let mut s = String::new();
    let Some(g) = analysis::growth(points, expected) else {
        return s;
    };
    let verdict = if g.as_expected(expected) {
        String::new()
    } else {
        format!(
            " **Not as it should be**: the fitted exponent is outside {}–{}.",
            expected.0, expected.1
        )
    };
    let steps = if g.outside.is_empty() {
        " No step leaves the expected range by more than the spread of its repeats.".to_string()
    } else {
        format!(
            " Steps outside {}–{} beyond the spread of the repeats: {}.",
            expected.0,
            expected.1,
            g.outside
                .iter()
                .map(|(a, b, l)| format!("{} → {}: {}", sig(*a), sig(*b), sig(*l)))
                .collect::<Vec<_>>()
                .join("; ")
        )
    };
    let _ = writeln!(
        s,
        "- **{title}**: fitted exponent {} over {} points (expected {what}); step slopes {}.{verdict}{steps}",
        sig(g.exponent),
        points.len(),
        g.steps.iter().map(|l| sig(*l)).collect::<Vec<_>>().join(", "),
    );
    s
}
