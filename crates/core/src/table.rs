//! Precomputed matrix tables looked up by ray time, and the error bound they guarantee.
//!
//! ## The bound
//! For a ray through image point c = (x, y, −1) (x ∈ [−aspect, aspect], y ∈ [−1, 1]),
//! the exact path gives the world direction M_p·D_p·c and the table M_q·D_q·c, where M
//! is the 3×3 part and D = diag(tan(fov/2), tan(fov/2), 1). By the triangle inequality
//! for angles, ∠ ≤ ∠(M_q·D_q·c, M_q·D_p·c) + ∠(M_q·w, M_p·w), w = D_p·c:
//!
//! * orientation: M_q·w = (I + E)·M_p·w with E = M_q·M_p⁻¹ − I, so for the exact ray
//!   direction ŵ, sin∠ ≤ |E·ŵ| ≤ ‖E‖₂ (all directions), with ∠ < 90° when ‖E‖₂ < 1;
//!   and sin∠ = |ŵ × E·ŵ| / |(I + E)·ŵ| ≤ |P⊥E·ŵ| / (1 − ‖E‖₂). Over the image's
//!   cone (ŵ between the four corner rays), with E = \[ω\]× + Sym and P⊥ blind to
//!   multiples of I: |P⊥E·ŵ| ≤ |ω|·max sin∠(ŵ, ω) + (λmax − λmin)(Sym)/2, the max taken
//!   at a corner unless the cone crosses the great circle ⊥ ω (then 1). Between samples
//!   the cone moves; P⊥E·ŵ is 3‖E‖₂-Lipschitz in ŵ, so the cone bound is widened by
//!   3‖E‖₂ times the chord of the cone's largest sample-to-sample turn. The smaller of
//!   the two angles is used;
//! * field of view: sin∠(M a, M b) ≤ κ(M)·|a − b|/|a| (κ = ‖M‖₂‖M⁻¹‖₂, 1 for a
//!   rotation), and |D_q c − D_p c|/|D_q c| = |t_q − t_p|·ρ/√(ρ²t_q² + 1) grows with
//!   ρ = |(x, y)|, so the image corner ρ = √(aspect² + 1) is the worst:
//!   F = κ(M_q)·|t_q − t_p|·ρ/√(ρ²t_q² + 1), ∠ ≤ asin F.
//!
//! Both are bounded over t per smooth piece (pieces split at the table's cells and the
//! path's key times, where the path is smooth): with samples tⱼ at spacing h,
//! ‖E(t)‖ ≤ maxⱼ‖E(tⱼ)‖ + h²/8·sup‖E''‖ (the piecewise-linear interpolant of E has a
//! norm below its largest sample, by convexity, and differs from E by at most
//! h²/8·sup‖E''‖); sup‖E''‖ is estimated from the sampled second differences,
//! ‖Eⱼ₋₁ − 2Eⱼ + Eⱼ₊₁‖_F / h², times [`BOUND_CURVATURE_SAFETY`]; the same for F. The
//! image-cone term keeps rolls (whose error is largest at the image corners) tight.
//!
//! Pixels: the angle divided by the angular size of the central pixel,
//! 2·atan(tan(fov/2)/height), at the smallest fov of the shutter (the largest pixel
//! figure; pixels off-centre subtend less, so this is a lower estimate there).
//!
//! Eye motion does not turn ray directions; [`CameraTable::error_bound_at_depth`] adds
//! asin(sup|eye_q − eye_p| / depth), the angle by which points at distance ≥ depth move.

use std::fmt;
use std::str::FromStr;

use glam::{DMat3, DVec3};

use crate::linalg::{frobenius3, linear, spectral_norm3, sym_max_eigenvalue};
use crate::metrics::pixel_angle_at_centre;
use crate::tolerance::{BOUND_CURVATURE_SAFETY, TABLE_MAX_ENTRIES};
use crate::{CameraPath, CameraSample, PathError};

/// How a renderer gets the camera at a ray's time.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Lookup {
    /// The table entry nearest in time ([`CameraTable::nearest`]).
    Nearest,
    /// Element-wise blend of the two neighbouring entries ([`CameraTable::linear`]).
    Linear,
    /// Evaluate the path itself.
    Exact,
}

impl Lookup {
    /// Name as the CLI spells it.
    pub fn name(self) -> &'static str {
        match self {
            Lookup::Nearest => "nearest",
            Lookup::Linear => "linear",
            Lookup::Exact => "exact",
        }
    }
}

impl fmt::Display for Lookup {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

impl FromStr for Lookup {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        match s {
            "nearest" => Ok(Lookup::Nearest),
            "linear" => Ok(Lookup::Linear),
            "exact" => Ok(Lookup::Exact),
            _ => Err(format!(
                "unknown lookup `{s}`: expected nearest, linear or exact"
            )),
        }
    }
}

