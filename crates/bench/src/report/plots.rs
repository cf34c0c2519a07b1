//! The SVG plots and the report's list of them.

use std::fmt::Write as _;

use anyhow::Result;
use shutter_core::Scheme;

use super::Ctx;
use crate::analysis::{big, exact_worst, rows_of, worst_at, PRIMARY};
use crate::gpu::lookup_ratio;
use crate::plot::{log_log, Panel, Series};
use crate::stats::median;
use crate::Results;

/// The fastest timings the scale sections measured, for the plots.
#[derive(Default)]
pub(super) struct Curves {
    /// Against triangles, the procedural torus.
    pub procedural: TriangleCurves,
    /// Against triangles, the shipped meshes.
    pub shipped: TriangleCurves,
    /// Frame time against pixel samples (image-size sweep).
    pub sizes: Vec<(f64, f64)>,
    /// Frame time against samples per pixel.
    pub spps: Vec<(f64, f64)>,
}

/// Fastest timings against triangle count.
#[derive(Default)]
pub(super) struct TriangleCurves {
    /// Primary-ray frame, ms.
    pub primary: Vec<(f64, f64)>,
    /// BVH build, ms.
    pub build: Vec<(f64, f64)>,
    /// Shaded frame, ms.
    pub shade: Vec<(f64, f64)>,
}

/// `## Plots`: the list of the SVGs written.
pub(super) fn list(md: &mut String, cx: &Ctx) {
    let (r, labels, dev) = (cx.r, &cx.labels, &cx.dev);
    let _ = writeln!(md, "## Plots\n");
    let _ = writeln!(md, "- ![error against N](error_vs_n.svg) `error_vs_n.svg`: `trs-slerp`, every path, pixels at {}.", labels[big(r)]);
    let _ = writeln!(md, "- ![error against N by scheme](error_vs_n_by_scheme.svg) `error_vs_n_by_scheme.svg`: every scheme, worst path.");
    let _ = writeln!(md, "- ![error against cost](error_vs_cost.svg) `error_vs_cost.svg`: CPU ns per lookup (and GPU frame time × static where measured) against the worst error.");
    if r.gpu.meshes.as_ref().is_some_and(|m| m.is_ok()) {
        let _ = writeln!(
            md,
            "- ![time against triangles](time_vs_triangles.svg) `time_vs_triangles.svg` ({dev})."
        );
    }
    if r.gpu.frames.as_ref().is_some_and(|m| m.is_ok()) {
        let _ = writeln!(md, "- ![time against pixels and samples](time_vs_pixels_spp.svg) `time_vs_pixels_spp.svg` ({dev}).");
    }
    md.push('\n');
}
/// Write every SVG plot.
///
/// # Errors
/// When a plot cannot be drawn or written.
pub(super) fn write(cx: &Ctx, curves: &Curves) -> Result<()> {
    error_vs_n(cx)?;
    error_vs_cost(cx)?;
    time_plots(cx, curves)
}

/// The largest image, its label, and a line at each target error.
fn axes(r: &Results) -> (usize, String, Vec<(f64, String)>) {
    let g = big(r);
    let label = r.config.sweep.grids[g].label();
    let hlines: Vec<(f64, String)> = r
        .config
        .sweep
        .budgets_px
        .iter()
        .map(|&b| (b, format!("{b} px")))
        .collect();
    (g, label, hlines)
}

