//! Checks run for every scheme (a macro expands them per scheme), the closed forms of the
//! rigid schemes, the lab's two cases and the hard cases of issue 2.
//!
//! Expected values come from closed forms written here (Rodrigues' formula, straight
//! lines, lerps of known factors), never from the code under test.

use glam::{DMat3, DMat4, DVec3, DVec4};
use proptest::prelude::*;
use proptest::test_runner::RngSeed;

use crate::error::PathError;
use crate::lookat::LookAt;
use crate::path::{CameraPath, Key, Pose};
use crate::scheme::Scheme;

/// Rodrigues' formula R = I + sin θ·K + (1 − cos θ)·K², K = \[n\]×, written independently.
fn rodrigues(n: DVec3, theta: f64) -> DMat3 {
    let n = n.normalize();
    let k = DMat3::from_cols(
        DVec3::new(0.0, n.z, -n.y),
        DVec3::new(-n.z, 0.0, n.x),
        DVec3::new(n.y, -n.x, 0.0),
    );
    DMat3::IDENTITY + k * theta.sin() + k * k * (1.0 - theta.cos())
}

fn lin(m: &DMat4) -> DMat3 {
    DMat3::from_mat4(*m)
}

fn mkey(time: f64, m: DMat4) -> Key {
    Key {
        time,
        pose: Pose::Matrix(m),
        fov_deg: 40.0,
    }
}

/// A LookAt key with a 40° fov.
fn lkey(time: f64, eye: DVec3, look: DVec3, up: DVec3) -> Key {
    Key::look_at(time, eye, look, up, 40.0)
}

fn dist3(a: &DMat3, b: &DMat3) -> f64 {
    (0..3)
        .map(|j| (a.col(j) - b.col(j)).length_squared())
        .sum::<f64>()
        .sqrt()
}

fn orthogonality(m: &DMat4) -> f64 {
    let r = lin(m);
    dist3(&(r.transpose() * r), &DMat3::IDENTITY)
}

fn all_finite(path: &CameraPath) -> bool {
    let (t0, t1) = (path.start_time(), path.end_time());
    (0..=200).all(|i| {
        let t = t0 + (t1 - t0) * (i as f64 / 200.0);
        let s = path.sample(t);
        s.world_from_camera.is_finite() && s.fov_deg.is_finite()
    })
}

fn cfg(cases: u32, seed: u64) -> ProptestConfig {
    ProptestConfig {
        cases,
        failure_persistence: None,
        rng_seed: RngSeed::Fixed(seed),
        ..ProptestConfig::default()
    }
}

/// A random rigid key: rotation of at most 2.8 rad, translation in ±10.
fn arb_rigid() -> impl Strategy<Value = DMat4> {
    (
        prop::array::uniform3(-1.0f64..1.0),
        0.0f64..2.8,
        prop::array::uniform3(-10.0f64..10.0),
    )
        .prop_filter_map("axis", |(ax, ang, t)| {
            let n = DVec3::from_array(ax);
            (n.length() > 0.1)
                .then(|| DMat4::from_mat3_translation(rodrigues(n, ang), DVec3::from_array(t)))
        })
}

/// A random affine key: rigid times a symmetric positive-definite stretch.
fn arb_affine() -> impl Strategy<Value = DMat4> {
    (
        arb_rigid(),
        prop::array::uniform3(0.6f64..1.6),
        prop::array::uniform3(-0.2f64..0.2),
    )
        .prop_map(|(m, sc, sh)| {
            let s = DMat3::from_cols(
                DVec3::new(sc[0], sh[0], sh[1]),
                DVec3::new(sh[0], sc[1], sh[2]),
                DVec3::new(sh[1], sh[2], sc[2]),
            );
            DMat4::from_mat3_translation(lin(&m) * s, m.w_axis.truncate())
        })
}

/// The keys of a scheme: LookAt keys for lookat-lerp (its natural input), matrices else.
fn keys_for(scheme: Scheme, ms: &[DMat4]) -> Vec<Key> {
    ms.iter()
        .enumerate()
        .map(|(i, m)| {
            if scheme == Scheme::LookAtLerp {
                let l = LookAt::from_world_from_camera(m);
                lkey(i as f64, l.eye, l.eye + (l.look - l.eye) * 3.0, l.up)
            } else {
                mkey(i as f64, *m)
            }
        })
        .collect()
}

