//! Choosing the table size: the smallest table that meets an error budget, found by a
//! scan and an interpolation search on the bound's scaling law.

use glam::DMat3;

use super::{CameraTable, ErrorBudget, Lookup, TABLE_AUTO_MAX};
use crate::error::PathError;
use crate::path::CameraPath;
use crate::pixel_error::ErrorBound;

/// `auto` with linear lookup tries every N up to this one before searching.
const LINEAR_SCAN: usize = 40;

impl CameraTable {
    /// The smallest table meeting `budget` for `lookup`, and the bound it guarantees
    /// (ray directions, see [`CameraTable::error_bound`]).
    ///
    /// A path static over the shutter (or an empty shutter) gives 1 entry; `Exact`
    /// gives 2 entries (the renderer evaluates the path) with a zero bound; `Linear` on a
    /// path that linear lookup reproduces exactly (every key in the shutter with the same
    /// 3×3 part and fov, the eye linear in t: a pure translation, under any scheme) gives
    /// 2; otherwise N ≥ 2: for `Linear` the first N ≤ 40 that meets the budget (the
    /// bound is not monotone in N there: an entry on a key time removes the kink's
    /// first-order error); beyond that an interpolation search on the scaling law
    /// bound ∝ (N − 1)⁻ᵖ (p = 1 nearest, 2 linear) that ends with N meeting the budget and
    /// the next smaller candidate not, up to [`TABLE_AUTO_MAX`]. For `Linear` with key
    /// times inside the shutter at simple fractions p/q (q ≤ 64) the candidates are first
    /// the N with an entry on every such key. Every returned table's bound is computed,
    /// not predicted. When the eye moves between the keys the shutter touches, the
    /// candidates are first the N with an entry on every inner key time (for `Nearest`
    /// too): the bound counts ray turn, not eye motion, so a table that skipped a key of
    /// a camera that only translates could meet it and never put the eye at that key.
    ///
    /// # Errors
    /// [`PathError::BadShutter`], [`PathError::BadBudget`],
    /// [`PathError::BudgetUnreachable`].
    pub fn auto(
        path: &CameraPath,
        open: f64,
        close: f64,
        lookup: Lookup,
        budget: ErrorBudget,
    ) -> Result<(CameraTable, ErrorBound), PathError> {
        Self::auto_at_depth(path, open, close, lookup, budget, f64::INFINITY)
    }

