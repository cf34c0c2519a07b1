//! Checks of meaning for single values: numbers, vectors, colours, matrices, each
//! refused with its span and the field's name.

use glam::{DMat3, DMat4, DVec3, DVec4};
use toml::Spanned;

use super::error::Located;
use crate::decompose::check_linear;

pub(super) fn vec3(field: &str, v: &Spanned<Vec<f64>>) -> Result<DVec3, Located> {
    let a = v.get_ref();
    if a.len() != 3 {
        return Err(Located::new(
            v.span(),
            format!("`{field}` must be 3 numbers [x, y, z], found {}", a.len()),
        ));
    }
    let out = DVec3::new(a[0], a[1], a[2]);
    if !out.is_finite() {
        return Err(Located::new(v.span(), format!("`{field}` must be finite")));
    }
    Ok(out)
}

pub(super) fn colour(field: &str, v: &Spanned<Vec<f64>>) -> Result<DVec3, Located> {
    let c = vec3(field, v)?;
    if c.min_element() < 0.0 {
        return Err(Located::new(
            v.span(),
            format!("`{field}` must be non-negative linear RGB"),
        ));
    }
    Ok(c)
}

pub(super) fn matrix_rows(field: &str, v: &Spanned<Vec<Vec<f64>>>) -> Result<DMat4, Located> {
    let rows = v.get_ref();
    if rows.len() != 4 || rows.iter().any(|r| r.len() != 4) {
        return Err(Located::new(
            v.span(),
            format!("`{field}` must be 4 rows of 4 numbers"),
        ));
    }
    if rows.iter().flatten().any(|x| !x.is_finite()) {
        return Err(Located::new(v.span(), format!("`{field}` must be finite")));
    }
    let m = DMat4::from_cols_array_2d(&[
        [rows[0][0], rows[1][0], rows[2][0], rows[3][0]],
        [rows[0][1], rows[1][1], rows[2][1], rows[3][1]],
        [rows[0][2], rows[1][2], rows[2][2], rows[3][2]],
        [rows[0][3], rows[1][3], rows[2][3], rows[3][3]],
    ]);
    if m.row(3) != DVec4::new(0.0, 0.0, 0.0, 1.0) {
        return Err(Located::new(
            v.span(),
            format!("`{field}` must be affine: its last row must be [0, 0, 0, 1]"),
        ));
    }
    Ok(m)
}

pub(super) fn int_in(field: &str, v: &Spanned<i64>, lo: i64, hi: i64) -> Result<i64, Located> {
    let x = *v.get_ref();
    if x < lo || x > hi {
        return Err(Located::new(
            v.span(),
            format!("`{field}` must be an integer in {lo}..={hi}, found {x}"),
        ));
    }
    Ok(x)
}

/// True when the 3×3 part of an affine `m` is singular in the sense of
/// [`check_linear`] (|det| ≤ [`crate::tolerance::SINGULAR_REL_DET`] times the product
/// of its column lengths, Hadamard's bound), or `m` is not finite.
pub(super) fn is_singular(m: &DMat4) -> bool {
    !m.is_finite() || check_linear(&DMat3::from_mat4(*m), false).is_err()
}