/// The error budget a table must meet.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ErrorBudget {
    /// Image width, pixels.
    pub width: u32,
    /// Image height, pixels.
    pub height: u32,
    /// Largest ray-angle error allowed, in pixels (of the central pixel).
    pub max_error_px: f64,
}

/// The error a table guarantees for one lookup and image: the largest angle between a
/// table ray and the exact path's ray through the same image point, at any time of the
/// shutter.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ErrorBound {
    /// The angle, arcseconds.
    pub max_angle_arcsec: f64,
    /// The angle in pixels: divided by the central pixel's angle at the smallest fov.
    pub max_error_px: f64,
}

impl ErrorBound {
    /// No error.
    pub const ZERO: ErrorBound = ErrorBound {
        max_angle_arcsec: 0.0,
        max_error_px: 0.0,
    };
}

impl fmt::Display for ErrorBound {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "{:.4}″ ({:.4} px)",
            self.max_angle_arcsec, self.max_error_px
        )
    }
}

/// N camera samples at x_i = i/(N−1) of the shutter [open, close].
#[derive(Clone, Debug)]
pub struct CameraTable {
    /// Shutter open (key time).
    pub open: f64,
    /// Shutter close (key time).
    pub close: f64,
    /// Entries.
    pub entries: Vec<CameraSample>,
}

/// Samples per smooth piece of the bound: 4 intervals for linear lookup (E is about
/// quadratic in t), 2 for nearest (E is about linear: the second difference then only
/// sets the margin).
const PIECE_SAMPLES: usize = 5;
const PIECE_SAMPLES_NEAREST: usize = 3;

/// `auto` with linear lookup tries every N up to this one before searching.
const LINEAR_SCAN: usize = 40;

fn lerp_sample(a: &CameraSample, b: &CameraSample, w: f64) -> CameraSample {
    CameraSample {
        world_from_camera: a.world_from_camera * (1.0 - w) + b.world_from_camera * w,
        fov_deg: a.fov_deg * (1.0 - w) + b.fov_deg * w,
    }
}

/// E = M_q·M_p⁻¹ − I of the module docs.
fn orientation_error(q: &CameraSample, p: &CameraSample) -> DMat3 {
    linear(&q.world_from_camera) * linear(&p.world_from_camera).inverse() - DMat3::IDENTITY
}

/// sup over the exact camera's image cone of |P⊥(E·ŵ)| (the part of E·ŵ that turns ŵ),
/// bounded by |ω|·σ + (λmax − λmin)/2 of Sym E, with E = \[ω\]× + Sym E (P⊥ removes any
/// multiple of I, so Sym E − λ·I with λ the midpoint of its eigenvalues counts):
/// σ = max sin∠(ŵ, ω) over the cone, 1 when the cone crosses the great circle ⊥ ω,
/// else the largest over its four corners (the angle to ±ω is quasi-convex on the
/// hemisphere, so a convex spherical quadrilateral attains it at a vertex).
fn cone_error(e: &DMat3, p: &CameraSample, aspect: f64) -> f64 {
    if !e.is_finite() {
        return f64::INFINITY;
    }
    let skew = (*e - e.transpose()) * 0.5;
    let sym = (*e + e.transpose()) * 0.5;
    let omega = DVec3::new(skew.y_axis.z, skew.z_axis.x, skew.x_axis.y);
    let w = omega.length();
    let sym_norm =
        (sym_max_eigenvalue(&sym) + sym_max_eigenvalue(&(-sym))).max(0.0) / 2.0 * (1.0 + 1e-12);
    if w == 0.0 {
        return sym_norm;
    }
    let axis = omega / w;
    let t = (p.fov_deg.to_radians() / 2.0).tan();
    let m = linear(&p.world_from_camera);
    let mut sign = 0.0f64;
    let mut sigma: f64 = 0.0;
    for (sx, sy) in [(-1.0, -1.0), (1.0, -1.0), (1.0, 1.0), (-1.0, 1.0)] {
        let Some(c) = (m * DVec3::new(sx * aspect * t, sy * t, -1.0)).try_normalize() else {
            return f64::INFINITY;
        };
        let d = c.dot(axis);
        if d == 0.0 || d * sign < 0.0 {
            sigma = 1.0;
            break;
        }
        sign = d;
        sigma = sigma.max((1.0 - d * d).max(0.0).sqrt());
    }
    w * sigma.min(1.0) + sym_norm
}