    /// As [`CameraTable::auto`] with [`CameraTable::error_bound_at_depth`]'s measure.
    ///
    /// # Errors
    /// As [`CameraTable::auto`].
    pub fn auto_at_depth(
        path: &CameraPath,
        open: f64,
        close: f64,
        lookup: Lookup,
        budget: ErrorBudget,
        min_depth: f64,
    ) -> Result<(CameraTable, ErrorBound), PathError> {
        if !(open.is_finite() && close.is_finite() && open <= close) {
            return Err(PathError::BadShutter { open, close });
        }
        if budget.width == 0
            || budget.height == 0
            || !(budget.max_error_px > 0.0 && budget.max_error_px.is_finite())
        {
            return Err(PathError::BadBudget {
                width: budget.width,
                height: budget.height,
                max_error_px: budget.max_error_px,
            });
        }
        if open == close || static_within(path, open, close) {
            return Ok((Self::uniform(path, open, close, 1), ErrorBound::ZERO));
        }
        if lookup == Lookup::Exact {
            return Ok((Self::uniform(path, open, close, 2), ErrorBound::ZERO));
        }
        let bound_of = |n: usize| {
            let t = Self::uniform(path, open, close, n);
            let b = t.error_bound_at_depth(path, lookup, budget.width, budget.height, min_depth);
            (t, b)
        };
        let ok = |b: &ErrorBound| b.max_error_px <= budget.max_error_px;
        if lookup == Lookup::Linear && linear_exact(path, open, close) {
            return Ok(bound_of(2));
        }
        // The bound measures ray directions, not the eye: a table that skips an inner key
        // of a moving eye (eye (0,0,0) → (1,0,0) → (0,0,0), no turn) would pass with 2
        // entries and never put the camera at the middle key. So when the eye moves, the
        // candidates are first the tables with an entry on every key time in the shutter.
        if let Some(step) = key_lattice(path, open, close).filter(|_| eye_moves(path, open, close))
        {
            if let Ok(found) = search_on_keys(lookup, step, &bound_of, budget.max_error_px) {
                return Ok(found);
            }
        }
        // Interpolation search on the scaling law bound ∝ (N − 1)^−p (p = 1 nearest,
        // p = 2 linear), kept inside the bracket (lo fails, hi meets) and falling back to
        // bisection, so it ends with hi − lo = 1: hi is the smallest N meeting the budget
        // (given a bound that falls with N), found in a handful of evaluations.
        if lookup == Lookup::Linear {
            // Across a key time the path has a kink and linear lookup errs to first order
            // unless an entry lands on it, so the bound is far from monotone in N for
            // small N: scan those.
            for n in 2..=LINEAR_SCAN {
                let (t, b) = bound_of(n);
                if ok(&b) {
                    return Ok((t, b));
                }
            }
        }
        let p = if lookup == Lookup::Nearest { 1.0 } else { 2.0 };
        let scanned = if lookup == Lookup::Linear {
            LINEAR_SCAN
        } else {
            1
        }; // 1 entry cannot show motion
        if lookup == Lookup::Linear {
            // Tables with an entry on every key time inside the shutter (N − 1 a multiple
            // of `step`) have no first-order kink error: search those first.
            if let Some(step) = key_lattice(path, open, close) {
                if let Ok(found) = search(scanned, step, p, &bound_of, budget.max_error_px) {
                    return Ok(found);
                }
            }
        }
        search(scanned, 1, p, &bound_of, budget.max_error_px).map_err(|best_px| {
            PathError::BudgetUnreachable {
                cap: TABLE_AUTO_MAX,
                budget_px: budget.max_error_px,
                best_px,
            }
        })
    }
}

/// Interpolation search over N = 1 + step·m for the smallest m whose table meets
/// `budget_px`, given that every N ≤ `scanned` fails: a guess from the scaling law
/// bound ∝ (N − 1)⁻ᵖ, kept inside the bracket (lo fails, hi meets), bisection after 8
/// guesses; it ends with hi − lo = 1 step. `Err(best_px)` when N ≤ TABLE_AUTO_MAX
/// cannot meet it.
fn search(
    scanned: usize,
    step: usize,
    p: f64,
    bound_of: &dyn Fn(usize) -> (CameraTable, ErrorBound),
    budget_px: f64,
) -> Result<(CameraTable, ErrorBound), f64> {
    let m_max = (TABLE_AUTO_MAX - 1) / step;
    let mut lo = (scanned - 1) / step; // largest m known to fail
    if lo >= m_max {
        return Err(f64::INFINITY);
    }
    let mut best: Option<(usize, CameraTable, ErrorBound)> = None;
    let mut lo_px = f64::INFINITY;
    let mut m = lo + 1;
    let mut was_guess = false;
    for guess in 0.. {
        let (t, b) = bound_of(1 + step * m);
        let px = b.max_error_px;
        let met = px <= budget_px;
        if met {
            best = Some((m, t, b));
        } else {
            lo = m;
            lo_px = px;
        }
        let Some((hi, _, hb)) = best.as_ref() else {
            if m == m_max {
                return Err(px);
            }
            // Growth: the scaling law from this failing m, at most ×8.
            let ratio = (px / budget_px).powf(1.0 / p);
            let pred = if ratio.is_finite() {
                (m as f64 * ratio * 1.001).ceil()
            } else {
                f64::INFINITY
            };
            m = (pred.min(m_max as f64) as usize).clamp(m + 1, (8 * m).min(m_max));
            continue;
        };
        let (hi, hi_px) = (*hi, hb.max_error_px);
        if hi - lo <= 1 {
            break;
        }
        // After a secant guess, probe its neighbour on the open side of the bracket.
        let probe = if met { m.checked_sub(1) } else { Some(m + 1) };
        if let Some(n) = probe.filter(|&n| was_guess && n > lo && n < hi) {
            was_guess = false;
            m = n;
            continue;
        }
        // Refinement: secant of log px against log m through the bracket (the scaling
        // law's exponent where lo's bound is not known), then the neighbour of the guess
        // to close the bracket; bisection after 12 guesses.
        let p_est = if lo_px.is_finite() && lo >= 1 && hi_px > 0.0 {
            ((lo_px / hi_px).ln() / (hi as f64 / lo as f64).ln()).max(0.1)
        } else {
            p
        };
        let pred = hi as f64 * (hi_px / budget_px).powf(1.0 / p_est);
        m = if guess < 12 && pred.is_finite() {
            (pred.ceil() as usize).clamp(lo + 1, hi - 1)
        } else {
            lo + (hi - lo) / 2
        };
        was_guess = true;
    }
    let (_, t, b) = best.expect("the search ends with a table that meets the budget");
    Ok((t, b))
}

