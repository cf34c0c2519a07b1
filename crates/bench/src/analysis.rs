//! What the report concludes from the measurements, apart from how it writes them:
//! which paths a scheme accepted, the worst error of a table size, the smallest N that
//! reaches a target, the cheapest evaluator on the Pareto front, and growth rates.
//!
//! Pure functions over [`Results`]; the report's sections format what they return.

use shutter_core::Scheme;

use crate::accuracy::ErrorRow;
use crate::fit::{local_slopes, log_log_slope};
use crate::gpu::lookup_ratio;
use crate::stats::{median, Stat};
use crate::Results;

/// The setup whose GPU costs the Pareto front ranks by.
pub const PRIMARY: &str = "subject, primary rays";

/// Index of the largest image (the one the front is stated for first).
pub fn big(r: &Results) -> usize {
    r.config.sweep.grids.len().saturating_sub(1)
}

/// The accuracy rows of one scheme and evaluator.
pub fn rows_of<'a>(
    r: &'a Results,
    scheme: Scheme,
    evaluator: &'a str,
) -> impl Iterator<Item = &'a ErrorRow> + 'a {
    r.sweep
        .rows
        .iter()
        .filter(move |x| x.scheme == scheme && x.evaluator == evaluator)
}

/// Paths a scheme accepted (those with any measured row), in the configuration's order.
pub fn accepted(r: &Results, scheme: Scheme) -> Vec<&'static str> {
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

