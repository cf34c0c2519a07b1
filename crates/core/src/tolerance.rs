//! Named tolerances (f64), each with the reason for its value.
//!
//! The shader works in f32 and keeps its own constants; these are the f64 values of the
//! host-side math and of the path validation.

/// Unit roundoff of f64 (2⁻⁵³), the scale every other tolerance is measured in.
pub const UNIT_ROUNDOFF: f64 = f64::EPSILON / 2.0;

/// Smallest sin(angle) between up and the view direction that LookAt accepts.
///
/// r = normalize(d × up) has a relative error of about ε / sin(angle): at 1e-6 that is
/// ~2e-10 rad (0.00005″), far below a pixel; closer to parallel the frame is noise.
pub const UP_VIEW_MIN_SIN: f64 = 1e-6;

/// Smallest |look − eye| relative to max(|eye|, |look|) that LookAt accepts.
///
/// Rounding the coordinates alone turns d by about ε·|eye| / |d|: at 1e-9 that is
/// ~1e-7 rad (0.02″). A camera 1e7 units from the origin may still look at a point
/// 0.01 units away.
pub const EYE_LOOK_MIN_REL: f64 = 1e-9;

/// Smallest |det| of a key's 3×3 part relative to the product of its column lengths
/// (Hadamard's bound): below it the key collapses camera rays onto a plane.
pub const SINGULAR_REL_DET: f64 = 1e-12;

/// Rotations (or complex eigenvalue pairs) within this angle of 180° have no usable
/// principal logarithm: the log's condition number grows like 1 / (π − θ), so at 1e-6
/// rad rounding already moves the log by ~1e-10; at exactly π the log is not unique.
pub const HALF_TURN_MARGIN: f64 = 1e-6;

/// Size relative to the eigenvalue's modulus |λ| below which its imaginary part counts
/// as zero in the principal-log test (a double eigenvalue −1 of a half turn comes out
/// of the cubic as a pair −1 ± i·√ε·…, ~1e-8). Relative to |λ|, not to ‖M‖: a stretch
/// of 1e7 along one axis must not make the unit pair e^{±i·170°} of the other two
/// count as real.
pub const EIGEN_IMAG_REL: f64 = 1e-7;

/// Smallest rotation angle (radians, 150°) at which the principal log and square root of
/// a rotation times a commuting stretch are taken in closed form
/// (`rotation_stretch.rs`) instead of by Denman–Beavers: below it the iteration is
/// at its floor (relative log error ≤ 7e-15 up to 160° on generic axes, measured), above
/// it the error grows like 1/(π − θ)² (6e-14 at 170°, 3e-11 at 178°, failure from 179°).
/// Every shipped scene's `alexa` keys turn less (≤ 120°), so their paths keep their bits.
pub const CLOSED_FORM_MIN_ANGLE: f64 = 150.0 * std::f64::consts::PI / 180.0;

/// Largest ‖S − (a·(I − nnᵀ) + c·nnᵀ)‖_F / ‖S‖_F at which a polar stretch S counts as
/// commuting with its rotation about n (64 ε): projecting S onto that form then moves the
/// matrix by no more than its own rounding does.
pub const STRETCH_COMMUTE_REL: f64 = 64.0 * f64::EPSILON;

/// Iteration cap of the Denman–Beavers square root: with determinant scaling it
/// converges in ≲ 10 steps for any matrix with a principal root that f64 can
/// represent; 64 steps only happen when there is none.
pub const SQRT_MAX_ITERATIONS: usize = 64;

/// Relative step ‖Yₖ₊₁ − Yₖ‖₁ / ‖Yₖ₊₁‖₁ at which Denman–Beavers has converged (the
/// iteration is quadratic, so the next step is at roundoff).
pub const SQRT_CONVERGENCE: f64 = 1e-13;

/// Largest ‖Y² − A‖₁ / ‖A‖₁ accepted from the square root. A well-conditioned root
/// leaves ~10ε; Denman–Beavers loses ~1/(π − θ)² for a rotation θ near 180° (4e-12 at
/// 179.9°, measured); 1e-10 admits that and still refuses any wrong or unconverged root.
pub const SQRT_RESIDUAL: f64 = 1e-10;

/// Inverse scaling and squaring takes square roots until ‖X − I‖₁ ≤ this; the
/// 8-point Padé (Gauss–Legendre) log is then accurate to ~1e-20.
pub const LOG_PADE_RADIUS: f64 = 0.25;

/// Cap on the square roots of inverse scaling and squaring (each halves the angle;
/// 2⁶⁰ covers any finite f64 matrix with a principal log).
pub const LOG_MAX_SQRTS: usize = 60;

/// Largest ‖exp(log A) − A‖₁ / ‖A‖₁ accepted from the logarithm (as
/// [`SQRT_RESIDUAL`]: the square roots of a near half turn set the floor).
pub const LOG_RESIDUAL: f64 = 1e-10;

/// Iteration cap of the scaled Newton polar decomposition (Higham 1986): it converges in
/// ≲ 9 steps for condition numbers up to 1e16.
pub const POLAR_MAX_ITERATIONS: usize = 100;

/// Relative step at which the polar Newton iteration stops (quadratic convergence: one
/// more unscaled step is taken, leaving ‖RᵀR − I‖ at roundoff).
pub const POLAR_CONVERGENCE: f64 = 1e-10;

/// Largest ‖R·S − M‖_F / ‖M‖_F and ‖RᵀR − I‖_F accepted from the polar decomposition.
pub const POLAR_RESIDUAL: f64 = 1e-12;

/// Below this rotation angle (radians) the series of (θ − sin θ)/θ³ and
/// (1 − (θ/2)·cot(θ/2))/θ² replace the closed forms, whose cancellation would cost
/// ~ε/θ² relative; the truncated series is exact to ~1e-19 there.
pub const SMALL_ANGLE: f64 = 0.05;

/// Safety factor on the second differences that estimate sup‖E''‖ in the table bound.
pub const BOUND_CURVATURE_SAFETY: f64 = 2.0;

/// Round-off floor of the table bound, in units of [`UNIT_ROUNDOFF`] times κ(M) (the
/// largest condition number of a table entry's 3×3 part; 1 for a rigid camera): a
/// table entry is an f64 sample, its lookup an f64 lerp (≤ 3u per entry), and a ray
/// direction M·c rounded componentwise is off by ≤ 3u·|M||c| ≤ 3u·κ·|M·c|·√3; with
/// the normalisation and the angle itself, two rays that agree exactly can differ by
/// ~15u·κ (1.5e-15 rad measured at κ = 1, fov 170°, where a lookup reproduces a
/// static path). 64 leaves a factor 4 over that; the floor is added to every stated
/// bound (7e-15 rad ≈ 1.5e-9″ for a rigid camera), so the bound holds where the
/// lookup is exact too.
pub const BOUND_ROUNDOFF_ULPS: f64 = 64.0;
