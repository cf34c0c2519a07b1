//! The error bound a table guarantees for a lookup: the largest angle between a table
//! ray and the exact path's ray through the same image point, over the shutter.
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
//! Round-off: a floor of [`BOUND_ROUNDOFF_ULPS`]·u·κ (κ the largest condition number of
//! an entry's 3×3 part, 1 for a rigid camera) is added, so the bound also holds where
//! a lookup reproduces the path exactly and only rounding separates the rays.
//!
//! Pixels: the angle divided by the angular size of the central pixel,
//! 2·atan(tan(fov/2)/height), at the smallest fov of the shutter (the largest pixel
//! figure; pixels off-centre subtend less, so this is a lower estimate there).
//!
//! Eye motion does not turn ray directions; [`CameraTable::error_bound_at_depth`] adds
//! asin(sup|eye_q − eye_p| / depth), the angle by which points at distance ≥ depth move.

use glam::{DMat3, DVec3};

use super::{lerp_sample, CameraTable, Lookup};
use crate::linalg::{frobenius3, spectral_norm3, sym_max_eigenvalue};
use crate::path::{CameraPath, CameraSample};
use crate::pixel_error::{camera_direction, pixel_angle_at_centre, ErrorBound};
use crate::tolerance::{BOUND_CURVATURE_SAFETY, BOUND_ROUNDOFF_ULPS, UNIT_ROUNDOFF};

/// Samples per smooth piece of the bound: 4 intervals for linear lookup (E is about
/// quadratic in t), 2 for nearest (E is about linear: the second difference then only
/// sets the margin).
const PIECE_SAMPLES: usize = 5;
const PIECE_SAMPLES_NEAREST: usize = 3;

