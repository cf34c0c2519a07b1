//! Quaternion slerp on the shortest arc, in pbrt's robust form.
//!
//! K. Shoemake, "Animating rotation with quaternion curves", SIGGRAPH 1985; the angle
//! and the sin(x)/x form follow pbrt-v4 (`Slerp`, `AngleBetween`, `SinXOverX` in
//! `util/math.h`), so small angles need no special branch.

use glam::DQuat;

/// sin(x)/x, exact 1 at x = 0 and accurate for every x (1 − x²/6 below √ε, where the
/// next term is below roundoff).
pub fn sin_x_over_x(x: f64) -> f64 {
    if 1.0 - x * x == 1.0 {
        1.0
    } else {
        x.sin() / x
    }
}

/// The 4D angle between unit quaternions, 2·asin(|q₁ − q₀|/2) when q₀·q₁ ≥ 0 and
/// π − 2·asin(|q₁ + q₀|/2) otherwise: accurate at 0 and at π, where acos(dot) is not.
pub fn angle_between(q0: DQuat, q1: DQuat) -> f64 {
    if q0.dot(q1) < 0.0 {
        std::f64::consts::PI - 2.0 * safe_asin((q0 + q1).length() / 2.0)
    } else {
        2.0 * safe_asin((q1 - q0).length() / 2.0)
    }
}

fn safe_asin(x: f64) -> f64 {
    x.clamp(-1.0, 1.0).asin()
}

/// The canonical sign of a rotation quaternion: w > 0, or for w = 0 the first nonzero of
/// x, y, z positive. q and −q are the same rotation; this choice makes the shortest-arc
/// tie-break of [`slerp`] a function of the matrices alone.
pub fn canonical(q: DQuat) -> DQuat {
    let first = [q.w, q.x, q.y, q.z]
        .into_iter()
        .find(|&c| c != 0.0)
        .unwrap_or(1.0);
    if first < 0.0 {
        -q
    } else {
        q
    }
}

/// Slerp on the shortest arc: q₁ is negated when q₀·q₁ < 0 (strictly; at exactly 0,
/// a 180° relative turn, q₁ is kept as given, so with [`canonical`] keys the turn goes
/// toward B's canonical quaternion). With θ = [`angle_between`] (≤ π/2 after the flip):
/// q(s) = q₀·(1−s)·sinc((1−s)θ)/sinc θ + q₁·s·sinc(sθ)/sinc θ, normalised.
///
/// s = 0 returns q₀ and s = 1 returns (the possibly negated) q₁, up to the final
/// normalisation (one rounding).
pub fn slerp(q0: DQuat, q1: DQuat, s: f64) -> DQuat {
    let q1 = if q0.dot(q1) < 0.0 { -q1 } else { q1 };
    let theta = angle_between(q0, q1);
    let sinc = sin_x_over_x(theta);
    let a = (1.0 - s) * sin_x_over_x((1.0 - s) * theta) / sinc;
    let b = s * sin_x_over_x(s * theta) / sinc;
    (q0 * a + q1 * b).normalize()
}

#[cfg(test)]
mod tests {
    use super::*;
    use glam::DVec3;

    #[test]
    fn slerp_about_a_fixed_axis_is_linear_in_angle() {
        let axis = DVec3::new(1.0, 1.0, 0.0).normalize();
        for &theta in &[1e-6, 0.5, 3.0, 179.9f64.to_radians()] {
            let q0 = DQuat::IDENTITY;
            let q1 = DQuat::from_axis_angle(axis, theta);
            for &s in &[0.0, 0.25, 0.5, 0.9, 1.0] {
                let q = slerp(q0, q1, s);
                let want = DQuat::from_axis_angle(axis, s * theta);
                assert!((q - want).length() < 1e-14, "θ={theta} s={s}");
            }
        }
    }

    #[test]
    fn shortest_arc_and_tie_break() {
        // 270° about z is −90°: the shortest arc goes the other way.
        let q1 = DQuat::from_rotation_z(1.5 * std::f64::consts::PI);
        let mid = slerp(DQuat::IDENTITY, q1, 0.5);
        let want = DQuat::from_rotation_z(-0.25 * std::f64::consts::PI);
        assert!((mid - want).length() < 1e-14 || (mid + want).length() < 1e-14);
        // Exactly 180° (dot = 0): toward the given q1 = (0, 0, 1, 0)·… i.e. +90° at s = ½.
        let q1 = canonical(DQuat::from_xyzw(0.0, 0.0, -1.0, 0.0));
        assert_eq!(q1, DQuat::from_xyzw(0.0, 0.0, 1.0, 0.0));
        let mid = slerp(DQuat::IDENTITY, q1, 0.5);
        assert!((mid - DQuat::from_rotation_z(std::f64::consts::FRAC_PI_2)).length() < 1e-15);
    }

    #[test]
    fn angle_between_is_accurate_at_both_ends() {
        let q = DQuat::from_rotation_x(2e-9);
        assert!((angle_between(DQuat::IDENTITY, q) - 1e-9).abs() < 1e-22);
        assert!((sin_x_over_x(0.0) - 1.0).abs() == 0.0);
        assert!((sin_x_over_x(1e-9) - 1.0).abs() < 1e-17);
    }
}
