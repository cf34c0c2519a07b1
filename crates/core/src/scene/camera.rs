//! The `[camera]` table: keys, scheme, lookup, warp, table size, error budget and
//! shutter, checked value by value and built into a validated [`CameraPath`].

use toml::Spanned;

use super::check::{matrix_rows, vec3};
use super::error::Located;
use super::raw::{RawCamera, RawKey, RawTable, RawWarp};
use super::{CameraDesc, TableSize};
use crate::lookat::LookAt;
use crate::path::{CameraPath, Key, Pose};
use crate::scheme::Scheme;
use crate::table::{Lookup, TABLE_FIXED_MAX};
use crate::warp::{Shutter, TimeWarp};

/// The pose of key `index`: exactly one of eye/look/up (all three, a valid LookAt) or
/// camera_to_world (an affine matrix, rows as written).
fn key_pose(index: usize, raw: &Spanned<RawKey>) -> Result<Pose, Located> {
    let span = raw.span();
    let k = raw.get_ref();
    let field = |f: &str| format!("camera.keys[{index}].{f}");
    let lookat_fields = [&k.eye, &k.look, &k.up];
    let has_lookat = lookat_fields.iter().any(|f| f.is_some());
    match (&k.camera_to_world, has_lookat) {
        (Some(_), true) => Err(Located::new(
            span,
            format!(
                "camera.keys[{index}] has both forms: give either eye/look/up or camera_to_world, not both"
            ),
        )),
        (None, false) => Err(Located::new(
            span,
            format!(
                "camera.keys[{index}] has no pose: expected eye, look and up, or camera_to_world"
            ),
        )),
        (Some(m), false) => Ok(Pose::Matrix(matrix_rows(&field("camera_to_world"), m)?)),
        (None, true) => {
            let get = |name: &str, v: &Option<Spanned<Vec<f64>>>| match v {
                Some(v) => vec3(&field(name), v),
                None => Err(Located::new(
                    span.clone(),
                    format!(
                        "camera.keys[{index}] lacks `{name}`: the LookAt form needs eye, look and up"
                    ),
                )),
            };
            let l = LookAt {
                eye: get("eye", &k.eye)?,
                look: get("look", &k.look)?,
                up: get("up", &k.up)?,
            };
            if let Err(e) = l.world_from_camera() {
                return Err(Located::new(span, format!("camera.keys[{index}]: {e}")));
            }
            Ok(Pose::LookAt(l))
        }
    }
}

/// Key `index`: a finite time, a fov in (0, 180) and its pose ([`key_pose`]).
pub(super) fn key(index: usize, raw: &Spanned<RawKey>) -> Result<Key, Located> {
    let k = raw.get_ref();
    let field = |f: &str| format!("camera.keys[{index}].{f}");
    let time = *k.time.get_ref();
    if !time.is_finite() {
        return Err(Located::new(
            k.time.span(),
            format!("`{}` must be finite", field("time")),
        ));
    }
    let fov_deg = *k.fov.get_ref();
    if !(fov_deg > 0.0 && fov_deg < 180.0) {
        return Err(Located::new(
            k.fov.span(),
            format!(
                "`{}` is the vertical field of view in degrees: expected 0 < fov < 180, found {fov_deg}",
                field("fov")
            ),
        ));
    }
    let pose = key_pose(index, raw)?;
    Ok(Key {
        time,
        pose,
        fov_deg,
    })
}

/// `camera.warp`: a name ([`TimeWarp::from_str`](std::str::FromStr)) or
/// `{ bias = b }` with 0 < b < 1; linear when absent.
fn warp(raw: Option<&Spanned<RawWarp>>) -> Result<TimeWarp, Located> {
    let Some(w) = raw else {
        return Ok(TimeWarp::Linear);
    };
    Ok(match w.get_ref() {
        RawWarp::Name(n) => n
            .parse::<TimeWarp>()
            .map_err(|e| Located::new(w.span(), format!("`camera.warp`: {e}")))?,
        RawWarp::Bias { bias } => {
            if !(*bias > 0.0 && *bias < 1.0) {
                return Err(Located::new(
                    w.span(),
                    format!("`camera.warp.bias` must be in (0, 1), found {bias}"),
                ));
            }
            TimeWarp::Bias(*bias)
        }
    })
}