/// The checks every scheme must pass.
macro_rules! every_scheme {
    ($($name:ident => $scheme:expr),* $(,)?) => {$(
        mod $name {
            use super::*;
            const SCHEME: Scheme = $scheme;

            proptest! {
                #![proptest_config(cfg(64, 11))]
                #[test]
                fn endpoints_exact(a in arb_rigid(), b in arb_rigid(), c in arb_rigid()) {
                    let path = CameraPath::new(SCHEME, keys_for(SCHEME, &[a, b, c]));
                    if SCHEME == Scheme::LookAtLerp {
                        // A random pair may make lerped up ∥ view: then it must be refused
                        // with that reason.
                        if let Err(e) = &path {
                            prop_assert!(matches!(e.problem(), PathError::UpParallelToView { .. } | PathError::EyeEqualsLook), "{e}");
                            return Ok(());
                        }
                    }
                    let path = path.unwrap();
                    for (k, m) in path.keys().iter().zip(path.key_matrices()) {
                        prop_assert_eq!(path.world_from_camera(k.time), *m);
                    }
                    prop_assert!(all_finite(&path));
                }
            }

            proptest! {
                #![proptest_config(cfg(64, 12))]
                #[test]
                fn endpoints_exact_affine(a in arb_affine(), b in arb_affine()) {
                    if SCHEME == Scheme::LookAtLerp {
                        // Its endpoints are LookAt matrices, which drop scale and shear.
                        return Ok(());
                    }
                    let path = CameraPath::new(SCHEME, vec![mkey(0.0, a), mkey(1.0, b)]);
                    if let Err(e) = &path {
                        // Only the log-based schemes may refuse (an eigenvalue on the
                        // negative real axis of a stretched key).
                        prop_assert!(matches!(SCHEME, Scheme::Alexa | Scheme::AlexaLocal), "{e}");
                        prop_assert!(matches!(e.problem(), PathError::NoPrincipalLog { .. }), "{e}");
                        return Ok(());
                    }
                    let path = path.unwrap();
                    prop_assert_eq!(path.world_from_camera(0.0), a);
                    prop_assert_eq!(path.world_from_camera(1.0), b);
                    prop_assert!(all_finite(&path));
                }
            }

            #[test]
            fn affine_keys_endpoints_exact() {
                let a = DMat4::from_mat3_translation(DMat3::from_diagonal(DVec3::new(1.0, 2.0, 0.5)), DVec3::new(1.0, 0.0, 0.0));
                let sh = DMat3::from_cols(DVec3::X, DVec3::new(0.5, 1.0, 0.0), DVec3::Z);
                let b = DMat4::from_mat3_translation(rodrigues(DVec3::Y, 0.8) * sh, DVec3::new(0.0, 2.0, 0.0));
                let path = CameraPath::new(SCHEME, vec![mkey(0.0, a), mkey(1.0, b)]).unwrap();
                if SCHEME != Scheme::LookAtLerp {
                    assert_eq!(path.world_from_camera(0.0), a);
                    assert_eq!(path.world_from_camera(1.0), b);
                }
                assert!(all_finite(&path));
            }

            #[test]
            fn identical_keys_are_the_key_exactly() {
                let m = LookAt { eye: DVec3::new(1.0, 2.0, 3.0), look: DVec3::ZERO, up: DVec3::Y }.world_from_camera().unwrap();
                let path = CameraPath::new(SCHEME, vec![mkey(0.0, m), mkey(1.0, m), mkey(3.0, m)]).unwrap();
                assert!(path.is_static());
                for t in [-1.0, 0.0, 0.3, 1.0, 2.5, 3.0, 9.0] {
                    if SCHEME == Scheme::LookAtLerp {
                        assert!(dist3(&lin(&path.world_from_camera(t)), &lin(&m)) < 1e-15);
                    } else {
                        assert_eq!(path.world_from_camera(t), m, "t={t}");
                    }
                }
            }

            #[test]
            fn t_at_and_beyond_the_ends() {
                let a = DMat4::from_mat3_translation(rodrigues(DVec3::Y, 0.3), DVec3::new(0.0, 0.0, 5.0));
                let b = DMat4::from_mat3_translation(rodrigues(DVec3::X, -0.4), DVec3::new(2.0, 0.0, 5.0));
                let path = CameraPath::new(SCHEME, keys_for(SCHEME, &[a, b])).unwrap();
                let (first, last) = (path.world_from_camera(0.0), path.world_from_camera(1.0));
                for t in [-1.0, -1e300, f64::NEG_INFINITY, f64::NAN] {
                    assert_eq!(path.world_from_camera(t), first, "t={t}");
                }
                for t in [1.0, 1.0 + 1e-12, 1e300, f64::INFINITY] {
                    assert_eq!(path.world_from_camera(t), last, "t={t}");
                }
                assert_eq!(path.segment(f64::INFINITY), (0, 1.0));
                assert_eq!(path.start_time(), 0.0);
                assert_eq!(path.end_time(), 1.0);
            }

            #[test]
            fn keys_one_ulp_apart() {
                let a = DMat4::from_mat3_translation(rodrigues(DVec3::Y, 0.3), DVec3::new(0.0, 0.0, 5.0));
                let b = DMat4::from_mat3_translation(rodrigues(DVec3::Y, 0.5), DVec3::new(1.0, 0.0, 5.0));
                let t0 = 0.25f64;
                let t1 = f64::from_bits(t0.to_bits() + 1);
                let mut keys = keys_for(SCHEME, &[a, b]);
                keys[0].time = t0;
                keys[1].time = t1;
                let path = CameraPath::new(SCHEME, keys).unwrap();
                assert_eq!(path.world_from_camera(t0), path.key_matrices()[0]);
                assert_eq!(path.world_from_camera(t1), path.key_matrices()[1]);
                for t in [t0, t1, 0.0, 1.0] {
                    assert!(path.world_from_camera(t).is_finite());
                }
                assert_eq!(path.segment(t1), (0, 1.0));
                assert_eq!(path.segment(t0), (0, 0.0));
            }

            #[test]
            fn keys_out_of_order_or_at_one_time() {
                let a = DMat4::from_mat3_translation(DMat3::IDENTITY, DVec3::new(0.0, 0.0, 5.0));
                let b = DMat4::from_mat3_translation(rodrigues(DVec3::Y, 0.5), DVec3::new(1.0, 0.0, 5.0));
                for times in [[0.0, 1.0, 1.0], [0.0, 2.0, 1.0]] {
                    let mut keys = keys_for(SCHEME, &[a, b, a]);
                    for (k, t) in keys.iter_mut().zip(times) {
                        k.time = t;
                    }
                    let e = CameraPath::new(SCHEME, keys).unwrap_err();
                    assert_eq!(e.key(), Some(2));
                    assert!(matches!(e.problem(), PathError::TimeNotIncreasing { .. }), "{e}");
                }
            }

            #[test]
            fn bad_key_values_are_named() {
                let a = DMat4::from_mat3_translation(DMat3::IDENTITY, DVec3::new(0.0, 0.0, 5.0));
                assert_eq!(CameraPath::new(SCHEME, vec![]).unwrap_err(), PathError::NoKeys);
                let mut k = mkey(0.0, a);
                k.fov_deg = 180.0;
                let e = CameraPath::new(SCHEME, vec![mkey(-1.0, a), k]).unwrap_err();
                assert_eq!(e.key(), Some(1));
                assert!(matches!(e.problem(), PathError::FovOutOfRange { .. }));
                let mut nan = a;
                nan.w_axis.x = f64::NAN;
                let e = CameraPath::new(SCHEME, vec![mkey(0.0, nan)]).unwrap_err();
                assert!(matches!(e.problem(), PathError::NonFinite { .. }), "{e}");
                let mut proj = a;
                proj.z_axis.w = -1.0;
                let e = CameraPath::new(SCHEME, vec![mkey(0.0, proj)]).unwrap_err();
                assert!(matches!(e.problem(), PathError::NotAffine { .. }));
                let flat = DMat4::from_mat3_translation(DMat3::from_diagonal(DVec3::new(1.0, 1.0, 0.0)), DVec3::ZERO);
                let e = CameraPath::new(SCHEME, vec![mkey(0.0, a), mkey(1.0, flat)]).unwrap_err();
                assert_eq!(e.key(), Some(1));
                assert!(matches!(e.problem(), PathError::Singular { .. }), "{e}");
                let mut t = mkey(f64::INFINITY, a);
                t.fov_deg = 30.0;
                assert!(matches!(CameraPath::new(SCHEME, vec![t]).unwrap_err().problem(), PathError::NonFinite { .. }));
                // A single key is a static camera.
                let one = CameraPath::new(SCHEME, vec![mkey(3.0, a)]).unwrap();
                assert!(one.is_static());
                assert_eq!(one.segment(10.0), (0, 0.0));
            }

            #[test]
            fn lookat_up_parallel_and_eye_equals_look() {
                let e = DVec3::new(0.0, 0.0, 5.0);
                let good = lkey(0.0, e, DVec3::ZERO, DVec3::Y);
                let up_par = lkey(1.0, e, DVec3::ZERO, DVec3::new(0.0, 0.0, -2.0));
                let err = CameraPath::new(SCHEME, vec![good, up_par]).unwrap_err();
                assert_eq!(err.key(), Some(1));
                assert!(matches!(err.problem(), PathError::UpParallelToView { .. }), "{err}");
                let same = lkey(1.0, e, e, DVec3::Y);
                let err = CameraPath::new(SCHEME, vec![good, same]).unwrap_err();
                assert_eq!(err.problem(), &PathError::EyeEqualsLook);
            }

            #[test]
            fn far_from_the_origin() {
                for d in [1e5, 1e7] {
                    let eye = DVec3::new(d, 0.3 * d, -0.7 * d);
                    let a = DMat4::from_mat3_translation(rodrigues(DVec3::Y, 0.2), eye);
                    let b = DMat4::from_mat3_translation(rodrigues(DVec3::Y, 0.2 + 10f64.to_radians()), eye + DVec3::new(1.0, 0.0, 0.0));
                    let path = CameraPath::new(SCHEME, keys_for(SCHEME, &[a, b])).unwrap();
                    assert!(all_finite(&path));
                    for s in [0.25, 0.5, 0.75] {
                        let m = path.world_from_camera(s);
                        if SCHEME != Scheme::MatrixLerp {
                            assert!(orthogonality(&m) < 1e-12, "d={d} s={s}: {:e}", orthogonality(&m));
                        }
                        if SCHEME != Scheme::Alexa {
                            // Every scheme but plain alexa moves the eye by ≤ the key offset.
                            assert!((m.w_axis.truncate() - eye).length() <= 1.0 + 1e-9 * d, "d={d}");
                        }
                    }
                }
            }
        }
    )*};
}

