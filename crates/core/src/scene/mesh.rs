//! `[[mesh]]`: the OBJ path, the material, and the transform: fixed (scale/rotate/
//! translate or `object_to_world`) or keyed (`[[mesh.keys]]` with an optional `scheme`,
//! built into a validated [`TransformPath`]).

use std::ops::Range;
use std::path::Path;

use glam::{DMat4, DVec3};
use toml::Spanned;

use super::check::{colour, is_singular, matrix_rows, vec3};
use super::error::Located;
use super::raw::{RawMesh, RawMeshKey, RawRotate, RawScale};
use super::{MeshDesc, MeshSource};
use crate::error::PathError;
use crate::scheme::Scheme;
use crate::transform_path::{TransformKey, TransformPath};

/// `{label}.scale`: one positive number or three, 1 when absent.
fn mesh_scale(field: &str, raw: Option<&Spanned<RawScale>>) -> Result<DVec3, Located> {
    let Some(s) = raw else { return Ok(DVec3::ONE) };
    let v = match s.get_ref() {
        RawScale::Uniform(x) => DVec3::splat(*x),
        RawScale::PerAxis(v) if v.len() == 3 => DVec3::new(v[0], v[1], v[2]),
        RawScale::PerAxis(_) => DVec3::NAN,
    };
    if !v.is_finite() || v.min_element() <= 0.0 {
        return Err(Located::new(
            s.span(),
            format!("`{field}` must be a positive number or 3 positive numbers"),
        ));
    }
    Ok(v)
}

/// `{label}.rotate`: `{ axis, degrees }` with a non-zero axis, the identity when absent.
fn mesh_rotation(field: &str, raw: Option<&Spanned<RawRotate>>) -> Result<DMat4, Located> {
    let Some(r) = raw else {
        return Ok(DMat4::IDENTITY);
    };
    let rr = r.get_ref();
    let axis = (rr.axis.len() == 3)
        .then(|| DVec3::new(rr.axis[0], rr.axis[1], rr.axis[2]))
        .and_then(|a| a.try_normalize());
    match axis {
        Some(a) if rr.degrees.is_finite() => Ok(DMat4::from_axis_angle(a, rr.degrees.to_radians())),
        _ => Err(Located::new(
            r.span(),
            format!("`{field}` must be {{ axis = [x, y, z] (non-zero), degrees = number }}"),
        )),
    }
}

/// The transform fields of a mesh or of one of its keys.
struct TransformFields<'a> {
    scale: Option<&'a Spanned<RawScale>>,
    rotate: Option<&'a Spanned<RawRotate>>,
    translate: Option<&'a Spanned<Vec<f64>>>,
    object_to_world: Option<&'a Spanned<Vec<Vec<f64>>>>,
}

/// `label`'s object-to-world transform: `object_to_world`, or translate · rotate · scale
/// (not both), refused when singular ([`is_singular`]).
fn transform(label: &str, span: Range<usize>, f: &TransformFields) -> Result<DMat4, Located> {
    let field = |n: &str| format!("{label}.{n}");
    let trs_given = f.scale.is_some() || f.rotate.is_some() || f.translate.is_some();
    let world_from_object = match (f.object_to_world, trs_given) {
        (Some(_), true) => {
            return Err(Located::new(
                span,
                format!("{label} has both `object_to_world` and scale/rotate/translate: give one"),
            ))
        }
        (Some(mat), false) => matrix_rows(&field("object_to_world"), mat)?,
        (None, _) => {
            let s = mesh_scale(&field("scale"), f.scale)?;
            let r = mesh_rotation(&field("rotate"), f.rotate)?;
            let t = match f.translate {
                None => DVec3::ZERO,
                Some(t) => vec3(&field("translate"), t)?,
            };
            DMat4::from_translation(t) * r * DMat4::from_scale(s)
        }
    };
    if is_singular(&world_from_object) {
        return Err(Located::new(
            span,
            format!("{label}: the object-to-world transform is singular"),
        ));
    }
    Ok(world_from_object)
}

