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