every_scheme! {
    matrix_lerp => Scheme::MatrixLerp,
    lookat_lerp => Scheme::LookAtLerp,
    trs_slerp => Scheme::TrsSlerp,
    alexa => Scheme::Alexa,
    alexa_local => Scheme::AlexaLocal,
    screw => Scheme::Screw,
    cubic => Scheme::Cubic,
}

/// The checks of the rigid schemes (trs-slerp, alexa, alexa-local, screw).
macro_rules! rigid_scheme {
    ($($name:ident => $scheme:expr, constant_speed: $speed:expr),* $(,)?) => {$(
        mod $name {
            use super::*;
            const SCHEME: Scheme = $scheme;

            proptest! {
                #![proptest_config(cfg(64, 21))]
                #[test]
                fn stays_rigid(a in arb_rigid(), b in arb_rigid(), s in 0.0f64..1.0) {
                    let path = CameraPath::new(SCHEME, vec![mkey(0.0, a), mkey(1.0, b)]).unwrap();
                    let m = path.world_from_camera(s);
                    prop_assert!(orthogonality(&m) <= 1e-12, "{:e}", orthogonality(&m));
                    prop_assert!((lin(&m).determinant() - 1.0).abs() <= 1e-12);
                    prop_assert_eq!(m.row(3), DVec4::W);
                }

                /// Rotation about a fixed axis at constant rate equals Rodrigues' formula.
                #[test]
                fn fixed_axis_is_rodrigues(
                    n in prop::array::uniform3(-1.0f64..1.0),
                    ta in -2.0f64..2.0,
                    dt in -2.5f64..2.5,
                    pa in prop::array::uniform3(-5.0f64..5.0),
                    pb in prop::array::uniform3(-5.0f64..5.0),
                    s in 0.0f64..1.0,
                ) {
                    let n = DVec3::from_array(n);
                    prop_assume!(n.length() > 0.1);
                    let tb = (ta + dt).clamp(-3.0, 3.0);
                    let a = DMat4::from_mat3_translation(rodrigues(n, ta), DVec3::from_array(pa));
                    let b = DMat4::from_mat3_translation(rodrigues(n, tb), DVec3::from_array(pb));
                    let path = CameraPath::new(SCHEME, vec![mkey(0.0, a), mkey(1.0, b)]).unwrap();
                    let got = lin(&path.world_from_camera(s));
                    let want = rodrigues(n, ta + s * (tb - ta));
                    prop_assert!(dist3(&got, &want) <= 1e-11, "{:e}", dist3(&got, &want));
                }
            }

            proptest! {
                #![proptest_config(cfg(if $speed { 64 } else { 0 }, 31))]
                /// The rotation angle from A grows at constant speed: ∠(R(0), R(s)) = s·∠(A, B).
                #[test]
                fn constant_angular_speed(a in arb_rigid(), b in arb_rigid(), s in 0.0f64..1.0) {
                    let (ra, rb) = (lin(&a), lin(&b));
                    let total = (((ra.transpose() * rb).to_cols_array()[0] + (ra.transpose() * rb).y_axis.y + (ra.transpose() * rb).z_axis.z - 1.0) / 2.0).clamp(-1.0, 1.0).acos();
                    prop_assume!(total < 3.0);
                    let path = CameraPath::new(SCHEME, vec![mkey(0.0, a), mkey(1.0, b)]).unwrap();
                    let rs = lin(&path.world_from_camera(s));
                    let rel = ra.transpose() * rs;
                    let ang = ((rel.x_axis.x + rel.y_axis.y + rel.z_axis.z - 1.0) / 2.0).clamp(-1.0, 1.0).acos();
                    prop_assert!((ang - s * total).abs() <= 1e-7, "{ang} vs {}", s * total);
                }
            }

            /// Identity to a half turn about y (a camera turning to look down world +z):
            /// every rigid scheme but alexa gives Rodrigues(+y, s·180°) (tie-break: toward
            /// B's canonical quaternion (0, 1, 0, 0)); alexa refuses key 1.
            #[test]
            fn half_turn_between_and_in_keys() {
                let eye = DVec3::new(0.0, 1.0, 0.0);
                let a = lkey(0.0, eye, eye + DVec3::new(0.0, 0.0, -1.0), DVec3::Y);
                let b = lkey(1.0, eye, eye + DVec3::new(0.0, 0.0, 1.0), DVec3::Y);
                let path = CameraPath::new(SCHEME, vec![a, b]);
                if SCHEME == Scheme::Alexa {
                    let e = path.unwrap_err();
                    assert_eq!(e.key(), Some(1));
                    assert!(matches!(e.problem(), PathError::NoPrincipalLog { .. }), "{e}");
                    return;
                }
                let path = path.unwrap();
                for s in [0.25, 0.5, 0.75] {
                    let m = path.world_from_camera(s);
                    assert!(dist3(&lin(&m), &rodrigues(DVec3::Y, s * std::f64::consts::PI)) < 1e-12, "s={s}");
                    assert!((m.w_axis.truncate() - eye).length() < 1e-12);
                }
            }

            #[test]
            fn turn_of_179_9_degrees() {
                let th = 179.9f64.to_radians();
                let a = DMat4::from_mat3_translation(DMat3::IDENTITY, DVec3::ZERO);
                let b = DMat4::from_mat3_translation(rodrigues(DVec3::Y, th), DVec3::ZERO);
                let path = CameraPath::new(SCHEME, vec![mkey(0.0, a), mkey(1.0, b)]).unwrap();
                for s in [0.1, 0.5, 0.9] {
                    let got = lin(&path.world_from_camera(s));
                    let tol = if SCHEME == Scheme::Alexa { 1e-8 } else { 1e-12 };
                    assert!(dist3(&got, &rodrigues(DVec3::Y, s * th)) < tol, "s={s}: {:e}", dist3(&got, &rodrigues(DVec3::Y, s * th)));
                }
            }

            #[test]
            fn rotations_of_1e_6_rad() {
                let a = DMat4::from_mat3_translation(DMat3::IDENTITY, DVec3::new(0.0, 0.0, 3.0));
                let b = DMat4::from_mat3_translation(rodrigues(DVec3::X, 1e-6), DVec3::new(0.0, 0.0, 3.0));
                let path = CameraPath::new(SCHEME, vec![mkey(0.0, a), mkey(1.0, b)]).unwrap();
                let r = lin(&path.world_from_camera(0.5));
                // The rotation angle from the skew part, sin θ = (R₂₁ − R₁₂)/2 about x.
                let ang = (r.y_axis.z - r.z_axis.y) / 2.0;
                assert!((ang - 0.5e-6).abs() <= 1e-6 * 0.5e-6, "{ang:e}");
                assert!(dist3(&r, &rodrigues(DVec3::X, 0.5e-6)) < 1e-15);
            }

            #[test]
            fn spin_of_360_degrees_in_four_keys() {
                let third = 2.0 * std::f64::consts::PI / 3.0;
                let keys: Vec<Key> = (0..4).map(|i| mkey(i as f64, DMat4::from_mat3_translation(rodrigues(DVec3::Z, third * i as f64), DVec3::ZERO))).collect();
                let path = CameraPath::new(SCHEME, keys).unwrap();
                for i in 0..=30 {
                    let t = i as f64 / 10.0;
                    let got = lin(&path.world_from_camera(t));
                    let want = if SCHEME == Scheme::Alexa && t > 1.0 && t < 2.0 {
                        // Principal logs: +120° to −120° (= 240°) passes through 0°.
                        rodrigues(DVec3::Z, third * (1.0 - 2.0 * (t - 1.0)))
                    } else {
                        rodrigues(DVec3::Z, third * t)
                    };
                    assert!(dist3(&got, &want) < 1e-11, "t={t}: {:e}", dist3(&got, &want));
                }
            }

            #[test]
            fn reflection_is_refused() {
                let a = DMat4::from_mat3_translation(DMat3::IDENTITY, DVec3::ZERO);
                let mirror = DMat4::from_mat3_translation(DMat3::from_diagonal(DVec3::new(-1.0, 1.0, 1.0)), DVec3::ZERO);
                let e = CameraPath::new(SCHEME, vec![mkey(0.0, a), mkey(1.0, mirror)]).unwrap_err();
                assert_eq!(e.key(), Some(1));
                assert!(matches!(e.problem(), PathError::Reflection { .. }), "{e}");
            }
        }
    )*};
}

