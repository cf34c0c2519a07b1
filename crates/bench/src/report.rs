//! The benchmark's outputs: a CSV per table, `report.md`, and SVG plots.
//!
//! Every number written here comes from [`Results`], i.e. was measured by this run.

use std::fmt::Write as _;
use std::path::Path;

use anyhow::Result;
use shutter_core::Scheme;

use super::accuracy::ErrorRow;
use super::fit::{local_slopes, log_log_slope};
use super::out::{full, markdown, opt, sig, Table};
use super::plot::{log_log, Panel, Series};
use super::Results;

/// The setup whose GPU costs the Pareto front ranks by.
const PRIMARY: &str = "subject, primary rays";

/// The current time, UTC, as `YYYY-MM-DD HH:MM:SS UTC`.
pub fn utc_now() -> String {
    let secs = std::time::SystemTime::now()
        .duration_since(std::time::UNIX_EPOCH)
        .map_or(0, |d| d.as_secs()) as i64;
    let (days, rem) = (secs.div_euclid(86_400), secs.rem_euclid(86_400));
    // Civil date from days since 1970-01-01 (Howard Hinnant's algorithm).
    let z = days + 719_468;
    let era = z.div_euclid(146_097);
    let doe = z - era * 146_097;
    let yoe = (doe - doe / 1460 + doe / 36_524 - doe / 146_096) / 365;
    let doy = doe - (365 * yoe + yoe / 4 - yoe / 100);
    let mp = (5 * doy + 2) / 153;
    let d = doy - (153 * mp + 2) / 5 + 1;
    let m = if mp < 10 { mp + 3 } else { mp - 9 };
    let y = yoe + era * 400 + i64::from(m <= 2);
    format!(
        "{y:04}-{m:02}-{d:02} {:02}:{:02}:{:02} UTC",
        rem / 3600,
        rem / 60 % 60,
        rem % 60
    )
}

/// CPU model, cores and memory, from /proc (Linux); "unknown" elsewhere.
fn machine() -> String {
    let cpu = std::fs::read_to_string("/proc/cpuinfo")
        .ok()
        .and_then(|s| {
            s.lines()
                .find(|l| l.starts_with("model name"))
                .map(|l| l.split(':').nth(1).unwrap_or("").trim().to_string())
        })
        .unwrap_or_else(|| "unknown CPU".into());
    let cores = std::thread::available_parallelism().map_or(1, |n| n.get());
    let mem = std::fs::read_to_string("/proc/meminfo")
        .ok()
        .and_then(|s| {
            s.lines().find(|l| l.starts_with("MemTotal")).and_then(|l| {
                l.split_whitespace()
                    .nth(1)
                    .and_then(|k| k.parse::<f64>().ok())
            })
        })
        .map(|kib| format!(", {:.0} GiB memory", kib / 1024.0 / 1024.0))
        .unwrap_or_default();
    format!("{cpu}, {cores} threads available{mem}")
}

fn grid_labels(r: &Results) -> Vec<String> {
    r.config.sweep.grids.iter().map(|g| g.label()).collect()
}

/// Index of the largest image (the one the front is stated for first).
fn big(r: &Results) -> usize {
    r.config.sweep.grids.len().saturating_sub(1)
}

fn rows_of<'a>(
    r: &'a Results,
    scheme: Scheme,
    evaluator: &'a str,
) -> impl Iterator<Item = &'a ErrorRow> + 'a {
    r.sweep
        .rows
        .iter()
        .filter(move |x| x.scheme == scheme && x.evaluator == evaluator)
}

/// Paths a scheme accepted.
fn accepted(r: &Results, scheme: Scheme) -> Vec<&'static str> {
    r.config
        .paths
        .iter()
        .map(|p| p.name)
        .filter(|p| {
            r.sweep
                .rows
                .iter()
                .any(|x| x.scheme == scheme && x.path == *p)
        })
        .collect()
}

/// Worst error over the accepted paths of a fixed-size table, and the path that sets it.
fn worst_at(
    r: &Results,
    scheme: Scheme,
    evaluator: &str,
    n: usize,
    g: usize,
) -> Option<(f64, &'static str)> {
    let rows: Vec<&ErrorRow> = rows_of(r, scheme, evaluator)
        .filter(|x| x.n == Some(n))
        .collect();
    if rows.is_empty() || rows.len() < accepted(r, scheme).len() {
        return None;
    }
    rows.iter()
        .map(|x| (x.px[g], x.path))
        .max_by(|a, b| a.0.total_cmp(&b.0))
}

