//! Unit dual quaternions, their logarithm and exponential, and screw interpolation.
//!
//! L. Kavan, S. Collins, C. O'Sullivan, J. Žára, "Dual quaternions for rigid
//! transformation blending", Tech. Rep. TCD-CS-2006-46, 2006, §3 (ScLERP):
//! ScLERP(q̂_A, q̂_B; s) = q̂_A (q̂_A* q̂_B)ˢ. The power is taken as exp(s·log) of the
//! relative motion, with log/exp written through the twist (ω, v) of se(3):
//! q̂ = exp(½(ω + εv)), rotation exp(\[ω\]×), translation J(ω)·v with
//! J = I + (1 − cos θ)/θ²·\[ω\]× + (θ − sin θ)/θ³·\[ω\]×² (Murray, Li, Sastry 1994, eq. 2.36).
//! Small angles use the series of the coefficients below [`SMALL_ANGLE`].

use glam::{DMat3, DQuat, DVec3};

use crate::slerp::sin_x_over_x;
use crate::tolerance::SMALL_ANGLE;

/// A unit dual quaternion q̂ = real + ε·dual, real = rotation, dual = ½·t·real.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DualQuat {
    /// The rotation quaternion.
    pub real: DQuat,
    /// ½·(0, t)·real.
    pub dual: DQuat,
}

/// A twist (ω, v) of se(3): rotation vector ω (angle |ω|, radians) and v = J(ω)⁻¹·t.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Twist {
    /// Rotation vector.
    pub omega: DVec3,
    /// Translational part.
    pub v: DVec3,
}

fn skew(w: DVec3) -> DMat3 {
    DMat3::from_cols(
        DVec3::new(0.0, w.z, -w.y),
        DVec3::new(-w.z, 0.0, w.x),
        DVec3::new(w.y, -w.x, 0.0),
    )
}

/// J(ω) = I + a·\[ω\]× + b·\[ω\]×², a = (1 − cos θ)/θ² = ½·sinc²(θ/2), b = (θ − sin θ)/θ³.
fn left_jacobian(w: DVec3) -> DMat3 {
    let theta = w.length();
    let a = 0.5 * sin_x_over_x(theta / 2.0).powi(2);
    let b = if theta < SMALL_ANGLE {
        let t2 = theta * theta;
        1.0 / 6.0 - t2 / 120.0 + t2 * t2 / 5040.0
    } else {
        (theta - theta.sin()) / (theta * theta * theta)
    };
    let k = skew(w);
    DMat3::IDENTITY + k * a + k * k * b
}

/// J(ω)⁻¹ = I − ½\[ω\]× + c·\[ω\]×², c = (1 − (θ/2)·cot(θ/2))/θ² (θ < 2π).
fn left_jacobian_inverse(w: DVec3) -> DMat3 {
    let theta = w.length();
    let c = if theta < SMALL_ANGLE {
        let t2 = theta * theta;
        1.0 / 12.0 + t2 / 720.0 + t2 * t2 / 30240.0
    } else {
        let h = theta / 2.0;
        (1.0 - h * h.cos() / h.sin()) / (theta * theta)
    };
    let k = skew(w);
    DMat3::IDENTITY - k * 0.5 + k * k * c
}

impl std::ops::Mul for DualQuat {
    type Output = DualQuat;
    /// The product (this motion after `o`): (a + εb)(c + εd) = ac + ε(ad + bc).
    fn mul(self, o: DualQuat) -> DualQuat {
        DualQuat {
            real: self.real * o.real,
            dual: self.real * o.dual + self.dual * o.real,
        }
    }
}

impl DualQuat {
    /// The identity motion.
    pub const IDENTITY: DualQuat = DualQuat {
        real: DQuat::IDENTITY,
        dual: DQuat::from_xyzw(0.0, 0.0, 0.0, 0.0),
    };

    /// The motion x ↦ R·x + t.
    pub fn from_rotation_translation(rotation: DQuat, translation: DVec3) -> Self {
        let t = DQuat::from_xyzw(translation.x, translation.y, translation.z, 0.0);
        DualQuat {
            real: rotation,
            dual: (t * rotation) * 0.5,
        }
    }

    /// The rotation.
    pub fn rotation(&self) -> DQuat {
        self.real
    }

