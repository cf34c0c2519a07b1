//! Motion bounds hold (issue 10): for random keyed objects under every scheme, at many
//! random times, every transformed vertex (the box's corners and random inner points)
//! lies inside the bound — [`MotionBounds::from_table`] for the object placed by a
//! `nearest` or `linear` table lookup, [`MotionBounds::exact`] for the f64 path itself
//! where a proof exists (`matrix-lerp`, `lookat-lerp`, `trs-slerp`).

use proptest::prelude::*;
use shutter_core::glam::{DMat4, DQuat, DVec3};
use shutter_core::{Aabb, CameraTable, Lookup, MotionBounds, Scheme, TransformKey, TransformPath};

/// Room for rounding: the bound and the point are computed by different f64 sums.
fn inside(b: &Aabb, p: DVec3) -> bool {
    let tol = 1e-12 * (1.0 + b.min.abs().max_element().max(b.max.abs().max_element()));
    b.grown(tol).contains(p)
}

fn key_strategy() -> impl Strategy<Value = (f64, [f64; 3], [f64; 3], f64, [f64; 3])> {
    (
        0.05f64..1.0,
        prop::array::uniform3(0.3f64..3.0),
        prop::array::uniform3(-1.0f64..1.0),
        -3.1f64..3.1,
        prop::array::uniform3(-20.0f64..20.0),
    )
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 512, ..ProptestConfig::default() })]

    #[test]
    fn every_vertex_lies_inside_the_motion_bound(
        raw_keys in prop::collection::vec(key_strategy(), 2..5),
        scheme_index in 0usize..Scheme::ALL.len(),
        box_lo in prop::array::uniform3(-2.0f64..0.0),
        box_size in prop::array::uniform3(0.01f64..4.0),
        shutter in (-0.5f64..1.5, 0.0f64..3.0),
        n in 1usize..40,
        times in prop::collection::vec(0.0f64..1.0, 16),
        inner in prop::collection::vec(prop::array::uniform3(0.0f64..1.0), 8),
    ) {
        let scheme = Scheme::ALL[scheme_index];
        let mut time = 0.0;
        let keys: Vec<TransformKey> = raw_keys
            .iter()
            .map(|(dt, s, axis, angle, t)| {
                time += dt;
                let axis = DVec3::from(*axis).try_normalize().unwrap_or(DVec3::Y);
                TransformKey {
                    time,
                    world_from_object: DMat4::from_scale_rotation_translation(
                        DVec3::from(*s),
                        DQuat::from_axis_angle(axis, *angle),
                        DVec3::from(*t),
                    ),
                }
            })
            .collect();
        // Keys a scheme refuses (alexa's half turns, lookat-lerp's degeneracies) are not
        // a path: nothing to bound.
        let Ok(path) = TransformPath::new(scheme, &keys) else { return Ok(()) };
        let lo = DVec3::from(box_lo);
        let object = Aabb { min: lo, max: lo + DVec3::from(box_size) };
        let (open, close) = (shutter.0, shutter.0 + shutter.1);
        let points: Vec<DVec3> = object
            .corners()
            .into_iter()
            .chain(inner.iter().map(|u| object.min + (object.max - object.min) * DVec3::from(*u)))
            .collect();
        let p = path.as_camera_path();
        let table = CameraTable::uniform(p, open, close, n);
        let matrices: Vec<DMat4> = table.entries().iter().map(|e| e.world_from_camera).collect();
        let from_table = MotionBounds::from_table(&matrices, &object);
        let exact = MotionBounds::exact(p, open, close, &object);
        for &x in &times {
            let t = open * (1.0 - x) + close * x;
            for lookup in [Lookup::Nearest, Lookup::Linear] {
                let m = table.lookup(p, lookup, t).world_from_camera;
                for q in &points {
                    let v = m.transform_point3(*q);
                    prop_assert!(inside(&from_table, v), "{scheme} {lookup} t={t}: {v} outside {from_table:?}");
                }
            }
            if let Some(b) = exact {
                let m = path.world_from_object(t);
                for q in &points {
                    let v = m.transform_point3(*q);
                    prop_assert!(inside(&b, v), "{scheme} exact t={t}: {v} outside {b:?}");
                }
            }
        }
        prop_assert_eq!(
            exact.is_some(),
            matches!(scheme, Scheme::MatrixLerp | Scheme::LookAtLerp | Scheme::TrsSlerp)
        );
    }
}
