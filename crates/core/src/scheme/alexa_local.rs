// alexa-local: Alexa's formula (M. Alexa, "Linear combination of transformations",
// SIGGRAPH 2002, eq. (7)) taken in the frame of the segment's middle pose
// C = trs-slerp(A, B, ½) (Shoemake & Duff 1992): C·exp((1−s)·log(C⁻¹A) + s·log(C⁻¹B)).

//! `alexa-local`: Alexa's interpolation relative to the segment's middle pose.

use glam::{DMat3, DMat4};

use crate::linalg::range_scale3;

use super::alexa::set_affine_row;
use super::trs_slerp::TrsSlerp;
use crate::error::PathError;
use crate::matrix_exp::exp_unchecked;
use crate::matrix_log::log;

/// Alexa's formula in the frame of C = trs-slerp(A, B, ½).
///
/// C⁻¹A and C⁻¹B turn by half the segment's relative rotation (≤ 90° for rigid keys,
/// since trs-slerp takes the shortest arc), so their principal logs exist even when A or
/// B is itself a 180° rotation (a camera looking down world +z), and even for a
/// segment that turns exactly 180°.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct AlexaLocal {
    /// The middle pose C.
    pub middle: DMat4,
    /// log(C⁻¹A).
    pub log_a: DMat4,
    /// log(C⁻¹B).
    pub log_b: DMat4,
}

/// C⁻¹ of an affine C: glam's inverse, except where C's entries are outside
/// [2⁻³⁰⁰, 2³⁰⁰] (a uniform scale of 1e±103, whose determinant over- or underflows):
/// there [A t; 0 1]⁻¹ = [A⁻¹, −A⁻¹t; 0 1] with A⁻¹ = k·(k·A)⁻¹, k the exact power of
/// two of [`range_scale3`].
fn affine_inverse(c: &DMat4) -> DMat4 {
    let a = DMat3::from_mat4(*c);
    let k = range_scale3(&a);
    if k == 1.0 {
        return c.inverse();
    }
    let a_inv = (a * k).inverse() * k;
    DMat4::from_mat3_translation(a_inv, -(a_inv * c.w_axis.truncate()))
}

impl AlexaLocal {
    /// Build C and the two local logs.
    ///
    /// # Errors
    /// As [`TrsSlerp::new`] for the keys, and as [`log`] for C⁻¹A and C⁻¹B (e.g. strong
    /// non-uniform stretch that puts an eigenvalue on the negative real axis).
    pub fn new(a: &DMat4, b: &DMat4) -> Result<Self, PathError> {
        Self::from_trs_slerp(&TrsSlerp::new(a, b)?, a, b)
    }

    /// With the trs-slerp of the keys already made.
    ///
    /// # Errors
    /// As [`AlexaLocal::new`].
    pub fn from_trs_slerp(trs: &TrsSlerp, a: &DMat4, b: &DMat4) -> Result<Self, PathError> {
        let middle = trs.eval(0.5);
        let inv = affine_inverse(&middle);
        let mut ca = inv * *a;
        let mut cb = inv * *b;
        set_affine_row(&mut ca);
        set_affine_row(&mut cb);
        Ok(AlexaLocal {
            middle,
            log_a: log(&ca)?,
            log_b: log(&cb)?,
        })
    }

    /// C·exp((1−s)·log(C⁻¹A) + s·log(C⁻¹B)), bottom row exactly (0, 0, 0, 1);
    /// s = 0 gives ≈ A and s = 1 ≈ B (the path returns the keys exactly).
    pub fn eval(&self, s: f64) -> DMat4 {
        let mut m = self.middle * exp_unchecked(&(self.log_a * (1.0 - s) + self.log_b * s));
        set_affine_row(&mut m);
        m
    }
}