/// The smallest table on the key lattice N = 1 + step·m meeting `budget_px`: for
/// `Linear` every such N ≤ [`LINEAR_SCAN`] in turn (the bound is not monotone there),
/// then [`search`]; for `Nearest` [`search`] from m = 1.
fn search_on_keys(
    lookup: Lookup,
    step: usize,
    bound_of: &dyn Fn(usize) -> (CameraTable, ErrorBound),
    budget_px: f64,
) -> Result<(CameraTable, ErrorBound), f64> {
    let p = if lookup == Lookup::Nearest { 1.0 } else { 2.0 };
    if lookup != Lookup::Linear {
        return search(1, step, p, bound_of, budget_px);
    }
    for n in (1 + step..=LINEAR_SCAN).step_by(step) {
        let (t, b) = bound_of(n);
        if b.max_error_px <= budget_px {
            return Ok((t, b));
        }
    }
    search(LINEAR_SCAN, step, p, bound_of, budget_px)
}

/// True when the eye is not the same point at every key time that the shutter
/// [open, close] touches (a camera that only turns has one eye).
fn eye_moves(path: &CameraPath, open: f64, close: f64) -> bool {
    let (a, b) = key_range(path, open, close);
    let eye = |i: usize| path.sample(path.keys()[i].time).world_from_camera.w_axis;
    (a..=b).any(|i| eye(i) != eye(a))
}

/// The smallest step such that N − 1 = step·m puts an entry on every key time inside
/// (open, close), when the key fractions are rationals p/q with q ≤ 64 (to 1e-9) and the
/// step stays ≤ 4096; `None` when there are no inner keys or no such step.
fn key_lattice(path: &CameraPath, open: f64, close: f64) -> Option<usize> {
    let mut step = 1usize;
    let mut any = false;
    for t in path.key_times_in(open, close) {
        let x = (t - open) / (close - open);
        let q = (1..=64usize).find(|&q| {
            let v = x * q as f64;
            (v - v.round()).abs() <= 1e-9
        })?;
        any = true;
        step = step / gcd(step, q) * q;
        if step > 4096 {
            return None;
        }
    }
    any.then_some(step)
}

fn gcd(a: usize, b: usize) -> usize {
    if b == 0 {
        a
    } else {
        gcd(b, a % b)
    }
}

/// Range of key indices whose segments the shutter [open, close] touches.
fn key_range(path: &CameraPath, open: f64, close: f64) -> (usize, usize) {
    let n = path.keys().len();
    let (i0, _) = path.segment(open);
    let (i1, _) = path.segment(close);
    (i0, (i1 + 1).min(n - 1))
}