/// `camera.max_error_px`: a positive number of pixels, [`super::DEFAULT_MAX_ERROR_PX`]
/// (0.05) when absent.
fn max_error_px(raw: Option<&Spanned<f64>>) -> Result<f64, Located> {
    let Some(e) = raw else {
        return Ok(super::DEFAULT_MAX_ERROR_PX);
    };
    let v = *e.get_ref();
    if !(v.is_finite() && v > 0.0) {
        return Err(Located::new(
            e.span(),
            format!("`camera.max_error_px` must be a positive number of pixels, found {v}"),
        ));
    }
    Ok(v)
}

/// `camera.table`: `"auto"` (also when absent) or 1..=[`TABLE_FIXED_MAX`] entries.
fn table_size(raw: Option<&Spanned<RawTable>>) -> Result<TableSize, Located> {
    let Some(t) = raw else {
        return Ok(TableSize::Auto);
    };
    match t.get_ref() {
        RawTable::Name(n) if n == "auto" => Ok(TableSize::Auto),
        RawTable::Count(n) if *n >= 1 && *n as u64 <= TABLE_FIXED_MAX as u64 => {
            Ok(TableSize::Fixed(*n as usize))
        }
        _ => Err(Located::new(
            t.span(),
            format!(
                "`camera.table` must be \"auto\" or a number of entries in 1..={TABLE_FIXED_MAX}"
            ),
        )),
    }
}

/// `camera.keys`: at least one key, times strictly increasing.
fn keys(raw: &Spanned<Vec<Spanned<RawKey>>>) -> Result<Vec<Key>, Located> {
    let raw_keys = raw.get_ref();
    if raw_keys.is_empty() {
        return Err(Located::new(
            raw.span(),
            "`camera.keys` is empty: a camera needs at least one key",
        ));
    }
    let mut keys = Vec::with_capacity(raw_keys.len());
    for (i, rk) in raw_keys.iter().enumerate() {
        let k = key(i, rk)?;
        if let Some(prev) = keys.last().map(|p: &Key| p.time) {
            if k.time <= prev {
                return Err(Located::new(
                    rk.get_ref().time.span(),
                    format!(
                        "`camera.keys[{i}].time` = {} is not after the previous key's time {prev}: key times must strictly increase",
                        k.time
                    ),
                ));
            }
        }
        keys.push(k);
    }
    Ok(keys)
}

/// `camera.shutter`: [open, close] with open ≤ close, finite; the keys' time span
/// when absent.
fn shutter_interval(raw: Option<&Spanned<Vec<f64>>>, keys: &[Key]) -> Result<(f64, f64), Located> {
    let Some(s) = raw else {
        return Ok((keys[0].time, keys[keys.len() - 1].time));
    };
    let v = s.get_ref();
    if v.len() != 2 || !v.iter().all(|x| x.is_finite()) || v[0] > v[1] {
        return Err(Located::new(
            s.span(),
            "`camera.shutter` must be [open, close] in key time with open <= close",
        ));
    }
    Ok((v[0], v[1]))
}

/// The `[camera]` table, checked in the order of its fields' meaning: scheme, lookup,
/// warp, budget, table size, keys, shutter, then the path the scheme builds.
pub(super) fn camera(raw: &Spanned<RawCamera>) -> Result<CameraDesc, Located> {
    let c = raw.get_ref();
    let scheme = match &c.scheme {
        None => Scheme::TrsSlerp,
        Some(s) => s
            .get_ref()
            .parse::<Scheme>()
            .map_err(|e| Located::new(s.span(), format!("`camera.scheme`: {e}")))?,
    };
    let lookup = match &c.lookup {
        None => Lookup::Linear,
        Some(s) => s
            .get_ref()
            .parse::<Lookup>()
            .map_err(|e| Located::new(s.span(), format!("`camera.lookup`: {e}")))?,
    };
    let warp = warp(c.warp.as_ref())?;
    let max_error_px = max_error_px(c.max_error_px.as_ref())?;
    let table = table_size(c.table.as_ref())?;
    let keys = keys(&c.keys)?;
    let (open, close) = shutter_interval(c.shutter.as_ref(), &keys)?;
    let path = CameraPath::new(scheme, keys)
        .map_err(|e| Located::new(raw.span(), format!("camera path ({scheme}): {e}")))?;
    Ok(CameraDesc {
        path,
        shutter: Shutter { open, close, warp },
        table,
        lookup,
        max_error_px,
    })
}
