//! End-to-end test of `shutter bench --quick` (issue 5): it writes every output, the
//! figures are finite and behave as the math says, the report states what the CSVs
//! hold, and `throughput.md` has its tables. Needs a Vulkan adapter (lavapipe): the GPU
//! half runs too.

use std::collections::HashMap;
use std::path::Path;
use std::process::Command;

mod bin_common;
use bin_common::{binary, root};

/// One CSV file as rows of named cells (RFC 4180 quotes).
struct Csv {
    header: Vec<String>,
    rows: Vec<Vec<String>>,
}

impl Csv {
    fn read(path: &Path) -> Csv {
        let text =
            std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
        let mut lines = text.lines().map(split);
        let header = lines.next().unwrap_or_default();
        let rows: Vec<Vec<String>> = lines.collect();
        for r in &rows {
            assert_eq!(
                r.len(),
                header.len(),
                "{}: row {r:?} vs header {header:?}",
                path.display()
            );
        }
        Csv { header, rows }
    }

    fn col(&self, name: &str) -> usize {
        self.header
            .iter()
            .position(|h| h == name)
            .unwrap_or_else(|| panic!("no column {name} in {:?}", self.header))
    }

    fn records(&self) -> Vec<HashMap<&str, &str>> {
        self.rows
            .iter()
            .map(|r| {
                self.header
                    .iter()
                    .map(String::as_str)
                    .zip(r.iter().map(String::as_str))
                    .collect()
            })
            .collect()
    }
}

fn split(line: &str) -> Vec<String> {
    let mut cells = Vec::new();
    let mut cur = String::new();
    let mut quoted = false;
    let mut chars = line.chars().peekable();
    while let Some(c) = chars.next() {
        match (c, quoted) {
            ('"', true) if chars.peek() == Some(&'"') => {
                cur.push('"');
                chars.next();
            }
            ('"', _) => quoted = !quoted,
            (',', false) => cells.push(std::mem::take(&mut cur)),
            _ => cur.push(c),
        }
    }
    cells.push(cur);
    cells
}

fn num(s: &str) -> f64 {
    s.parse().unwrap_or_else(|_| panic!("not a number: `{s}`"))
}

/// Run `shutter bench --quick` with `extra` flags into target/test-output/bench/`name`;
/// assert it succeeded without a panic. Returns the output folder and stdout.
fn run_quick(name: &str, extra: &[&str]) -> (std::path::PathBuf, String) {
    let out = root()
        .join("target")
        .join("test-output")
        .join("bench")
        .join(name);
    let _ = std::fs::remove_dir_all(&out);
    let o = Command::new(binary())
        .args(["bench", "--quick"])
        .args(extra)
        .arg("--out")
        .arg(&out)
        .current_dir(root())
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(
        o.status.success(),
        "shutter bench --quick {} failed:\n{err}",
        extra.join(" ")
    );
    assert!(!err.contains("panicked"), "{err}");
    (out, String::from_utf8_lossy(&o.stdout).into_owned())
}

/// Every output file exists; the SVGs are SVG.
fn check_files(out: &Path) {
    for f in [
        "report.md",
        "throughput.md",
        "accuracy.csv",
        "skipped.csv",
        "schemes.csv",
        "cpu_cost.csv",
        "gpu_lookup.csv",
        "image_error.csv",
        "exact_check.csv",
        "scale_triangles.csv",
        "scale_frames.csv",
        "timings.csv",
        "objects_error.csv",
        "objects_cost.csv",
        "error_vs_n.svg",
        "error_vs_n_by_scheme.svg",
        "error_vs_cost.svg",
        "time_vs_triangles.svg",
        "time_vs_pixels_spp.svg",
    ] {
        let p = out.join(f);
        assert!(p.is_file(), "{} is missing", p.display());
        if f.ends_with(".svg") {
            let s = std::fs::read_to_string(&p).unwrap();
            assert!(
                s.starts_with("<svg") && s.contains("</svg>"),
                "{f} is not an SVG"
            );
        }
    }
}

