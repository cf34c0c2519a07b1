//! The error sweep: for every scheme × path, the shader's f32 `exact` and the tables
//! (`nearest`, `linear`, N = 2 … 4096, and the N that `CameraTable::auto` picks),
//! measured against the f64 reference of the same scheme, densely over the shutter.

use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::Mutex;
use std::time::Instant;

use glam::DMat4;
use shutter_core::{CameraPath, ErrorBudget, Lookup, Scheme};

use super::metric::{ImageGrid, ARCSEC_PER_RAD};
use super::paths::BenchPath;
use super::twin::ShaderCamera;

/// What the sweep measures.
#[derive(Clone, Debug)]
pub struct SweepConfig {
    /// Table sizes N.
    pub table_sizes: Vec<usize>,
    /// Budgets (pixels) handed to `CameraTable::auto`.
    pub budgets_px: Vec<f64>,
    /// Images at which errors are stated (pixels depend on the size).
    pub grids: Vec<ImageGrid>,
    /// Times per table interval (equally spaced, from the interval's start).
    pub per_interval: usize,
    /// Most intervals measured for one table; larger tables are measured on every
    /// k-th interval (k = ⌈(N − 1) / this⌉) and the last.
    pub max_intervals: usize,
    /// Times at which `exact-f32` is measured (uniform over the shutter).
    pub exact_times: usize,
}

/// One evaluator's measured error on one scheme × path.
#[derive(Clone, Debug)]
pub struct ErrorRow {
    /// Scheme.
    pub scheme: Scheme,
    /// Path name.
    pub path: &'static str,
    /// `exact-f32`, `nearest`, `linear`, `auto-nearest`, `auto-linear`.
    pub evaluator: &'static str,
    /// Table entries (None for exact).
    pub n: Option<usize>,
    /// For auto: the budget in pixels and the image it was stated for.
    pub budget: Option<(f64, String)>,
    /// For auto: the bound `auto` states, pixels.
    pub bound_px: Option<f64>,
    /// Largest ray angle over the image and the shutter, arcseconds, per grid.
    pub arcsec: Vec<f64>,
    /// The same in pixels (of the reference's fov at each time), per grid.
    pub px: Vec<f64>,
    /// Largest eye-position error, scene units.
    pub eye: f64,
    /// Number of shutter times measured.
    pub times: usize,
}

/// A combination that was not measured, and why.
#[derive(Clone, Debug)]
pub struct Skip {
    /// Scheme.
    pub scheme: Scheme,
    /// Path name.
    pub path: &'static str,
    /// What was skipped.
    pub what: String,
    /// For an auto table: its budget (pixels) and image.
    pub budget: Option<(f64, String)>,
    /// Why.
    pub reason: String,
}

/// The sweep's output.
#[derive(Default)]
pub struct Sweep {
    /// Measured rows.
    pub rows: Vec<ErrorRow>,
    /// Skipped combinations.
    pub skips: Vec<Skip>,
}

/// Shutter times (fractions of [0, 1]) at which a table of `n` entries is measured:
/// `per` equally spaced times in each interval (from its node), then x = 1.
pub fn table_times(n: usize, per: usize, max_intervals: usize) -> Vec<f64> {
    let intervals = n.saturating_sub(1).max(1);
    let stride = intervals.div_ceil(max_intervals.max(1));
    let mut xs = Vec::new();
    let mut push_interval = |i: usize| {
        for j in 0..per {
            xs.push((i as f64 + j as f64 / per as f64) / intervals as f64);
        }
    };
    let mut i = 0;
    while i < intervals {
        push_interval(i);
        i += stride;
    }
    if !(intervals - 1).is_multiple_of(stride) {
        push_interval(intervals - 1);
    }
    xs.push(1.0);
    xs
}

/// Max errors of several evaluators against the reference path at the times `xs`
/// (shutter fractions; the shutter is [0, 1] in key time).
struct Measured {
    angle: Vec<f64>,
    px: Vec<f64>,
    eye: f64,
}