    /// The translation t = 2·dual·real*.
    pub fn translation(&self) -> DVec3 {
        let t = (self.dual * self.real.conjugate()) * 2.0;
        DVec3::new(t.x, t.y, t.z)
    }

    /// The conjugate (real*, dual*): the inverse of a unit dual quaternion.
    pub fn conjugate(self) -> DualQuat {
        DualQuat {
            real: self.real.conjugate(),
            dual: self.dual.conjugate(),
        }
    }

    /// Negate both parts (the same motion; the other sheet of the double cover).
    pub fn negate(self) -> DualQuat {
        DualQuat {
            real: -self.real,
            dual: -self.dual,
        }
    }

    /// The twist of this motion (principal: rotation angle ≤ π when real.w ≥ 0).
    ///
    /// ω = 2·atan2(|r⃗|, w)·r⃗/|r⃗| (0 at the identity, accurate at small angles),
    /// v = J(ω)⁻¹·t. Finite for every unit input with real.w ≥ 0.
    pub fn log(&self) -> Twist {
        let r = self.real;
        let rv = DVec3::new(r.x, r.y, r.z);
        let n = rv.length();
        let omega = if n == 0.0 {
            DVec3::ZERO
        } else {
            rv * (2.0 * n.atan2(r.w) / n)
        };
        Twist {
            omega,
            v: left_jacobian_inverse(omega) * self.translation(),
        }
    }

    /// The motion of a twist: rotation (cos(θ/2), ½·sinc(θ/2)·ω), translation J(ω)·v.
    pub fn exp(twist: Twist) -> DualQuat {
        let theta = twist.omega.length();
        let xyz = twist.omega * (0.5 * sin_x_over_x(theta / 2.0));
        let real = DQuat::from_xyzw(xyz.x, xyz.y, xyz.z, (theta / 2.0).cos());
        DualQuat::from_rotation_translation(real, left_jacobian(twist.omega) * twist.v)
    }

    /// Screw interpolation on the shortest arc: b is negated when a.real·b.real < 0
    /// (at exactly 0 it is kept, as in [`crate::slerp::slerp`]), then
    /// a·exp(s·log(a*·b)). s = 0 gives a, s = 1 gives b (to roundoff).
    pub fn sclerp(a: DualQuat, b: DualQuat, s: f64) -> DualQuat {
        let b = if a.real.dot(b.real) < 0.0 {
            b.negate()
        } else {
            b
        };
        let tw = (a.conjugate() * b).log();
        a * DualQuat::exp(Twist {
            omega: tw.omega * s,
            v: tw.v * s,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn round_trip_and_jacobians() {
        for &theta in &[0.0, 1e-7, 0.04, 0.06, 1.0, 3.1] {
            let w = DVec3::new(0.3, -0.5, 0.8).normalize() * theta;
            let prod = left_jacobian(w) * left_jacobian_inverse(w);
            assert!(
                crate::linalg::frobenius3(&(prod - DMat3::IDENTITY)) < 1e-14,
                "θ={theta}"
            );
            let q = DualQuat::from_rotation_translation(
                DQuat::from_scaled_axis(w),
                DVec3::new(1.0, 2.0, -3.0),
            );
            let back = DualQuat::exp(q.log());
            assert!((back.real - q.real).length() < 1e-14);
            assert!((back.translation() - DVec3::new(1.0, 2.0, -3.0)).length() < 1e-13);
        }
    }

    #[test]
    fn screw_about_a_fixed_axis() {
        // Rotation about the z axis through (1, 0, 0) by 90°, with 2 units of slide
        // along it: at s the point (1, 0, 0) + (cos sθ … ) – checked on the origin.
        let theta = std::f64::consts::FRAC_PI_2;
        let axis_point = DVec3::new(1.0, 0.0, 0.0);
        let motion = |ang: f64, slide: f64| {
            let r = DQuat::from_rotation_z(ang);
            DualQuat::from_rotation_translation(r, axis_point - r * axis_point + DVec3::Z * slide)
        };
        let a = DualQuat::IDENTITY;
        let b = motion(theta, 2.0);
        for &s in &[0.25, 0.5, 0.75] {
            let m = DualQuat::sclerp(a, b, s);
            let want = motion(s * theta, 2.0 * s);
            assert!((m.real - want.real).length() < 1e-15);
            assert!(
                (m.translation() - want.translation()).length() < 1e-14,
                "s={s}"
            );
        }
    }
}
