//! `cubic` through many keys, against closed forms: keys passed exactly, C1 at keys
//! (measured by one-sided finite differences, against trs-slerp's kink), lines, parabolas
//! and constant-speed spins through a 180° key reproduced, random keys without NaN or
//! flips.

use glam::{DMat3, DMat4, DQuat, DVec3};
use proptest::prelude::*;

use super::{cfg, dist3, lin, lkey, mkey, orthogonality, rodrigues};
use crate::path::{CameraPath, Key};
use crate::scheme::cubic::quat_log;
use crate::scheme::Scheme;

/// Five LookAt keys of a camera circling and rising, at uneven times.
fn five_keys() -> Vec<Key> {
    let times = [0.0, 0.4, 1.1, 1.5, 2.6];
    times
        .iter()
        .enumerate()
        .map(|(i, &t)| {
            let a = 0.6 * i as f64;
            let eye = DVec3::new(8.0 * a.cos(), 1.0 + 0.5 * i as f64, 8.0 * a.sin());
            lkey(t, eye, DVec3::new(0.0, 0.2 * i as f64, 0.0), DVec3::Y)
        })
        .collect()
}

/// The body-frame angular velocity between t and t + dt, log(R(t)ᵀ·R(t + dt))/dt.
fn angular_velocity(path: &CameraPath, t: f64, dt: f64) -> DVec3 {
    let r0 = lin(&path.world_from_camera(t));
    let r1 = lin(&path.world_from_camera(t + dt));
    let q = DQuat::from_mat3(&(r0.transpose() * r1));
    let q = if q.w < 0.0 { -q } else { q };
    quat_log(q) / dt
}

/// Jumps of the eye velocity and of the angular velocity at each inner key, from one-sided
/// differences of step `eps` on either side.
fn jumps(path: &CameraPath, eps: f64) -> Vec<(f64, f64)> {
    let keys = path.keys();
    keys[1..keys.len() - 1]
        .iter()
        .map(|k| {
            let t = k.time;
            let eye = |t: f64| path.world_from_camera(t).w_axis.truncate();
            let v_after = (eye(t + eps) - eye(t)) / eps;
            let v_before = (eye(t) - eye(t - eps)) / eps;
            // Angular velocity before the key, in the key's body frame (the rotation over
            // [t − eps, t] has the same axis in both frames).
            let w_after = angular_velocity(path, t, eps);
            let w_before = angular_velocity(path, t - eps, eps);
            ((v_after - v_before).length(), (w_after - w_before).length())
        })
        .collect()
}

#[test]
fn passes_through_every_key_exactly_and_continuously() {
    let path = CameraPath::new(Scheme::Cubic, five_keys()).unwrap();
    for (k, m) in path.keys().iter().zip(path.key_matrices()) {
        assert_eq!(path.world_from_camera(k.time), *m);
        // The curves themselves meet the key, from both sides.
        for dt in [-1e-9, 1e-9] {
            let near = path.world_from_camera(k.time + dt);
            let d = dist3(&lin(&near), &lin(m)) + (near.w_axis - m.w_axis).length();
            assert!(d < 1e-7, "t={} dt={dt}: {d:e}", k.time);
        }
    }
}

/// C1: at the three inner keys of a 5-key path the velocity and angular-velocity jumps,
/// measured with one-sided differences of 1e-5, are O(eps) for cubic (≤ 1e-3 of
/// trs-slerp's, which are O(1)).
#[test]
fn velocity_and_angular_velocity_are_continuous_at_keys() {
    let eps = 1e-5;
    let cubic = jumps(&CameraPath::new(Scheme::Cubic, five_keys()).unwrap(), eps);
    let kinked = jumps(
        &CameraPath::new(Scheme::TrsSlerp, five_keys()).unwrap(),
        eps,
    );
    for (i, (c, k)) in cubic.iter().zip(&kinked).enumerate() {
        eprintln!(
            "key {}: eye-velocity jump cubic {:.2e} trs-slerp {:.2e}; angular {:.2e} vs {:.2e}",
            i + 1,
            c.0,
            k.0,
            c.1,
            k.1
        );
        assert!(k.0 > 0.5 && k.1 > 0.05, "the trs-slerp kink: {k:?}");
        assert!(
            c.0 < 1e-3 * k.0,
            "key {}: eye {:e} vs {:e}",
            i + 1,
            c.0,
            k.0
        );
        assert!(
            c.1 < 1e-3 * k.1,
            "key {}: angular {:e} vs {:e}",
            i + 1,
            c.1,
            k.1
        );
    }
}

