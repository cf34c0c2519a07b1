// The camera at a ray's time: shutter warp, table lookup (nearest, linear) or the exact
// in-shader evaluation of matrix-lerp, lookat-lerp and trs-slerp, then the camera ray.
// CPU twin: crates/render/src/camera.rs (same formulas in the same order).

struct CameraSample {
    world_from_camera: mat4x4<f32>,
    fov_deg: f32,
}

struct CameraRay {
    origin: vec3<f32>,
    direction: vec3<f32>,
}

// The shutter's time warp w(u) of the fraction u ∈ [0, 1] (shutter-core warp.rs).
fn warp_shutter(u: f32) -> f32 {
    switch camera.warp {
        case WARP_EASE_IN: { return u * u; }
        case WARP_EASE_OUT: { return 1.0 - (1.0 - u) * (1.0 - u); }
        case WARP_SMOOTHSTEP: { return u * u * (3.0 - 2.0 * u); }
        case WARP_BIAS: {
            if u <= 0.0 { return 0.0; }
            return pow(u, camera.warp_exponent);
        }
        default: { return u; }
    }
}

// The rolling shutter: image row y is sensor row k (y, or height − 1 − y bottom-up), which
// sees warped fraction w at shutter fraction k·row_delay + exposure·w (exactly w for a
// global shutter: row_delay = 0, exposure = 1).
fn row_fraction(y: u32, w: f32) -> f32 {
    let k = select(y, frame.height - 1u - y, camera.rows_bottom_up != 0u);
    return f32(k) * camera.row_delay + camera.exposure * w;
}

// Entry e's matrix, last row (0, 0, 0, 1) (layout.rs CameraEntry::matrix).
fn entry_matrix(e: CameraEntry) -> mat4x4<f32> {
    return mat4x4<f32>(
        vec4<f32>(e.packed0.xyz, 0.0),
        vec4<f32>(e.packed0.w, e.packed1.xy, 0.0),
        vec4<f32>(e.packed1.zw, e.packed2.x, 0.0),
        vec4<f32>(e.packed2.yzw, 1.0),
    );
}

// Entry i's fov: its own where the table's entries differ, else the one in CameraParams.
fn entry_fov(i: u32) -> f32 {
    if CAMERA_FOV_VARIES != 0u {
        return camera_fovs[i];
    }
    return camera.fov_deg;
}

fn table_entry(i: u32) -> CameraSample {
    return CameraSample(entry_matrix(camera_entries[i]), entry_fov(i));
}

// nearest: i = floor(x·(N−1) + ½).
fn lookup_nearest(x: f32) -> CameraSample {
    let n = camera.entry_count;
    let i = min(u32(floor(x * f32(n - 1u) + 0.5)), n - 1u);
    return table_entry(i);
}

// linear: i0 = min(floor(x·(N−1)), N−2), w = x·(N−1) − i0; a·(1−w) + b·w element-wise,
// on the packed entries (the twelve floats a ray uses). No branch for N = 1: then x·0 = 0,
// i0 = 0, w = 0 and b = a, and a·1 + a·0 = a exactly (the twin returns entry 0).
fn lookup_linear(x: f32) -> CameraSample {
    let n = camera.entry_count;
    let f = x * f32(n - 1u);
    let i0 = min(u32(floor(f)), max(n, 2u) - 2u);
    let w = f - f32(i0);
    let a = camera_entries[i0];
    let b = camera_entries[min(i0 + 1u, n - 1u)];
    let fa = entry_fov(i0);
    let fb = entry_fov(min(i0 + 1u, n - 1u));
    let blend = CameraEntry(
        a.packed0 * (1.0 - w) + b.packed0 * w,
        a.packed1 * (1.0 - w) + b.packed1 * w,
        a.packed2 * (1.0 - w) + b.packed2 * w,
    );
    return CameraSample(entry_matrix(blend), fa * (1.0 - w) + fb * w);
}

// The key segment holding t and the local parameter s (shutter-core CameraPath::segment).
fn key_segment(t: f32) -> vec2<f32> {
    let n = camera.key_count;
    if n == 1u || t <= camera_keys[0].time {
        return vec2<f32>(0.0, 0.0);
    }
    if t >= camera_keys[n - 1u].time {
        return vec2<f32>(f32(n - 2u), 1.0);
    }
    var i = 0u;
    loop {
        if i + 2u >= n || camera_keys[i + 1u].time > t {
            break;
        }
        i += 1u;
    }
    let t0 = camera_keys[i].time;
    let t1 = camera_keys[i + 1u].time;
    return vec2<f32>(f32(i), (t - t0) / (t1 - t0));
}

fn safe_asin(x: f32) -> f32 {
    return asin(clamp(x, -1.0, 1.0));
}

// sin(x)/x without a branch at small x (pbrt-v4 SinXOverX).
fn sin_x_over_x(x: f32) -> f32 {
    if 1.0 + x * x == 1.0 {
        return 1.0;
    }
    return sin(x) / x;
}

// pbrt-v4 Slerp (util/vecmath.h): θ = 2·asin(|q₁−q₀|/2), weights sin((1−s)θ)/sin θ and
// sin(sθ)/sin θ through sin(x)/x. s = 0 gives q0, s = 1 gives q1.
fn slerp(s: f32, q0: vec4<f32>, q1: vec4<f32>) -> vec4<f32> {
    var theta: f32;
    if dot(q0, q1) < 0.0 {
        theta = PI - 2.0 * safe_asin(length(q0 + q1) / 2.0);
    } else {
        theta = 2.0 * safe_asin(length(q1 - q0) / 2.0);
    }
    let sin_theta_over_theta = sin_x_over_x(theta);
    let q = q0 * (1.0 - s) * sin_x_over_x((1.0 - s) * theta) / sin_theta_over_theta
        + q1 * s * sin_x_over_x(s * theta) / sin_theta_over_theta;
    return normalize(q);
}

