//! The f32 helpers of `shaders/camera.wgsl` (LookAt, slerp, quaternion to matrix, the key
//! segment), in the shader's order of operations so that they round as it does.

use glam::{Mat3, Mat4, Vec3, Vec4};

/// The affine matrix with 3×3 part `rs` and translation `t`.
pub fn trs(rs: Mat3, t: Vec3) -> Mat4 {
    Mat4::from_cols(
        rs.x_axis.extend(0.0),
        rs.y_axis.extend(0.0),
        rs.z_axis.extend(0.0),
        t.extend(1.0),
    )
}

/// look_at of camera.wgsl: d = normalize(look − eye), r = normalize(d × up), u = r × d;
/// columns r, u, −d, eye.
pub fn look_at(eye: Vec3, look: Vec3, up: Vec3) -> Mat4 {
    let d = (look - eye).normalize();
    let r = d.cross(up).normalize();
    let u = r.cross(d);
    Mat4::from_cols(
        r.extend(0.0),
        u.extend(0.0),
        (-d).extend(0.0),
        eye.extend(1.0),
    )
}

/// sin(x)/x, 1 where x² vanishes against 1.
pub fn sin_x_over_x(x: f32) -> f32 {
    if 1.0 + x * x == 1.0 {
        1.0
    } else {
        x.sin() / x
    }
}

/// slerp of camera.wgsl (pbrt-v4 Slerp: θ = 2·asin(|q₁ − q₀|/2), sin(x)/x weights).
/// s = 0 gives q0, s = 1 gives q1.
pub fn slerp(s: f32, q0: Vec4, q1: Vec4) -> Vec4 {
    let theta = if q0.dot(q1) < 0.0 {
        std::f32::consts::PI - 2.0 * ((q0 + q1).length() / 2.0).clamp(-1.0, 1.0).asin()
    } else {
        2.0 * ((q1 - q0).length() / 2.0).clamp(-1.0, 1.0).asin()
    };
    let sto = sin_x_over_x(theta);
    let q = q0 * (1.0 - s) * sin_x_over_x((1.0 - s) * theta) / sto
        + q1 * s * sin_x_over_x(s * theta) / sto;
    q.normalize()
}

/// quat_to_mat3 of camera.wgsl; q = (x, y, z, w).
pub fn quat_to_mat3(q: Vec4) -> Mat3 {
    let (x2, y2, z2) = (q.x + q.x, q.y + q.y, q.z + q.z);
    let (xx, xy, xz) = (q.x * x2, q.x * y2, q.x * z2);
    let (yy, yz, zz) = (q.y * y2, q.y * z2, q.z * z2);
    let (wx, wy, wz) = (q.w * x2, q.w * y2, q.w * z2);
    Mat3::from_cols(
        Vec3::new(1.0 - (yy + zz), xy + wz, xz - wy),
        Vec3::new(xy - wz, 1.0 - (xx + zz), yz + wx),
        Vec3::new(xz + wy, yz - wx, 1.0 - (xx + yy)),
    )
}

/// key_segment of camera.wgsl: the segment i holding key time `t` among `n` keys whose
/// times `time(i)` increase, and the local parameter s = (t − tᵢ)/(tᵢ₊₁ − tᵢ); before the
/// first key (0, 0), after the last (n − 2, 1), and (0, 0) for a single key.
pub fn key_segment(n: usize, time: impl Fn(usize) -> f32, t: f32) -> (usize, f32) {
    if n == 1 || t <= time(0) {
        return (0, 0.0);
    }
    if t >= time(n - 1) {
        return (n - 2, 1.0);
    }
    let mut i = 0;
    while !(i + 2 >= n || time(i + 1) > t) {
        i += 1;
    }
    let (t0, t1) = (time(i), time(i + 1));
    (i, (t - t0) / (t1 - t0))
}