/// `error_vs_n.svg` (trs-slerp, each path) and `error_vs_n_by_scheme.svg` (worst path).
fn error_vs_n(cx: &Ctx) -> Result<()> {
    let (r, dir) = (cx.r, cx.dir);
    let (g, label, hlines) = axes(r);
    // Error against N, trs-slerp, each path.
    let panel = |evaluator: &str| Panel {
        title: format!("trs-slerp, {evaluator} lookup"),
        x_label: "table entries N".into(),
        y_label: format!("max ray error, px at {label}"),
        series: r
            .config
            .paths
            .iter()
            .map(|p| Series {
                name: p.name.to_string(),
                points: rows_of(r, Scheme::TrsSlerp, evaluator)
                    .filter(|x| x.path == p.name)
                    .filter_map(|x| x.n.map(|n| (n as f64, x.px[g])))
                    .collect(),
                points_only: false,
            })
            .collect(),
        hlines: hlines.clone(),
    };
    log_log(
        &dir.join("error_vs_n.svg"),
        &[panel("nearest"), panel("linear")],
        (1400, 560),
    )?;
    // By scheme: worst path.
    let by_scheme = |evaluator: &str| Panel {
        title: format!("every scheme, {evaluator} lookup, worst path"),
        x_label: "table entries N".into(),
        y_label: format!("max ray error, px at {label}"),
        series: Scheme::ALL
            .iter()
            .map(|&s| Series {
                name: s.name().to_string(),
                points: r
                    .config
                    .sweep
                    .table_sizes
                    .iter()
                    .filter_map(|&n| worst_at(r, s, evaluator, n, g).map(|(e, _)| (n as f64, e)))
                    .collect(),
                points_only: false,
            })
            .collect(),
        hlines: hlines.clone(),
    };
    log_log(
        &dir.join("error_vs_n_by_scheme.svg"),
        &[by_scheme("nearest"), by_scheme("linear")],
        (1400, 560),
    )?;
    Ok(())
}

/// `error_vs_cost.svg`: CPU ns per lookup, and GPU frame time × static where measured.
fn error_vs_cost(cx: &Ctx) -> Result<()> {
    let (r, dir) = (cx.r, cx.dir);
    let (g, label, hlines) = axes(r);
    // Error against cost.
    let cpu_at = |ev: &str, n: usize| {
        r.cost
            .iter()
            .find(|c| c.evaluator == ev && c.n == Some(n))
            .map(|c| c.timing.min_ns)
    };
    let mut series = Vec::new();
    for (ev, cost_ev) in [
        ("nearest", "table-nearest-f32"),
        ("linear", "table-linear-f32"),
    ] {
        series.push(Series {
            name: format!(
                "{ev} (N = {}…{})",
                r.config.sweep.table_sizes[0],
                r.config.sweep.table_sizes.last().copied().unwrap_or(0)
            ),
            points: r
                .config
                .sweep
                .table_sizes
                .iter()
                .filter_map(|&n| {
                    Some((
                        cpu_at(cost_ev, n)?,
                        worst_at(r, Scheme::TrsSlerp, ev, n, g)?.0,
                    ))
                })
                .collect(),
            points_only: false,
        });
    }
    for s in [Scheme::MatrixLerp, Scheme::LookAtLerp, Scheme::TrsSlerp] {
        let ns: Vec<f64> = r
            .cost
            .iter()
            .filter(|c| c.evaluator == "exact-f32" && c.scheme == Some(s))
            .map(|c| c.timing.min_ns)
            .collect();
        if let (Some(e), false) = (exact_worst(r, s, g), ns.is_empty()) {
            series.push(Series {
                name: format!("exact f32 {s} (own reference)"),
                points: vec![(median(&ns), e)],
                points_only: true,
            });
        }
    }
    let mut panels = vec![Panel {
        title: "CPU: cost of one lookup (trs-slerp tables)".into(),
        x_label: "ns per evaluation (fastest repeat)".into(),
        y_label: format!("worst max ray error, px at {label}"),
        series,
        hlines: hlines.clone(),
    }];
    if let (Some(Ok(v)), Some((dev, _))) = (&r.gpu.lookup, &r.gpu.device) {
        let n = r.config.lookup.table_n;
        let mut s = Vec::new();
        for (mode, ev) in [("nearest", "nearest"), ("linear", "linear")] {
            if let (Some(c), Some((e, _))) = (
                v.iter()
                    .find(|c| c.setup == PRIMARY && c.mode.starts_with(mode)),
                worst_at(r, Scheme::TrsSlerp, ev, n, g),
            ) {
                s.push(Series {
                    name: format!("{mode}, N = {n}"),
                    points: vec![(lookup_ratio(v, c, r.gpu.lookup_paired).0, e)],
                    points_only: true,
                });
            }
        }
        if let (Some(c), Some(e)) = (
            v.iter()
                .find(|c| c.setup == PRIMARY && c.mode == "exact trs-slerp"),
            exact_worst(r, Scheme::TrsSlerp, g),
        ) {
            s.push(Series {
                name: "exact trs-slerp".into(),
                points: vec![(lookup_ratio(v, c, r.gpu.lookup_paired).0, e)],
                points_only: true,
            });
        }
        panels.push(Panel {
            title: format!("GPU: {dev}"),
            x_label: "frame time / static camera's (primary rays)".into(),
            y_label: format!("worst max ray error, px at {label}"),
            series: s,
            hlines,
        });
    }
    log_log(&dir.join("error_vs_cost.svg"), &panels, (1400, 560))?;
    Ok(())
}