rigid_scheme! {
    rigid_trs_slerp => Scheme::TrsSlerp, constant_speed: true,
    rigid_alexa => Scheme::Alexa, constant_speed: false,
    rigid_alexa_local => Scheme::AlexaLocal, constant_speed: false,
    rigid_screw => Scheme::Screw, constant_speed: true,
    rigid_cubic => Scheme::Cubic, constant_speed: true,
}

/// The lab's shift: eye (1,1,8) → (5,1,8), look (0,0,0), up (0,1,0): lookat-lerp moves
/// the eye on the straight line.
#[test]
fn lab_shift_lookat_lerp_eye_on_the_line() {
    let keys = vec![
        lkey(0.0, DVec3::new(1.0, 1.0, 8.0), DVec3::ZERO, DVec3::Y),
        lkey(1.0, DVec3::new(5.0, 1.0, 8.0), DVec3::ZERO, DVec3::Y),
    ];
    let path = CameraPath::new(Scheme::LookAtLerp, keys).unwrap();
    for i in 0..=20 {
        let s = i as f64 / 20.0;
        let eye = path.world_from_camera(s).w_axis.truncate();
        assert!(
            (eye - DVec3::new(1.0 + 4.0 * s, 1.0, 8.0)).length() < 1e-15,
            "s={s}"
        );
        // And it looks at the origin.
        let view = -path.world_from_camera(s).z_axis.truncate();
        assert!(view.cross(-eye).length() / eye.length() < 1e-15);
    }
}

