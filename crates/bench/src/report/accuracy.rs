//! Error against N: `accuracy.csv`, `skipped.csv`, the nearest and linear tables per
//! path, the shader's f32 `exact`, the N that `CameraTable::auto` picks, and what was
//! skipped.

use std::fmt::Write as _;

use anyhow::Result;
use shutter_core::Scheme;

use super::Ctx;
use crate::accuracy::ErrorRow;
use crate::analysis::{big, rows_of};
use crate::stats::median;
use crate::table_out::{full, markdown, opt, sig, Table};
/// The accuracy CSVs and sections.
pub(super) fn write(md: &mut String, c: &Ctx) -> Result<()> {
    csv(c)?;
    error_tables(md, c);
    exact_f32(md, c);
    auto(md, c);
    skipped(md, c);
    Ok(())
}

/// `accuracy.csv` (every row) and `skipped.csv`.
fn csv(c: &Ctx) -> Result<()> {
    let (r, labels, dir) = (c.r, &c.labels, c.dir);
    let mut acc = Table::new(&[]);
    acc.header = [
        "scheme",
        "path",
        "evaluator",
        "n",
        "budget_px",
        "budget_image",
        "bound_px",
    ]
    .iter()
    .map(|s| s.to_string())
    .chain(
        labels
            .iter()
            .flat_map(|l| [format!("arcsec_{l}"), format!("px_{l}")]),
    )
    .chain(["eye_error".to_string(), "times".to_string()])
    .collect();
    for x in &r.sweep.rows {
        let mut row = vec![
            x.scheme.name().to_string(),
            x.path.to_string(),
            x.evaluator.to_string(),
            x.n.map(|n| n.to_string()).unwrap_or_default(),
            x.budget
                .as_ref()
                .map(|b| b.0.to_string())
                .unwrap_or_default(),
            x.budget.as_ref().map(|b| b.1.clone()).unwrap_or_default(),
            opt(x.bound_px),
        ];
        for g in 0..labels.len() {
            row.push(full(x.arcsec[g]));
            row.push(full(x.px[g]));
        }
        row.push(full(x.eye));
        row.push(x.times.to_string());
        acc.push(row);
    }
    acc.write_csv(&dir.join("accuracy.csv"))?;
    let mut skipped = Table::new(&["scheme", "path", "what", "reason"]);
    for s in &r.sweep.skips {
        skipped.push(vec![
            s.scheme.name().into(),
            s.path.into(),
            s.what.clone(),
            s.reason.clone(),
        ]);
    }
    skipped.write_csv(&dir.join("skipped.csv"))
}

/// `## Error against N`: the paths, then nearest and linear per N and path.
fn error_tables(md: &mut String, c: &Ctx) {
    let (r, labels) = (c.r, &c.labels);

    let _ = writeln!(
        md,
        "## Error against N (`trs-slerp`, pixels at {})\n",
        labels[big(r)]
    );
    let _ = writeln!(
        md,
        "Measured at {} times per table interval (every k-th interval for N − 1 > {}), and at {} uniform times for \
         `exact`; the ray angle is the largest over a 7×7 grid of rays with the corners, edges and centre (checked against \
         shutter-core's every-pixel-corner measure in the unit tests). Pixels are the angle of the reference's central pixel. \
         The paths:\n",
        r.config.sweep.per_interval, r.config.sweep.max_intervals, r.config.sweep.exact_times
    );
    for p in &r.config.paths {
        let _ = writeln!(md, "- `{}`: {}", p.name, p.what);
    }
    md.push('\n');
    for evaluator in ["nearest", "linear"] {
        let mut header = vec![format!("{evaluator}: N")];
        header.extend(r.config.paths.iter().map(|p| format!("`{}`", p.name)));
        let rows: Vec<Vec<String>> = r
            .config
            .sweep
            .table_sizes
            .iter()
            .map(|&n| {
                let mut row = vec![n.to_string()];
                for p in &r.config.paths {
                    row.push(
                        rows_of(r, Scheme::TrsSlerp, evaluator)
                            .find(|x| x.n == Some(n) && x.path == p.name)
                            .map_or("refused".into(), |x| sig(x.px[big(r)])),
                    );
                }
                row
            })
            .collect();
        md.push_str(&markdown(&header, &rows));
        md.push('\n');
    }
}

/// `### The shader's exact in f32`.
fn exact_f32(md: &mut String, c: &Ctx) {
    let (r, labels) = (c.r, &c.labels);
    let _ = writeln!(
        md,
        "### The shader's `exact` in f32 (pixels at {} / arcseconds)\n",
        labels[big(r)]
    );
    let _ = writeln!(
        md,
        "The shader evaluates `matrix-lerp`, `lookat-lerp` and `trs-slerp` per ray in f32. Here that arithmetic is emulated on \
         the host (glam f32, the WGSL's order of operations; keys converted as the renderer uploads them: positions minus the \
         mid-shutter eye in f64, then f32; rotations as f32 quaternions of an f64 polar decomposition) and compared with the \
         f64 path. The GPU's own `exact` is checked against a fine table further down.\n"
    );
    {
        let shader = [Scheme::MatrixLerp, Scheme::LookAtLerp, Scheme::TrsSlerp];
        let mut header = vec!["path".to_string()];
        header.extend(shader.iter().map(|s| format!("`{}`", s.name())));
        let rows: Vec<Vec<String>> = r
            .config
            .paths
            .iter()
            .map(|p| {
                let mut row = vec![format!("`{}`", p.name)];
                for s in shader {
                    row.push(
                        rows_of(r, s, "exact-f32")
                            .find(|x| x.path == p.name)
                            .map_or("refused".into(), |x| {
                                format!("{} px / {}″", sig(x.px[big(r)]), sig(x.arcsec[big(r)]))
                            }),
                    );
                }
                row
            })
            .collect();
        md.push_str(&markdown(&header, &rows));
        md.push('\n');
    }
}

