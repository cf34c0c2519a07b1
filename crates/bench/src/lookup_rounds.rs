//! The camera lookup's cost in whole frames, robust to a shared machine (issue 13,
//! goal 5: `linear` within 3% of a static camera in lit frames): the scene uploaded
//! once, one warm-up frame of every camera mode, then rounds of one frame of every mode,
//! the order reversed every other round, each frame timed by wall clock and by this
//! process's CPU time (on lavapipe the kernels run on this process's threads, so the CPU
//! time is the frame's work whatever else the machine runs; `breakdown.rs` does the same).
//!
//! Each mode is compared with the static camera of the same round (a paired ratio:
//! what drifts more slowly than a round cancels); the median over the rounds is the
//! estimate, the middle half of the rounds (first to third quartile) its spread, and a
//! sign-test confidence interval of the median says whether 3% is resolved.

use std::fmt::Write as _;

use anyhow::{anyhow, Result};
use shutter_render::{FrameCamera, ImageSettings, RenderMode, Scene};

use crate::gpu::{Frame, GpuBench};
use crate::stats::{MedianInterval, Quartiles, Stat};

/// The frames of every mode (the static camera first) over `rounds` interleaved rounds,
/// after one warm-up frame each; `frames[mode][round]`.
///
/// # Errors
/// When the scene cannot be uploaded or a render fails.
pub(crate) fn measure(
    g: &GpuBench,
    scene: &Scene,
    cameras: &[&FrameCamera],
    settings: &ImageSettings,
    mode: RenderMode,
    rounds: usize,
) -> Result<Vec<Vec<Frame>>> {
    let prepared = g.prepare(scene).map_err(|e| anyhow!(e))?;
    for cam in cameras {
        g.render(scene, &prepared, cam, settings, mode)?;
    }
    let mut frames = vec![Vec::with_capacity(rounds); cameras.len()];
    for round in 0..rounds.max(1) {
        let mut order: Vec<usize> = (0..cameras.len()).collect();
        if round % 2 == 1 {
            order.reverse();
        }
        for i in order {
            frames[i].push(g.render(scene, &prepared, cameras[i], settings, mode)?.0);
        }
    }
    Ok(frames)
}

/// Where a cost ratio stands against a `limit` (1.03 for "within 3%"), given the
/// confidence interval of its median over the rounds: resolved only when the whole
/// interval lies on one side of the limit.
pub(crate) fn verdict(m: &MedianInterval, limit: f64) -> &'static str {
    if m.hi <= limit {
        "within"
    } else if m.lo > limit {
        "over"
    } else {
        "not resolved"
    }
}

/// Per-round ratios of `x` to `base` by CPU time, `None` where a frame's CPU time is
/// unknown.
fn cpu_ratios(x: &[Frame], base: &[Frame]) -> Option<Vec<f64>> {
    x.iter()
        .zip(base)
        .map(|(a, b)| Some(a.cpu_ms? / b.cpu_ms?))
        .collect()
}

/// The quartiles of [`cpu_ratios`].
pub(crate) fn cpu_ratio(x: &[Frame], base: &[Frame]) -> Option<Quartiles> {
    cpu_ratios(x, base).map(|r| Quartiles::of(&r))
}

fn wall(x: &[Frame]) -> Vec<f64> {
    x.iter().map(|f| f.wall_ms).collect()
}

/// A ratio's quartiles as percent over the static camera: `+1.2% (−0.5 to +2.9%)`.
fn percent(q: &Quartiles) -> String {
    let p = |r: f64| format!("{:+.1}", 100.0 * (r - 1.0));
    format!("{}% ({} to {}%)", p(q.median), p(q.q25), p(q.q75))
}