fn quat_to_mat3(q: vec4<f32>) -> mat3x3<f32> {
    let x2 = q.x + q.x;
    let y2 = q.y + q.y;
    let z2 = q.z + q.z;
    let xx = q.x * x2;
    let xy = q.x * y2;
    let xz = q.x * z2;
    let yy = q.y * y2;
    let yz = q.y * z2;
    let zz = q.z * z2;
    let wx = q.w * x2;
    let wy = q.w * y2;
    let wz = q.w * z2;
    return mat3x3<f32>(
        vec3<f32>(1.0 - (yy + zz), xy + wz, xz - wy),
        vec3<f32>(xy - wz, 1.0 - (xx + zz), yz + wx),
        vec3<f32>(xz + wy, yz - wx, 1.0 - (xx + yy)),
    );
}

// LookAt: d = normalize(look − eye), r = normalize(d × up), u = r × d; columns r, u, −d, eye.
fn look_at(eye: vec3<f32>, look: vec3<f32>, up: vec3<f32>) -> mat4x4<f32> {
    let d = normalize(look - eye);
    let r = normalize(cross(d, up));
    let u = cross(r, d);
    return mat4x4<f32>(vec4<f32>(r, 0.0), vec4<f32>(u, 0.0), vec4<f32>(-d, 0.0), vec4<f32>(eye, 1.0));
}

fn camera_exact(t: f32) -> CameraSample {
    let seg = key_segment(t);
    let i = u32(seg.x);
    let s = seg.y;
    let a = camera_keys[i];
    if camera.key_count == 1u {
        return exact_key_pose(a);
    }
    let b = camera_keys[i + 1u];
    let fov = a.fov_deg * (1.0 - s) + b.fov_deg * s;
    switch CAMERA_LOOKUP {
        case EXACT_LOOKAT_LERP: {
            // lookat-lerp: lerp eye, look and up, then LookAt.
            let eye = a.m[0].xyz * (1.0 - s) + b.m[0].xyz * s;
            let look = a.m[1].xyz * (1.0 - s) + b.m[1].xyz * s;
            let up = a.m[2].xyz * (1.0 - s) + b.m[2].xyz * s;
            return CameraSample(look_at(eye, look, up), fov);
        }
        case EXACT_TRS_SLERP: {
            // trs-slerp (Shoemake & Duff 1992, "Matrix animation and polar decomposition"):
            // T lerped, R slerped, S lerped; M = T·R·S.
            let tr = a.m[3].xyz * (1.0 - s) + b.m[3].xyz * s;
            let r = quat_to_mat3(slerp(s, a.rotation, b.rotation));
            let st = mat3x3<f32>(a.m[0].xyz, a.m[1].xyz, a.m[2].xyz) * (1.0 - s)
                + mat3x3<f32>(b.m[0].xyz, b.m[1].xyz, b.m[2].xyz) * s;
            let rs = r * st;
            return CameraSample(mat4x4<f32>(vec4<f32>(rs[0], 0.0), vec4<f32>(rs[1], 0.0), vec4<f32>(rs[2], 0.0), vec4<f32>(tr, 1.0)), fov);
        }
        default: {
            // matrix-lerp: (1−s)·A + s·B element-wise.
            return CameraSample(a.m * (1.0 - s) + b.m * s, fov);
        }
    }
}

// The pose of a single key in the exact encoding.
fn exact_key_pose(a: ExactKey) -> CameraSample {
    switch CAMERA_LOOKUP {
        case EXACT_LOOKAT_LERP: {
            return CameraSample(look_at(a.m[0].xyz, a.m[1].xyz, a.m[2].xyz), a.fov_deg);
        }
        case EXACT_TRS_SLERP: {
            let rs = quat_to_mat3(a.rotation) * mat3x3<f32>(a.m[0].xyz, a.m[1].xyz, a.m[2].xyz);
            return CameraSample(mat4x4<f32>(vec4<f32>(rs[0], 0.0), vec4<f32>(rs[1], 0.0), vec4<f32>(rs[2], 0.0), vec4<f32>(a.m[3].xyz, 1.0)), a.fov_deg);
        }
        default: {
            return CameraSample(a.m, a.fov_deg);
        }
    }
}

// The camera at warped shutter fraction x (= (t − open)/(close − open)) and key time t.
fn camera_at(x: f32, t: f32) -> CameraSample {
    switch CAMERA_LOOKUP {
        case LOOKUP_NEAREST: { return lookup_nearest(x); }
        case LOOKUP_LINEAR: { return lookup_linear(x); }
        default: { return camera_exact(t); }
    }
}

// Raster position (x right, y down, in pixels) to a camera ray: direction
// normalize((2·px/W − 1)·tan(fov/2)·aspect, (1 − 2·py/H)·tan(fov/2), −1) in camera space.
fn generate_ray(raster: vec2<f32>, cam: CameraSample) -> CameraRay {
    let tan_half = tan(cam.fov_deg * (PI / 180.0) * 0.5);
    let ndc_x = (2.0 * raster.x / f32(frame.width) - 1.0) * tan_half * camera.aspect;
    let ndc_y = (1.0 - 2.0 * raster.y / f32(frame.height)) * tan_half;
    let d_camera = normalize(vec3<f32>(ndc_x, ndc_y, -1.0));
    let d_world = normalize((cam.world_from_camera * vec4<f32>(d_camera, 0.0)).xyz);
    return CameraRay(cam.world_from_camera[3].xyz, d_world);
}