/// Two keys: T and S lerped, R the constant-speed rotation (Rodrigues), written out.
#[test]
fn two_keys_are_the_closed_form_lerp_and_constant_speed_rotation() {
    let n = DVec3::new(1.0, -2.0, 0.5);
    let (sa, sb) = (
        DMat3::from_diagonal(DVec3::new(1.0, 2.0, 0.5)),
        DMat3::from_diagonal(DVec3::new(3.0, 1.0, 1.0)),
    );
    let (pa, pb) = (DVec3::new(1.0, 2.0, 3.0), DVec3::new(-4.0, 0.5, 9.0));
    let a = DMat4::from_mat3_translation(rodrigues(n, 0.3) * sa, pa);
    let b = DMat4::from_mat3_translation(rodrigues(n, 2.9) * sb, pb);
    let path = CameraPath::new(Scheme::Cubic, vec![mkey(1.0, a), mkey(3.0, b)]).unwrap();
    for i in 0..=10 {
        let s = i as f64 / 10.0;
        let m = path.world_from_camera(1.0 + 2.0 * s);
        let want = rodrigues(n, 0.3 + 2.6 * s) * (sa * (1.0 - s) + sb * s);
        assert!(dist3(&lin(&m), &want) < 1e-12, "s={s}");
        assert!(
            (m.w_axis.truncate() - pa.lerp(pb, s)).length() < 1e-13,
            "s={s}"
        );
    }
}

/// Keys of a parabola p(t) = a + b·t + c·t² at uneven times: the segments between inner
/// keys are the parabola exactly (the tangent rule is exact for quadratics); keys on a
/// line at constant speed give that line everywhere.
#[test]
fn parabola_between_inner_keys_and_line_everywhere() {
    let times = [0.0, 0.3, 1.0, 1.2, 2.5, 3.0];
    let (a, b, c) = (
        DVec3::new(1.0, 0.0, 5.0),
        DVec3::new(-2.0, 1.0, 0.5),
        DVec3::new(0.7, -0.3, 0.2),
    );
    let quad = |t: f64| a + b * t + c * t * t;
    let line = |t: f64| a + b * t;
    for (f, all) in [(&quad as &dyn Fn(f64) -> DVec3, false), (&line, true)] {
        let keys: Vec<Key> = times
            .iter()
            .map(|&t| mkey(t, DMat4::from_translation(f(t))))
            .collect();
        let path = CameraPath::new(Scheme::Cubic, keys).unwrap();
        let (lo, hi) = if all { (0.0, 3.0) } else { (0.3, 2.5) };
        for i in 0..=100 {
            let t = lo + (hi - lo) * i as f64 / 100.0;
            let got = path.world_from_camera(t).w_axis.truncate();
            assert!((got - f(t)).length() < 1e-12, "t={t}: {got} vs {}", f(t));
        }
    }
}

/// A turn about y at a constant π/2 rad/s over keys at uneven times, one of them at
/// exactly 180° (q ≈ (0, 1, 0, 0·…), whose canonical sign is a coin toss) and the last at
/// 360°: the path is Rodrigues(y, ω·t) throughout, so it never flips.
#[test]
fn constant_speed_spin_through_a_180_degree_key_at_uneven_times() {
    let omega = std::f64::consts::FRAC_PI_2;
    let times = [0.0, 0.7, 1.1, 2.0, 3.3, 4.0];
    let keys: Vec<Key> = times
        .iter()
        .map(|&t| {
            let m = DMat4::from_mat3_translation(rodrigues(DVec3::Y, omega * t), DVec3::ZERO);
            mkey(t, m)
        })
        .collect();
    let path = CameraPath::new(Scheme::Cubic, keys).unwrap();
    for i in 0..=200 {
        let t = 4.0 * i as f64 / 200.0;
        let got = lin(&path.world_from_camera(t));
        let d = dist3(&got, &rodrigues(DVec3::Y, omega * t));
        assert!(d < 1e-11, "t={t}: {d:e}");
    }
}

/// Random rigid keys with turns up to 2.8 rad each and times whose steps differ by up to
/// 4×.
fn arb_keys() -> impl Strategy<Value = Vec<Key>> {
    prop::collection::vec((super::arb_rigid(), 0.5f64..2.0), 3..7).prop_map(|ks| {
        let mut t = 0.0;
        ks.into_iter()
            .map(|(m, dt)| {
                t += dt;
                mkey(t, m)
            })
            .collect()
    })
}

proptest! {
    #![proptest_config(cfg(48, 41))]
    /// No NaN, rigid throughout, and no flip: with turns ≤ π between keys and steps
    /// within 4×, the rotation moves less than 0.05 rad between samples 1/1000 of a
    /// segment apart (its angular speed in s is at most 3|ω₁| + 1.5|ω₂| + 3|ω₃| ≤ 30).
    #[test]
    fn random_keys_no_nan_no_flip(keys in arb_keys()) {
        let path = CameraPath::new(Scheme::Cubic, keys).unwrap();
        let times: Vec<f64> = path.keys().iter().map(|k| k.time).collect();
        for w in times.windows(2) {
            let mut prev = lin(&path.world_from_camera(w[0]));
            for j in 1..=1000 {
                let m = path.world_from_camera(w[0] + (w[1] - w[0]) * j as f64 / 1000.0);
                prop_assert!(m.is_finite());
                prop_assert!(orthogonality(&m) < 1e-12, "{:e}", orthogonality(&m));
                let r = lin(&m);
                let step = DQuat::from_mat3(&(prev.transpose() * r));
                let ang = quat_log(if step.w < 0.0 { -step } else { step }).length();
                prop_assert!(ang < 0.05, "t={} step {ang}", w[0]);
                prev = r;
            }
        }
    }
}