/// `time_vs_triangles.svg` and `time_vs_pixels_spp.svg`, where measured.
fn time_plots(cx: &Ctx, curves: &Curves) -> Result<()> {
    let (r, dir) = (cx.r, cx.dir);
    let (procedural, shipped) = (&curves.procedural, &curves.shipped);
    let (sizes, spps) = (&curves.sizes, &curves.spps);
    if !procedural.primary.is_empty() || !shipped.primary.is_empty() {
        let dev = r.gpu.device.as_ref().map_or(String::new(), |d| d.0.clone());
        let render = Panel {
            title: format!("render time ({dev})"),
            x_label: "triangles".into(),
            y_label: if r.gpu.scale_cpu_basis {
                "CPU ms per frame (lavapipe threads)"
            } else {
                "ms per frame (fastest)"
            }
            .into(),
            series: vec![
                Series {
                    name: "primary, procedural".into(),
                    points: procedural.primary.clone(),
                    points_only: false,
                },
                Series {
                    name: "shade, procedural".into(),
                    points: procedural.shade.clone(),
                    points_only: false,
                },
                Series {
                    name: "primary, shipped meshes".into(),
                    points: shipped.primary.clone(),
                    points_only: true,
                },
                Series {
                    name: "shade, shipped meshes".into(),
                    points: shipped.shade.clone(),
                    points_only: true,
                },
            ],
            hlines: Vec::new(),
        };
        let bvh = Panel {
            title: "CWBVH build time (CPU)".into(),
            x_label: "triangles".into(),
            y_label: "ms".into(),
            series: vec![
                Series {
                    name: "procedural".into(),
                    points: procedural.build.clone(),
                    points_only: false,
                },
                Series {
                    name: "shipped meshes".into(),
                    points: shipped.build.clone(),
                    points_only: true,
                },
            ],
            hlines: Vec::new(),
        };
        log_log(
            &dir.join("time_vs_triangles.svg"),
            &[render, bvh],
            (1400, 560),
        )?;
    }
    if !sizes.is_empty() {
        let dev = r.gpu.device.as_ref().map_or(String::new(), |d| d.0.clone());
        log_log(
            &dir.join("time_vs_pixels_spp.svg"),
            &[
                Panel {
                    title: format!("image size ({dev})"),
                    x_label: "pixel samples per frame".into(),
                    y_label: if r.gpu.frames_cpu_basis {
                        "CPU ms per frame (lavapipe threads)"
                    } else {
                        "ms per frame (fastest)"
                    }
                    .into(),
                    series: vec![Series {
                        name: "primary rays".into(),
                        points: sizes.to_vec(),
                        points_only: false,
                    }],
                    hlines: Vec::new(),
                },
                Panel {
                    title: format!("samples per pixel ({dev})"),
                    x_label: "spp".into(),
                    y_label: if r.gpu.frames_cpu_basis {
                        "CPU ms per frame (lavapipe threads)"
                    } else {
                        "ms per frame (fastest)"
                    }
                    .into(),
                    series: vec![Series {
                        name: "direct lighting".into(),
                        points: spps.to_vec(),
                        points_only: false,
                    }],
                    hlines: Vec::new(),
                },
            ],
            (1400, 560),
        )?;
    }
    Ok(())
}