/// True when the path is constant over [open, close].
pub(crate) fn static_within(path: &CameraPath, open: f64, close: f64) -> bool {
    if path.is_static() {
        return true;
    }
    if let Some(is_static) = path.exact_static_within(open, close) {
        // Equal samples at the keys say nothing between them (a cubic's tangents).
        return is_static;
    }
    let (a, b) = key_range(path, open, close);
    let first = path.sample(path.keys()[a].time);
    (a..=b).all(|i| path.sample(path.keys()[i].time) == first)
}

/// True when linear lookup of 2 entries reproduces the path over [open, close]: same 3×3
/// part and fov at every key involved, and the eye linear in t.
fn linear_exact(path: &CameraPath, open: f64, close: f64) -> bool {
    if path.chain().is_some() {
        // The keys do not shape the exact motion between them: no shortcut.
        return false;
    }
    let (a, b) = key_range(path, open, close);
    let first = path.sample(path.keys()[a].time);
    let l0 = DMat3::from_mat4(first.world_from_camera);
    let same = (a..=b).all(|i| {
        let s = path.sample(path.keys()[i].time);
        DMat3::from_mat4(s.world_from_camera) == l0 && s.fov_deg == first.fov_deg
    });
    if !same {
        return false;
    }
    let e0 = path.sample(open).world_from_camera.w_axis.truncate();
    let e1 = path.sample(close).world_from_camera.w_axis.truncate();
    let scale = e0.length().max(e1.length()).max(f64::MIN_POSITIVE);
    path.key_times_in(open, close).all(|t| {
        let x = (t - open) / (close - open);
        let e = path.sample(t).world_from_camera.w_axis.truncate();
        (e - (e0 * (1.0 - x) + e1 * x)).length() <= 1e-12 * scale
    })
}

#[cfg(test)]
mod tests {
    use super::super::test_support::{measured_angle, test_paths};
    use super::*;
    use crate::path::Key;
    use crate::pixel_error::pixel_angle_at_centre;
    use crate::scheme::Scheme;
    use glam::DVec3;

    #[test]
    fn static_path_is_one_entry() {
        let eye = DVec3::new(1.0, 1.0, 8.0);
        let k = |t| Key::look_at(t, eye, DVec3::ZERO, DVec3::Y, 40.0);
        let budget = ErrorBudget {
            width: 640,
            height: 480,
            max_error_px: 0.1,
        };
        for scheme in Scheme::ALL {
            let p = CameraPath::new(scheme, vec![k(0.0), k(1.0)]).unwrap();
            for lookup in [Lookup::Nearest, Lookup::Linear, Lookup::Exact] {
                let (t, b) = CameraTable::auto(&p, 0.0, 1.0, lookup, budget).unwrap();
                assert_eq!(t.len(), 1, "{scheme}");
                assert_eq!(b, ErrorBound::ZERO);
            }
        }
        // Static over the shutter only: moving keys outside it.
        let moving = Key::look_at(2.0, eye + DVec3::X, DVec3::ZERO, DVec3::Y, 40.0);
        let p = CameraPath::new(Scheme::TrsSlerp, vec![k(0.0), k(1.0), moving]).unwrap();
        assert_eq!(
            CameraTable::auto(&p, 0.2, 0.9, Lookup::Nearest, budget)
                .unwrap()
                .0
                .len(),
            1
        );
        assert!(
            CameraTable::auto(&p, 0.2, 1.5, Lookup::Nearest, budget)
                .unwrap()
                .0
                .len()
                > 1
        );
        // An empty shutter.
        let p = CameraPath::new(Scheme::TrsSlerp, vec![k(0.0), moving]).unwrap();
        assert_eq!(
            CameraTable::auto(&p, 0.5, 0.5, Lookup::Linear, budget)
                .unwrap()
                .0
                .len(),
            1
        );
    }

