//! The benchmark's outputs: a CSV per table, `report.md`, and SVG plots.
//!
//! Every number written here comes from [`Results`], i.e. was measured by this run.
//! [`write`] calls the sections in the report's order; each writes its CSVs and its
//! Markdown, and the GPU sections name their failures.

mod accuracy;
mod cpu_cost;
mod front;
mod gpu;
mod header;
mod objects;
mod plots;
mod scale;
mod schemes;

use std::fmt::Write as _;
use std::path::Path;

use anyhow::Result;

use super::table_out::{full, opt, Table};
use super::Results;

pub use header::utc_now;

/// What every section reads: the results, the output folder, the image labels and the
/// device's name.
pub(crate) struct Ctx<'a> {
    /// The run's results.
    pub r: &'a Results,
    /// The output folder.
    pub dir: &'a Path,
    /// The accuracy sweep's image labels (`640x480`, …).
    pub labels: Vec<String>,
    /// The GPU's name, or `no GPU`.
    pub dev: String,
}

/// What [`write`] leaves beside the files.
pub struct Written {
    /// The GPU sections that failed, each with why.
    pub failures: Vec<String>,
    /// The Pareto-front section, as written into `report.md` (printed on stdout).
    pub front: String,
}

/// The method section's prose, with the run's sizes in its placeholders.
fn method(r: &Results) -> String {
    include_str!("method.md")
        .replace("{per_interval}", &r.config.sweep.per_interval.to_string())
        .replace("{max_intervals}", &r.config.sweep.max_intervals.to_string())
        .replace("{repeats}", &r.config.timing.repeats.to_string())
}

/// Write every output: the CSVs, the SVG plots and `report.md`.
///
/// # Errors
/// When a file cannot be written.
pub fn write(r: &Results, dir: &Path) -> Result<Written> {
    let c = Ctx {
        r,
        dir,
        labels: r.config.sweep.grids.iter().map(|g| g.label()).collect(),
        dev: r
            .gpu
            .device
            .as_ref()
            .map_or_else(|| "no GPU".into(), |d| d.0.clone()),
    };
    let mut md = String::new();
    let mut failures = Vec::new();
    header::write(&mut md, &c);
    let front = front::pareto(&c);
    md.push_str(&front);
    front::per_scheme(&mut md, &c);
    accuracy::write(&mut md, &c)?;
    schemes::write(&mut md, &c)?;
    cpu_cost::write(&mut md, &c)?;
    gpu::write(&mut md, &mut failures, &c)?;
    let curves = scale::write(&mut md, &mut failures, &c)?;
    objects::write_csv(&r.objects, dir)?;
    md.push_str(&objects::markdown(&r.objects, &c.dev));
    md.push('\n');
    failures.extend(objects::failures(&r.objects));
    plots::write(&c, &curves)?;
    md.push_str(&method(r));
    md.push('\n');
    plots::list(&mut md, &c);
    files(&mut md, &c)?;
    std::fs::write(dir.join("report.md"), md)?;
    Ok(Written { failures, front })
}

/// `shutter bench --objects-only`: the moving-objects CSVs and `objects.md` (the
/// command, start time, how long it took and how busy the machine was, the machine,
/// then the section) in `dir`; returns the failures.
///
/// # Errors
/// When a file cannot be written.
pub fn write_objects_only(
    o: &crate::objects::ObjectResults,
    dir: &Path,
    command: &str,
    started: &str,
    dev: &str,
    took: &crate::Section,
) -> Result<Vec<String>> {
    objects::write_csv(o, dir)?;
    let others = took.others_cpu.map_or(String::new(), |s| {
        format!(
            " (other processes used {:.0}% of the machine's CPU meanwhile)",
            100.0 * s
        )
    });
    let text = format!(
        "# Moving objects\n\nCommand: `{command}`, {started}, {:.0} s{others}. Machine: {}; GPU: {dev}.\n\n{}",
        took.seconds,
        header::machine(),
        objects::markdown(o, dev)
    );
    std::fs::write(dir.join("objects.md"), text)?;
    Ok(objects::failures(o))
}

/// `timings.csv`, then the list of every CSV and SVG in the folder.
fn files(md: &mut String, c: &Ctx) -> Result<()> {
    let mut timings = Table::new(&["section", "seconds", "other_processes_cpu_share"]);
    for s in &c.r.sections {
        timings.push(vec![s.name.clone(), full(s.seconds), opt(s.others_cpu)]);
    }
    timings.write_csv(&c.dir.join("timings.csv"))?;

    let _ = writeln!(md, "## Files\n");
    let mut files: Vec<String> = std::fs::read_dir(c.dir)?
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
    Ok(())
}