/// `mesh[index].keys[k]`: a finite time and its transform.
fn mesh_key(index: usize, k: usize, raw: &Spanned<RawMeshKey>) -> Result<TransformKey, Located> {
    let r = raw.get_ref();
    let label = format!("mesh[{index}].keys[{k}]");
    let time = *r.time.get_ref();
    if !time.is_finite() {
        return Err(Located::new(
            r.time.span(),
            format!("`{label}.time` must be finite"),
        ));
    }
    let fields = TransformFields {
        scale: r.scale.as_ref(),
        rotate: r.rotate.as_ref(),
        translate: r.translate.as_ref(),
        object_to_world: r.object_to_world.as_ref(),
    };
    Ok(TransformKey {
        time,
        world_from_object: transform(&label, raw.span(), &fields)?,
    })
}

/// `mesh[index].keys` with `mesh[index].scheme` (`trs-slerp` when absent): the keys in
/// non-decreasing time (two at one time are a jump, [`TransformPath::new`]), and the
/// path when there are two or more.
fn mesh_path(
    index: usize,
    m: &RawMesh,
    keys: &Spanned<Vec<Spanned<RawMeshKey>>>,
) -> Result<(DMat4, Option<TransformPath>), Located> {
    let scheme = match &m.scheme {
        None => Scheme::TrsSlerp,
        Some(s) => s
            .get_ref()
            .parse::<Scheme>()
            .map_err(|e| Located::new(s.span(), format!("`mesh[{index}].scheme`: {e}")))?,
    };
    let raw_keys = keys.get_ref();
    let mut out: Vec<TransformKey> = Vec::with_capacity(raw_keys.len());
    for (k, rk) in raw_keys.iter().enumerate() {
        let key = mesh_key(index, k, rk)?;
        if let Some(prev) = out.last().map(|p| p.time) {
            if key.time < prev {
                return Err(Located::new(
                    rk.get_ref().time.span(),
                    format!(
                        "`mesh[{index}].keys[{k}].time` = {} is before the previous key's time {prev}: key times must increase (two keys at one time make a jump)",
                        key.time
                    ),
                ));
            }
        }
        out.push(key);
    }
    if out.len() < 2 {
        let m = out.first().map_or(DMat4::IDENTITY, |k| k.world_from_object);
        return Ok((m, None));
    }
    let path = TransformPath::new(scheme, &out).map_err(|e| {
        let span = match &e {
            PathError::Key { key, .. } => raw_keys[*key].span(),
            PathError::Segment { segment, .. } => raw_keys[*segment + 1].span(),
            _ => keys.span(),
        };
        Located::new(span, format!("mesh[{index}] path ({scheme}): {e}"))
    })?;
    Ok((out[0].world_from_object, Some(path)))
}

/// `mesh[index]`: a non-empty OBJ path (resolved against `dir`), albedo in [0, 1]
/// (0.8 when absent), emission (0 when absent), `double_sided` (true when absent) and
/// the transform: fixed, or keys (not both; a `scheme` needs keys).
pub(super) fn mesh(index: usize, raw: &Spanned<RawMesh>, dir: &Path) -> Result<MeshDesc, Located> {
    let m = raw.get_ref();
    let field = |f: &str| format!("mesh[{index}].{f}");
    if m.path.get_ref().is_empty() {
        return Err(Located::new(
            m.path.span(),
            format!("`{}` is empty", field("path")),
        ));
    }
    let path = dir.join(m.path.get_ref());
    let albedo = match &m.albedo {
        None => DVec3::splat(0.8),
        Some(a) => {
            let a_v = colour(&field("albedo"), a)?;
            if a_v.max_element() > 1.0 {
                return Err(Located::new(
                    a.span(),
                    format!("`{}` must be in [0, 1]: a diffuse surface cannot reflect more than it receives", field("albedo")),
                ));
            }
            a_v
        }
    };
    let emission = match &m.emission {
        None => DVec3::ZERO,
        Some(e) => colour(&field("emission"), e)?,
    };
    let fields = TransformFields {
        scale: m.scale.as_ref(),
        rotate: m.rotate.as_ref(),
        translate: m.translate.as_ref(),
        object_to_world: m.object_to_world.as_ref(),
    };
    let fixed = fields.scale.is_some()
        || fields.rotate.is_some()
        || fields.translate.is_some()
        || fields.object_to_world.is_some();
    let (world_from_object, motion) = match &m.keys {
        Some(_) if fixed => {
            return Err(Located::new(
                raw.span(),
                format!("mesh[{index}] has both `keys` and a fixed transform (scale/rotate/translate or object_to_world): give the transform in each key"),
            ))
        }
        Some(keys) => mesh_path(index, m, keys)?,
        None => {
            if let Some(s) = &m.scheme {
                return Err(Located::new(
                    s.span(),
                    format!("`mesh[{index}].scheme` needs `[[mesh.keys]]`: a fixed mesh does not move"),
                ));
            }
            (transform(&format!("mesh[{index}]"), raw.span(), &fields)?, None)
        }
    };
    Ok(MeshDesc {
        source: MeshSource::Obj(path),
        world_from_object,
        motion,
        albedo,
        emission,
        double_sided: m.double_sided.unwrap_or(true),
    })
}