    #[test]
    fn pure_translation_is_two_entries_for_linear() {
        let budget = ErrorBudget {
            width: 640,
            height: 480,
            max_error_px: 0.01,
        };
        let k = |t: f64, x: f64| {
            Key::look_at(
                t,
                DVec3::new(x, 1.0, 8.0),
                DVec3::new(x, 0.0, 0.0),
                DVec3::Y,
                40.0,
            )
        };
        for scheme in [
            Scheme::MatrixLerp,
            Scheme::TrsSlerp,
            Scheme::LookAtLerp,
            Scheme::Screw,
            Scheme::Alexa,
            Scheme::AlexaLocal,
        ] {
            // Three keys on a line at constant speed.
            let p = CameraPath::new(scheme, vec![k(0.0, 0.0), k(0.5, 2.0), k(1.0, 4.0)]).unwrap();
            let (t, b) = CameraTable::auto(&p, 0.0, 1.0, Lookup::Linear, budget).unwrap();
            assert_eq!(t.len(), 2, "{scheme}");
            assert!(b.max_error_px < 1e-9, "{scheme}: {b}");
            for i in 0..=50 {
                let time = i as f64 / 50.0;
                let d = t.linear(time).world_from_camera - p.world_from_camera(time);
                assert!(
                    d.abs().to_cols_array().iter().all(|&e| e < 1e-12),
                    "{scheme} t={time}"
                );
            }
            // Ray directions do not change, so nearest needs only the keys (the eye moves:
            // an entry on the middle key); eye offsets count at a depth.
            let (t, _) = CameraTable::auto(&p, 0.0, 1.0, Lookup::Nearest, budget).unwrap();
            assert_eq!(t.len(), 3);
            let (t, b) =
                CameraTable::auto_at_depth(&p, 0.0, 1.0, Lookup::Nearest, budget, 10.0).unwrap();
            assert!(t.len() > 3 && b.max_error_px <= 0.01);
        }
        // Not at constant speed: linear lookup no longer exact, the budget decides.
        let p = CameraPath::new(
            Scheme::TrsSlerp,
            vec![k(0.0, 0.0), k(0.2, 2.0), k(1.0, 4.0)],
        )
        .unwrap();
        let (t, _) =
            CameraTable::auto_at_depth(&p, 0.0, 1.0, Lookup::Linear, budget, 10.0).unwrap();
        assert!(t.len() > 2);
    }

    /// Issue 10's bug: an eye that goes (0,0,0) → (1,0,0) → (0,0,0) at t = 0, ½, 1
    /// looking down −z never turns, so a 2-entry table met the direction bound and put the
    /// camera at x = 0 all through the shutter. Now the middle key is an entry: a near
    /// point on the axis at t = ½, (1, 0, −1), is where the path puts it, at the centre.
    #[test]
    fn a_moving_eye_keeps_its_middle_key() {
        let k = |t: f64, x: f64| {
            Key::look_at(
                t,
                DVec3::new(x, 0.0, 0.0),
                DVec3::new(x, 0.0, -1.0),
                DVec3::Y,
                40.0,
            )
        };
        let budget = ErrorBudget {
            width: 64,
            height: 48,
            max_error_px: 0.05,
        };
        for scheme in [Scheme::TrsSlerp, Scheme::LookAtLerp, Scheme::MatrixLerp] {
            let p = CameraPath::new(scheme, vec![k(0.0, 0.0), k(0.5, 1.0), k(1.0, 0.0)]).unwrap();
            for lookup in [Lookup::Nearest, Lookup::Linear] {
                let (t, _) = CameraTable::auto(&p, 0.0, 1.0, lookup, budget).unwrap();
                assert_eq!((t.len() - 1) % 2, 0, "{scheme} {lookup}: N = {}", t.len());
                let m = t.lookup(&p, lookup, 0.5).world_from_camera;
                let q = m.inverse().transform_point3(DVec3::new(1.0, 0.0, -1.0));
                assert!(
                    (q - DVec3::new(0.0, 0.0, -1.0)).length() < 1e-12,
                    "{scheme} {lookup}: {q}"
                );
            }
            // Linear lookup between the keys: the eye at t = ¼ is at x = ½ (each scheme
            // lerps a pure translation).
            let (t, _) = CameraTable::auto(&p, 0.0, 1.0, Lookup::Linear, budget).unwrap();
            let eye = t.linear(0.25).world_from_camera.w_axis.truncate();
            assert!(
                (eye - DVec3::new(0.5, 0.0, 0.0)).length() < 1e-12,
                "{scheme}: {eye}"
            );
        }
    }