/// Moving objects: every table's bound is at least its measured error, `auto` meets
/// the 0.05 px budget (or stops at its 4096-entry cap), and the error falls with N for
/// each path, scheme and lookup; the cost rows (when measured) are positive rates.
fn check_objects(out: &Path, cost: bool) {
    let e = Csv::read(&out.join("objects_error.csv"));
    assert!(!e.rows.is_empty());
    let mut by_key: HashMap<(String, String, String), Vec<(usize, f64)>> = HashMap::new();
    for r in e.records() {
        let (bound, measured, n) = (num(r["bound_px"]), num(r["measured_px"]), num(r["n"]));
        assert!(measured <= bound, "{r:?}");
        if r["auto"] == "true" {
            assert!(bound <= 0.05 || n == 4096.0, "{r:?}");
        } else if measured.is_finite() {
            let key = (r["path"].into(), r["scheme"].into(), r["lookup"].into());
            by_key.entry(key).or_default().push((n as usize, measured));
        }
    }
    for (key, mut v) in by_key {
        v.sort_by_key(|p| p.0);
        let (first, last) = (v[0].1, v[v.len() - 1].1);
        assert!(last <= first + 1e-9, "{key:?}: {v:?}");
    }
    let md =
        std::fs::read_to_string(out.join(if cost { "report.md" } else { "objects.md" })).unwrap();
    assert!(md.contains("## Moving objects (issue 10)"), "{md}");
    if !cost {
        assert!(md.contains("Not measured (--skip-gpu)."), "{md}");
        assert!(!out.join("objects_cost.csv").exists());
        return;
    }
    let c = Csv::read(&out.join("objects_cost.csv"));
    assert_eq!(c.rows.len(), 3 * 2 + 4, "{:?}", c.rows);
    for r in c.records() {
        for k in ["gpu_mrays_per_s", "cpu_mrays_per_s"] {
            let v = num(r[k]);
            assert!(v.is_finite() && v > 0.0, "{r:?}");
        }
        let moving = r["case"] != "static";
        assert_eq!(num(r["instances"]) > 0.0, moving, "{r:?}");
    }
}

/// Errors of the nearest and linear tables by (scheme, path, evaluator): (N, px at 4K).
type ByKey = HashMap<(String, String, String), Vec<(usize, f64)>>;

/// Accuracy: finite, non-negative, and shaped as interpolation theory says.
fn check_accuracy(out: &Path) -> ByKey {
    let acc = Csv::read(&out.join("accuracy.csv"));
    let px4k = acc.col("px_3840x2160");
    let mut by_key: HashMap<(String, String, String), Vec<(usize, f64)>> = HashMap::new();
    for r in &acc.rows {
        for (i, h) in acc.header.iter().enumerate() {
            if h.starts_with("px_") || h.starts_with("arcsec_") || h == "eye_error" {
                let v = num(&r[i]);
                assert!(v.is_finite() && v >= 0.0, "{h} = {v} in {r:?}");
            }
        }
        let (scheme, path, ev) = (
            r[acc.col("scheme")].clone(),
            r[acc.col("path")].clone(),
            r[acc.col("evaluator")].clone(),
        );
        if ev == "exact-f32" {
            // The f32 floor of the shader's own evaluation: far below a pixel.
            assert!(
                num(&r[px4k]) < 0.01,
                "exact-f32 {scheme} {path}: {} px",
                r[px4k]
            );
        }
        if ev == "nearest" || ev == "linear" {
            by_key
                .entry((scheme, path, ev.clone()))
                .or_default()
                .push((num(&r[acc.col("n")]) as usize, num(&r[px4k])));
        }
        if ev.starts_with("auto-") {
            // The N that auto picked meets its budget (f32 rounding may add a hair).
            let budget = num(&r[acc.col("budget_px")]);
            let img = &r[acc.col("budget_image")];
            let measured = num(&r[acc.col(&format!("px_{img}"))]);
            assert!(
                measured <= budget * 1.01,
                "{r:?}: measured {measured} px > budget {budget}"
            );
            assert!(num(&r[acc.col("bound_px")]) <= budget, "{r:?}");
        }
    }
    assert!(!by_key.is_empty());
    for ((scheme, path, ev), mut v) in by_key.clone() {
        v.sort_by_key(|a| a.0);
        for w in v.windows(2) {
            // Doubling N never makes a table worse (beyond the f32 floor).
            assert!(
                w[1].1 <= w[0].1 * 1.05 + 1e-3,
                "{scheme} {path} {ev}: N {} → {} px, N {} → {} px",
                w[0].0,
                w[0].1,
                w[1].0,
                w[1].1
            );
        }
        if ev == "linear" {
            let nearest = &by_key[&(scheme.clone(), path.clone(), "nearest".to_string())];
            let (n, e) = *v.last().unwrap();
            let ne = nearest.iter().find(|x| x.0 == n).unwrap().1;
            assert!(
                e < ne,
                "{scheme} {path}: linear {e} px ≥ nearest {ne} px at N = {n}"
            );
        }
    }

    by_key
}