/// The table of one setup into `md`: the existing columns (best frame, its difference
/// from the static camera's best, that as a share of the frame), then the median CPU
/// time and the per-round ratios by CPU time and by wall time, then a line per moving
/// mode saying whether the 3% of goal 5 is resolved by CPU time.
pub(crate) fn write(md: &mut String, title: &str, names: &[&str], frames: &[Vec<Frame>]) {
    let rounds = frames.first().map_or(0, Vec::len);
    let _ = writeln!(
        md,
        "\n## Camera lookup cost ({title}; trs-slerp path, {rounds} interleaved rounds, the order reversed every other round)\n"
    );
    let _ = writeln!(
        md,
        "| lookup | frame (s) | vs static | share of frame | wall, median (s) | CPU time, median (s) | per round / static, CPU time: median (middle half) | per round / static, wall: median (middle half) |"
    );
    let _ = writeln!(md, "|---|---:|---:|---:|---:|---:|---:|---:|");
    let best = |i: usize| Stat::of(&wall(&frames[i])).min * 1e-3;
    for (i, name) in names.iter().enumerate() {
        let w = Stat::of(&wall(&frames[i]));
        let cpu: Option<Vec<f64>> = frames[i].iter().map(|f| f.cpu_ms).collect();
        let cpu = cpu.map_or("—".into(), |c| {
            format!("{:.3}", Stat::of(&c).median * 1e-3)
        });
        let (vs, share, by_cpu, by_wall) = if i == 0 {
            ("—".into(), "—".into(), "—".into(), "—".into())
        } else {
            let delta = best(i) - best(0);
            (
                format!("{delta:+.3} s"),
                format!("{:+.1}%", 100.0 * delta / best(i)),
                cpu_ratio(&frames[i], &frames[0]).map_or("—".into(), |q| percent(&q)),
                percent(&Quartiles::paired(&wall(&frames[i]), &wall(&frames[0]))),
            )
        };
        let _ = writeln!(
            md,
            "| {name} | {:.3} | {vs} | {share} | {:.3} | {cpu} | {by_cpu} | {by_wall} |",
            best(i),
            w.median * 1e-3
        );
    }
    let _ = writeln!(md);
    for (i, name) in names.iter().enumerate().skip(1) {
        let Some(r) = cpu_ratios(&frames[i], &frames[0]) else {
            continue;
        };
        let Some(m) = MedianInterval::of(&r, 0.95) else {
            continue;
        };
        let p = |r: f64| format!("{:+.1}%", 100.0 * (r - 1.0));
        let _ = writeln!(
            md,
            "- {name} against static by CPU time: median {} per round, the median between {} and {} ({:.1}% confidence, sign test); 3% (goal 5): {}.",
            p(Quartiles::of(&r).median),
            p(m.lo),
            p(m.hi),
            100.0 * m.coverage,
            verdict(&m, 1.03)
        );
    }
}

/// Per-round differences of `x` from `base` by CPU time (ms), `None` where a frame's CPU
/// time is unknown.
fn cpu_differences(x: &[Frame], base: &[Frame]) -> Option<Vec<f64>> {
    x.iter()
        .zip(base)
        .map(|(a, b)| Some(a.cpu_ms? - b.cpu_ms?))
        .collect()
}