/// The lab's roll: up (0,1,0) → (1,0,0): matrix-lerp loses rigidity mid-shutter,
/// trs-slerp keeps it.
#[test]
fn lab_roll_matrix_lerp_shrinks_trs_slerp_keeps_rigid() {
    let eye = DVec3::new(1.0, 1.0, 8.0);
    let keys = vec![
        lkey(0.0, eye, DVec3::ZERO, DVec3::Y),
        lkey(1.0, eye, DVec3::ZERO, DVec3::X),
    ];
    let ml = CameraPath::new(Scheme::MatrixLerp, keys.clone()).unwrap();
    let det = lin(&ml.world_from_camera(0.5)).determinant();
    assert!(det < 0.75, "matrix-lerp det {det}");
    let ts = CameraPath::new(Scheme::TrsSlerp, keys).unwrap();
    for s in [0.25, 0.5, 0.75] {
        let m = ts.world_from_camera(s);
        assert!((lin(&m).determinant() - 1.0).abs() < 1e-14);
        assert!(orthogonality(&m) < 1e-14);
    }
}

#[test]
fn matrix_lerp_and_lookat_lerp_accept_reflections() {
    let a = DMat4::from_mat3_translation(DMat3::IDENTITY, DVec3::ZERO);
    let mirror = DMat4::from_mat3_translation(
        DMat3::from_diagonal(DVec3::new(-1.0, 1.0, 1.0)),
        DVec3::ZERO,
    );
    for s in [Scheme::MatrixLerp, Scheme::LookAtLerp] {
        let p = CameraPath::new(s, vec![mkey(0.0, a), mkey(1.0, mirror)]).unwrap();
        assert!(all_finite(&p));
    }
}