    #[test]
    fn auto_meets_the_budget_with_the_smallest_table() {
        for path in test_paths() {
            for lookup in [Lookup::Nearest, Lookup::Linear] {
                for px in [2.0, 0.25] {
                    let budget = ErrorBudget {
                        width: 640,
                        height: 480,
                        max_error_px: px,
                    };
                    let start = std::time::Instant::now();
                    let (t, b) = CameraTable::auto(&path, 0.0, 1.0, lookup, budget).unwrap();
                    let took = start.elapsed();
                    let n = t.len();
                    assert!(b.max_error_px <= px);
                    assert_eq!(b, t.error_bound(&path, lookup, 640, 480));
                    // The candidates: every N, or with a moving eye those with an entry
                    // on each key (the orbit's key at 0.4: N − 1 a multiple of 5).
                    let step = if eye_moves(&path, 0.0, 1.0) {
                        key_lattice(&path, 0.0, 1.0).unwrap_or(1)
                    } else {
                        1
                    };
                    if n > 1 + step {
                        let smaller = CameraTable::uniform(&path, 0.0, 1.0, n - step)
                            .error_bound(&path, lookup, 640, 480);
                        assert!(
                            smaller.max_error_px > px,
                            "{} {lookup}: {n} not minimal",
                            path.scheme()
                        );
                    }
                    // The measured error is within the bound, in pixels too.
                    let m = measured_angle(&t, &path, lookup, 640, 480, 400);
                    assert!(
                        m / pixel_angle_at_centre(
                            path.keys().iter().map(|k| k.fov_deg).fold(180.0, f64::min),
                            480
                        ) <= px
                    );
                    eprintln!(
                        "{:>11} {lookup:>7} {px:>4} px: N = {n:>5}, bound {b}, {took:?}",
                        path.scheme().name()
                    );
                }
            }
        }
    }

    #[test]
    fn auto_errors() {
        let p = &test_paths()[0];
        let ok = ErrorBudget {
            width: 640,
            height: 480,
            max_error_px: 0.5,
        };
        for bad in [
            ErrorBudget { width: 0, ..ok },
            ErrorBudget { height: 0, ..ok },
            ErrorBudget {
                max_error_px: 0.0,
                ..ok
            },
            ErrorBudget {
                max_error_px: f64::NAN,
                ..ok
            },
        ] {
            assert!(matches!(
                CameraTable::auto(p, 0.0, 1.0, Lookup::Linear, bad),
                Err(PathError::BadBudget { .. })
            ));
        }
        assert!(matches!(
            CameraTable::auto(p, 1.0, 0.0, Lookup::Linear, ok),
            Err(PathError::BadShutter { .. })
        ));
        assert!(matches!(
            CameraTable::auto(p, 0.0, f64::NAN, Lookup::Linear, ok),
            Err(PathError::BadShutter { .. })
        ));
        // matrix-lerp through a 180° roll collapses the camera mid-shutter: no table helps.
        let eye = DVec3::new(0.0, 0.0, 5.0);
        let keys = vec![
            Key::look_at(0.0, eye, DVec3::ZERO, DVec3::Y, 40.0),
            Key::look_at(1.0, eye, DVec3::ZERO, -DVec3::Y, 40.0),
        ];
        let p = CameraPath::new(Scheme::MatrixLerp, keys).unwrap();
        assert!(p.world_from_camera(0.5).is_finite());
        let e = CameraTable::auto(&p, 0.0, 1.0, Lookup::Linear, ok).unwrap_err();
        assert!(matches!(e, PathError::BudgetUnreachable { .. }), "{e}");
        assert!(!e.to_string().contains("NaN"));
    }

