//! CPU cost of one camera evaluation: `cpu_cost.csv`, exact f64/f32 per scheme, and
//! the table lookups per N.

use std::fmt::Write as _;

use anyhow::Result;
use shutter_core::Scheme;

use super::Ctx;
use crate::analysis::cpu_ns;
use crate::stats::median;
use crate::table_out::{full, markdown, sig, Table};

/// `cpu_cost.csv` and `## CPU cost of one camera evaluation`.
pub(super) fn write(md: &mut String, c: &Ctx) -> Result<()> {
    let (r, dir) = (c.r, c.dir);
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
                    sig(median(&v)),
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
                    row.push(cpu_ns(r, ev, Some(n)).map_or("—".into(), sig));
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
    Ok(())
}
