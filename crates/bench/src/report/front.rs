//! The Pareto front: for each target error and image, the smallest table of each
//! lookup that reaches it, the shader's `exact`, and the cheapest of them; then the
//! smallest N per scheme.

use std::fmt::Write as _;

use shutter_core::Scheme;

use super::Ctx;
use crate::analysis::{self, accepted, big, exact_worst, min_n};
use crate::gpu::lookup_ratio;
use crate::table_out::{markdown, sig};

/// "N" or "> the largest N measured".
pub(super) fn n_or_more(c: &Ctx, n: Option<usize>) -> String {
    let r = c.r;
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

/// `## The Pareto front`: the front table, whether `exact` costs more than a table on
/// the GPU, and the path that sets the linear table's N. The text `shutter bench`
/// prints on stdout.
pub(super) fn pareto(c: &Ctx) -> String {
    let mut md = String::new();
    let md = &mut md;
    let (r, labels, dev) = (c.r, &c.labels, &c.dev);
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
    let gpu_ratio = |mode_prefix: &str| analysis::gpu_lookup(r, mode_prefix).map(|x| x.0);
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
        let unit = if gpu_cost.is_some() {
            "× static"
        } else {
            "ns on the CPU"
        };
        let mut rows = Vec::new();
        for &target in &r.config.sweep.budgets_px {
            for (g, label) in labels.iter().enumerate() {
                let front = analysis::front_row(r, g, target);
                let cheapest = match front.candidates.as_slice() {
                    [] => "none".to_string(),
                    [c] => format!("{} ({} {unit})", c.name, sig(c.cost)),
                    [c, d, ..] => format!(
                        "{} ({} {unit}){}",
                        c.name,
                        sig(c.cost),
                        if analysis::ties(c, d, gpu_cost.is_some()) {
                            format!(
                                "; ties with {} ({}) within the spread of the repeats",
                                d.name,
                                sig(d.cost)
                            )
                        } else {
                            String::new()
                        }
                    ),
                };
                rows.push(vec![
                    format!("{target} px"),
                    label.clone(),
                    n_or_more(c, front.nearest),
                    n_or_more(c, front.linear),
                    front.exact.map_or("n/a".into(), |e| {
                        format!(
                            "{} px{}",
                            sig(e),
                            if e <= target { "" } else { " (misses)" }
                        )
                    }),
                    match (
                        gpu_ratio("nearest"),
                        gpu_ratio("linear"),
                        gpu_ratio("exact trs-slerp"),
                    ) {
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
                let (re, ne) = lookup_ratio(v, e, paired);
                let (rl, nl) = lookup_ratio(v, l, paired);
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
    let hardest: Vec<String> = analysis::hardest_paths(r)
        .iter()
        .map(|(t, p)| format!("{t} px: `{p}`"))
        .collect();
    if !hardest.is_empty() {
        let _ = writeln!(
            md,
            "The path that sets the linear table's N at {}: {}.\n",
            labels[big(r)],
            hardest.join(", ")
        );
    }
    std::mem::take(md)
}

/// `### Every scheme`: smallest N reaching each target, worst over the accepted paths.
pub(super) fn per_scheme(md: &mut String, c: &Ctx) {
    let (r, labels) = (c.r, &c.labels);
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
                    row.push(n_or_more(c, min_n(r, s, "nearest", big(r), t, None)));
                    row.push(n_or_more(c, min_n(r, s, "linear", big(r), t, None)));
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
}