/// The Pareto front in the report is the one the CSV implies.
fn check_front(report: &str, by_key: &ByKey) {
    let sizes: Vec<usize> = {
        let mut s: Vec<usize> = by_key.values().flatten().map(|x| x.0).collect();
        s.sort();
        s.dedup();
        s
    };
    for ev in ["nearest", "linear"] {
        let worst = |n: usize| {
            by_key
                .iter()
                .filter(|(k, _)| k.0 == "trs-slerp" && k.2 == ev)
                .map(|(_, v)| v.iter().find(|x| x.0 == n).unwrap().1)
                .fold(0.0, f64::max)
        };
        let min_n = sizes.iter().copied().find(|&n| worst(n) <= 0.1);
        let cell = min_n.map_or(format!("> {}", sizes.last().unwrap()), |n| n.to_string());
        let line = report
            .lines()
            .find(|l| l.starts_with("| 0.1 px | 3840x2160 |"))
            .unwrap_or_else(|| panic!("no front row in the report:\n{report}"));
        let cells: Vec<&str> = line.split('|').map(str::trim).collect();
        let at = if ev == "nearest" { 3 } else { 4 };
        assert_eq!(cells[at], cell, "front row `{line}`: {ev} N");
    }
}

/// GPU: the device is named beside its figures; the static camera is the baseline.
fn check_gpu_lookup(out: &Path, report: &str) {
    let lookup = Csv::read(&out.join("gpu_lookup.csv"));
    let recs = lookup.records();
    let device = recs[0]["device"];
    assert!(
        !device.is_empty() && report.contains(device),
        "device `{device}` not named in the report"
    );
    for r in recs.iter().filter(|r| r["mode"].starts_with("static")) {
        assert_eq!(num(r["ratio_to_static_median"]), 1.0, "{r:?}");
    }
    for r in &recs {
        let (q25, m, q75) = (
            num(r["ratio_to_static_q25"]),
            num(r["ratio_to_static_median"]),
            num(r["ratio_to_static_q75"]),
        );
        assert!(q25 <= m && m <= q75 && q25 > 0.0, "{r:?}");
        assert!(!r["rounds_ms"].is_empty(), "{r:?}");
    }
    assert!(recs.iter().any(|r| r["mode"] == "exact trs-slerp"));
    for r in &recs {
        assert!(num(r["wall_median_ms"]) > 0.0, "{r:?}");
    }
}

/// The shader's exact evaluation is the scheme core defines: it agrees with a fine
/// table; and a bigger linear table is closer to exact than a 2-entry nearest one.
fn check_exact_and_image_error(out: &Path) {
    for r in Csv::read(&out.join("exact_check.csv")).records() {
        assert!(num(r["rmse"]) < 1e-3, "shader exact vs linear-4096: {r:?}");
        assert!(num(r["primitive_mismatch"]) < 0.01, "{r:?}");
    }

    let img_csv = Csv::read(&out.join("image_error.csv"));
    let img = img_csv.records();
    let get = |lookup: &str, n: &str| {
        img.iter()
            .find(|r| r["lookup"] == lookup && r["n"] == n)
            .map(|r| num(r["rmse_vs_same_samples"]))
            .unwrap_or_else(|| panic!("no {lookup} {n} in image_error.csv"))
    };
    let biggest = img
        .iter()
        .filter(|r| r["lookup"] == "linear")
        .map(|r| r["n"])
        .max_by_key(|n| n.parse::<usize>().unwrap())
        .unwrap();
    assert!(
        get("linear", biggest) < get("nearest", "2"),
        "linear {biggest} not better than nearest 2"
    );
}

/// Scale: every mesh has a build time; rendered ones have frame times.
fn check_scale(out: &Path) {
    for r in Csv::read(&out.join("scale_triangles.csv")).records() {
        assert!(
            num(r["build_ms"]) >= 0.0 && num(r["triangles"]) > 0.0,
            "{r:?}"
        );
        if r["skipped"].is_empty() {
            assert!(
                num(r["primary_ms"]) > 0.0 && num(r["shade_ms"]) > 0.0,
                "{r:?}"
            );
        }
    }
}

