//! The `[camera]` table: keys, scheme, lookup, warp, table size, error budget and
//! shutter (an interval or a film shutter), checked value by value and built into a validated [`CameraPath`].

use toml::Spanned;

use super::check::{matrix_rows, vec3};
use super::error::Located;
use super::raw::{RawCamera, RawKey, RawRolling, RawTable, RawWarp};
use super::{CameraDesc, TableSize};
use crate::film::{FilmClock, FilmShutter, FilmShutterError, ShutterPosition};
use crate::lookat::LookAt;
use crate::path::{CameraPath, Key, Pose};
use crate::rolling::{RollingShutter, RowDirection};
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
pub(super) fn keys(raw: &Spanned<Vec<Spanned<RawKey>>>) -> Result<Vec<Key>, Located> {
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
/// when absent, so one key at t is a still frame at [t, t] (moving meshes sit where
/// their paths are at t).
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

/// The film camera's clock ([`FilmClock`]): `camera.fps`, `camera.shutter_angle` (180°
/// when absent), `camera.shutter_position` (`centre` when absent) and
/// `camera.frame_offset` (0 when absent). The film fields without `fps`, or `fps` with
/// `shutter`, are errors. Without `fps`: `None` when `shutter` gives an explicit interval
/// (the scene has no frames), else [`FilmClock::DEFAULT`] (24 fps, 180°, centred).
fn film_clock<K>(c: &RawCamera<K>) -> Result<Option<FilmClock>, Located> {
    let Some(fps) = &c.fps else {
        let stray = [
            ("shutter_angle", c.shutter_angle.as_ref().map(|x| x.span())),
            (
                "shutter_position",
                c.shutter_position.as_ref().map(|x| x.span()),
            ),
            ("frame", c.frame.as_ref().map(|x| x.span())),
            ("frame_offset", c.frame_offset.as_ref().map(|x| x.span())),
        ];
        if let Some((name, Some(span))) = stray.into_iter().find(|(_, s)| s.is_some()) {
            return Err(Located::new(
                span,
                format!("`camera.{name}` needs `camera.fps`: the film shutter is derived from the frame rate"),
            ));
        }
        return Ok(c.shutter.is_none().then_some(FilmClock::DEFAULT));
    };
    if let Some(s) = &c.shutter {
        return Err(Located::new(
            s.span(),
            "`camera.shutter` and `camera.fps` conflict: give either [open, close] or the film shutter (fps, shutter_angle, shutter_position, frame)",
        ));
    }
    let position = match &c.shutter_position {
        None => ShutterPosition::Centre,
        Some(p) => p
            .get_ref()
            .parse::<ShutterPosition>()
            .map_err(|e| Located::new(p.span(), format!("`camera.shutter_position`: {e}")))?,
    };
    let angle = c
        .shutter_angle
        .as_ref()
        .map_or(FilmShutter::DEFAULT_ANGLE_DEG, |a| *a.get_ref());
    let film = FilmShutter::new(*fps.get_ref(), angle, position).map_err(|e| {
        let span = match e {
            FilmShutterError::Angle(_) => c.shutter_angle.as_ref().map_or(fps.span(), |a| a.span()),
            _ => fps.span(),
        };
        let field = match e {
            FilmShutterError::Angle(_) => "shutter_angle",
            _ => "fps",
        };
        Located::new(span, format!("`camera.{field}`: {e}"))
    })?;
    let offset = c.frame_offset.as_ref().map_or(0.0, |o| *o.get_ref());
    let clock = FilmClock::new(film, offset).map_err(|e| {
        let span = c.frame_offset.as_ref().map_or(fps.span(), |o| o.span());
        Located::new(span, format!("`camera.frame_offset`: {e}"))
    })?;
    Ok(Some(clock))
}

/// The interval of the film shutter's `camera.frame` (the frame at the first key's time,
/// t₀·fps + frame_offset, when absent), as [`FilmClock::interval`] derives it.
fn film_interval<K>(
    c: &RawCamera<K>,
    clock: &FilmClock,
    keys: &[Key],
) -> Result<(f64, f64), Located> {
    clock.interval(film_frame(c, clock, keys)).map_err(|e| {
        let span = c
            .frame
            .as_ref()
            .or(c.fps.as_ref())
            .map_or(0..0, |f| f.span());
        Located::new(span, format!("`camera.frame`: {e}"))
    })
}

/// The frame a film shutter exposes: `camera.frame`, or the frame at the first key.
fn film_frame<K>(c: &RawCamera<K>, clock: &FilmClock, keys: &[Key]) -> f64 {
    c.frame
        .as_ref()
        .map_or(clock.frame_at(keys[0].time), |f| *f.get_ref())
}

/// `camera.rolling_shutter = { readout = r, direction = "top-down" | "bottom-up" }`,
/// 0 ≤ r ≤ 1; the global shutter when absent.
fn rolling(raw: Option<&Spanned<RawRolling>>) -> Result<RollingShutter, Located> {
    let Some(r) = raw else {
        return Ok(RollingShutter::GLOBAL);
    };
    let rr = r.get_ref();
    let direction = match &rr.direction {
        None => RowDirection::TopDown,
        Some(d) => d.get_ref().parse::<RowDirection>().map_err(|e| {
            Located::new(d.span(), format!("`camera.rolling_shutter.direction`: {e}"))
        })?,
    };
    RollingShutter::new(*rr.readout.get_ref(), direction).map_err(|e| {
        Located::new(
            rr.readout.span(),
            format!("`camera.rolling_shutter.readout`: {e}"),
        )
    })
}

/// The `[camera]` table, checked in the order of its fields' meaning: scheme, lookup,
/// warp, budget, table size, keys, shutter, then the path the scheme builds; with the
/// film clock of the scene's frames ([`film_clock`]).
pub(super) fn camera(raw: &Spanned<RawCamera>) -> Result<(CameraDesc, Option<FilmClock>), Located> {
    camera_with_keys(raw.get_ref(), raw.span(), None, || {
        keys(&raw.get_ref().keys)
    })
}

/// A `[camera]` table whose keys come from `keys` (the table's own, or a glTF camera's),
/// checked as [`camera`] does; `span` locates errors of the path. A glTF camera's
/// `chain` makes the path [`CameraPath::from_animated`] under the default `trs-slerp`
/// scheme; another scheme interpolates the chain's keys as it would any keys.
pub(super) fn camera_with_keys<K>(
    c: &RawCamera<K>,
    span: std::ops::Range<usize>,
    chain: Option<&crate::path::CameraChain>,
    keys: impl FnOnce() -> Result<Vec<Key>, Located>,
) -> Result<(CameraDesc, Option<FilmClock>), Located> {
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
    let rolling = rolling(c.rolling_shutter.as_ref())?;
    let keys = keys()?;
    let clock = film_clock(c)?;
    let ((open, close), frame_time) = match (&c.fps, &clock) {
        (Some(_), Some(clock)) => (
            film_interval(c, clock, &keys)?,
            Some(clock.time(film_frame(c, clock, &keys))),
        ),
        _ => (shutter_interval(c.shutter.as_ref(), &keys)?, None),
    };
    let path = match chain {
        Some(chain) if scheme == Scheme::TrsSlerp => CameraPath::from_animated(keys, chain.clone()),
        _ => CameraPath::new(scheme, keys),
    }
    .map_err(|e| Located::new(span, format!("camera path ({scheme}): {e}")))?;
    let desc = CameraDesc {
        path,
        shutter: Shutter { open, close, warp },
        table,
        lookup,
        max_error_px,
        rolling,
        frame_time,
    };
    Ok((desc, clock))
}

#[cfg(test)]
mod tests {
    use std::path::Path;

    use super::super::file::{parse_camera, SceneError};

    /// Two keys at 0 s and 1 s; `extra` goes into `[camera]`.
    fn film(extra: &str) -> Result<(f64, f64), (usize, usize, String)> {
        let text = format!(
            "[camera]\n{extra}\n[[camera.keys]]\ntime = 0.0\neye = [0.0, 0.0, 5.0]\nlook = [0.0, 0.0, 0.0]\nup = [0.0, 1.0, 0.0]\nfov = 40.0\n[[camera.keys]]\ntime = 1.0\neye = [1.0, 0.0, 5.0]\nlook = [0.0, 0.0, 0.0]\nup = [0.0, 1.0, 0.0]\nfov = 40.0\n"
        );
        match parse_camera(&text, Path::new("c.toml")) {
            Ok(c) => Ok((c.shutter.open, c.shutter.close)),
            Err(SceneError::At {
                line, col, message, ..
            }) => Err((line, col, message)),
            Err(e) => panic!("{e}"),
        }
    }

    #[test]
    fn film_shutter_gives_the_frame_interval() {
        // 24 fps, frame 12 is at 0.5 s; 180° (the default) exposes 1/48 s.
        let l = 1.0 / 48.0;
        assert_eq!(
            film("fps = 24\nframe = 12"),
            Ok((0.5 - l / 2.0, 0.5 + l / 2.0))
        );
        assert_eq!(
            film("fps = 24.0\nframe = 12.0\nshutter_angle = 180.0\nshutter_position = \"centre\""),
            Ok((0.5 - l / 2.0, 0.5 + l / 2.0))
        );
        assert_eq!(
            film("fps = 24\nframe = 12\nshutter_position = \"start\""),
            Ok((0.5, 0.5 + l))
        );
        assert_eq!(
            film("fps = 24\nframe = 12\nshutter_position = \"end\""),
            Ok((0.5 - l, 0.5))
        );
        // 360° at 4 fps, frame defaults to the first key's (t₀·fps = 0).
        assert_eq!(film("fps = 4\nshutter_angle = 360"), Ok((-0.125, 0.125)));
        // Without fps the interval is the keys' span, as before.
        assert_eq!(film(""), Ok((0.0, 1.0)));
        // frame_offset = 1: frame 1 sits at t = 0, so the default frame (the first key's)
        // and `frame = 25` (t = 1 s) expose around 0 s and 1 s.
        assert_eq!(film("fps = 24\nframe_offset = 1"), Ok((-l / 2.0, l / 2.0)));
        assert_eq!(
            film("fps = 24\nframe_offset = 1\nframe = 25"),
            Ok((1.0 - l / 2.0, 1.0 + l / 2.0))
        );
    }

    #[test]
    fn rolling_shutter_is_read_and_checked() {
        use crate::rolling::{RollingShutter, RowDirection};
        let parse = |extra: &str| {
            let text = format!("[camera]\n{extra}\n[[camera.keys]]\ntime = 0.0\neye = [0.0, 0.0, 5.0]\nlook = [0.0, 0.0, 0.0]\nup = [0.0, 1.0, 0.0]\nfov = 40.0\n");
            parse_camera(&text, Path::new("c.toml"))
        };
        assert_eq!(parse("").unwrap().rolling, RollingShutter::GLOBAL);
        let r = parse("rolling_shutter = { readout = 0.3 }")
            .unwrap()
            .rolling;
        assert_eq!(r, RollingShutter::new(0.3, RowDirection::TopDown).unwrap());
        let r = parse("rolling_shutter = { readout = 0.5, direction = \"bottom-up\" }")
            .unwrap()
            .rolling;
        assert_eq!(r.direction, RowDirection::BottomUp);
        for (bad, want) in [
            (
                "rolling_shutter = { readout = 1.5 }",
                "`camera.rolling_shutter.readout`",
            ),
            (
                "rolling_shutter = { readout = 0.2, direction = \"up\" }",
                "top-down or bottom-up",
            ),
            ("rolling_shutter = { readout = 0.2, rows = 3 }", "rows"),
            ("rolling_shutter = { direction = \"top-down\" }", "readout"),
        ] {
            let e = parse(bad).unwrap_err();
            let SceneError::At { line, message, .. } = &e else {
                panic!("{e}")
            };
            assert_eq!(*line, 2, "{bad}");
            assert!(message.contains(want), "{bad}: {message}");
        }
    }

    #[test]
    fn film_shutter_errors_are_located() {
        let (line, _, m) = film("shutter_angle = 90.0").unwrap_err();
        assert_eq!(line, 2);
        assert!(
            m.contains("`camera.shutter_angle` needs `camera.fps`"),
            "{m}"
        );
        let (line, col, m) = film("fps = 24\nshutter = [0.0, 0.5]").unwrap_err();
        assert_eq!((line, col), (3, 11));
        assert!(m.contains("conflict"), "{m}");
        let (line, _, m) = film("fps = 0").unwrap_err();
        assert_eq!(line, 2);
        assert!(m.contains("`camera.fps`") && m.contains("> 0"), "{m}");
        let (line, _, m) = film("fps = 24\nshutter_angle = 400").unwrap_err();
        assert_eq!(line, 3);
        assert!(m.contains("(0°, 360°]"), "{m}");
        let (line, _, m) = film("fps = 24\nshutter_angle = 0").unwrap_err();
        assert_eq!(line, 3);
        assert!(m.contains("`camera.shutter_angle`"), "{m}");
        let (line, _, m) = film("fps = 24\nshutter_position = \"center\"").unwrap_err();
        assert_eq!(line, 3);
        assert!(m.contains("centre, start, end"), "{m}");
        let (line, _, m) = film("fps = 24\nframe = nan").unwrap_err();
        assert_eq!(line, 3);
        assert!(m.contains("`camera.frame`"), "{m}");
        let (line, _, m) = film("frame_offset = 1").unwrap_err();
        assert_eq!(line, 2);
        assert!(
            m.contains("`camera.frame_offset` needs `camera.fps`"),
            "{m}"
        );
        let (line, _, m) = film("fps = 24\nframe_offset = inf").unwrap_err();
        assert_eq!(line, 3);
        assert!(
            m.contains("`camera.frame_offset`") && m.contains("finite"),
            "{m}"
        );
    }
}