    #[test]
    fn exact_lookup_has_no_error() {
        let p = &test_paths()[3];
        let (t, b) = CameraTable::auto(
            p,
            0.0,
            1.0,
            Lookup::Exact,
            ErrorBudget {
                width: 8,
                height: 8,
                max_error_px: 1.0,
            },
        )
        .unwrap();
        assert_eq!(b, ErrorBound::ZERO);
        assert_eq!(t.lookup(p, Lookup::Exact, 0.3), p.sample(0.3));
        // The bound's `Display` and the lookup names are tested beside them
        // (`pixel_error`, `table::lookup`).
    }

    /// A CUBICSPLINE camera (a rotation Hermite track about a tilted axis through keys at
    /// 0, 0.4 and 1 with tangents that bend it off the slerp, the eye moving LINEAR):
    /// `auto` sizes its table through the exact chain, and the table meets its stated
    /// bound under dense sampling of the chain (the angle between corresponding rays,
    /// as the bound tests measure), with the bound within the budget.
    #[test]
    fn a_cubicspline_camera_table_meets_its_bound() {
        use crate::animated::{AnimatedTransform, Channel, Level, Track, TrsChannels};
        use crate::path::{CameraChain, Pose};
        use crate::scheme::cubic::{HermiteKey, HermiteTrack};
        use glam::DQuat;
        let axis = DVec3::new(0.3, 1.0, 0.2).normalize();
        let key = |time: f64, deg: f64, tangent: f64| HermiteKey {
            time,
            in_tangent: DQuat::from_xyzw(0.0, tangent, 0.0, 0.0),
            value: DQuat::from_axis_angle(axis, deg.to_radians()),
            out_tangent: DQuat::from_xyzw(tangent, -tangent, 0.0, 0.0),
        };
        let rotation = HermiteTrack::new(vec![
            key(0.0, 0.0, 0.0),
            key(0.4, 25.0, 0.9),
            key(1.0, 40.0, -0.5),
        ])
        .unwrap();
        let eye = Track::new(
            vec![0.0, 1.0],
            vec![DVec3::new(0.0, 1.0, 5.0), DVec3::new(1.0, 1.0, 4.0)],
        )
        .unwrap();
        let chain = CameraChain {
            transform: AnimatedTransform::new(vec![Level::Animated(TrsChannels {
                translation: Channel::Linear(eye),
                rotation: Channel::Cubic(rotation),
                scale: Channel::Constant(DVec3::ONE),
            })]),
            name: "cameras[0]".into(),
            jumps: Vec::new(),
        };
        let keys = chain
            .transform
            .key_times()
            .into_iter()
            .map(|t| Key {
                time: t,
                pose: Pose::Matrix(chain.world_from_camera(t)),
                fov_deg: 40.0,
            })
            .collect();
        let path = CameraPath::from_animated(keys, chain).unwrap();
        let (w, h) = (640, 480);
        for lookup in [Lookup::Nearest, Lookup::Linear] {
            let budget = ErrorBudget {
                width: w,
                height: h,
                max_error_px: 0.25,
            };
            let (table, bound) = CameraTable::auto(&path, 0.1, 0.9, lookup, budget).unwrap();
            assert!(bound.max_error_px <= 0.25, "{lookup}: {bound}");
            let measured = measured_angle(&table, &path, lookup, w, h, 3000).to_degrees() * 3600.0;
            assert!(measured > 0.0, "{lookup}");
            assert!(
                measured <= bound.max_angle_arcsec * (1.0 + 1e-9) + 1e-9,
                "{lookup} n={}: measured {measured}″ > bound {}″",
                table.len(),
                bound.max_angle_arcsec
            );
        }
    }
}
