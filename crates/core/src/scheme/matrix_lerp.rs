// matrix-lerp: element-wise (1 − s)·A + s·B, the classic baseline (pbrt-v1 Exercise 6.1,
// the lab's "linear technique"); no paper, and not rigid: mid-segment the 3×3 part of a
// rotation shrinks (det < 1) and can become singular for a 180° turn.

//! `matrix-lerp`: element-wise lerp of the two key matrices.

use glam::DMat4;

/// Element-wise lerp of two camera-to-world matrices.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MatrixLerp {
    /// Key A (s = 0).
    pub a: DMat4,
    /// Key B (s = 1).
    pub b: DMat4,
}

impl MatrixLerp {
    /// The segment from A to B.
    pub fn new(a: &DMat4, b: &DMat4) -> Self {
        MatrixLerp { a: *a, b: *b }
    }

    /// A·(1 − s) + B·s, element-wise: s = 0 gives A and s = 1 gives B exactly.
    pub fn eval(&self, s: f64) -> DMat4 {
        self.a * (1.0 - s) + self.b * s
    }
}
