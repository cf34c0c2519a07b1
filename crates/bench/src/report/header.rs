//! The run's header: the command, start time, machine, GPU, and the sections' times
//! and the other processes' share of the CPU meanwhile.

use std::fmt::Write as _;

use super::Ctx;
use crate::table_out::sig;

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
pub(super) fn machine() -> String {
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

/// The title and the run's facts.
pub(super) fn write(md: &mut String, c: &Ctx) {
    let r = c.r;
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
}
