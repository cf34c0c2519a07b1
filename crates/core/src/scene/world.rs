//! The rest of a scene: image settings, meshes and their transforms, the sun, area
//! lights and the sky; and the whole scene from its raw tables.

use std::path::Path;

use glam::{DMat4, DVec3};
use toml::Spanned;

use super::camera::camera;
use super::check::{colour, int_in, is_singular, matrix_rows, vec3};
use super::error::Located;
use super::file::{MAX_IMAGE_SIDE, MAX_SPP};
use super::raw::{RawImage, RawMesh, RawRotate, RawScale, RawScene};
use super::{AreaLight, ImageSettings, MeshDesc, SceneDesc, Sun};

/// `[image]`: width and height in 1..=[`MAX_IMAGE_SIDE`], spp in 1..=[`MAX_SPP`], a
/// u32 seed; 640×480, 16 spp, seed 0 for what is absent.
pub(super) fn image(raw: Option<&Spanned<RawImage>>) -> Result<ImageSettings, Located> {
    let mut out = ImageSettings {
        width: 640,
        height: 480,
        spp: 16,
        seed: 0,
    };
    let Some(raw) = raw else { return Ok(out) };
    let raw = raw.get_ref();
    let side = i64::from(MAX_IMAGE_SIDE);
    if let Some(w) = &raw.width {
        out.width = int_in("image.width", w, 1, side)? as u32;
    }
    if let Some(h) = &raw.height {
        out.height = int_in("image.height", h, 1, side)? as u32;
    }
    if let Some(s) = &raw.spp {
        out.spp = int_in("image.spp", s, 1, i64::from(MAX_SPP))? as u32;
    }
    if let Some(s) = &raw.seed {
        out.seed = int_in("image.seed", s, 0, i64::from(u32::MAX))? as u32;
    }
    Ok(out)
}

/// `mesh[index].scale`: one positive number or three, 1 when absent.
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

/// `mesh[index].rotate`: `{ axis, degrees }` with a non-zero axis, the identity when
/// absent.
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

/// A mesh's object-to-world transform: `object_to_world`, or translate · rotate ·
/// scale (not both), refused when singular ([`is_singular`]).
fn mesh_transform(index: usize, raw: &Spanned<RawMesh>) -> Result<DMat4, Located> {
    let m = raw.get_ref();
    let field = |f: &str| format!("mesh[{index}].{f}");
    let trs_given = m.scale.is_some() || m.rotate.is_some() || m.translate.is_some();
    let world_from_object = match (&m.object_to_world, trs_given) {
        (Some(_), true) => {
            return Err(Located::new(
                raw.span(),
                format!(
                    "mesh[{index}] has both `object_to_world` and scale/rotate/translate: give one"
                ),
            ))
        }
        (Some(mat), false) => matrix_rows(&field("object_to_world"), mat)?,
        (None, _) => {
            let s = mesh_scale(&field("scale"), m.scale.as_ref())?;
            let r = mesh_rotation(&field("rotate"), m.rotate.as_ref())?;
            let t = match &m.translate {
                None => DVec3::ZERO,
                Some(t) => vec3(&field("translate"), t)?,
            };
            DMat4::from_translation(t) * r * DMat4::from_scale(s)
        }
    };
    if is_singular(&world_from_object) {
        return Err(Located::new(
            raw.span(),
            format!("mesh[{index}]: the object-to-world transform is singular"),
        ));
    }
    Ok(world_from_object)
}

/// `mesh[index]`: a non-empty OBJ path (resolved against `dir`), albedo in [0, 1]
/// (0.8 when absent), emission (0 when absent) and the transform.
fn mesh(index: usize, raw: &Spanned<RawMesh>, dir: &Path) -> Result<MeshDesc, Located> {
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
    let world_from_object = mesh_transform(index, raw)?;
    Ok(MeshDesc {
        path,
        world_from_object,
        albedo,
        emission,
    })
}

/// The whole scene: image, camera, meshes, sun, area lights (refused when their edges
/// are parallel) and sky, in that order.
pub(super) fn scene(raw: &RawScene, dir: &Path) -> Result<SceneDesc, Located> {
    let image = image(raw.image.as_ref())?;
    let camera = camera(&raw.camera)?;
    let meshes = raw
        .mesh
        .iter()
        .enumerate()
        .map(|(i, m)| mesh(i, m, dir))
        .collect::<Result<Vec<_>, _>>()?;
    let sun = match &raw.sun {
        None => None,
        Some(s) => {
            let r = s.get_ref();
            let d = vec3("sun.direction", &r.direction)?;
            let direction = d.try_normalize().ok_or_else(|| {
                Located::new(r.direction.span(), "`sun.direction` must be non-zero")
            })?;
            Some(Sun {
                direction,
                irradiance: colour("sun.irradiance", &r.irradiance)?,
            })
        }
    };
    let area_lights = raw
        .area_light
        .iter()
        .enumerate()
        .map(|(i, l)| {
            let r = l.get_ref();
            let f = |n: &str| format!("area_light[{i}].{n}");
            let light = AreaLight {
                corner: vec3(&f("corner"), &r.corner)?,
                edge_u: vec3(&f("edge_u"), &r.edge_u)?,
                edge_v: vec3(&f("edge_v"), &r.edge_v)?,
                emission: colour(&f("emission"), &r.emission)?,
            };
            if light.edge_u.cross(light.edge_v).length() <= 0.0 {
                return Err(Located::new(
                    l.span(),
                    format!(
                        "area_light[{i}]: edge_u and edge_v are parallel: the light has no area"
                    ),
                ));
            }
            Ok(light)
        })
        .collect::<Result<Vec<_>, _>>()?;
    let sky = match &raw.sky {
        None => DVec3::ZERO,
        Some(s) => colour("sky.radiance", &s.get_ref().radiance)?,
    };
    Ok(SceneDesc {
        image,
        camera,
        meshes,
        sun,
        area_lights,
        sky,
    })
}