/// Non-uniform scale with rotation: trs-slerp, screw and (on two keys) cubic give
/// slerp(R)·lerp(S) of the known factors.
#[test]
fn nonuniform_scale_with_rotation() {
    let (sa, sb) = (
        DMat3::from_diagonal(DVec3::new(1.0, 2.0, 0.5)),
        DMat3::from_diagonal(DVec3::new(3.0, 1.0, 1.0)),
    );
    let n = DVec3::new(1.0, 1.0, 0.0);
    let a = DMat4::from_mat3_translation(rodrigues(n, 0.2) * sa, DVec3::ZERO);
    let b = DMat4::from_mat3_translation(rodrigues(n, 1.4) * sb, DVec3::ZERO);
    for scheme in [Scheme::TrsSlerp, Scheme::Screw, Scheme::Cubic] {
        let p = CameraPath::new(scheme, vec![mkey(0.0, a), mkey(1.0, b)]).unwrap();
        for s in [0.3, 0.5, 0.8] {
            let want = rodrigues(n, 0.2 + 1.2 * s) * (sa * (1.0 - s) + sb * s);
            assert!(
                dist3(&lin(&p.world_from_camera(s)), &want) < 1e-12,
                "{scheme} s={s}"
            );
        }
    }
    for scheme in [
        Scheme::Alexa,
        Scheme::AlexaLocal,
        Scheme::MatrixLerp,
        Scheme::LookAtLerp,
    ] {
        let p = CameraPath::new(scheme, vec![mkey(0.0, a), mkey(1.0, b)]).unwrap();
        assert!(all_finite(&p), "{scheme}");
    }
}