/// `### The N that CameraTable::auto picks`, and how tight its bound is.
fn auto(md: &mut String, c: &Ctx) {
    let (r, labels) = (c.r, &c.labels);
    let _ = writeln!(md, "### The N that `CameraTable::auto` picks (`trs-slerp`), its stated bound and the measured error\n");
    {
        let header: Vec<String> = [
            "path",
            "lookup",
            "budget",
            "image",
            "N",
            "bound (px)",
            "measured (px)",
        ]
        .iter()
        .map(|s| s.to_string())
        .collect();
        let mut rows = Vec::new();
        for p in &r.config.paths {
            for ev in ["auto-nearest", "auto-linear"] {
                for x in rows_of(r, Scheme::TrsSlerp, ev).filter(|x| x.path == p.name) {
                    let (b, img) = x.budget.clone().unwrap_or((0.0, String::new()));
                    let g = labels.iter().position(|l| *l == img).unwrap_or(0);
                    rows.push(vec![
                        format!("`{}`", p.name),
                        ev.trim_start_matches("auto-").into(),
                        format!("{b} px"),
                        img,
                        x.n.map(|n| n.to_string()).unwrap_or_default(),
                        x.bound_px.map(sig).unwrap_or_default(),
                        sig(x.px[g]),
                    ]);
                }
                for s in r.sweep.skips.iter().filter(|s| {
                    s.scheme == Scheme::TrsSlerp && s.path == p.name && s.what.starts_with(ev)
                }) {
                    let (b, img) = s.budget.clone().unwrap_or((0.0, String::new()));
                    rows.push(vec![
                        format!("`{}`", p.name),
                        ev.trim_start_matches("auto-").into(),
                        format!("{b} px"),
                        img,
                        "—".into(),
                        s.reason.clone(),
                        "—".into(),
                    ]);
                }
            }
        }
        md.push_str(&markdown(&header, &rows));
        md.push('\n');
        // Over every scheme: how tight the bound is and whether f32 pushes past it.
        let autos: Vec<&ErrorRow> = r
            .sweep
            .rows
            .iter()
            .filter(|x| x.evaluator.starts_with("auto-"))
            .collect();
        let measured = |x: &ErrorRow| {
            let img = x.budget.as_ref().map(|b| b.1.clone()).unwrap_or_default();
            x.px[labels.iter().position(|l| *l == img).unwrap_or(0)]
        };
        let over: Vec<String> = autos
            .iter()
            .filter(|x| x.budget.as_ref().is_some_and(|b| measured(x) > b.0))
            .map(|x| {
                let b = x.budget.as_ref().map_or(0.0, |b| b.0);
                format!(
                    "{} on `{}` ({}, {b} px at {}: +{}%)",
                    x.scheme,
                    x.path,
                    x.evaluator,
                    x.budget.as_ref().map_or(String::new(), |b| b.1.clone()),
                    sig(100.0 * (measured(x) / b - 1.0))
                )
            })
            .collect();
        // Tables whose bound is at the f32 floor (a linear table that reproduces the
        // path) say nothing about the bound's tightness.
        let ratios: Vec<f64> = autos
            .iter()
            .filter_map(|x| x.bound_px.filter(|b| *b > 1e-3).map(|b| measured(x) / b))
            .collect();
        if !ratios.is_empty() {
            let _ = writeln!(
                md,
                "Over the {} auto tables of every scheme whose bound is above 0.001 px: measured / stated bound is {} to {} \
                 (median {}). {}\n",
                ratios.len(),
                sig(ratios.iter().copied().fold(f64::INFINITY, f64::min)),
                sig(ratios.iter().copied().fold(0.0, f64::max)),
                sig(median(&ratios)),
                if over.is_empty() {
                    "No auto table exceeded its budget when measured.".to_string()
                } else {
                    format!(
                        "Measured above the budget, by the f32 lookup's rounding (the bound covers the f64 table): {}.",
                        over.join("; ")
                    )
                }
            );
        }
    }
}

/// `### Skipped`: the schemes that refused a path.
fn skipped(md: &mut String, c: &Ctx) {
    let r = c.r;
    let refusals: Vec<String> = r
        .sweep
        .skips
        .iter()
        .filter(|s| s.what == "every evaluator")
        .map(|s| format!("- `{}` on `{}`: {}", s.scheme, s.path, s.reason))
        .collect();
    let _ = writeln!(md, "### Skipped\n");
    if refusals.is_empty() {
        let _ = writeln!(md, "Every scheme accepted every path.");
    } else {
        let _ = writeln!(
            md,
            "Schemes that refused a path (none of its evaluators measured):\n\n{}",
            refusals.join("\n")
        );
    }
    let tabled: Vec<String> = Scheme::ALL
        .into_iter()
        .filter(|s| !shutter_render::EXACT_SCHEMES.contains(s))
        .map(|s| format!("`{s}`"))
        .collect();
    let _ = writeln!(
        md,
        "\n`exact-f32` is measured for the shader's three schemes only; {} render through a \
         table. Auto tables that no size up to the cap meets are listed in `skipped.csv` ({} of them).\n",
        tabled.join(", "),
        r.sweep.skips.iter().filter(|s| s.what.starts_with("auto-")).count()
    );
}