/// The lookup's cost alone, as a share of a lit frame: each mode's CPU time over the
/// static camera's in the sky frames `alone` (per-round differences, their median and its
/// sign-test interval), divided by the median CPU time of the static camera's lit frame
/// (`lit[0]`). The lookup is the same instructions a camera ray in both frames, so this
/// is its share of the lit frame, resolved far better than the lit frames' own ratios
/// (whose spread is the whole frame's); a line per moving mode with the 3% verdict.
pub(crate) fn write_alone(
    md: &mut String,
    names: &[&str],
    alone: &[Vec<Frame>],
    lit: &[Vec<Frame>],
    lit_title: &str,
) {
    let lit_cpu: Option<Vec<f64>> = lit
        .first()
        .and_then(|f| f.iter().map(|f| f.cpu_ms).collect());
    let Some(lit_cpu) = lit_cpu.filter(|c| !c.is_empty()) else {
        return;
    };
    let lit_ms = Stat::of(&lit_cpu).median;
    let _ = writeln!(
        md,
        "\nThe lookup alone, as a share of {lit_title} (static camera: {:.3} s CPU time, the median of its rounds), from the sky frames' per-round CPU-time differences from the static camera (the same lookup a camera ray in both frames):\n",
        lit_ms * 1e-3
    );
    for (i, name) in names.iter().enumerate().skip(1) {
        let Some(d) = cpu_differences(&alone[i], &alone[0]) else {
            continue;
        };
        let Some(m) = MedianInterval::of(&d, 0.95) else {
            continue;
        };
        let share = |ms: f64| 1.0 + ms / lit_ms;
        let share_interval = MedianInterval {
            lo: share(m.lo),
            hi: share(m.hi),
            coverage: m.coverage,
        };
        let p = |ms: f64| format!("{:+.1}%", 100.0 * ms / lit_ms);
        let _ = writeln!(
            md,
            "- {name}: {:+.1} ms CPU time a frame (median of {} rounds; between {:+.1} and {:+.1} ms, {:.1}% confidence, sign test), {} of the lit frame (between {} and {}); 3% (goal 5): {}.",
            Quartiles::of(&d).median,
            d.len(),
            m.lo,
            m.hi,
            100.0 * m.coverage,
            p(Quartiles::of(&d).median),
            p(m.lo),
            p(m.hi),
            verdict(&share_interval, 1.03)
        );
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn m(lo: f64, hi: f64) -> MedianInterval {
        MedianInterval {
            lo,
            hi,
            coverage: 0.95,
        }
    }

    #[test]
    fn verdict_needs_the_whole_interval_on_one_side() {
        assert_eq!(verdict(&m(0.99, 1.02), 1.03), "within");
        assert_eq!(verdict(&m(1.04, 1.07), 1.03), "over");
        assert_eq!(verdict(&m(1.01, 1.05), 1.03), "not resolved");
    }

    /// Sky frames 2 ms dearer a round for one mode, 20 ms for another, against a lit
    /// static frame of 100 ms: +2% (within) and +20% (over) of it.
    #[test]
    fn the_lookup_alone_is_a_share_of_the_lit_frame() {
        let f = |cpu: f64| Frame {
            wall_ms: cpu,
            cpu_ms: Some(cpu),
        };
        let base: Vec<Frame> = (0..12).map(|k| f(10.0 + k as f64)).collect();
        let cheap: Vec<Frame> = base.iter().map(|b| f(b.cpu_ms.unwrap() + 2.0)).collect();
        let dear: Vec<Frame> = base.iter().map(|b| f(b.cpu_ms.unwrap() + 20.0)).collect();
        let lit = vec![(0..12)
            .map(|k| f(if k % 2 == 0 { 99.0 } else { 101.0 }))
            .collect()];
        let mut md = String::new();
        write_alone(
            &mut md,
            &["static", "cheap", "dear"],
            &[base, cheap, dear],
            &lit,
            "lit",
        );
        assert!(
            md.contains("static camera: 0.101 s") || md.contains("static camera: 0.099 s"),
            "{md}"
        );
        let line = |name: &str| {
            md.lines()
                .find(|l| l.starts_with(&format!("- {name}:")))
                .unwrap()
                .to_string()
        };
        assert!(
            line("cheap").contains("+2.0 ms") && line("cheap").ends_with("within."),
            "{md}"
        );
        assert!(
            line("dear").contains("+20.0 ms") && line("dear").ends_with("over."),
            "{md}"
        );
    }

    #[test]
    fn ratios_pair_frames_of_the_same_round() {
        let f = |wall_ms, cpu| Frame {
            wall_ms,
            cpu_ms: cpu,
        };
        // Round 2 is slow for both modes on the wall clock; the CPU times say 10% more.
        let base = [
            f(100.0, Some(200.0)),
            f(300.0, Some(200.0)),
            f(100.0, Some(200.0)),
        ];
        let x = [
            f(110.0, Some(220.0)),
            f(330.0, Some(220.0)),
            f(110.0, Some(220.0)),
        ];
        let c = cpu_ratio(&x, &base).unwrap();
        assert!((c.median - 1.1).abs() < 1e-12 && (c.q25 - 1.1).abs() < 1e-12);
        assert_eq!(percent(&c), "+10.0% (+10.0 to +10.0%)");
        let unknown = [f(1.0, None), f(1.0, Some(1.0)), f(1.0, Some(1.0))];
        assert!(cpu_ratio(&unknown, &base).is_none());
    }
}