/// Smallest N of the sweep whose worst error over the accepted paths is ≤ target.
fn min_n(
    r: &Results,
    scheme: Scheme,
    evaluator: &str,
    g: usize,
    target: f64,
    path: Option<&str>,
) -> Option<usize> {
    r.config
        .sweep
        .table_sizes
        .iter()
        .copied()
        .find(|&n| match path {
            Some(p) => rows_of(r, scheme, evaluator)
                .any(|x| x.n == Some(n) && x.path == p && x.px[g] <= target),
            None => worst_at(r, scheme, evaluator, n, g).is_some_and(|(e, _)| e <= target),
        })
}

fn n_or_more(r: &Results, n: Option<usize>) -> String {
    n.map_or_else(
        || {
            format!(
                "> {}",
                r.config.sweep.table_sizes.last().copied().unwrap_or(0)
            )
        },
        |n| n.to_string(),
    )
}

fn exact_worst(r: &Results, scheme: Scheme, g: usize) -> Option<f64> {
    let v: Vec<f64> = rows_of(r, scheme, "exact-f32").map(|x| x.px[g]).collect();
    (!v.is_empty()).then(|| v.iter().copied().fold(0.0, f64::max))
}

/// Write every output; returns the GPU sections that failed.
pub fn write(r: &Results, dir: &Path) -> Result<Vec<String>> {
    let mut md = String::new();
    let mut failures = Vec::new();
    let labels = grid_labels(r);
    let device = r.gpu.device.as_ref().map(|d| d.0.clone());
    let dev = device.clone().unwrap_or_else(|| "no GPU".into());

    let _ = writeln!(md, "# Shutter: speed against error\n");
    if r.config.quick {
        let _ = writeln!(
            md,
            "> **Quick (smoke) run**: few paths, small tables and tiny frames. Not for quoting.\n"
        );
    }
    let _ = writeln!(md, "- Command: `{}`", r.command);
    let _ = writeln!(md, "- Started: {}", r.started);
    let _ = writeln!(md, "- Machine: {}", machine());
    match &r.gpu.device {
        Some((name, driver)) => {
            let _ = writeln!(md, "- GPU: **{name}**, driver {driver}");
        }
        None => {
            let _ = writeln!(
                md,
                "- GPU: not measured ({})",
                r.gpu.not_run.clone().unwrap_or_default()
            );
        }
    }
    let total = r
        .sections
        .iter()
        .find(|s| s.name == "total")
        .map_or(0.0, |s| s.seconds);
    let _ = writeln!(md, "- Run time: {total:.0} s ({})", {
        r.sections
            .iter()
            .filter(|s| s.name != "total")
            .map(|s| format!("{} {:.0} s", s.name, s.seconds))
            .collect::<Vec<_>>()
            .join(", ")
    });
    let busy: Vec<String> = r
        .sections
        .iter()
        .filter_map(|s| {
            s.others_cpu
                .map(|o| format!("{} {}%", s.name, sig(100.0 * o)))
        })
        .collect();
    if !busy.is_empty() {
        let _ = writeln!(
            md,
            "- Other processes' share of the machine's CPU time during each section (they slow every timing, \
             lavapipe's most, which runs on the same cores): {}",
            busy.join(", ")
        );
    }
    let _ = writeln!(
        md,
        "- Every figure below was measured by this command in this run; ratios compare measurements of the same run.\n"
    );

    // ---- Pareto front.
    let gpu_cost = r.gpu.lookup.as_ref().and_then(|x| x.as_ref().ok());
    let _ = writeln!(md, "## The Pareto front\n");
    let _ = writeln!(
        md,
        "Largest ray-angle error over the image and the shutter, worst over the {} paths, against the f64 path of the same \
         scheme (`trs-slerp`, the renderer's default; every scheme is in `accuracy.csv` and the tables below). Tables are \
         looked up as the shader does (f32 entries relative to the mid-shutter eye). N is the smallest of N = {} that reaches \
         the target. The GPU costs are frame times of one run against a static camera (next sections; tables of {} entries: \
         a lookup reads one or two entries whatever N is); \"cheapest\" ranks by them, or by the CPU cost where the GPU was \
         not measured.\n",
        r.config.paths.len(),
        r.config.sweep.table_sizes.iter().map(|n| n.to_string()).collect::<Vec<_>>().join(", "),
        r.config.lookup.table_n
    );
    let paired = r.gpu.lookup_paired;
    let gpu_lookup = |mode_prefix: &str| -> Option<(f64, f64)> {
        gpu_cost.and_then(|v| {
            v.iter()
                .find(|c| c.setup == PRIMARY && c.mode.starts_with(mode_prefix))
                .map(|c| super::gpu::lookup_ratio(v, c, paired))
        })
    };
    let gpu_ratio = |mode_prefix: &str| gpu_lookup(mode_prefix).map(|x| x.0);
    let cpu_ns = |evaluator: &str, n: Option<usize>| -> Option<f64> {
        let v: Vec<f64> = r
            .cost
            .iter()
            .filter(|c| {
                c.evaluator == evaluator
                    && (n.is_none() || c.n == n)
                    && (c.scheme.is_none() || c.scheme == Some(Scheme::TrsSlerp))
            })
            .map(|c| c.timing.min_ns)
            .collect();
        (!v.is_empty()).then(|| super::stats::median(&v))
    };
    {
        let header: Vec<String> = [
            "target",
            "image",
            "nearest: N",
            "linear: N",
            "exact: the shader's f32 arithmetic (host emulation)",
            "GPU frame time vs static: nearest / linear / exact",
            "cheapest that reaches it",
        ]
        .iter()
        .map(|s| s.to_string())
        .collect();
        let mut rows = Vec::new();
        for &target in &r.config.sweep.budgets_px {
            for (g, label) in labels.iter().enumerate() {
                let nn = min_n(r, Scheme::TrsSlerp, "nearest", g, target, None);
                let nl = min_n(r, Scheme::TrsSlerp, "linear", g, target, None);
                let ex = exact_worst(r, Scheme::TrsSlerp, g);
                let (rn, rl, re) = (
                    gpu_ratio("nearest"),
                    gpu_ratio("linear"),
                    gpu_ratio("exact trs-slerp"),
                );
                // (name, cost, relative spread of its repeats).
                let mut candidates: Vec<(String, f64, f64)> = Vec::new();
                let spread = |prefix: &str| gpu_lookup(prefix).map_or(0.0, |x| x.1);
                let cost_of =
                    |gpu: Option<f64>, cpu: Option<f64>| gpu.or(cpu).unwrap_or(f64::INFINITY);
                if let Some(n) = nn {
                    candidates.push((
                        format!("nearest, N = {n}"),
                        cost_of(rn, cpu_ns("table-nearest-f32", Some(n))),
                        spread("nearest"),
                    ));
                }
                if let Some(n) = nl {
                    candidates.push((
                        format!("linear, N = {n}"),
                        cost_of(rl, cpu_ns("table-linear-f32", Some(n))),
                        spread("linear"),
                    ));
                }
                if ex.is_some_and(|e| e <= target) {
                    candidates.push((
                        "exact".into(),
                        cost_of(re, cpu_ns("exact-f32", None)),
                        spread("exact trs-slerp"),
                    ));
                }
                candidates.sort_by(|a, b| a.1.total_cmp(&b.1));
                let unit = if gpu_cost.is_some() {
                    "× static"
                } else {
                    "ns on the CPU"
                };
                let cheapest = match candidates.as_slice() {
                    [] => "none".to_string(),
                    [c] => format!("{} ({} {unit})", c.0, sig(c.1)),
                    [c, d, ..] => {
                        let tie = gpu_cost.is_some() && d.1 / c.1 - 1.0 <= c.2.max(d.2);
                        format!(
                            "{} ({} {unit}){}",
                            c.0,
                            sig(c.1),
                            if tie {
                                format!(
                                    "; ties with {} ({}) within the spread of the repeats",
                                    d.0,
                                    sig(d.1)
                                )
                            } else {
                                String::new()
                            }
                        )
                    }
                };
                rows.push(vec![
                    format!("{target} px"),
                    label.clone(),
                    n_or_more(r, nn),
                    n_or_more(r, nl),
                    ex.map_or("n/a".into(), |e| {
                        format!(
                            "{} px{}",
                            sig(e),
                            if e <= target { "" } else { " (misses)" }
                        )
                    }),
                    match (rn, rl, re) {
                        (Some(a), Some(b), Some(c)) => {
                            format!("{} / {} / {}", sig(a), sig(b), sig(c))
                        }
                        _ => "not measured".into(),
                    },
                    cheapest,
                ]);
            }
        }
        md.push_str(&markdown(&header, &rows));
        md.push('\n');
    }
    if let Some(v) = gpu_cost {
        let mut setups: Vec<&str> = v.iter().map(|c| c.setup).collect();
        setups.dedup();
        for setup in setups {
            let get = |m: &str| v.iter().find(|c| c.setup == setup && c.mode.starts_with(m));
            if let (Some(s), Some(l), Some(e)) =
                (get("static"), get("linear"), get("exact trs-slerp"))
            {
                let (re, ne) = super::gpu::lookup_ratio(v, e, paired);
                let (rl, nl) = super::gpu::lookup_ratio(v, l, paired);
                let diff = re / rl - 1.0;
                let noise = ne.max(nl);
                let verdict = if diff.abs() <= noise {
                    "not measurably: the difference is within the noise of the measurement"
                } else if diff > 0.0 {
                    "yes"
                } else {
                    "no: it is faster"
                };
                let _ = writeln!(
                    md,
                    "- Does `exact` in the shader cost more than a table on **{dev}** ({setup})? {verdict}. By {}: \
                     exact trs-slerp {} × static, linear {} × static, exact / linear = {} (noise ±{}%); fastest frames \
                     {} ms (exact), {} ms (linear), {} ms (static).",
                    if paired { "the per-round ratios (median)" } else { "the fastest frames" },
                    sig(re),
                    sig(rl),
                    sig(re / rl),
                    sig(100.0 * noise),
                    sig(e.ms.min),
                    sig(l.ms.min),
                    sig(s.ms.min)
                );
            }
        }
        md.push('\n');
    }
    let hardest: Vec<String> = r
        .config
        .sweep
        .budgets_px
        .iter()
        .filter_map(|&t| {
            let n = min_n(r, Scheme::TrsSlerp, "linear", big(r), t, None)?;
            let prev = r
                .config
                .sweep
                .table_sizes
                .iter()
                .copied()
                .take_while(|&m| m < n)
                .last()?;
            worst_at(r, Scheme::TrsSlerp, "linear", prev, big(r))
                .map(|(_, p)| format!("{t} px: `{p}`"))
        })
        .collect();
    if !hardest.is_empty() {
        let _ = writeln!(
            md,
            "The path that sets the linear table's N at {}: {}.\n",
            labels[big(r)],
            hardest.join(", ")
        );
    }

    // ---- Per-scheme front.
    let _ = writeln!(
        md,
        "### Every scheme: smallest N reaching the target, worst over the paths it accepts ({})\n",
        labels[big(r)]
    );
    {
        let mut header = vec!["scheme".to_string(), "paths".to_string()];
        for &t in &r.config.sweep.budgets_px {
            header.push(format!("nearest {t} px"));
            header.push(format!("linear {t} px"));
        }
        header.push("exact f32 in the shader".into());
        let rows: Vec<Vec<String>> = Scheme::ALL
            .iter()
            .map(|&s| {
                let mut row = vec![s.name().to_string(), accepted(r, s).len().to_string()];
                for &t in &r.config.sweep.budgets_px {
                    row.push(n_or_more(r, min_n(r, s, "nearest", big(r), t, None)));
                    row.push(n_or_more(r, min_n(r, s, "linear", big(r), t, None)));
                }
                row.push(
                    exact_worst(r, s, big(r))
                        .map_or("not in the shader".into(), |e| format!("{} px", sig(e))),
                );
                row
            })
            .collect();
        md.push_str(&markdown(&header, &rows));
        md.push('\n');
    }

    // ---- Accuracy tables.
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
    skipped.write_csv(&dir.join("skipped.csv"))?;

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
                sig(super::stats::median(&ratios)),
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
    let _ = writeln!(
        md,
        "\n`exact-f32` is measured for the shader's three schemes only; `alexa`, `alexa-local` and `screw` render through a \
         table. Auto tables that no size up to the cap meets are listed in `skipped.csv` ({} of them).\n",
        r.sweep.skips.iter().filter(|s| s.what.starts_with("auto-")).count()
    );

    // ---- Between schemes.
    let (scheme_rows, scheme_refusals) = &r.schemes;
    let mut st = Table::new(&[
        "path",
        "scheme",
        "vs_trs_px",
        "vs_trs_eye",
        "vs_trs_depth_px",
        "vs_lookat_px",
        "vs_lookat_eye",
        "rigidity_defect",
        "min_det",
        "speed_nonuniformity",
        "mean_speed_deg",
        "speed_error",
    ]);
    for x in scheme_rows {
        st.push(vec![
            x.path.into(),
            x.scheme.name().into(),
            opt(x.vs_trs_px),
            opt(x.vs_trs_eye),
            opt(x.vs_trs_depth_px),
            opt(x.vs_lookat_px),
            opt(x.vs_lookat_eye),
            full(x.rigidity_defect),
            full(x.min_det),
            x.speed_nonuniformity
                .as_ref()
                .map(|v| full(*v))
                .unwrap_or_default(),
            opt(x.mean_speed_deg),
            x.speed_nonuniformity
                .as_ref()
                .err()
                .cloned()
                .unwrap_or_default(),
        ]);
    }
    st.write_csv(&dir.join("schemes.csv"))?;
    let _ = writeln!(md, "## Between schemes (pixels at {})\n", labels[0]);
    let _ = writeln!(
        md,
        "Each scheme's own path against `trs-slerp`'s and `lookat-lerp`'s, over {} shutter times: the largest ray-angle \
         departure (px), the largest eye distance (scene units), and the screen displacement of points at the subject's \
         distance against `trs-slerp` (shutter-core's `screen_displacement_px`, every pixel corner, {} times; ∞ where a point \
         falls behind the other camera). Rigidity: largest ‖MᵀM − I‖_F and smallest det of the 3×3 part. Speed: \
         (max − min) / mean of the rotation's angular speed (shutter-core's `angular_speed`; 0 is uniform).\n",
        r.config.scheme_times.0, r.config.scheme_times.1
    );
    {
        let header: Vec<String> = [
            "path",
            "scheme",
            "vs trs-slerp (px)",
            "vs lookat-lerp (px)",
            "eye vs trs-slerp",
            "at subject depth vs trs-slerp (px)",
            "‖MᵀM − I‖",
            "min det",
            "speed non-uniformity",
        ]
        .iter()
        .map(|s| s.to_string())
        .collect();
        let rows: Vec<Vec<String>> = scheme_rows
            .iter()
            .map(|x| {
                vec![
                    format!("`{}`", x.path),
                    x.scheme.name().into(),
                    x.vs_trs_px.map_or("—".into(), sig),
                    x.vs_lookat_px.map_or("—".into(), sig),
                    x.vs_trs_eye.map_or("—".into(), sig),
                    x.vs_trs_depth_px.map_or("—".into(), sig),
                    sig(x.rigidity_defect),
                    sig(x.min_det),
                    match &x.speed_nonuniformity {
                        Ok(v) => sig(*v),
                        Err(e) => format!("none: {e}"),
                    },
                ]
            })
            .collect();
        md.push_str(&markdown(&header, &rows));
        md.push('\n');
        for f in scheme_refusals {
            let _ = writeln!(md, "- `{}` refused `{}`: {}", f.scheme, f.path, f.reason);
        }
        md.push('\n');
    }

    // ---- CPU cost.
    let mut ct = Table::new(&[
        "evaluator",
        "scheme",
        "path",
        "n",
        "median_ns",
        "min_ns",
        "max_ns",
    ]);
    for c in &r.cost {
        ct.push(vec![
            c.evaluator.into(),
            c.scheme.map(|s| s.name().to_string()).unwrap_or_default(),
            c.path.into(),
            c.n.map(|n| n.to_string()).unwrap_or_default(),
            full(c.timing.median_ns),
            full(c.timing.min_ns),
            full(c.timing.max_ns),
        ]);
    }
    ct.write_csv(&dir.join("cpu_cost.csv"))?;
    let _ = writeln!(md, "## CPU cost of one camera evaluation (ns)\n");
    let _ = writeln!(
        md,
        "A loop over {} pre-drawn shutter times in a scrambled order, `std::hint::black_box` on every input and output, {} \
         repeats after a warm-up pass; the fastest repeat (other work only adds time; the median is in `cpu_cost.csv`). \
         Per scheme: the median over the paths (fastest–slowest path).\n",
        r.config.timing.evals, r.config.timing.repeats
    );
    {
        let header: Vec<String> = [
            "scheme",
            "exact f64 (shutter-core)",
            "exact f32 (shader arithmetic)",
        ]
        .iter()
        .map(|s| s.to_string())
        .collect();
        let summary = |s: Scheme, ev: &str| {
            let v: Vec<f64> = r
                .cost
                .iter()
                .filter(|c| c.scheme == Some(s) && c.evaluator == ev)
                .map(|c| c.timing.min_ns)
                .collect();
            if v.is_empty() {
                "—".to_string()
            } else {
                format!(
                    "{} ({}–{})",
                    sig(super::stats::median(&v)),
                    sig(v.iter().copied().fold(f64::INFINITY, f64::min)),
                    sig(v.iter().copied().fold(0.0, f64::max))
                )
            }
        };
        let rows: Vec<Vec<String>> = Scheme::ALL
            .iter()
            .map(|&s| {
                vec![
                    s.name().into(),
                    summary(s, "exact-f64"),
                    summary(s, "exact-f32"),
                ]
            })
            .collect();
        md.push_str(&markdown(&header, &rows));
        md.push('\n');
        let header: Vec<String> = [
            "N",
            "nearest f64",
            "linear f64",
            "nearest f32 (shader)",
            "linear f32 (shader)",
        ]
        .iter()
        .map(|s| s.to_string())
        .collect();
        let rows: Vec<Vec<String>> = r
            .config
            .sweep
            .table_sizes
            .iter()
            .map(|&n| {
                let mut row = vec![n.to_string()];
                for ev in [
                    "table-nearest-f64",
                    "table-linear-f64",
                    "table-nearest-f32",
                    "table-linear-f32",
                ] {
                    row.push(cpu_ns(ev, Some(n)).map_or("—".into(), sig));
                }
                row
            })
            .collect();
        let _ = writeln!(
            md,
            "Table lookups (on `orbit-90`; a lookup does not depend on the scheme):\n"
        );
        md.push_str(&markdown(&header, &rows));
        md.push('\n');
    }

    // ---- GPU sections.
    let _ = writeln!(md, "## GPU: the camera lookup's share of frame time\n");
    match &r.gpu.lookup {
        None => {
            let _ = writeln!(
                md,
                "Not measured ({}).\n",
                r.gpu.not_run.clone().unwrap_or_default()
            );
        }
        Some(Err(e)) => {
            failures.push(format!("lookup cost: {e}"));
            let _ = writeln!(md, "**Failed**: {e}\n");
        }
        Some(Ok(v)) => {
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
                 camera rays. CPU times of the process (lavapipe's threads) are in `gpu_lookup.csv`.\n",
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
                            row.extend(std::iter::repeat_n("—".to_string(), 5));
                            continue;
                        };
                        row.push(format!("{} ({})", sig(x.ms.min), sig(x.ms.median)));
                        let fixed = x.mode.starts_with("1×1");
                        let q = x.ratio;
                        let (ratio, _) = super::gpu::lookup_ratio(v, x, paired);
                        let base = v
                            .iter()
                            .find(|y| y.setup == *s && y.mode.starts_with("static"));
                        row.push(base.map_or("—".into(), |b| sig(x.ms.min / b.ms.min)));
                        row.push(format!("{} ({}–{})", sig(q.median), sig(q.q25), sig(q.q75)));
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
        }
    }

    let _ = writeln!(
        md,
        "## GPU: image error of tables against a many-sample `exact` render\n"
    );
    match &r.gpu.image {
        None => {
            let _ = writeln!(md, "Not measured.\n");
        }
        Some(Err(e)) => {
            failures.push(format!("image error: {e}"));
            let _ = writeln!(md, "**Failed**: {e}\n");
        }
        Some(Ok(v)) => {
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
        }
    }

    let _ = writeln!(
        md,
        "## GPU: the shader's `exact` against a 4096-entry `linear` table\n"
    );
    match &r.gpu.exact_check {
        None => {
            let _ = writeln!(md, "Not measured.\n");
        }
        Some(Err(e)) => {
            failures.push(format!("exact check: {e}"));
            let _ = writeln!(md, "**Failed**: {e}\n");
        }
        Some(Ok(v)) => {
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
        }
    }

    let _ = writeln!(md, "## Scale\n");
    let mut procedural_curves = Curves::default();
    let mut shipped = Curves::default();
    let mut size_points = Vec::new();
    let mut spp_points = Vec::new();
    match &r.gpu.meshes {
        None => {
            let _ = writeln!(md, "Not measured.\n");
        }
        Some(Err(e)) => {
            failures.push(format!("triangle sweep: {e}"));
            let _ = writeln!(md, "**Failed**: {e}\n");
        }
        Some(Ok(v)) => {
            let c = &r.config.scale;
            let rays =
                f64::from(c.primary.width) * f64::from(c.primary.height) * f64::from(c.primary.spp);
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
            let (mut grow_tri, mut grow_shade, mut grow_build) =
                (Vec::new(), Vec::new(), Vec::new());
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
                let with_median =
                    |m: &super::stats::Stat| format!("{} ({})", sig(m.min), sig(m.median));
                let mib =
                    (x.triangles as f64 * 48.0 + x.nodes as f64 * 80.0) / f64::from(1u32 << 20);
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
                    &mut procedural_curves
                } else {
                    &mut shipped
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
        }
    }
    match &r.gpu.frames {
        None => {}
        Some(Err(e)) => {
            failures.push(format!("pixel and sample sweeps: {e}"));
            let _ = writeln!(md, "**Pixel and sample sweeps failed**: {e}\n");
        }
        Some(Ok(super::gpu::FrameSweeps {
            mesh: mesh_name,
            sizes,
            spps,
        })) => {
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
                        size_points.push((x.samples(), basis.min));
                        grow_size.push((x.samples(), basis));
                    } else {
                        spp_points.push((f64::from(x.spp), basis.min));
                        grow_spp.push((f64::from(x.spp), basis));
                    }
                }
            }
            t.write_csv(&dir.join("scale_frames.csv"))?;
            let mut header: Vec<String> =
                ["sweep", "image", "spp", "wall ms", "M samples/s (fastest)"]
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
        }
    }

    // ---- Plots.
    plots(
        r,
        dir,
        &procedural_curves,
        &shipped,
        &size_points,
        &spp_points,
    )?;
    let _ = writeln!(
        md,
        "## Method, and the choices made where the issue was silent\n"
    );
    let _ = writeln!(
        md,
        "- **Reference**: each scheme's own f64 path (`CameraPath::sample`); errors are never measured against another \
         scheme except in \"Between schemes\".\n\
         - **Ray-angle error**: the angle between corresponding camera rays (same raster position, each camera's own fov), \
         the largest over a 7×7 grid of raster positions that includes the image's corners, edge midpoints and centre, at \
         640×480 and 3840×2160 (the aspect changes which rays exist); pixels are that angle over the reference's central \
         pixel, 2·atan(tan(fov/2)/H) (shutter-core's `pixel_angle_at_centre`). Eye-position errors are in `accuracy.csv` \
         (`eye_error`, scene units); directions are what the tables and the bound of `CameraTable::auto` are about.\n\
         - **Shutter times**: {} equally spaced times in every table interval (from its node, so the midpoints where \
         `nearest` switches are included), every k-th interval when there are more than {}, plus the closing time; the \
         shutter is [0, 1] in key time with a linear warp.\n\
         - **The shader's arithmetic**: tables and `exact` are evaluated as `shaders/camera.wgsl` does, in f32 on the host \
         (module `shader_f32`), because reading per-ray cameras back from the GPU would need a kernel of its own; the GPU's \
         own `exact` is checked against a fine table on the GPU (\"the shader's exact against a 4096-entry linear \
         table\").\n\
         - **CPU timing**: a hand-written loop (fastest of {} repeats, `std::hint::black_box`) rather than criterion or divan, \
         so the one command needs no cargo bench and finishes in minutes.\n\
         - **GPU timing**: whole frames through the renderer's public entry point (`render_prepared`). The lookup's cost \
         is a ratio of frames timed in the same round (every mode once per round, the order reversed every other round), \
         the median over the rounds, on a path that moves by 1e-6 rad so that every mode traces the same rays: this \
         machine is shared, and a ratio within a round cancels what other processes do on a slower time scale. The scale \
         sweeps take the fastest of their repeats, or, on a CPU adapter while other processes took more than 15% of the \
         machine, the least CPU time of this process (lavapipe runs the kernels on its threads). lavapipe runs on CPU \
         cores, so its figures say how the kernel's arithmetic weighs against traversal on a CPU, not on a discrete GPU; \
         no other device was lent to this run.\n\
         - **Image error**: RMSE of linear RGB (nv-flip was not tried); same-sample comparisons isolate the camera's \
         error from the sampling noise.\n\
         - **Procedural mesh**: a bumpy torus (two sums of sines on the tube radius), exactly 2·u·v triangles, so the sweep \
         reaches 4M triangles without a large file. Meshes the adapter cannot bind are built and timed, not rendered.\n",
        r.config.sweep.per_interval, r.config.sweep.max_intervals,
        r.config.timing.repeats
    );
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

    let mut timings = Table::new(&["section", "seconds", "other_processes_cpu_share"]);
    for s in &r.sections {
        timings.push(vec![s.name.clone(), full(s.seconds), opt(s.others_cpu)]);
    }
    timings.write_csv(&dir.join("timings.csv"))?;

    let _ = writeln!(md, "## Files\n");
    let mut files: Vec<String> = std::fs::read_dir(dir)?
        .filter_map(|e| e.ok())
        .map(|e| e.file_name().to_string_lossy().into_owned())
        .filter(|f| f.ends_with(".csv") || f.ends_with(".svg"))
        .collect();
    files.sort();
    let _ = writeln!(
        md,
        "{}",
        files
            .iter()
            .map(|f| format!("`{f}`"))
            .collect::<Vec<_>>()
            .join(", ")
    );
    std::fs::write(dir.join("report.md"), md)?;
    Ok(failures)
}