/// F = κ(M_q)·|t_q − t_p|·ρ/√(ρ²t_q² + 1) of the module docs (ρ² = aspect² + 1).
fn fov_error(q: &CameraSample, p: &CameraSample, rho: f64) -> f64 {
    let tq = (q.fov_deg.to_radians() / 2.0).tan();
    let tp = (p.fov_deg.to_radians() / 2.0).tan();
    if tq == tp {
        return 0.0;
    }
    let m = linear(&q.world_from_camera);
    let kappa = spectral_norm3(&m) * spectral_norm3(&m.inverse());
    let kappa = if kappa.is_finite() {
        kappa
    } else {
        f64::INFINITY
    };
    kappa * (tq - tp).abs() * rho / (rho * rho * tq * tq + 1.0).sqrt()
}

impl CameraTable {
    /// Sample `n` entries uniformly: entry i at x_i = i/(N−1), key time
    /// open·(1−x) + close·x (exactly open and close at the ends); N = 1 (or 0) gives the
    /// single entry at `open`.
    pub fn uniform(path: &CameraPath, open: f64, close: f64, n: usize) -> Self {
        let n = n.max(1);
        let entries = (0..n)
            .map(|i| {
                let x = if n == 1 {
                    0.0
                } else {
                    i as f64 / (n - 1) as f64
                };
                path.sample(open * (1.0 - x) + close * x)
            })
            .collect();
        Self {
            open,
            close,
            entries,
        }
    }

    /// The shutter fraction x = clamp((t − open)/(close − open), 0, 1); 0 for an empty
    /// shutter or a NaN t.
    pub fn fraction(&self, t: f64) -> f64 {
        let x = (t - self.open) / (self.close - self.open);
        if x >= 0.0 {
            x.min(1.0)
        } else {
            0.0
        }
    }

    /// The entry nearest in time: i = floor(x·(N−1) + ½), clamped to N − 1 (the lab's
    /// floor index, centred). x = 0 gives entry 0, x = 1 the last.
    pub fn nearest(&self, t: f64) -> CameraSample {
        let n = self.entries.len();
        if n == 1 {
            return self.entries[0];
        }
        let i = ((self.fraction(t) * (n - 1) as f64 + 0.5).floor() as usize).min(n - 1);
        self.entries[i]
    }

    /// The blend of the two neighbours: i₀ = min(floor(x·(N−1)), N−2),
    /// w = x·(N−1) − i₀, element-wise a·(1−w) + b·w of the matrix and the fov (no
    /// renormalisation: the shader does exactly this in f32). x = 0 and x = 1 give the
    /// first and last entries exactly.
    pub fn linear(&self, t: f64) -> CameraSample {
        let n = self.entries.len();
        if n == 1 {
            return self.entries[0];
        }
        let f = self.fraction(t) * (n - 1) as f64;
        let i0 = (f.floor() as usize).min(n - 2);
        lerp_sample(&self.entries[i0], &self.entries[i0 + 1], f - i0 as f64)
    }

    /// The camera at `t` by `lookup` (`Exact` evaluates `path`).
    pub fn lookup(&self, path: &CameraPath, lookup: Lookup, t: f64) -> CameraSample {
        match lookup {
            Lookup::Nearest => self.nearest(t),
            Lookup::Linear => self.linear(t),
            Lookup::Exact => path.sample(t),
        }
    }

    /// The bound this table guarantees for `lookup` on a `width`×`height` image (ray
    /// directions; see the module docs). `Exact` gives zero.
    pub fn error_bound(
        &self,
        path: &CameraPath,
        lookup: Lookup,
        width: u32,
        height: u32,
    ) -> ErrorBound {
        self.error_bound_at_depth(path, lookup, width, height, f64::INFINITY)
    }