/// Worst error at image `g` over the accepted paths of a fixed-size table, and the path
/// that sets it; `None` unless every accepted path has a row at that size.
pub fn worst_at(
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

/// Smallest N of the sweep whose error at image `g` is ≤ `target`: on `path`, or worst
/// over the accepted paths.
pub fn min_n(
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

/// Worst error at image `g` of the shader's f32 `exact` over the paths; `None` where the
/// shader does not evaluate the scheme.
pub fn exact_worst(r: &Results, scheme: Scheme, g: usize) -> Option<f64> {
    let v: Vec<f64> = rows_of(r, scheme, "exact-f32").map(|x| x.px[g]).collect();
    (!v.is_empty()).then(|| v.iter().copied().fold(0.0, f64::max))
}

/// Median over the paths of the fastest CPU ns of an evaluator (at table size `n`
/// where given; `trs-slerp` or scheme-free rows only).
pub fn cpu_ns(r: &Results, evaluator: &str, n: Option<usize>) -> Option<f64> {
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
    (!v.is_empty()).then(|| median(&v))
}

/// A lookup mode's GPU frame time over the static camera's on the [`PRIMARY`] setup,
/// and the noise of that ratio; `None` where the GPU was not measured.
pub fn gpu_lookup(r: &Results, mode_prefix: &str) -> Option<(f64, f64)> {
    let v = r.gpu.lookup.as_ref()?.as_ref().ok()?;
    v.iter()
        .find(|c| c.setup == PRIMARY && c.mode.starts_with(mode_prefix))
        .map(|c| lookup_ratio(v, c, r.gpu.lookup_paired))
}

/// One evaluator that reaches a target on the Pareto front.
#[derive(Clone, Debug, PartialEq)]
pub struct Candidate {
    /// `nearest, N = 64`, `linear, N = 16`, `exact`.
    pub name: String,
    /// GPU frame time × static where measured, else CPU ns (∞ where neither is).
    pub cost: f64,
    /// Relative spread of the GPU cost's repeats (0 without the GPU).
    pub spread: f64,
}

/// One row of the Pareto front: the smallest N of each lookup that reaches `target` at
/// image `g`, the shader's `exact` worst error, and the evaluators that reach it, the
/// cheapest first.
#[derive(Clone, Debug, PartialEq)]
pub struct FrontRow {
    /// Smallest `nearest` N.
    pub nearest: Option<usize>,
    /// Smallest `linear` N.
    pub linear: Option<usize>,
    /// Worst error of `exact-f32`.
    pub exact: Option<f64>,
    /// The evaluators that reach the target, cheapest first.
    pub candidates: Vec<Candidate>,
}

/// The Pareto front at one target and image (`trs-slerp`).
pub fn front_row(r: &Results, g: usize, target: f64) -> FrontRow {
    let nearest = min_n(r, Scheme::TrsSlerp, "nearest", g, target, None);
    let linear = min_n(r, Scheme::TrsSlerp, "linear", g, target, None);
    let exact = exact_worst(r, Scheme::TrsSlerp, g);
    let spread = |prefix: &str| gpu_lookup(r, prefix).map_or(0.0, |x| x.1);
    let cost = |prefix: &str, cpu: Option<f64>| {
        gpu_lookup(r, prefix)
            .map(|x| x.0)
            .or(cpu)
            .unwrap_or(f64::INFINITY)
    };
    let mut candidates = Vec::new();
    if let Some(n) = nearest {
        candidates.push(Candidate {
            name: format!("nearest, N = {n}"),
            cost: cost("nearest", cpu_ns(r, "table-nearest-f32", Some(n))),
            spread: spread("nearest"),
        });
    }
    if let Some(n) = linear {
        candidates.push(Candidate {
            name: format!("linear, N = {n}"),
            cost: cost("linear", cpu_ns(r, "table-linear-f32", Some(n))),
            spread: spread("linear"),
        });
    }
    if exact.is_some_and(|e| e <= target) {
        candidates.push(Candidate {
            name: "exact".into(),
            cost: cost("exact trs-slerp", cpu_ns(r, "exact-f32", None)),
            spread: spread("exact trs-slerp"),
        });
    }
    candidates.sort_by(|a, b| a.cost.total_cmp(&b.cost));
    FrontRow {
        nearest,
        linear,
        exact,
        candidates,
    }
}

/// Whether the two cheapest candidates tie: the second costs no more than the first by
/// more than the larger spread of their repeats (only GPU costs have a spread).
pub fn ties(first: &Candidate, second: &Candidate, gpu_measured: bool) -> bool {
    gpu_measured && second.cost / first.cost - 1.0 <= first.spread.max(second.spread)
}

/// For each target, the path that sets the linear table's N at the largest image: the
/// worst path at the next smaller N of the sweep.
pub fn hardest_paths(r: &Results) -> Vec<(f64, &'static str)> {
    let g = big(r);
    r.config
        .sweep
        .budgets_px
        .iter()
        .filter_map(|&t| {
            let n = min_n(r, Scheme::TrsSlerp, "linear", g, t, None)?;
            let prev = r
                .config
                .sweep
                .table_sizes
                .iter()
                .copied()
                .take_while(|&m| m < n)
                .last()?;
            worst_at(r, Scheme::TrsSlerp, "linear", prev, g).map(|(_, p)| (t, p))
        })
        .collect()
}

/// A growth rate fitted to repeated timings.
#[derive(Clone, Debug, PartialEq)]
pub struct Growth {
    /// The log–log slope fitted to the fastest timings.
    pub exponent: f64,
    /// The slope of each step between consecutive points.
    pub steps: Vec<f64>,
    /// Steps (x from, x to, slope) outside the expected range even at the most
    /// favourable pairing of fastest and slowest repeats.
    pub outside: Vec<(f64, f64, f64)>,
}

impl Growth {
    /// Whether the fitted exponent is inside `expected` (inclusive).
    pub fn as_expected(&self, expected: (f64, f64)) -> bool {
        (expected.0..=expected.1).contains(&self.exponent)
    }
}

/// The growth of `points` (x, timings): the exponent fitted to the fastest timings, the
/// slope of each step, and the steps whose slope is outside `expected` even at the most
/// favourable pairing of fastest and slowest repeats (so a step is named only where the
/// timing noise cannot explain it). `None` with fewer than two positive points.
pub fn growth(points: &[(f64, Stat)], expected: (f64, f64)) -> Option<Growth> {
    let best: Vec<(f64, f64)> = points.iter().map(|(x, t)| (*x, t.min)).collect();
    let exponent = log_log_slope(&best)?;
    let steps = local_slopes(&best);
    let slope = |x0: f64, y0: f64, x1: f64, y1: f64| (y1 / y0).ln() / (x1 / x0).ln();
    let outside = points
        .windows(2)
        .zip(&steps)
        .filter(|(w, _)| {
            let (a, b) = (&w[0], &w[1]);
            let lo = slope(a.0, a.1.max, b.0, b.1.min);
            let hi = slope(a.0, a.1.min, b.0, b.1.max);
            hi < expected.0 || lo > expected.1
        })
        .map(|(w, l)| (w[0].0, w[1].0, *l))
        .collect();
    Some(Growth {
        exponent,
        steps,
        outside,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::accuracy::Sweep;
    use crate::timing::{CostRow, Timing};
    use crate::{Config, GpuResults};

    /// A row of `scheme` on `path` by `evaluator` at N = `n`, with `px` at both images.
    fn row(
        scheme: Scheme,
        path: &'static str,
        evaluator: &'static str,
        n: Option<usize>,
        px: f64,
    ) -> ErrorRow {
        ErrorRow {
            scheme,
            path,
            evaluator,
            n,
            budget: None,
            bound_px: None,
            arcsec: vec![0.0, 0.0],
            px: vec![px, px],
            eye: 0.0,
            times: 1,
        }
    }

    fn cost(evaluator: &'static str, n: Option<usize>, ns: f64) -> CostRow {
        CostRow {
            evaluator,
            scheme: n.is_none().then_some(Scheme::TrsSlerp),
            path: "orbit-90",
            n,
            timing: Timing {
                median_ns: ns,
                min_ns: ns,
                max_ns: ns,
            },
        }
    }

    /// The quick configuration (paths shift, roll, orbit-90; N = 2, 4, 8, 16) with
    /// trs-slerp tables whose error halves (nearest) or quarters (linear) with each
    /// doubling of N, `orbit-90` the hardest; `matrix-lerp` accepts `shift` only.
    fn results() -> Results {
        let mut rows = Vec::new();
        for (path, k) in [("shift", 1.0), ("roll", 2.0), ("orbit-90", 4.0)] {
            for n in [2usize, 4, 8, 16] {
                let nf = n as f64;
                rows.push(row(Scheme::TrsSlerp, path, "nearest", Some(n), k / nf));
                rows.push(row(
                    Scheme::TrsSlerp,
                    path,
                    "linear",
                    Some(n),
                    k / (nf * nf),
                ));
            }
            rows.push(row(Scheme::TrsSlerp, path, "exact-f32", None, 1e-4 * k));
        }
        rows.push(row(Scheme::MatrixLerp, "shift", "linear", Some(2), 0.5));
        Results {
            config: Config::quick(),
            sweep: Sweep {
                rows,
                skips: Vec::new(),
            },
            schemes: (Vec::new(), Vec::new()),
            cost: vec![
                cost("table-nearest-f32", Some(16), 3.0),
                cost("table-linear-f32", Some(16), 5.0),
                cost("exact-f32", None, 80.0),
            ],
            gpu: GpuResults::default(),
            objects: crate::objects::ObjectResults {
                errors: Ok(Vec::new()),
                cost: None,
                frame: Config::quick().objects.frame,
                times: 0,
                shown: Vec::new(),
            },
            sections: Vec::new(),
            started: String::new(),
            command: String::new(),
        }
    }

    #[test]
    fn accepted_worst_and_min_n() {
        let r = results();
        assert_eq!(
            accepted(&r, Scheme::TrsSlerp),
            ["shift", "roll", "orbit-90"]
        );
        assert_eq!(accepted(&r, Scheme::MatrixLerp), ["shift"]);
        assert!(accepted(&r, Scheme::Screw).is_empty());
        assert_eq!(
            worst_at(&r, Scheme::TrsSlerp, "nearest", 4, 1),
            Some((1.0, "orbit-90"))
        );
        // No row at N = 32, and matrix-lerp's only path has a row at 2.
        assert_eq!(worst_at(&r, Scheme::TrsSlerp, "nearest", 32, 1), None);
        assert_eq!(
            worst_at(&r, Scheme::MatrixLerp, "linear", 2, 0),
            Some((0.5, "shift"))
        );
        // Worst nearest: 4/N ≤ 0.3 first at N = 16; linear: 4/N² ≤ 0.1 at N = 8.
        assert_eq!(
            min_n(&r, Scheme::TrsSlerp, "nearest", 1, 0.3, None),
            Some(16)
        );
        assert_eq!(min_n(&r, Scheme::TrsSlerp, "linear", 1, 0.1, None), Some(8));
        assert_eq!(min_n(&r, Scheme::TrsSlerp, "nearest", 1, 0.1, None), None);
        // On `shift` alone: 1/N ≤ 0.3 at N = 4.
        assert_eq!(
            min_n(&r, Scheme::TrsSlerp, "nearest", 1, 0.3, Some("shift")),
            Some(4)
        );
        assert_eq!(exact_worst(&r, Scheme::TrsSlerp, 1), Some(4e-4));
        assert_eq!(exact_worst(&r, Scheme::Alexa, 1), None);
    }

    #[test]
    fn the_front_ranks_by_cpu_cost_without_the_gpu() {
        let r = results();
        let row = front_row(&r, 1, 0.3);
        assert_eq!((row.nearest, row.linear), (Some(16), Some(4)));
        assert_eq!(row.exact, Some(4e-4));
        // linear N = 4 has no CPU timing here (∞), so nearest N = 16 (3 ns) and exact
        // (80 ns) come first.
        let names: Vec<&str> = row.candidates.iter().map(|c| c.name.as_str()).collect();
        assert_eq!(names, ["nearest, N = 16", "exact", "linear, N = 4"]);
        assert_eq!(row.candidates[0].cost, 3.0);
        assert!(!ties(&row.candidates[0], &row.candidates[1], false));
        // The linear table's N = 8 at 0.1 px is set by the worst path at N = 4.
        assert_eq!(hardest_paths(&r), [(0.1, "orbit-90")]);
    }

    #[test]
    fn ties_within_the_spread() {
        let a = Candidate {
            name: "a".into(),
            cost: 1.0,
            spread: 0.05,
        };
        let b = Candidate {
            name: "b".into(),
            cost: 1.04,
            spread: 0.01,
        };
        assert!(ties(&a, &b, true));
        assert!(!ties(&a, &b, false));
        let c = Candidate { cost: 1.2, ..b };
        assert!(!ties(&a, &c, true));
    }

    #[test]
    fn growth_of_a_linear_law() {
        let s = |t: f64| Stat {
            min: t,
            median: t,
            max: t,
        };
        let points = [(1.0, s(2.0)), (2.0, s(4.0)), (4.0, s(8.0)), (8.0, s(32.0))];
        let g = growth(&points, (0.85, 1.15)).unwrap();
        assert_eq!(g.steps.len(), 3);
        assert!((g.steps[0] - 1.0).abs() < 1e-12 && (g.steps[2] - 2.0).abs() < 1e-12);
        // Only the last step (slope 2) is outside 0.85–1.15.
        assert_eq!(g.outside.len(), 1);
        assert_eq!((g.outside[0].0, g.outside[0].1), (4.0, 8.0));
        assert!(!g.as_expected((0.85, 1.15)));
        // Noisy repeats that could explain the step keep it in.
        let noisy = [
            (
                4.0,
                Stat {
                    max: 16.0,
                    ..s(8.0)
                },
            ),
            (8.0, s(32.0)),
        ];
        assert!(growth(&noisy, (0.85, 1.15)).unwrap().outside.is_empty());
        assert!(growth(&points[..1], (0.85, 1.15)).is_none());
    }
}
