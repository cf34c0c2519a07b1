//! Strategies shared by the property tests.

use glam::{DMat3, DMat4, DVec3};
use proptest::prelude::*;

/// Random affine matrices R·S + t (rotations up to 2.8 rad, symmetric stretch with shear,
/// det S > 0.1) that have a real principal log and square root: no eigenvalue of the
/// 3×3 part on (−∞, 0].
pub fn arb_affine() -> impl Strategy<Value = DMat4> {
    (
        prop::array::uniform3(-1.0f64..1.0),
        0.0f64..2.8,
        prop::array::uniform3(0.5f64..2.0),
        prop::array::uniform3(-10.0f64..10.0),
        prop::array::uniform3(-0.3f64..0.3),
    )
        .prop_filter_map("axis", |(ax, ang, sc, t, sh)| {
            let axis = DVec3::from_array(ax).try_normalize()?;
            let s = DMat3::from_cols(
                DVec3::new(sc[0], sh[0], sh[1]),
                DVec3::new(sh[0], sc[1], sh[2]),
                DVec3::new(sh[1], sh[2], sc[2]),
            );
            if s.determinant() <= 0.1 {
                return None;
            }
            let m = DMat4::from_mat3_translation(
                DMat3::from_axis_angle(axis, ang) * s,
                DVec3::from_array(t),
            );
            crate::linalg::check_principal(&DMat3::from_mat4(m))
                .ok()
                .map(|_| m)
        })
}

/// \[w\]×, the cross-product matrix (w × x = \[w\]×·x), written independently of glam.
pub fn skew(w: DVec3) -> DMat3 {
    DMat3::from_cols(
        DVec3::new(0.0, w.z, -w.y),
        DVec3::new(-w.z, 0.0, w.x),
        DVec3::new(w.y, -w.x, 0.0),
    )
}

/// Rodrigues' formula R(n, θ) = I + sin θ·K + (1 − cos θ)·K², K = \[n\]× (n unit).
pub fn rodrigues(n: DVec3, theta: f64) -> DMat3 {
    let k = skew(n);
    DMat3::IDENTITY + k * theta.sin() + k * k * (1.0 - theta.cos())
}

/// Unit axes from a fixed-seed generator (PCG-style LCG), none near x, y or z.
pub fn generic_axes(count: usize, seed: u64) -> Vec<DVec3> {
    let mut state = seed;
    let mut next = move || {
        state = state
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        ((state >> 11) as f64) / (1u64 << 53) as f64 * 2.0 - 1.0
    };
    let mut axes = Vec::with_capacity(count);
    while axes.len() < count {
        let v = DVec3::new(next(), next(), next());
        let Some(n) = v.try_normalize() else { continue };
        if n.abs().max_element() < 0.95 && n.abs().min_element() > 0.05 {
            axes.push(n);
        }
    }
    axes
}

/// The sweep of issue 9: 178° to 180° − 2·HALF_TURN_MARGIN, dense near 180°.
pub fn near_half_turn_angles() -> Vec<f64> {
    let pi = std::f64::consts::PI;
    let mut a: Vec<f64> = [178.0, 178.5, 179.0, 179.5, 179.9, 179.99, 179.999, 179.9999]
        .iter()
        .map(|d: &f64| d.to_radians())
        .collect();
    a.extend([1e-4, 1e-5, 3e-6, 2e-6].iter().map(|m| pi - m));
    a
}