    /// As [`CameraTable::error_bound`], plus the angle asin(sup|Δeye| / depth) by which
    /// the eye offset moves points at distance ≥ `min_depth` (∞: directions only).
    pub fn error_bound_at_depth(
        &self,
        path: &CameraPath,
        lookup: Lookup,
        width: u32,
        height: u32,
        min_depth: f64,
    ) -> ErrorBound {
        let n = self.entries.len();
        let aspect = width.max(1) as f64 / height.max(1) as f64;
        let rho = (aspect * aspect + 1.0).sqrt();
        if lookup == Lookup::Exact {
            return ErrorBound::ZERO;
        }
        let (open, close) = (self.open, self.close);
        let span = close - open;
        let time = |x: f64| open * (1.0 - x) + close * x;
        // Breakpoints in x: cell boundaries and key times.
        let mut cuts = vec![0.0, 1.0];
        if n > 1 {
            let m = (n - 1) as f64;
            match lookup {
                Lookup::Nearest => cuts.extend((0..n - 1).map(|i| (i as f64 + 0.5) / m)),
                _ => cuts.extend((1..n - 1).map(|i| i as f64 / m)),
            }
        }
        if span > 0.0 {
            cuts.extend(
                path.key_times_in(open, close)
                    .map(|t| ((t - open) / span).clamp(0.0, 1.0)),
            );
        }
        cuts.sort_by(f64::total_cmp);
        cuts.dedup();
        let mut worst_e: f64 = 0.0;
        let mut worst_f: f64 = 0.0;
        let mut worst_eye: f64 = 0.0;
        let mut min_fov = f64::INFINITY;
        for w in cuts.windows(2) {
            let (xa, xb) = (w[0], w[1]);
            if !(xb >= xa) {
                continue;
            }
            let xm = 0.5 * (xa + xb);
            // The table's value on this piece, with the cell fixed by its midpoint.
            let table_at = |x: f64| -> CameraSample {
                if n == 1 {
                    return self.entries[0];
                }
                let m = (n - 1) as f64;
                match lookup {
                    Lookup::Nearest => self.entries[((xm * m + 0.5).floor() as usize).min(n - 1)],
                    _ => {
                        let i0 = ((xm * m).floor() as usize).min(n - 2);
                        lerp_sample(&self.entries[i0], &self.entries[i0 + 1], x * m - i0 as f64)
                    }
                }
            };
            let k = if lookup == Lookup::Nearest {
                PIECE_SAMPLES_NEAREST
            } else {
                PIECE_SAMPLES
            };
            let mut es = [DMat3::ZERO; PIECE_SAMPLES];
            let mut norms = [0.0; PIECE_SAMPLES];
            let mut cone = [0.0; PIECE_SAMPLES];
            let mut fs = [0.0; PIECE_SAMPLES];
            let mut eyes = [DVec3::ZERO; PIECE_SAMPLES];
            let mut piece_f: f64 = 0.0;
            let mut piece_eye: f64 = 0.0;
            let mut moved: f64 = 0.0;
            let mut prev: Option<CameraSample> = None;
            for j in 0..k {
                let x = xa + (xb - xa) * j as f64 / (k - 1) as f64;
                let p = path.sample(time(x));
                let q = table_at(x);
                min_fov = min_fov.min(p.fov_deg);
                es[j] = orientation_error(&q, &p);
                norms[j] = spectral_norm3(&es[j]);
                cone[j] = cone_error(&es[j], &p, aspect);
                fs[j] = fov_error(&q, &p, rho);
                piece_f = piece_f.max(fs[j]);
                eyes[j] =
                    q.world_from_camera.w_axis.truncate() - p.world_from_camera.w_axis.truncate();
                piece_eye = piece_eye.max(eyes[j].length());
                if let Some(a) = prev {
                    // How far the exact image cone turns between samples: the sin bound of
                    // the orientation change plus the fov change (the same two terms).
                    let turn = spectral_norm3(&orientation_error(&p, &a));
                    let zoom = fov_error(&p, &a, rho);
                    moved = moved.max(turn.min(1.0).asin() + zoom.min(1.0).asin());
                }
                prev = Some(p);
            }
            let mut curv_e: f64 = 0.0;
            let mut curv_f: f64 = 0.0;
            let mut curv_eye: f64 = 0.0;
            for j in 1..k - 1 {
                curv_e = curv_e.max(frobenius3(&(es[j - 1] - es[j] * 2.0 + es[j + 1])));
                curv_f = curv_f.max((fs[j - 1] - 2.0 * fs[j] + fs[j + 1]).abs());
                curv_eye = curv_eye.max((eyes[j - 1] - eyes[j] * 2.0 + eyes[j + 1]).length());
            }
            let margin = BOUND_CURVATURE_SAFETY / 8.0;
            // Orientation: the all-directions bound asin‖E‖₂, or the image-cone bound
            // asin(sup|P⊥E·ŵ| / (1 − ‖E‖₂)) widened by the cone's motion (P⊥E·ŵ is
            // 3‖E‖-Lipschitz in ŵ), whichever is smaller. NaN (a singular exact camera)
            // counts as unbounded.
            let chord = 2.0 * (moved / 2.0).min(std::f64::consts::FRAC_PI_2).sin();
            let nan_max = |a: f64, b: f64| {
                if a.is_nan() || b.is_nan() {
                    f64::INFINITY
                } else {
                    a.max(b)
                }
            };
            let full = norms[..k].iter().cloned().fold(0.0, nan_max) + margin * curv_e;
            let numer = (0..k)
                .map(|j| cone[j] + 3.0 * norms[j] * chord)
                .fold(0.0, nan_max)
                + margin * curv_e;
            let full_angle = if full < 1.0 {
                full.asin()
            } else {
                std::f64::consts::PI
            };
            let cone_angle = if full < 1.0 && numer < 1.0 - full {
                (numer / (1.0 - full)).asin()
            } else {
                std::f64::consts::PI
            };
            let piece_angle = if full.is_nan() || numer.is_nan() || chord.is_nan() {
                std::f64::consts::PI
            } else {
                full_angle.min(cone_angle)
            };
            worst_e = worst_e.max(piece_angle);
            worst_f = worst_f.max(piece_f + margin * curv_f);
            worst_eye = worst_eye.max(piece_eye + margin * curv_eye);
        }
        let worst_e = if worst_e.is_nan() {
            f64::INFINITY
        } else {
            worst_e
        };
        let worst_f = if worst_f.is_nan() {
            f64::INFINITY
        } else {
            worst_f
        };
        let mut angle = worst_e;
        angle += if worst_f < 1.0 {
            worst_f.asin()
        } else {
            std::f64::consts::PI
        };
        if min_depth.is_finite() && min_depth > 0.0 {
            let r = worst_eye / min_depth;
            angle += if r < 1.0 {
                r.asin()
            } else {
                std::f64::consts::FRAC_PI_2
            };
        }
        let angle = angle.min(std::f64::consts::PI);
        ErrorBound {
            max_angle_arcsec: angle.to_degrees() * 3600.0,
            max_error_px: angle / pixel_angle_at_centre(min_fov, height.max(1)),
        }
    }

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
    /// the next smaller candidate not, up to [`TABLE_MAX_ENTRIES`]. For `Linear` with key
    /// times inside the shutter at simple fractions p/q (q ≤ 64) the candidates are first
    /// the N with an entry on every such key. Every returned table's bound is computed,
    /// not predicted.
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
                cap: TABLE_MAX_ENTRIES,
                budget_px: budget.max_error_px,
                best_px,
            }
        })
    }
}