/// Shear: rotation-based schemes stay orientation-preserving and finite.
#[test]
fn shear_keys() {
    let sh = DMat3::from_cols(
        DVec3::X,
        DVec3::new(0.9, 1.0, 0.0),
        DVec3::new(0.0, -0.4, 1.0),
    );
    let a = DMat4::from_mat3_translation(sh, DVec3::ZERO);
    let b = DMat4::from_mat3_translation(
        rodrigues(DVec3::Z, 1.0) * sh.transpose(),
        DVec3::new(1.0, 2.0, 3.0),
    );
    for scheme in Scheme::ALL {
        let p = CameraPath::new(scheme, vec![mkey(0.0, a), mkey(1.0, b)]).unwrap();
        assert!(all_finite(&p), "{scheme}");
        for s in [0.25, 0.5, 0.75] {
            assert!(lin(&p.world_from_camera(s)).determinant() > 0.0, "{scheme}");
        }
    }
}

/// lookat-lerp refuses a segment whose lerped up turns parallel to the view, or whose
/// lerped eye meets the lerped look, although both keys are valid.
#[test]
fn lookat_lerp_degenerate_inside_a_segment() {
    let e = DVec3::new(0.0, 0.0, 5.0);
    let a = lkey(0.0, e, DVec3::ZERO, DVec3::new(1.0, 0.0, -1.0));
    let b = lkey(1.0, e, DVec3::ZERO, DVec3::new(-1.0, 0.0, -1.0));
    let err = CameraPath::new(Scheme::LookAtLerp, vec![a, b]).unwrap_err();
    assert_eq!(err.segment(), Some(0));
    assert!(
        matches!(err.problem(), PathError::UpParallelToView { .. }),
        "{err}"
    );
    // The other schemes take the same keys (their matrices are fine).
    assert!(CameraPath::new(Scheme::TrsSlerp, vec![a, b]).is_ok());
    let a = lkey(0.0, DVec3::new(0.0, 0.0, 1.0), DVec3::ZERO, DVec3::Y);
    let b = lkey(1.0, DVec3::new(0.0, 0.0, -1.0), DVec3::ZERO, DVec3::Y);
    let err = CameraPath::new(Scheme::LookAtLerp, vec![a, b]).unwrap_err();
    assert_eq!(err.segment(), Some(0));
    assert_eq!(err.problem(), &PathError::EyeEqualsLook);
}