type Eval<'a> = Box<dyn Fn(f64) -> (DMat4, f64) + 'a>;

fn measure(
    reference: &CameraPath,
    xs: &[f64],
    evals: &[Eval<'_>],
    grids: &[ImageGrid],
) -> Vec<Measured> {
    let mut out: Vec<Measured> = evals
        .iter()
        .map(|_| Measured {
            angle: vec![0.0; grids.len()],
            px: vec![0.0; grids.len()],
            eye: 0.0,
        })
        .collect();
    let mut results: Vec<(DMat4, f64)> = Vec::with_capacity(evals.len());
    for &x in xs {
        let r = reference.sample(x);
        let r_eye = r.world_from_camera.w_axis.truncate();
        results.clear();
        results.extend(evals.iter().map(|e| e(x)));
        for (m, (em, _)) in out.iter_mut().zip(&results) {
            let d = (em.w_axis.truncate() - r_eye).length();
            m.eye = m.eye.max(d);
        }
        for (g, grid) in grids.iter().enumerate() {
            let pixel = grid.pixel_angle(r.fov_deg);
            for (m, (em, efov)) in out.iter_mut().zip(&results) {
                let a = grid.max_angle((&r.world_from_camera, r.fov_deg), (em, *efov));
                m.angle[g] = m.angle[g].max(a);
                m.px[g] = m.px[g].max(a / pixel);
            }
        }
    }
    out
}

fn row(
    scheme: Scheme,
    path: &'static str,
    evaluator: &'static str,
    n: Option<usize>,
    m: &Measured,
    times: usize,
) -> ErrorRow {
    ErrorRow {
        scheme,
        path,
        evaluator,
        n,
        budget: None,
        bound_px: None,
        arcsec: m.angle.iter().map(|a| a * ARCSEC_PER_RAD).collect(),
        px: m.px.clone(),
        eye: m.eye,
        times,
    }
}

/// Measure one scheme on one path.
fn one(cfg: &SweepConfig, scheme: Scheme, bp: &BenchPath, sweep: &Mutex<Sweep>) {
    let path = match CameraPath::new(scheme, bp.keys.clone()) {
        Ok(p) => p,
        Err(e) => {
            sweep.lock().unwrap().skips.push(Skip {
                scheme,
                path: bp.name,
                what: "every evaluator".into(),
                budget: None,
                reason: format!("CameraPath::new refused the keys: {e}"),
            });
            return;
        }
    };
    let mut rows = Vec::new();
    let mut skips = Vec::new();

    // exact-f32: the shader's own evaluation.
    match ShaderCamera::exact(&path) {
        Some(ex) => {
            let xs: Vec<f64> = (0..cfg.exact_times)
                .map(|i| i as f64 / (cfg.exact_times - 1) as f64)
                .collect();
            let evals: Vec<Eval<'_>> = vec![Box::new(|x: f64| ex.eval(x))];
            let m = measure(&path, &xs, &evals, &cfg.grids);
            rows.push(row(scheme, bp.name, "exact-f32", None, &m[0], xs.len()));
        }
        None => skips.push(Skip {
            scheme,
            path: bp.name,
            what: "exact-f32".into(),
            budget: None,
            reason: "the shader evaluates only matrix-lerp, lookat-lerp and trs-slerp per ray"
                .into(),
        }),
    }

    // Tables of fixed size.
    for &n in &cfg.table_sizes {
        let nearest = ShaderCamera::table(&path, n, Lookup::Nearest);
        let linear = ShaderCamera::table(&path, n, Lookup::Linear);
        let xs = table_times(n, cfg.per_interval, cfg.max_intervals);
        let evals: Vec<Eval<'_>> = vec![
            Box::new(|x: f64| nearest.eval(x)),
            Box::new(|x: f64| linear.eval(x)),
        ];
        let m = measure(&path, &xs, &evals, &cfg.grids);
        rows.push(row(scheme, bp.name, "nearest", Some(n), &m[0], xs.len()));
        rows.push(row(scheme, bp.name, "linear", Some(n), &m[1], xs.len()));
    }

    // The N that auto picks, per budget and image.
    for (lookup, name) in [
        (Lookup::Nearest, "auto-nearest"),
        (Lookup::Linear, "auto-linear"),
    ] {
        for &budget_px in &cfg.budgets_px {
            for grid in &cfg.grids {
                let budget = ErrorBudget {
                    width: grid.width,
                    height: grid.height,
                    max_error_px: budget_px,
                };
                match ShaderCamera::auto(&path, lookup, budget) {
                    Ok(camera) => {
                        let (n, bound) = (camera.entries(), camera.bound_px());
                        let xs = table_times(n, cfg.per_interval, cfg.max_intervals);
                        let evals: Vec<Eval<'_>> = vec![Box::new(|x: f64| camera.eval(x))];
                        let m = measure(&path, &xs, &evals, &cfg.grids);
                        let mut r = row(scheme, bp.name, name, Some(n), &m[0], xs.len());
                        r.budget = Some((budget_px, grid.label()));
                        r.bound_px = bound;
                        rows.push(r);
                    }
                    Err(e) => skips.push(Skip {
                        scheme,
                        path: bp.name,
                        what: format!("{name} for {budget_px} px at {}", grid.label()),
                        budget: Some((budget_px, grid.label())),
                        reason: e,
                    }),
                }
            }
        }
    }
    let mut s = sweep.lock().unwrap();
    s.rows.extend(rows);
    s.skips.extend(skips);
}