/// A paragraph on a growth rate: the exponent fitted to the fastest timings, the slope
/// of each step, and the steps whose slope is outside `expected` even at the most
/// favourable pairing of fastest and slowest repeats (so a step is named only where
/// the timing noise cannot explain it).
fn growth(
    title: &str,
    points: &[(f64, super::stats::Stat)],
    expected: (f64, f64),
    what: &str,
) -> String {
    let mut s = String::new();
    let best: Vec<(f64, f64)> = points.iter().map(|(x, t)| (*x, t.min)).collect();
    let Some(k) = log_log_slope(&best) else {
        return s;
    };
    let local = local_slopes(&best);
    let slope = |x0: f64, y0: f64, x1: f64, y1: f64| (y1 / y0).ln() / (x1 / x0).ln();
    let outside: Vec<String> = points
        .windows(2)
        .zip(&local)
        .filter(|(w, _)| {
            let (a, b) = (&w[0], &w[1]);
            let lo = slope(a.0, a.1.max, b.0, b.1.min);
            let hi = slope(a.0, a.1.min, b.0, b.1.max);
            hi < expected.0 || lo > expected.1
        })
        .map(|(w, l)| format!("{} → {}: {}", sig(w[0].0), sig(w[1].0), sig(*l)))
        .collect();
    let verdict = if k < expected.0 || k > expected.1 {
        format!(
            " **Not as it should be**: the fitted exponent is outside {}–{}.",
            expected.0, expected.1
        )
    } else {
        String::new()
    };
    let steps = if outside.is_empty() {
        " No step leaves the expected range by more than the spread of its repeats.".to_string()
    } else {
        format!(
            " Steps outside {}–{} beyond the spread of the repeats: {}.",
            expected.0,
            expected.1,
            outside.join("; ")
        )
    };
    let _ = writeln!(
        s,
        "- **{title}**: fitted exponent {} over {} points (expected {what}); step slopes {}.{verdict}{steps}",
        sig(k),
        points.len(),
        local.iter().map(|l| sig(*l)).collect::<Vec<_>>().join(", "),
    );
    s
}

/// Fastest timings against triangle count, for the plots.
#[derive(Default)]
struct Curves {
    /// Primary-ray frame, ms.
    primary: Vec<(f64, f64)>,
    /// BVH build, ms.
    build: Vec<(f64, f64)>,
    /// Shaded frame, ms.
    shade: Vec<(f64, f64)>,
}

fn plots(
    r: &Results,
    dir: &Path,
    procedural: &Curves,
    shipped: &Curves,
    sizes: &[(f64, f64)],
    spps: &[(f64, f64)],
) -> Result<()> {
    let g = big(r);
    let label = r.config.sweep.grids[g].label();
    let hlines: Vec<(f64, String)> = r
        .config
        .sweep
        .budgets_px
        .iter()
        .map(|&b| (b, format!("{b} px")))
        .collect();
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
                points: vec![(super::stats::median(&ns), e)],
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
                    points: vec![(super::gpu::lookup_ratio(v, c, r.gpu.lookup_paired).0, e)],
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
                points: vec![(super::gpu::lookup_ratio(v, c, r.gpu.lookup_paired).0, e)],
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