/// alexa-local takes a camera looking down world +z (a 180° key) that alexa refuses.
#[test]
fn alexa_local_takes_a_camera_looking_down_plus_z() {
    let eye = DVec3::new(0.0, 0.0, -5.0);
    let a = lkey(0.0, eye, eye + DVec3::new(0.2, 0.0, 1.0), DVec3::Y);
    let b = lkey(1.0, eye, eye + DVec3::new(0.0, 0.0, 1.0), DVec3::Y);
    let e = CameraPath::new(Scheme::Alexa, vec![a, b]).unwrap_err();
    assert_eq!(e.key(), Some(1));
    let p = CameraPath::new(Scheme::AlexaLocal, vec![a, b]).unwrap();
    let turn = 0.2f64.atan();
    for s in [0.0, 0.5, 1.0] {
        // Looking down +z, turned about y by (1 − s)·atan(0.2) toward +x.
        let want = rodrigues(DVec3::Y, std::f64::consts::PI + (1.0 - s) * turn);
        assert!(dist3(&lin(&p.world_from_camera(s)), &want) < 1e-12, "s={s}");
    }
}

#[test]
fn fov_is_lerped_in_s() {
    let a = DMat4::from_mat3_translation(DMat3::IDENTITY, DVec3::ZERO);
    let mut k0 = mkey(0.0, a);
    k0.fov_deg = 30.0;
    let mut k1 = mkey(2.0, a);
    k1.fov_deg = 60.0;
    let p = CameraPath::new(Scheme::TrsSlerp, vec![k0, k1]).unwrap();
    assert_eq!(p.sample(0.5).fov_deg, 30.0 * 0.75 + 60.0 * 0.25);
    assert_eq!(p.sample(-1.0).fov_deg, 30.0);
    assert_eq!(p.sample(3.0).fov_deg, 60.0);
    assert!(!p.is_static());
}

/// The checks of `cubic` alone: C1 at keys, closed forms through many keys.
#[path = "tests_cubic.rs"]
mod cubic_paths;