/// E = M_q·M_p⁻¹ − I of the module docs.
fn orientation_error(q: &CameraSample, p: &CameraSample) -> DMat3 {
    DMat3::from_mat4(q.world_from_camera) * DMat3::from_mat4(p.world_from_camera).inverse()
        - DMat3::IDENTITY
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
    let m = DMat3::from_mat4(p.world_from_camera);
    let mut sign = 0.0f64;
    let mut sigma: f64 = 0.0;
    for (sx, sy) in [(-1.0, -1.0), (1.0, -1.0), (1.0, 1.0), (-1.0, 1.0)] {
        let Some(c) = (m * camera_direction(sx, sy, t, aspect)).try_normalize() else {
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
    let m = DMat3::from_mat4(q.world_from_camera);
    let kappa = spectral_norm3(&m) * spectral_norm3(&m.inverse());
    let kappa = if kappa.is_finite() {
        kappa
    } else {
        f64::INFINITY
    };
    kappa * (tq - tp).abs() * rho / (rho * rho * tq * tq + 1.0).sqrt()
}

/// The terms of the bound sampled at the k points of one smooth piece.
struct PieceSamples {
    /// Samples taken (`PIECE_SAMPLES` or `PIECE_SAMPLES_NEAREST`).
    k: usize,
    /// E at each sample.
    es: [DMat3; PIECE_SAMPLES],
    /// ‖E‖₂ at each sample.
    norms: [f64; PIECE_SAMPLES],
    /// The image-cone term [`cone_error`] at each sample.
    cone: [f64; PIECE_SAMPLES],
    /// F at each sample.
    fs: [f64; PIECE_SAMPLES],
    /// eye_q − eye_p at each sample.
    eyes: [DVec3; PIECE_SAMPLES],
    /// Largest F sampled.
    max_f: f64,
    /// Largest |eye_q − eye_p| sampled.
    max_eye: f64,
    /// Largest turn of the exact image cone between neighbouring samples, radians.
    moved: f64,
    /// Smallest exact fov sampled, degrees.
    min_fov: f64,
}

/// What one smooth piece contributes to the bound.
struct PieceBound {
    /// Orientation angle, radians (π when unbounded).
    orientation: f64,
    /// F, the sine of the field-of-view angle.
    fov: f64,
    /// sup |eye_q − eye_p|.
    eye: f64,
    /// Smallest exact fov sampled, degrees.
    min_fov: f64,
}

/// The larger of two terms, +∞ when either is NaN (a singular exact camera).
fn nan_max(a: f64, b: f64) -> f64 {
    if a.is_nan() || b.is_nan() {
        f64::INFINITY
    } else {
        a.max(b)
    }
}

/// The orientation angle of one piece: the all-directions bound asin‖E‖₂, or the
/// image-cone bound asin(sup|P⊥E·ŵ| / (1 − ‖E‖₂)) widened by the cone's motion `moved`
/// (P⊥E·ŵ is 3‖E‖-Lipschitz in ŵ), whichever is smaller; `widen` is the curvature
/// margin added to both. NaN counts as unbounded (π).
fn orientation_angle(norms: &[f64], cone: &[f64], moved: f64, widen: f64) -> f64 {
    let chord = 2.0 * (moved / 2.0).min(std::f64::consts::FRAC_PI_2).sin();
    let full = norms.iter().cloned().fold(0.0, nan_max) + widen;
    let numer = norms
        .iter()
        .zip(cone)
        .map(|(n, c)| c + 3.0 * n * chord)
        .fold(0.0, nan_max)
        + widen;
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
    if full.is_nan() || numer.is_nan() || chord.is_nan() {
        std::f64::consts::PI
    } else {
        full_angle.min(cone_angle)
    }
}

/// asin of a sine bound, `cap` when it is 1 or more (or NaN).
fn asin_or(s: f64, cap: f64) -> f64 {
    if s < 1.0 {
        s.asin()
    } else {
        cap
    }
}

/// The bound from the worst pieces: orientation angle + asin F (+ asin(Δeye / depth)),
/// at most π, in arcseconds and in pixels of the central pixel at `min_fov`.
#[allow(clippy::too_many_arguments)] // the terms of the bound, each named in the docs
fn total_bound(
    worst_e: f64,
    worst_f: f64,
    worst_eye: f64,
    floor: f64,
    min_depth: f64,
    min_fov: f64,
    height: u32,
) -> ErrorBound {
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
    let mut angle = worst_e + if floor.is_nan() { f64::INFINITY } else { floor };
    angle += asin_or(worst_f, std::f64::consts::PI);
    if min_depth.is_finite() && min_depth > 0.0 {
        angle += asin_or(worst_eye / min_depth, std::f64::consts::FRAC_PI_2);
    }
    let angle = angle.min(std::f64::consts::PI);
    ErrorBound {
        max_angle_arcsec: angle.to_degrees() * 3600.0,
        max_error_px: angle / pixel_angle_at_centre(min_fov, height.max(1)),
    }
}

impl CameraTable {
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
        let aspect = width.max(1) as f64 / height.max(1) as f64;
        let rho = (aspect * aspect + 1.0).sqrt();
        if lookup == Lookup::Exact {
            return ErrorBound::ZERO;
        }
        let mut worst_e: f64 = 0.0;
        let mut worst_f: f64 = 0.0;
        let mut worst_eye: f64 = 0.0;
        let mut min_fov = f64::INFINITY;
        for w in self.piece_cuts(path, lookup).windows(2) {
            let (xa, xb) = (w[0], w[1]);
            if !(xb >= xa) {
                continue;
            }
            let piece = self.piece_bound(path, lookup, (xa, xb), aspect, rho);
            worst_e = worst_e.max(piece.orientation);
            worst_f = worst_f.max(piece.fov);
            worst_eye = worst_eye.max(piece.eye);
            min_fov = min_fov.min(piece.min_fov);
        }
        let floor = BOUND_ROUNDOFF_ULPS * UNIT_ROUNDOFF * self.max_condition();
        total_bound(
            worst_e, worst_f, worst_eye, floor, min_depth, min_fov, height,
        )
    }

    /// The largest condition number κ = ‖M‖₂‖M⁻¹‖₂ of an entry's 3×3 part (≥ 1; +∞
    /// for a singular or non-finite entry): the scale of the bound's round-off floor.
    fn max_condition(&self) -> f64 {
        self.entries
            .iter()
            .map(|e| {
                let m = DMat3::from_mat4(e.world_from_camera);
                let k = spectral_norm3(&m) * spectral_norm3(&m.inverse());
                if k.is_nan() {
                    f64::INFINITY
                } else {
                    k
                }
            })
            .fold(1.0, f64::max)
    }

    /// The breakpoints of the smooth pieces, in shutter fraction x, sorted: 0, 1, the
    /// cell boundaries of `lookup` and the key times inside the shutter.
    fn piece_cuts(&self, path: &CameraPath, lookup: Lookup) -> Vec<f64> {
        let n = self.entries.len();
        let (open, close) = (self.open, self.close);
        let span = close - open;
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
                    .map(|t| crate::path::local_parameter(t, open, close)),
            );
        }
        cuts.sort_by(f64::total_cmp);
        cuts.dedup();
        cuts
    }

    /// The table's value at shutter fraction `x` on the piece whose midpoint is `xm`:
    /// the cell is fixed by the midpoint, so a piece never changes cell.
    fn piece_table_at(&self, lookup: Lookup, xm: f64, x: f64) -> CameraSample {
        let n = self.entries.len();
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
    }

    /// The bound's terms at the samples of the piece [xa, xb] (shutter fractions).
    fn sample_piece(
        &self,
        path: &CameraPath,
        lookup: Lookup,
        (xa, xb): (f64, f64),
        aspect: f64,
        rho: f64,
    ) -> PieceSamples {
        let (open, close) = (self.open, self.close);
        let time = |x: f64| open * (1.0 - x) + close * x;
        let xm = 0.5 * (xa + xb);
        let k = if lookup == Lookup::Nearest {
            PIECE_SAMPLES_NEAREST
        } else {
            PIECE_SAMPLES
        };
        let mut s = PieceSamples {
            k,
            es: [DMat3::ZERO; PIECE_SAMPLES],
            norms: [0.0; PIECE_SAMPLES],
            cone: [0.0; PIECE_SAMPLES],
            fs: [0.0; PIECE_SAMPLES],
            eyes: [DVec3::ZERO; PIECE_SAMPLES],
            max_f: 0.0,
            max_eye: 0.0,
            moved: 0.0,
            min_fov: f64::INFINITY,
        };
        let mut prev: Option<CameraSample> = None;
        for j in 0..k {
            let x = xa + (xb - xa) * j as f64 / (k - 1) as f64;
            let p = path.sample(time(x));
            let q = self.piece_table_at(lookup, xm, x);
            s.min_fov = s.min_fov.min(p.fov_deg);
            s.es[j] = orientation_error(&q, &p);
            s.norms[j] = spectral_norm3(&s.es[j]);
            s.cone[j] = cone_error(&s.es[j], &p, aspect);
            s.fs[j] = fov_error(&q, &p, rho);
            s.max_f = s.max_f.max(s.fs[j]);
            s.eyes[j] =
                q.world_from_camera.w_axis.truncate() - p.world_from_camera.w_axis.truncate();
            s.max_eye = s.max_eye.max(s.eyes[j].length());
            if let Some(a) = prev {
                // How far the exact image cone turns between samples: the sin bound of
                // the orientation change plus the fov change (the same two terms).
                let turn = spectral_norm3(&orientation_error(&p, &a));
                let zoom = fov_error(&p, &a, rho);
                s.moved = s.moved.max(turn.min(1.0).asin() + zoom.min(1.0).asin());
            }
            prev = Some(p);
        }
        s
    }

    /// The bound of one smooth piece `piece` = [xa, xb]: the sampled maxima plus
    /// [`BOUND_CURVATURE_SAFETY`]/8 times the largest second difference (h²/8·sup‖E''‖).
    fn piece_bound(
        &self,
        path: &CameraPath,
        lookup: Lookup,
        piece: (f64, f64),
        aspect: f64,
        rho: f64,
    ) -> PieceBound {
        let s = self.sample_piece(path, lookup, piece, aspect, rho);
        let k = s.k;
        let mut curv_e: f64 = 0.0;
        let mut curv_f: f64 = 0.0;
        let mut curv_eye: f64 = 0.0;
        for j in 1..k - 1 {
            curv_e = curv_e.max(frobenius3(&(s.es[j - 1] - s.es[j] * 2.0 + s.es[j + 1])));
            curv_f = curv_f.max((s.fs[j - 1] - 2.0 * s.fs[j] + s.fs[j + 1]).abs());
            curv_eye = curv_eye.max((s.eyes[j - 1] - s.eyes[j] * 2.0 + s.eyes[j + 1]).length());
        }
        let margin = BOUND_CURVATURE_SAFETY / 8.0;
        PieceBound {
            orientation: orientation_angle(&s.norms[..k], &s.cone[..k], s.moved, margin * curv_e),
            fov: s.max_f + margin * curv_f,
            eye: s.max_eye + margin * curv_eye,
            min_fov: s.min_fov,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::super::test_support::{measured_angle, sample_angle, test_paths};
    use super::*;
    use crate::path::Key;
    use crate::scheme::Scheme;
    use crate::table::ErrorBudget;

    /// Issue 9, item 9: where a lookup reproduces the path exactly (a static camera:
    /// every entry the key, E = 0, no curvature) only rounding separates the table's
    /// rays from the path's, and the stated bound still covers them: it is the floor,
    /// BOUND_ROUNDOFF_ULPS·u for a rigid camera, and at least the measured angle.
    #[test]
    fn the_bound_has_a_round_off_floor() {
        let key = |t: f64| {
            Key::look_at(
                t,
                DVec3::new(1.0, 1.0, 8.0),
                DVec3::ZERO,
                DVec3::new(0.3, 1.0, 0.1),
                170.0,
            )
        };
        let path = CameraPath::new(Scheme::MatrixLerp, vec![key(0.0), key(1.0)]).unwrap();
        let floor = BOUND_ROUNDOFF_ULPS * UNIT_ROUNDOFF;
        for n in [2, 3, 9] {
            let table = CameraTable::uniform(&path, 0.0, 1.0, n);
            for lookup in [Lookup::Nearest, Lookup::Linear] {
                let b = table.error_bound(&path, lookup, 320, 240);
                let bound = (b.max_angle_arcsec / 3600.0).to_radians();
                let measured = measured_angle(&table, &path, lookup, 320, 240, 300);
                assert!(
                    measured > 0.0,
                    "n={n} {lookup}: the lookup is not exact to the bit"
                );
                assert!(
                    measured <= bound,
                    "n={n} {lookup}: {measured:e} > {bound:e}"
                );
                assert!(
                    bound >= floor && bound <= 1.1 * floor,
                    "{bound:e} vs {floor:e}"
                );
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
                Key::look_at(0.0, eye, look(0.0), DVec3::Y, 40.0),
                Key::look_at(1.0, eye, look(179.0), DVec3::Y, 40.0),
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
            let n = table.len();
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
            scheme in 0usize..Scheme::ALL.len(),
            n in 2usize..24,
            nearest in proptest::bool::ANY,
        ) {
            let keys: Vec<Key> = (0..3)
                .map(|i| {
                    let eye = DVec3::from_array(eyes[i]) + DVec3::new(0.0, 0.0, 10.0);
                    Key::look_at(i as f64 * 0.5, eye, DVec3::from_array(looks[i]), DVec3::Y, fovs[i])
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
}