#[cfg(test)]
mod tests {
    use std::path::Path;

    use super::super::file::{parse_scene, SceneError};
    use glam::DVec3;

    const HEAD: &str = "[camera]\n[[camera.keys]]\ntime = 0.0\neye = [0.0, 0.0, 5.0]\nlook = [0.0, 0.0, 0.0]\nup = [0.0, 1.0, 0.0]\nfov = 40.0\n[[mesh]]\npath = \"m.obj\"\n";

    fn parse(mesh: &str) -> Result<super::MeshDesc, (usize, String)> {
        match parse_scene(&format!("{HEAD}{mesh}"), Path::new("s.toml")) {
            Ok(s) => Ok(s.meshes[0].clone()),
            Err(SceneError::At { line, message, .. }) => Err((line, message)),
            Err(e) => panic!("{e}"),
        }
    }

    const KEY0: &str = "[[mesh.keys]]\ntime = 0.0\ntranslate = [0.0, 0.0, 0.0]\n";

    /// Two consecutive keys at one time are a jump: x = 2t up to 0.5 (its left limit 1
    /// at the jump), then 4 + 2(t − 0.5) from the second key at 0.5; a key refused after the
    /// jump is located at its own key in the file (index into all the keys).
    #[test]
    fn two_keys_at_one_time_are_a_jump() {
        let keys = |second: &str| {
            format!("{KEY0}[[mesh.keys]]\ntime = 0.5\ntranslate = [1.0, 0.0, 0.0]\n[[mesh.keys]]\ntime = 0.5\ntranslate = [4.0, 0.0, 0.0]\n[[mesh.keys]]\ntime = 1.0\n{second}\n")
        };
        let p = parse(&keys("translate = [6.0, 0.0, 0.0]"))
            .unwrap()
            .motion
            .unwrap();
        assert_eq!(p.jump_times().collect::<Vec<_>>(), vec![0.5]);
        for (t, x) in [(0.25, 0.5), (0.5, 4.0), (0.75, 5.0), (1.0, 6.0)] {
            assert_eq!(p.world_from_object(t).w_axis.x, x, "t = {t}");
        }
        let left = crate::TimeSampled::sample(p.piece_at(0.25), 0.5);
        assert_eq!(left.world_from_camera.w_axis.x, 1.0);
        let (line, msg) = parse(&format!(
            "scheme = \"alexa\"\n{}",
            keys("rotate = { axis = [0.0, 1.0, 0.0], degrees = 180.0 }")
        ))
        .unwrap_err();
        assert_eq!(line, 20, "{msg}");
        assert!(msg.contains("key 3:"), "{msg}");
    }

