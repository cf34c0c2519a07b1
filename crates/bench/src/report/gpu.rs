//! The GPU sections: the camera lookup's share of frame time, the image error of
//! tables, and the shader's `exact` against a fine table; and [`gpu_section`], the
//! "not measured / failed / measured" pattern every GPU section shares.

use std::fmt::Write as _;

use anyhow::Result;

use super::Ctx;
use crate::analysis::rows_of;
use crate::gpu::{lookup_ratio, ExactCheck, ImageError, LookupCost};
use crate::table_out::{full, markdown, opt, sig, Table};

/// How a GPU section reads when it did not run or failed.
pub(super) struct GpuSection<'a> {
    /// The section's name in the list of failures (`lookup cost`, …).
    pub name: &'a str,
    /// The Markdown title written first, if any.
    pub title: Option<&'a str>,
    /// The paragraph when the section did not run (`None`: nothing).
    pub not_measured: Option<String>,
    /// What precedes the error when it failed (`**Failed**:`).
    pub failed: &'a str,
}

impl<'a> GpuSection<'a> {
    /// A section with a title that says "Not measured." or "**Failed**: …".
    pub fn titled(name: &'a str, title: &'a str) -> GpuSection<'a> {
        GpuSection {
            name,
            title: Some(title),
            not_measured: Some("Not measured.".into()),
            failed: "**Failed**:",
        }
    }
}

/// The pattern every GPU section shares: its title; then "not measured" when it did
/// not run, the failure (also pushed onto `failures`) when it failed, or `body` over
/// what it measured.
///
/// # Errors
/// Those of `body` (a CSV that cannot be written).
pub(super) fn gpu_section<T>(
    md: &mut String,
    failures: &mut Vec<String>,
    s: GpuSection,
    result: &Option<Result<T, String>>,
    body: impl FnOnce(&mut String, &T) -> Result<()>,
) -> Result<()> {
    if let Some(t) = s.title {
        let _ = writeln!(md, "{t}\n");
    }
    match result {
        None => {
            if let Some(t) = s.not_measured {
                let _ = writeln!(md, "{t}\n");
            }
        }
        Some(Err(e)) => {
            failures.push(format!("{}: {e}", s.name));
            let _ = writeln!(md, "{} {e}\n", s.failed);
        }
        Some(Ok(v)) => body(md, v)?,
    }
    Ok(())
}

/// The three GPU sections before the scale sweeps.
pub(super) fn write(md: &mut String, failures: &mut Vec<String>, cx: &Ctx) -> Result<()> {
    let r = cx.r;
    gpu_section(
        md,
        failures,
        GpuSection {
            not_measured: Some(format!(
                "Not measured ({}).",
                r.gpu.not_run.clone().unwrap_or_default()
            )),
            ..GpuSection::titled(
                "lookup cost",
                "## GPU: the camera lookup's share of frame time",
            )
        },
        &r.gpu.lookup,
        |md, v| lookup_cost(md, cx, v),
    )?;
    gpu_section(
        md,
        failures,
        GpuSection::titled(
            "image error",
            "## GPU: image error of tables against a many-sample `exact` render",
        ),
        &r.gpu.image,
        |md, v| image_error(md, cx, v),
    )?;
    gpu_section(
        md,
        failures,
        GpuSection::titled(
            "exact check",
            "## GPU: the shader's `exact` against a 4096-entry `linear` table",
        ),
        &r.gpu.exact_check,
        |md, v| exact_check(md, cx, v),
    )
}