/// Throughput: the four tables, each with its columns and finite positive rates.
fn check_throughput(out: &Path) {
    let text = std::fs::read_to_string(out.join("throughput.md")).unwrap();
    assert!(text.starts_with("# Renderer throughput\n"), "{text}");
    for (section, columns) in [
        (
            "## BVH build preset",
            "| preset | build (s) | nodes | GPU primary Mrays/s | build + 16 spp frame (s) |",
        ),
        ("## Primary rays", "| tracer | rays | time (s) | Mrays/s |"),
        (
            "## Direct lighting",
            "| tracer | samples | time (s) | Msamples/s |",
        ),
        (
            "## Camera lookup cost",
            "| lookup | frame (s) | vs static | share of frame |",
        ),
        (
            "## Where the lit kernel's time goes: lit box",
            "| kernel | samples | frame (s) | Msamples/s | GPU / CPU reference |",
        ),
        (
            "## Where the lit kernel's time goes: lit box",
            "| part | s | share of the whole frame |",
        ),
        ("## Where the lit kernel's time goes: the peer scene", "\n"),
        ("## Mitsuba 3 on the peer scene", "\n"),
    ] {
        let at = text
            .find(section)
            .unwrap_or_else(|| panic!("no `{section}` in throughput.md:\n{text}"));
        assert!(text[at..].contains(columns), "{section}: no `{columns}`");
    }
    // The rate columns (the last of the tracer tables, the fourth of the presets').
    for line in text.lines().filter(|l| l.starts_with("| ")) {
        let cells: Vec<&str> = line.split('|').map(str::trim).collect();
        let rate = match cells[1] {
            "GPU" | "GPU (wgpu compute)" => cells[4],
            c if c.starts_with("CPU reference") => cells[4],
            c if c.ends_with("_build") => cells[4],
            // The breakdown's kernels: the rate is the fourth column too.
            c if c.starts_with("whole kernel") || c.starts_with("no ") => cells[4],
            _ => continue,
        };
        let v = num(rate);
        assert!(v.is_finite() && v > 0.0, "`{line}`");
    }
}

#[test]
fn bench_quick_writes_consistent_outputs() {
    let (out, _) = run_quick("quick", &[]);
    check_files(&out);
    let report = std::fs::read_to_string(out.join("report.md")).unwrap();
    let by_key = check_accuracy(&out);
    check_front(&report, &by_key);
    check_gpu_lookup(&out, &report);
    check_exact_and_image_error(&out);
    check_scale(&out);
    check_throughput(&out);
    check_objects(&out, true);
    assert!(
        report.contains("## The Pareto front") && report.contains("Quick"),
        "{report}"
    );
}

#[test]
fn bench_skip_gpu_measures_the_cpu_half_only() {
    let (out, stdout) = run_quick("skip-gpu", &["--skip-gpu"]);
    let report = std::fs::read_to_string(out.join("report.md")).unwrap();
    assert!(
        report.contains("GPU: not measured (--skip-gpu)"),
        "{report}"
    );
    assert!(
        report.contains("ns on the CPU"),
        "the front ranks by CPU cost:\n{report}"
    );
    assert!(out.join("accuracy.csv").is_file() && out.join("error_vs_n.svg").is_file());
    assert!(
        !out.join("gpu_lookup.csv").exists(),
        "no GPU figures without the GPU"
    );
    let throughput = std::fs::read_to_string(out.join("throughput.md")).unwrap();
    assert!(
        throughput.contains("Not measured (--skip-gpu)."),
        "{throughput}"
    );
    // The front is printed on stdout too.
    assert!(stdout.contains("## The Pareto front"));
}

/// `--objects-only` runs the moving-objects section alone: its CSV and `objects.md`,
/// no other output.
#[test]
fn bench_objects_only_writes_its_section_alone() {
    let (out, _) = run_quick("objects-only", &["--objects-only", "--skip-gpu"]);
    check_objects(&out, false);
    for other in ["report.md", "throughput.md", "accuracy.csv", "timings.csv"] {
        assert!(!out.join(other).exists(), "{other} written");
    }
}
