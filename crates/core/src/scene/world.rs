//! The rest of a scene: image settings, the sun, area lights and the sky; and the
//! whole scene from its raw tables (meshes in [`super::mesh`]).

use std::path::Path;

use glam::DVec3;
use toml::Spanned;

use super::camera::camera;
use super::check::{colour, int_in, vec3};
use super::error::Located;
use super::file::{MAX_IMAGE_SIDE, MAX_SPP};
use super::mesh::mesh;
use super::raw::{RawAreaLight, RawImage, RawMesh, RawScene, RawSky, RawSun};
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

/// The whole scene: image, camera, meshes, sun, area lights (refused when their edges
/// are parallel) and sky, in that order.
pub(super) fn scene(raw: &RawScene, dir: &Path) -> Result<SceneDesc, Located> {
    let image = image(raw.image.as_ref())?;
    let (camera, film) = camera(&raw.camera)?;
    let w = world(
        RawWorld {
            mesh: &raw.mesh,
            sun: raw.sun.as_ref(),
            area_light: &raw.area_light,
            sky: raw.sky.as_ref(),
        },
        dir,
    )?;
    Ok(SceneDesc {
        image,
        camera,
        meshes: w.meshes,
        sun: w.sun,
        area_lights: w.area_lights,
        sky: w.sky,
        film,
        aspect: None,
    })
}

/// The tables of a scene file besides `[image]` and `[camera]`.
pub(super) struct RawWorld<'a> {
    pub(super) mesh: &'a [Spanned<RawMesh>],
    pub(super) sun: Option<&'a Spanned<RawSun>>,
    pub(super) area_light: &'a [Spanned<RawAreaLight>],
    pub(super) sky: Option<&'a Spanned<RawSky>>,
}

/// What [`world`] reads: meshes, the sun, area lights and the sky.
pub(super) struct World {
    pub(super) meshes: Vec<MeshDesc>,
    pub(super) sun: Option<Sun>,
    pub(super) area_lights: Vec<AreaLight>,
    pub(super) sky: DVec3,
}

/// Meshes, sun, area lights (refused when their edges are parallel) and sky, in that
/// order.
pub(super) fn world(raw: RawWorld<'_>, dir: &Path) -> Result<World, Located> {
    let meshes = raw
        .mesh
        .iter()
        .enumerate()
        .map(|(i, m)| mesh(i, m, dir))
        .collect::<Result<Vec<_>, _>>()?;
    let sun = match raw.sun {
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
    let sky = match raw.sky {
        None => DVec3::ZERO,
        Some(s) => colour("sky.radiance", &s.get_ref().radiance)?,
    };
    Ok(World {
        meshes,
        sun,
        area_lights,
        sky,
    })
}