    #[test]
    fn keys_build_a_path_and_one_key_is_static() {
        let m = parse(&format!("scheme = \"matrix-lerp\"\n{KEY0}[[mesh.keys]]\ntime = 1.0\ntranslate = [2.0, 0.0, 0.0]\nrotate = {{ axis = [0.0, 1.0, 0.0], degrees = 0.0 }}\n")).unwrap();
        let p = m.motion.unwrap();
        assert_eq!(p.scheme(), crate::Scheme::MatrixLerp);
        assert_eq!(
            p.world_from_object(0.5).w_axis.truncate(),
            DVec3::new(1.0, 0.0, 0.0)
        );
        let one = parse("[[mesh.keys]]\ntime = 0.0\nobject_to_world = [[1.0, 0.0, 0.0, 3.0], [0.0, 1.0, 0.0, 0.0], [0.0, 0.0, 1.0, 0.0], [0.0, 0.0, 0.0, 1.0]]\n").unwrap();
        assert!(one.motion.is_none());
        assert_eq!(one.world_from_object.w_axis.x, 3.0);
        let default = parse(&format!("{KEY0}[[mesh.keys]]\ntime = 1.0\nscale = 2.0\n")).unwrap();
        assert_eq!(default.motion.unwrap().scheme(), crate::Scheme::TrsSlerp);
    }

    /// `double_sided`: true when absent, as written otherwise; not a boolean is refused
    /// on its line.
    #[test]
    fn double_sided_defaults_to_true() {
        assert!(parse("").unwrap().double_sided);
        assert!(!parse("double_sided = false\n").unwrap().double_sided);
        assert!(parse("double_sided = true\n").unwrap().double_sided);
        let (line, msg) = parse("albedo = [0.5, 0.5, 0.5]\ndouble_sided = 0\n").unwrap_err();
        assert_eq!(line, HEAD.lines().count() + 2, "{msg}");
        assert!(msg.contains("bool"), "{msg}");
    }

    /// Bad keys are located at the key (line numbers count from the file's first line).
    #[test]
    fn bad_keys_are_located() {
        let head_lines = HEAD.lines().count();
        let cases = [
            (format!("{KEY0}[[mesh.keys]]\ntime = -1.0\nscale = 2.0\n"), 5, "must increase"),
            (format!("{KEY0}[[mesh.keys]]\ntime = nan\n"), 5, "must be finite"),
            (format!("{KEY0}[[mesh.keys]]\ntime = 1.0\nscale = [1.0, 0.0, 1.0]\n"), 6, "positive"),
            (format!("{KEY0}[[mesh.keys]]\ntime = 1.0\nscale = 2.0\nobject_to_world = [[1.0, 0.0, 0.0, 0.0], [0.0, 1.0, 0.0, 0.0], [0.0, 0.0, 1.0, 0.0], [0.0, 0.0, 0.0, 1.0]]\n"), 4, "both"),
            (format!("{KEY0}[[mesh.keys]]\ntime = 1.0\nobject_to_world = [[1.0, 0.0, 0.0, 0.0], [0.0, 1.0, 0.0, 0.0], [0.0, 0.0, 0.0, 0.0], [0.0, 0.0, 0.0, 1.0]]\n"), 4, "singular"),
            (format!("{KEY0}[[mesh.keys]]\ntime = 1.0\nobject_to_world = [[1.0, 0.0, 0.0, 0.0], [0.0, 1.0, 0.0, 0.0], [0.0, 0.0, 1.0, 0.0], [0.0, 0.0, 1.0, 1.0]]\n"), 6, "affine"),
            (format!("scheme = \"alexa\"\n{KEY0}[[mesh.keys]]\ntime = 1.0\nrotate = {{ axis = [0.0, 1.0, 0.0], degrees = 180.0 }}\n"), 5, "alexa"),
            (format!("scheme = \"slerp\"\n{KEY0}"), 1, "mesh[0].scheme"),
            ("scheme = \"screw\"\n".to_string(), 1, "needs `[[mesh.keys]]`"),
            (format!("translate = [1.0, 0.0, 0.0]\n{KEY0}"), -1, "both `keys`"),
        ];
        for (text, line, want) in cases {
            let (got_line, msg) = parse(&text).unwrap_err();
            assert!(msg.contains(want), "{text}: {msg}");
            let want_line = (head_lines as i64 + line) as usize;
            assert_eq!(got_line, want_line, "{text}: {msg}");
        }
    }
}