/// `gpu_lookup.csv` and the lookup-cost table.
fn lookup_cost(md: &mut String, cx: &Ctx, v: &[LookupCost]) -> Result<()> {
    let (r, dir, dev) = (cx.r, cx.dir, &cx.dev);
    let paired = r.gpu.lookup_paired;
    let c = r.config.lookup;
    let _ = writeln!(
        md,
        "On **{dev}**: {}×{}, {} spp; one frame = one `render_prepared` call (camera upload, passes, readback); {} \
         rounds after a warm-up, each round one frame of every mode, the order reversed every other round. The \
         moving camera is the `near-identity` path (1e-6 rad), so every mode traces the same rays and the \
         differences are the lookup's cost; `static` is a one-entry table; tables have {} entries. The sky-only \
         scene has one triangle behind the camera, so every ray misses: the largest share the lookup can take.\n\n\
         Two estimates of each mode's cost against the static camera: the fastest frame over the static \
         camera's fastest (other work only ever adds time, so on a quiet machine the fastest frames are the \
         cleanest figure), and the median over the rounds of the mode's frame over the static frame of the same \
         round (what drifts more slowly than a round cancels, the better figure on a busy machine). This run uses \
         the **{}**{}. Share = 1 − 1 / ratio; \"ns per camera ray\" = (ratio − 1) × the static frame's time / \
         camera rays. The per-round ratio by CPU time (this process's, every thread: on lavapipe the frame's work, \
         which other processes do not inflate) moves least with the machine's load; CPU times are in \
         `gpu_lookup.csv`.\n",
        c.width,
        c.height,
        c.spp,
        c.repeats,
        c.table_n,
        if paired { "per-round ratios" } else { "fastest frames" },
        if paired {
            ": other processes used more than 15% of the machine during the measurement"
        } else {
            ": other processes used less than 15% of the machine during the measurement"
        },
    );
    let mut t = Table::new(&[
        "device",
        "setup",
        "mode",
        "width",
        "height",
        "spp",
        "wall_min_ms",
        "wall_median_ms",
        "wall_max_ms",
        "cpu_min_ms",
        "cpu_median_ms",
        "cpu_max_ms",
        "ratio_to_static_median",
        "ratio_to_static_q25",
        "ratio_to_static_q75",
        "rounds_ms",
        "cpu_ratio_to_static_median",
        "cpu_ratio_to_static_q25",
        "cpu_ratio_to_static_q75",
    ]);
    for x in v {
        t.push(vec![
            dev.clone(),
            x.setup.into(),
            x.mode.clone(),
            c.width.to_string(),
            c.height.to_string(),
            c.spp.to_string(),
            full(x.ms.min),
            full(x.ms.median),
            full(x.ms.max),
            opt(x.cpu_ms.map(|s| s.min)),
            opt(x.cpu_ms.map(|s| s.median)),
            opt(x.cpu_ms.map(|s| s.max)),
            full(x.ratio.median),
            full(x.ratio.q25),
            full(x.ratio.q75),
            x.rounds_ms
                .iter()
                .map(|m| format!("{m:.3}"))
                .collect::<Vec<_>>()
                .join(" "),
            opt(x.cpu_ratio.map(|q| q.median)),
            opt(x.cpu_ratio.map(|q| q.q25)),
            opt(x.cpu_ratio.map(|q| q.q75)),
        ]);
    }
    t.write_csv(&dir.join("gpu_lookup.csv"))?;
    let mut setups: Vec<&str> = v.iter().map(|c| c.setup).collect();
    setups.dedup();
    let mut header = vec!["mode".to_string()];
    for s in &setups {
        header.push(format!("{s}: ms, fastest (median)"));
        header.push("fastest / static's".into());
        header.push("per round / static (middle half)".into());
        header.push("per round / static by CPU time (middle half)".into());
        header.push("share".into());
        header.push("ns per camera ray".into());
    }
    let rays = f64::from(c.width) * f64::from(c.height) * f64::from(c.spp);
    let mut modes: Vec<&String> = Vec::new();
    for x in v {
        if !modes.contains(&&x.mode) {
            modes.push(&x.mode);
        }
    }
    let rows: Vec<Vec<String>> = modes
        .iter()
        .map(|m| {
            let mut row = vec![(*m).clone()];
            for s in &setups {
                let Some(x) = v.iter().find(|x| x.setup == *s && &x.mode == *m) else {
                    row.extend(std::iter::repeat_n("—".to_string(), 6));
                    continue;
                };
                row.push(format!("{} ({})", sig(x.ms.min), sig(x.ms.median)));
                let fixed = x.mode.starts_with("1×1");
                let q = x.ratio;
                let (ratio, _) = lookup_ratio(v, x, paired);
                let base = v
                    .iter()
                    .find(|y| y.setup == *s && y.mode.starts_with("static"));
                row.push(base.map_or("—".into(), |b| sig(x.ms.min / b.ms.min)));
                row.push(format!("{} ({}–{})", sig(q.median), sig(q.q25), sig(q.q75)));
                row.push(x.cpu_ratio.map_or("—".into(), |q| {
                    format!("{} ({}–{})", sig(q.median), sig(q.q25), sig(q.q75))
                }));
                row.push(if fixed {
                    "—".into()
                } else {
                    format!("{}%", sig(100.0 * (1.0 - 1.0 / ratio)))
                });
                row.push(match base {
                    Some(b) if !fixed => {
                        let t = if paired { b.ms.median } else { b.ms.min };
                        format!("{:+.1}", (ratio - 1.0) * t * 1e6 / rays)
                    }
                    _ => "—".into(),
                });
            }
            row
        })
        .collect();
    md.push_str(&markdown(&header, &rows));
    md.push('\n');
    Ok(())
}

