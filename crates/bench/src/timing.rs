//! CPU cost of one camera evaluation: a timing loop over pre-drawn shutter times with
//! `std::hint::black_box` on every input and output, repeated; the fastest repeat is
//! the figure (other work on the machine only adds time), the median beside it.

use std::hint::black_box;
use std::time::Instant;

use shutter_core::{CameraPath, CameraTable, Lookup, Scheme};

use super::paths::BenchPath;
use super::stats::Stat;
use super::twin::ShaderCamera;

/// The timing loop's size.
#[derive(Clone, Copy, Debug)]
pub struct TimingConfig {
    /// Evaluations per repeat.
    pub evals: usize,
    /// Repeats; the median is reported.
    pub repeats: usize,
}

/// Median, fastest and slowest repeat, nanoseconds per evaluation.
#[derive(Clone, Copy, Debug)]
pub struct Timing {
    /// Median over the repeats.
    pub median_ns: f64,
    /// Fastest repeat.
    pub min_ns: f64,
    /// Slowest repeat.
    pub max_ns: f64,
}

/// Time `f` over `xs`, `repeats` times after one warm-up pass.
pub fn time_per_call<T>(xs: &[f64], repeats: usize, mut f: impl FnMut(f64) -> T) -> Timing {
    for &x in xs {
        black_box(f(black_box(x)));
    }
    let per: Vec<f64> = (0..repeats.max(1))
        .map(|_| {
            let start = Instant::now();
            for &x in xs {
                black_box(f(black_box(x)));
            }
            start.elapsed().as_secs_f64() * 1e9 / xs.len() as f64
        })
        .collect();
    let s = Stat::of(&per);
    Timing {
        median_ns: s.median,
        min_ns: s.min,
        max_ns: s.max,
    }
}

/// Shutter fractions in a scrambled order (a golden-ratio sequence), so the branch
/// predictor and the segment search see ray times as a renderer does.
pub fn scrambled_times(n: usize) -> Vec<f64> {
    let g = 0.618_033_988_749_894_9;
    (0..n).map(|i| (0.5 + i as f64 * g).fract()).collect()
}

/// One timed evaluator.
#[derive(Clone, Debug)]
pub struct CostRow {
    /// `exact-f64`, `exact-f32`, `table-nearest-f64`, `table-linear-f64`,
    /// `table-nearest-f32`, `table-linear-f32`.
    pub evaluator: &'static str,
    /// Scheme (the lookups do not depend on it; they are timed once, on trs-slerp).
    pub scheme: Option<Scheme>,
    /// Path name.
    pub path: &'static str,
    /// Table entries, for lookups.
    pub n: Option<usize>,
    /// The timing.
    pub timing: Timing,
}

/// Time every scheme's exact evaluation (f64, and the shader's f32 where it has one)
/// on every path, and the table lookups at every size in `lookup_sizes` on the path
/// named `lookup_path` (a lookup's cost does not depend on the scheme or the path).
pub fn run(
    cfg: TimingConfig,
    paths: &[BenchPath],
    lookup_sizes: &[usize],
    lookup_path: &str,
) -> Vec<CostRow> {
    let xs = scrambled_times(cfg.evals);
    let mut rows = Vec::new();
    for bp in paths {
        for scheme in Scheme::ALL {
            let Ok(path) = CameraPath::new(scheme, bp.keys.clone()) else {
                continue;
            };
            let timing = time_per_call(&xs, cfg.repeats, |t| path.sample(t));
            rows.push(CostRow {
                evaluator: "exact-f64",
                scheme: Some(scheme),
                path: bp.name,
                n: None,
                timing,
            });
            if let Some(ex) = ShaderCamera::exact(&path) {
                let timing = time_per_call(&xs, cfg.repeats, |t| ex.eval_f32(t as f32));
                rows.push(CostRow {
                    evaluator: "exact-f32",
                    scheme: Some(scheme),
                    path: bp.name,
                    n: None,
                    timing,
                });
            }
            if scheme == Scheme::TrsSlerp && bp.name == lookup_path {
                for &n in lookup_sizes {
                    let table = CameraTable::uniform(&path, 0.0, 1.0, n);
                    let nearest32 = ShaderCamera::table(&path, n, Lookup::Nearest);
                    let linear32 = ShaderCamera::table(&path, n, Lookup::Linear);
                    let lookups: [(&'static str, Timing); 4] = [
                        (
                            "table-nearest-f64",
                            time_per_call(&xs, cfg.repeats, |t| table.nearest(t)),
                        ),
                        (
                            "table-linear-f64",
                            time_per_call(&xs, cfg.repeats, |t| table.linear(t)),
                        ),
                        (
                            "table-nearest-f32",
                            time_per_call(&xs, cfg.repeats, |t| nearest32.eval_f32(t as f32)),
                        ),
                        (
                            "table-linear-f32",
                            time_per_call(&xs, cfg.repeats, |t| linear32.eval_f32(t as f32)),
                        ),
                    ];
                    for (evaluator, timing) in lookups {
                        rows.push(CostRow {
                            evaluator,
                            scheme: None,
                            path: bp.name,
                            n: Some(n),
                            timing,
                        });
                    }
                }
            }
        }
    }
    rows
}