/// Run the sweep over every scheme × path on `threads` threads.
pub fn run(cfg: &SweepConfig, paths: &[BenchPath], threads: usize) -> Sweep {
    let jobs: Vec<(Scheme, &BenchPath)> = paths
        .iter()
        .flat_map(|p| Scheme::ALL.into_iter().map(move |s| (s, p)))
        .collect();
    let next = AtomicUsize::new(0);
    let sweep = Mutex::new(Sweep::default());
    let start = Instant::now();
    std::thread::scope(|scope| {
        for _ in 0..threads.max(1) {
            scope.spawn(|| loop {
                let i = next.fetch_add(1, Ordering::Relaxed);
                let Some(&(scheme, p)) = jobs.get(i) else {
                    break;
                };
                let t = Instant::now();
                one(cfg, scheme, p, &sweep);
                eprintln!(
                    "  accuracy {:>2}/{}: {scheme} on {} in {:.1} s ({:.0} s in all)",
                    i + 1,
                    jobs.len(),
                    p.name,
                    t.elapsed().as_secs_f64(),
                    start.elapsed().as_secs_f64()
                );
            });
        }
    });
    let mut s = sweep.into_inner().unwrap();
    let order = |r: &ErrorRow| {
        (
            paths.iter().position(|p| p.name == r.path),
            Scheme::ALL.iter().position(|s| *s == r.scheme),
        )
    };
    s.rows.sort_by_key(|r| order(r));
    s
}

#[cfg(test)]
mod tests {
    use super::table_times;

    #[test]
    fn table_times_cover_every_interval_and_both_ends() {
        let xs = table_times(5, 4, 100);
        assert_eq!(xs.len(), 4 * 4 + 1);
        assert_eq!(xs[0], 0.0);
        assert_eq!(*xs.last().unwrap(), 1.0);
        assert!(xs.windows(2).all(|w| w[0] < w[1]));
        // Capped: every k-th interval, and the last one.
        let xs = table_times(1001, 2, 100);
        assert_eq!(
            xs.len(),
            2 * (100 + 1) + 1,
            "100 strided intervals and the last"
        );
        assert!(
            xs.iter().any(|&x| (x - 999.0 / 1000.0).abs() < 1e-12),
            "the last interval is measured"
        );
    }
}