/// `image_error.csv` and its table.
fn image_error(md: &mut String, cx: &Ctx, v: &[ImageError]) -> Result<()> {
    let (r, dir, dev) = (cx.r, cx.dir, &cx.dev);
    let c = &r.config.image;
    let _ = writeln!(
        md,
        "On **{dev}**: the subject scene, `trs-slerp`, {}×{}. Reference: `exact` at {} spp. Every other render at {} spp, \
         seed 1. RMSE of linear RGB; \"same samples\" compares with the `exact` render at {} spp and the same seed, so the \
         sampling noise cancels and what remains is the table's camera error. The first row of each path is the noise \
         floor: `exact` at {} spp against the reference.\n",
        c.width, c.height, c.reference_spp, c.spp, c.spp, c.spp
    );
    let mut t = Table::new(&[
        "device",
        "path",
        "scheme",
        "lookup",
        "n",
        "rmse_vs_reference",
        "rmse_vs_same_samples",
        "reference_mean",
        "width",
        "height",
        "spp",
        "reference_spp",
    ]);
    for x in v {
        t.push(vec![
            dev.clone(),
            x.path.into(),
            x.scheme.name().into(),
            x.lookup.name().into(),
            x.n.to_string(),
            full(x.rmse_vs_reference),
            full(x.rmse_vs_same_samples),
            full(x.reference_mean),
            c.width.to_string(),
            c.height.to_string(),
            c.spp.to_string(),
            c.reference_spp.to_string(),
        ]);
    }
    t.write_csv(&dir.join("image_error.csv"))?;
    let header: Vec<String> = [
        "path",
        "lookup",
        "N",
        "RMSE vs reference",
        "RMSE vs same samples",
        "max ray error (px at this size, from the sweep's 640×480 figure)",
    ]
    .iter()
    .map(|s| s.to_string())
    .collect();
    let rows: Vec<Vec<String>> = v
        .iter()
        .map(|x| {
            let px = rows_of(r, x.scheme, x.lookup.name())
                .find(|e| e.path == x.path && e.n == Some(x.n))
                .map_or("—".into(), |e| sig(e.px[0] * f64::from(c.height) / 480.0));
            vec![
                format!("`{}`", x.path),
                if x.lookup == shutter_core::Lookup::Exact {
                    format!("exact, {} spp", c.spp)
                } else {
                    x.lookup.name().into()
                },
                if x.n == 0 {
                    "—".into()
                } else {
                    x.n.to_string()
                },
                sig(x.rmse_vs_reference),
                if x.lookup == shutter_core::Lookup::Exact {
                    "—".into()
                } else {
                    sig(x.rmse_vs_same_samples)
                },
                px,
            ]
        })
        .collect();
    md.push_str(&markdown(&header, &rows));
    md.push('\n');
    Ok(())
}

/// `exact_check.csv` and its table.
fn exact_check(md: &mut String, cx: &Ctx, v: &[ExactCheck]) -> Result<()> {
    let (r, dir, dev) = (cx.r, cx.dir, &cx.dev);
    let (_, size, spp) = &r.config.exact_check;
    let _ = writeln!(
        md,
        "On **{dev}**, {}×{}, {spp} spp, same samples. A 4096-entry linear table is within ~1e-4 px of the f64 path \
         (sweep above), so these two renders should agree to the last bits; a large RMSE or many pixels with a \
         different first hit mean the shader's `exact` does not evaluate the scheme that shutter-core defines.\n",
        size.0, size.1
    );
    let mut t = Table::new(&["device", "path", "scheme", "rmse", "primitive_mismatch"]);
    let mut rows = Vec::new();
    for x in v {
        t.push(vec![
            dev.clone(),
            x.path.into(),
            x.scheme.name().into(),
            full(x.rmse),
            full(x.primitive_mismatch),
        ]);
        rows.push(vec![
            format!("`{}`", x.path),
            x.scheme.name().into(),
            sig(x.rmse),
            format!("{}%", sig(100.0 * x.primitive_mismatch)),
        ]);
    }
    t.write_csv(&dir.join("exact_check.csv"))?;
    let header: Vec<String> = ["path", "scheme", "RMSE", "first hit differs"]
        .iter()
        .map(|s| s.to_string())
        .collect();
    md.push_str(&markdown(&header, &rows));
    md.push('\n');
    Ok(())
}