/// Interpolation search over N = 1 + step·m for the smallest m whose table meets
/// `budget_px`, given that every N ≤ `scanned` fails: a guess from the scaling law
/// bound ∝ (N − 1)⁻ᵖ, kept inside the bracket (lo fails, hi meets), bisection after 8
/// guesses; it ends with hi − lo = 1 step. `Err(best_px)` when N ≤ TABLE_MAX_ENTRIES
/// cannot meet it.
fn search(
    scanned: usize,
    step: usize,
    p: f64,
    bound_of: &dyn Fn(usize) -> (CameraTable, ErrorBound),
    budget_px: f64,
) -> Result<(CameraTable, ErrorBound), f64> {
    let m_max = (TABLE_MAX_ENTRIES - 1) / step;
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
fn static_within(path: &CameraPath, open: f64, close: f64) -> bool {
    if path.is_static() {
        return true;
    }
    let (a, b) = key_range(path, open, close);
    let first = path.sample(path.keys()[a].time);
    (a..=b).all(|i| path.sample(path.keys()[i].time) == first)
}

/// True when linear lookup of 2 entries reproduces the path over [open, close]: same 3×3
/// part and fov at every key involved, and the eye linear in t.
fn linear_exact(path: &CameraPath, open: f64, close: f64) -> bool {
    let (a, b) = key_range(path, open, close);
    let first = path.sample(path.keys()[a].time);
    let l0 = linear(&first.world_from_camera);
    let same = (a..=b).all(|i| {
        let s = path.sample(path.keys()[i].time);
        linear(&s.world_from_camera) == l0 && s.fov_deg == first.fov_deg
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
    use super::*;
    use crate::{Key, LookAt, Pose, Scheme};
    use glam::{DMat4, DVec3};

    fn lkey(time: f64, eye: DVec3, look: DVec3, up: DVec3, fov_deg: f64) -> Key {
        Key {
            time,
            pose: Pose::LookAt(LookAt { eye, look, up }),
            fov_deg,
        }
    }

    /// Paths of every scheme with rotation, translation and fov change.
    fn test_paths() -> Vec<CameraPath> {
        let eye = DVec3::new(1.0, 1.0, 8.0);
        let roll = vec![
            lkey(0.0, eye, DVec3::ZERO, DVec3::Y, 40.0),
            lkey(1.0, eye, DVec3::ZERO, DVec3::X, 40.0),
        ];
        let orbit = vec![
            lkey(0.0, DVec3::new(8.0, 1.0, 0.0), DVec3::ZERO, DVec3::Y, 50.0),
            lkey(0.4, DVec3::new(0.0, 2.0, 8.0), DVec3::ZERO, DVec3::Y, 35.0),
            lkey(
                1.0,
                DVec3::new(-8.0, 1.0, 1.0),
                DVec3::new(0.0, 1.0, 0.0),
                DVec3::new(0.2, 1.0, 0.0),
                45.0,
            ),
        ];
        let mut paths = Vec::new();
        for scheme in Scheme::ALL {
            paths.push(CameraPath::new(scheme, roll.clone()).unwrap());
            paths.push(CameraPath::new(scheme, orbit.clone()).unwrap());
        }
        paths
    }

    /// An independent dense measurement: angles by acos of normalised dot products over a
    /// 33×33 lattice of pixel corners, at `times` times (far more than the bound's 5 per
    /// piece).
    fn measured_angle(
        table: &CameraTable,
        path: &CameraPath,
        lookup: Lookup,
        w: u32,
        h: u32,
        times: usize,
    ) -> f64 {
        let mut worst: f64 = 0.0;
        for i in 0..=times {
            let t = table.open + (table.close - table.open) * i as f64 / times as f64;
            let q = table.lookup(path, lookup, t);
            let p = path.sample(t);
            worst = worst.max(sample_angle(&q, &p, w, h));
        }
        worst
    }

    /// The largest angle between corresponding rays of two cameras over a 33×33 lattice
    /// of pixel corners, by the chord form 2·asin(|â − b̂|/2).
    fn sample_angle(q: &CameraSample, p: &CameraSample, w: u32, h: u32) -> f64 {
        let mut worst: f64 = 0.0;
        for iy in 0..=32 {
            for ix in 0..=32 {
                let (px, py) = (w as f64 * ix as f64 / 32.0, h as f64 * iy as f64 / 32.0);
                let dir = |c: &CameraSample| {
                    let tn = (c.fov_deg.to_radians() / 2.0).tan();
                    let cam = DVec3::new(
                        (2.0 * px / w as f64 - 1.0) * tn * w as f64 / h as f64,
                        (1.0 - 2.0 * py / h as f64) * tn,
                        -1.0,
                    );
                    let m = c.world_from_camera;
                    (m.x_axis.truncate() * cam.x
                        + m.y_axis.truncate() * cam.y
                        + m.z_axis.truncate() * cam.z)
                        .normalize()
                };
                let (a, b) = (dir(q), dir(p));
                worst = worst.max(2.0 * ((a - b).length() / 2.0).min(1.0).asin());
            }
        }
        worst
    }

    #[test]
    fn uniform_entries_and_lookups_at_entries() {
        let path = &test_paths()[4];
        let t = CameraTable::uniform(path, 0.2, 0.9, 8);
        assert_eq!(t.entries.len(), 8);
        for (i, e) in t.entries.iter().enumerate() {
            let x = i as f64 / 7.0;
            let time = 0.2 * (1.0 - x) + 0.9 * x;
            assert_eq!(*e, path.sample(time));
            assert_eq!(t.nearest(time).world_from_camera, e.world_from_camera);
        }
        assert_eq!(t.entries[0], path.sample(0.2));
        assert_eq!(t.entries[7], path.sample(0.9));
        assert_eq!(t.linear(0.2), t.entries[0]);
        assert_eq!(t.linear(0.9), t.entries[7]);
        // Clamped outside.
        assert_eq!(t.nearest(-5.0), t.entries[0]);
        assert_eq!(t.linear(5.0), t.entries[7]);
        assert_eq!(t.linear(f64::NAN), t.entries[0]);
        // Linear at the middle of a cell is the element-wise average, fov included.
        let mid = 0.2 + 0.7 * 2.5 / 7.0;
        let l = t.linear(mid);
        let want = (t.entries[2].world_from_camera + t.entries[3].world_from_camera) * 0.5;
        assert!((l.world_from_camera - want)
            .abs()
            .to_cols_array()
            .iter()
            .all(|&d| d < 1e-15));
        assert!((l.fov_deg - 0.5 * (t.entries[2].fov_deg + t.entries[3].fov_deg)).abs() < 1e-13);
        // Nearest: floor(x·(N−1) + ½) — just below the half goes down, at it goes up.
        let below = 0.2 + 0.7 * (2.5 - 1e-9) / 7.0;
        assert_eq!(t.nearest(below), t.entries[2]);
        assert_eq!(t.nearest(0.2 + 0.7 * 2.6 / 7.0), t.entries[3]);
        let one = CameraTable::uniform(path, 0.2, 0.9, 1);
        assert_eq!(one.entries, vec![path.sample(0.2)]);
        assert_eq!(one.linear(0.5), one.entries[0]);
    }

    #[test]
    fn lookups_converge_to_the_exact_path() {
        for path in test_paths() {
            let mut prev = [f64::INFINITY; 2];
            for n in [5, 20, 80] {
                let t = CameraTable::uniform(&path, 0.0, 1.0, n);
                for (k, lookup) in [Lookup::Nearest, Lookup::Linear].into_iter().enumerate() {
                    let m = measured_angle(&t, &path, lookup, 64, 48, 200);
                    assert!(
                        m < prev[k] || m < 1e-12,
                        "{} n={n} {lookup}: {m} vs {}",
                        path.scheme(),
                        prev[k]
                    );
                    prev[k] = m;
                }
            }
        }
    }

    #[test]
    fn the_stated_bound_holds_under_dense_evaluation() {
        let (w, h) = (320, 240);
        let mut ratios = Vec::new();
        for path in test_paths() {
            for n in [2, 3, 9, 33] {
                let table = CameraTable::uniform(&path, 0.0, 1.0, n);
                for lookup in [Lookup::Nearest, Lookup::Linear] {
                    let bound = table.error_bound(&path, lookup, w, h);
                    let measured =
                        measured_angle(&table, &path, lookup, w, h, 700).to_degrees() * 3600.0;
                    assert!(
                        measured <= bound.max_angle_arcsec * (1.0 + 1e-9) + 1e-9,
                        "{} n={n} {lookup}: measured {measured}″ > bound {}″",
                        path.scheme(),
                        bound.max_angle_arcsec
                    );
                    if measured > 1.0 {
                        ratios.push(bound.max_angle_arcsec / measured);
                    }
                }
            }
        }
        ratios.sort_by(f64::total_cmp);
        eprintln!(
            "bound / measured: min {:.3}, median {:.3}, max {:.3} over {} cases",
            ratios[0],
            ratios[ratios.len() / 2],
            ratios[ratios.len() - 1],
            ratios.len()
        );
    }

    /// The hard case the benchmark found: lookat-lerp through a 179° pan with the look
    /// point one unit from the eye. Mid-shutter the lerped look point passes 0.009 units
    /// from the eye, so the view turns almost 180° within a sliver of the shutter: a
    /// sharp peak of the curvature that a few samples per cell must not miss.
    #[test]
    fn bound_holds_through_a_near_singular_lookat_pan() {
        let eye = DVec3::new(0.0, 0.5, 7.0);
        let look = |deg: f64| {
            let a = deg.to_radians();
            eye + DVec3::new(-a.sin(), 0.0, -a.cos())
        };
        let path = CameraPath::new(
            Scheme::LookAtLerp,
            vec![
                lkey(0.0, eye, look(0.0), DVec3::Y, 40.0),
                lkey(1.0, eye, look(179.0), DVec3::Y, 40.0),
            ],
        )
        .unwrap();
        let (w, h) = (3840, 2160);
        for budget_px in [0.1, 0.01] {
            let budget = ErrorBudget {
                width: w,
                height: h,
                max_error_px: budget_px,
            };
            let (table, bound) =
                CameraTable::auto(&path, 0.0, 1.0, Lookup::Linear, budget).unwrap();
            // Dense in the middle of the shutter, where the view turns fastest.
            let n = table.entries.len();
            let steps = 4000;
            let worst = (0..=steps)
                .map(|i| {
                    let t = 0.48 + 0.04 * i as f64 / steps as f64;
                    sample_angle(&table.linear(t), &path.sample(t), w, h)
                })
                .fold(0.0, f64::max);
            let measured = worst.to_degrees() * 3600.0;
            assert!(
                measured <= bound.max_angle_arcsec * (1.0 + 1e-9),
                "budget {budget_px} px, N = {n}: measured {measured}″ > bound {}″",
                bound.max_angle_arcsec
            );
        }
    }

    proptest::proptest! {
        #![proptest_config(proptest::test_runner::Config {
            cases: 24,
            failure_persistence: None,
            rng_seed: proptest::test_runner::RngSeed::Fixed(7),
            ..proptest::test_runner::Config::default()
        })]
        /// Random rigid keys, fovs, schemes and table sizes: the bound holds against the
        /// dense independent measurement.
        #[test]
        fn bound_holds_on_random_paths(
            eyes in proptest::array::uniform3(proptest::array::uniform3(-5.0f64..5.0)),
            looks in proptest::array::uniform3(proptest::array::uniform3(-1.0f64..1.0)),
            fovs in proptest::array::uniform3(20.0f64..90.0),
            scheme in 0usize..6,
            n in 2usize..24,
            nearest in proptest::bool::ANY,
        ) {
            let keys: Vec<Key> = (0..3)
                .map(|i| {
                    let eye = DVec3::from_array(eyes[i]) + DVec3::new(0.0, 0.0, 10.0);
                    lkey(i as f64 * 0.5, eye, DVec3::from_array(looks[i]), DVec3::Y, fovs[i])
                })
                .collect();
            let Ok(path) = CameraPath::new(Scheme::ALL[scheme], keys) else { return Ok(()) };
            let lookup = if nearest { Lookup::Nearest } else { Lookup::Linear };
            let table = CameraTable::uniform(&path, 0.1, 0.9, n);
            let bound = table.error_bound(&path, lookup, 200, 100);
            let measured = measured_angle(&table, &path, lookup, 200, 100, 400).to_degrees() * 3600.0;
            proptest::prop_assert!(measured <= bound.max_angle_arcsec * (1.0 + 1e-9) + 1e-9,
                "{} n={n} {lookup}: {measured} > {}", path.scheme(), bound.max_angle_arcsec);
        }
    }

    #[test]
    fn static_path_is_one_entry() {
        let eye = DVec3::new(1.0, 1.0, 8.0);
        let k = |t| lkey(t, eye, DVec3::ZERO, DVec3::Y, 40.0);
        let budget = ErrorBudget {
            width: 640,
            height: 480,
            max_error_px: 0.1,
        };
        for scheme in Scheme::ALL {
            let p = CameraPath::new(scheme, vec![k(0.0), k(1.0)]).unwrap();
            for lookup in [Lookup::Nearest, Lookup::Linear, Lookup::Exact] {
                let (t, b) = CameraTable::auto(&p, 0.0, 1.0, lookup, budget).unwrap();
                assert_eq!(t.entries.len(), 1, "{scheme}");
                assert_eq!(b, ErrorBound::ZERO);
            }
        }
        // Static over the shutter only: moving keys outside it.
        let moving = lkey(2.0, eye + DVec3::X, DVec3::ZERO, DVec3::Y, 40.0);
        let p = CameraPath::new(Scheme::TrsSlerp, vec![k(0.0), k(1.0), moving]).unwrap();
        assert_eq!(
            CameraTable::auto(&p, 0.2, 0.9, Lookup::Nearest, budget)
                .unwrap()
                .0
                .entries
                .len(),
            1
        );
        assert!(
            CameraTable::auto(&p, 0.2, 1.5, Lookup::Nearest, budget)
                .unwrap()
                .0
                .entries
                .len()
                > 1
        );
        // An empty shutter.
        let p = CameraPath::new(Scheme::TrsSlerp, vec![k(0.0), moving]).unwrap();
        assert_eq!(
            CameraTable::auto(&p, 0.5, 0.5, Lookup::Linear, budget)
                .unwrap()
                .0
                .entries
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
            lkey(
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
            assert_eq!(t.entries.len(), 2, "{scheme}");
            assert!(b.max_error_px < 1e-9, "{scheme}: {b}");
            for i in 0..=50 {
                let time = i as f64 / 50.0;
                let d = t.linear(time).world_from_camera - p.world_from_camera(time);
                assert!(
                    d.abs().to_cols_array().iter().all(|&e| e < 1e-12),
                    "{scheme} t={time}"
                );
            }
            // Ray directions do not change; eye offsets do, at a depth.
            let (t, _) = CameraTable::auto(&p, 0.0, 1.0, Lookup::Nearest, budget).unwrap();
            assert_eq!(t.entries.len(), 2);
            let (t, b) =
                CameraTable::auto_at_depth(&p, 0.0, 1.0, Lookup::Nearest, budget, 10.0).unwrap();
            assert!(t.entries.len() > 2 && b.max_error_px <= 0.01);
        }
        // Not at constant speed: linear lookup no longer exact, the budget decides.
        let p = CameraPath::new(
            Scheme::TrsSlerp,
            vec![k(0.0, 0.0), k(0.2, 2.0), k(1.0, 4.0)],
        )
        .unwrap();
        let (t, _) =
            CameraTable::auto_at_depth(&p, 0.0, 1.0, Lookup::Linear, budget, 10.0).unwrap();
        assert!(t.entries.len() > 2);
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
                    let n = t.entries.len();
                    assert!(b.max_error_px <= px);
                    assert_eq!(b, t.error_bound(&path, lookup, 640, 480));
                    if n > 2 {
                        let smaller = CameraTable::uniform(&path, 0.0, 1.0, n - 1)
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
            lkey(0.0, eye, DVec3::ZERO, DVec3::Y, 40.0),
            lkey(1.0, eye, DVec3::ZERO, -DVec3::Y, 40.0),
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
        assert_eq!(
            format!(
                "{}",
                ErrorBound {
                    max_angle_arcsec: 1.5,
                    max_error_px: 0.25
                }
            ),
            "1.5000″ (0.2500 px)"
        );
        assert_eq!("linear".parse::<Lookup>(), Ok(Lookup::Linear));
        assert!("bilinear".parse::<Lookup>().is_err());
        let _ = DMat4::IDENTITY;
    }
}
