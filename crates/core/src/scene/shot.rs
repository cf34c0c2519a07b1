//! A scene from a glTF shot: a scene file's `[gltf]` table, or a `.gltf`/`.glb` given
//! on its own. The glTF file gives the meshes (with materials and motion), the camera's
//! keys and the sun; the scene file gives what glTF does not say or what it overrides:
//! `[image]`, `[camera]` (scheme, lookup, table, warp, budget, shutter or film shutter,
//! rolling shutter; its own keys, if it has any, replace the glTF camera), more
//! `[[mesh]]`es, `[sun]` (replacing the glTF's), `[[area_light]]`s and `[sky]`.
//!
//! Defaults: the film shutter at 24 fps (180°, centred on the frame of the camera's
//! first key, as `camera.fps = 24` in a scene file); the image's long side 640 px and its
//! short side from the camera's `aspectRatio` (640×480 without one): width 640 and
//! height round(640 / a) for a ≥ 1, height 640 and width round(640·a) below. An
//! `[image]` with one side gives the other from the aspect ratio; with both, they must
//! keep it to whole pixels ([`CameraAspect`], the aspect rule), or the scene is refused
//! naming the camera and the sizes that fit. The scene keeps the rule
//! ([`SceneDesc::aspect`]) for sizes given later (`--size`).

use std::path::Path;

use toml::Spanned;

use super::camera::{camera_with_keys, keys};
use super::error::{locate, Located, SceneError};
use super::raw::{RawCamera, RawGltf, RawGltfScene, RawKeys};
use super::world::{image, world, RawWorld};
use super::{CameraAspect, ImageSettings, SceneDesc};
use crate::gltf::{read_gltf, GltfError};

/// The frame rate of a glTF shot whose scene file gives neither `camera.fps` nor
/// `camera.shutter`: 24 fps, Blender's default and the cinema's.
pub const GLTF_DEFAULT_FPS: f64 = 24.0;

/// The image's long side when the scene file gives no size, pixels.
const LONG_SIDE: u32 = 640;

/// The image size from the camera's aspect ratio as the module docs state; an `[image]`
/// with both sides must keep it ([`CameraAspect::check`]).
fn sized(
    mut image: ImageSettings,
    raw: &RawGltfScene,
    aspect: Option<&CameraAspect>,
) -> Result<ImageSettings, Located> {
    let given = raw.image.as_ref().map_or((false, false), |i| {
        (i.get_ref().width.is_some(), i.get_ref().height.is_some())
    });
    let Some(aspect) = aspect else {
        return Ok(image);
    };
    let a = aspect.ratio;
    let side = |x: f64| (x.round() as u32).clamp(1, super::MAX_IMAGE_SIDE);
    match given {
        (true, true) => {
            let span = raw.image.as_ref().map_or(0..0, Spanned::span);
            aspect
                .check(image.width, image.height)
                .map_err(|e| Located::new(span, format!("[image]: {e}")))?;
        }
        (true, false) => image.height = side(f64::from(image.width) / a),
        (false, true) => image.width = side(f64::from(image.height) * a),
        (false, false) if a >= 1.0 => {
            image.width = LONG_SIDE;
            image.height = side(f64::from(LONG_SIDE) / a);
        }
        (false, false) => {
            image.height = LONG_SIDE;
            image.width = side(f64::from(LONG_SIDE) * a);
        }
    }
    Ok(image)
}

/// The scene of a `[gltf]` scene file (`dir` its folder), and the glTF's warnings.
fn build(raw: &RawGltfScene, dir: &Path) -> Result<(SceneDesc, Vec<String>), SceneOrLocated> {
    let g: &Spanned<RawGltf> = raw.gltf.as_ref().expect("a [gltf] table");
    let path = dir.join(g.get_ref().path.get_ref());
    let name = g.get_ref().camera.as_ref().map(|c| c.get_ref().as_str());
    let shot = read_gltf(&path, name).map_err(SceneOrLocated::Gltf)?;
    let image = image(raw.image.as_ref()).map_err(SceneOrLocated::Located)?;
    let default_camera = Spanned::new(0..0, RawCamera::<Option<RawKeys>>::default());
    let rc = raw.camera.as_ref().unwrap_or(&default_camera);
    let mut c = rc.get_ref().clone();
    if c.fps.is_none() && c.shutter.is_none() {
        c.fps = Some(Spanned::new(rc.span(), GLTF_DEFAULT_FPS));
    }
    let own_keys = c.keys.clone();
    let aspect = match &own_keys {
        Some(_) => None,
        None => shot.camera.as_ref().and_then(|k| {
            k.aspect_ratio.map(|ratio| CameraAspect {
                file: path.clone(),
                camera: k.object.clone(),
                ratio,
            })
        }),
    };
    let (camera, film) = match own_keys {
        Some(k) => {
            camera_with_keys(&c, rc.span(), None, || keys(&k)).map_err(SceneOrLocated::Located)?
        }
        None => {
            let Some(cam) = &shot.camera else {
                return Err(SceneOrLocated::Gltf(GltfError {
                    file: path,
                    object: "cameras".into(),
                    message: "the file has no camera and the scene gives no `[[camera.keys]]`: export one (Blender: enable `export_cameras`, Include → Cameras) or give the keys".into(),
                }));
            };
            camera_with_keys(&c, rc.span(), cam.chain.as_ref(), || Ok(cam.keys.clone()))
                .map_err(SceneOrLocated::Located)?
        }
    };
    let w = world(
        RawWorld {
            mesh: &raw.mesh,
            sun: raw.sun.as_ref(),
            area_light: &raw.area_light,
            sky: raw.sky.as_ref(),
        },
        dir,
    )
    .map_err(SceneOrLocated::Located)?;
    let image = sized(image, raw, aspect.as_ref()).map_err(SceneOrLocated::Located)?;
    let mut meshes = shot.meshes;
    meshes.extend(w.meshes);
    let scene = SceneDesc {
        image,
        camera,
        meshes,
        sun: w.sun.or(shot.sun),
        area_lights: w.area_lights,
        sky: w.sky,
        film,
        aspect,
    };
    Ok((scene, shot.warnings))
}

/// A glTF error, or a problem located in the scene file's text.
enum SceneOrLocated {
    Gltf(GltfError),
    Located(Located),
}

/// Parse a scene file with a `[gltf]` table (`text` is the file's content).
pub(super) fn parse_gltf_scene(
    raw: &RawGltfScene,
    text: &str,
    file: &Path,
) -> Result<(SceneDesc, Vec<String>), SceneError> {
    let dir = file.parent().unwrap_or(Path::new("."));
    build(raw, dir).map_err(|e| match e {
        SceneOrLocated::Gltf(g) => SceneError::Gltf(g),
        SceneOrLocated::Located(l) => locate(file, text, l),
    })
}

/// The scene of a `.gltf`/`.glb` file on its own: every default of the module docs.
pub(super) fn glb_scene(file: &Path) -> Result<(SceneDesc, Vec<String>), SceneError> {
    let name = file
        .file_name()
        .map_or_else(String::new, |n| n.to_string_lossy().into_owned());
    let raw = RawGltfScene {
        gltf: Some(Spanned::new(
            0..0,
            RawGltf {
                path: Spanned::new(0..0, name),
                camera: None,
            },
        )),
        ..RawGltfScene::default()
    };
    parse_gltf_scene(&raw, "", file)
}

#[cfg(test)]
mod tests {
    use std::path::{Path, PathBuf};

    use glam::DVec3;

    use super::super::file::{load_scene, load_scene_with_warnings, parse_scene, SceneError};
    use crate::gltf::fixture::GltfWriter;
    use crate::scheme::Scheme;

    /// A shot: one triangle (node "Box", moving +2 in x over key times 1/24 and 25/24 s,
    /// Blender's frames 1 and 25) and a camera node "Cam" at z = 5 with yfov 0.5 and
    /// `aspect`; written as `name` in a fresh folder.
    fn shot(name: &str, aspect: &str, camera: bool) -> PathBuf {
        let d = std::env::temp_dir().join(format!("shutter-shot-{}-{name}", std::process::id()));
        std::fs::create_dir_all(&d).unwrap();
        let mut w = GltfWriter::new();
        let pos = w.floats(&[0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0, 0.0], "VEC3", 3);
        let t = w.floats(&[1.0 / 24.0, 25.0 / 24.0], "SCALAR", 1);
        let v = w.floats(&[0.0, 0.0, 0.0, 2.0, 0.0, 0.0], "VEC3", 3);
        let (cam_node, cameras) = if camera {
            (
                ", {\"name\": \"Cam\", \"camera\": 0, \"translation\": [0.0, 0.0, 5.0]}".to_string(),
                format!(", \"cameras\": [{{\"type\": \"perspective\", \"perspective\": {{\"yfov\": 0.5{aspect}, \"znear\": 0.1}}}}]"),
            )
        } else {
            (String::new(), String::new())
        };
        let members = format!(
            "\"nodes\": [{{\"name\": \"Box\", \"mesh\": 0}}{cam_node}], \
             \"meshes\": [{{\"primitives\": [{{\"attributes\": {{\"POSITION\": {pos}}}}}]}}]{cameras}, \
             \"animations\": [{{\"samplers\": [{{\"input\": {t}, \"output\": {v}}}], \"channels\": [{{\"sampler\": 0, \"target\": {{\"node\": 0, \"path\": \"translation\"}}}}]}}]"
        );
        let f = d.join(name);
        std::fs::write(&f, w.glb(&members)).unwrap();
        f
    }

    /// On its own: 24 fps, a 180° shutter centred on frame 1 (the camera's one key sits
    /// at the shot's first key time, 1/24 s), 640 × round(640/1.5) = 640×427.
    #[test]
    fn a_glb_alone_takes_the_defaults() {
        let f = shot("alone.glb", ", \"aspectRatio\": 1.5", true);
        let s = load_scene(&f).unwrap();
        assert_eq!((s.image.width, s.image.height, s.image.spp), (640, 427, 16));
        let (open, close) = (s.camera.shutter.open, s.camera.shutter.close);
        let frame = f64::from(1.0f32 / 24.0) * 24.0;
        assert!((open - (frame - 0.25) / 24.0).abs() < 1e-15, "{open}");
        assert!((close - (frame + 0.25) / 24.0).abs() < 1e-15, "{close}");
        assert_eq!(s.camera.path.keys().len(), 1);
        assert_eq!(s.meshes.len(), 1);
        assert!(s.meshes[0].motion.is_some());
        // Portrait: the height is the long side.
        let f = shot("tall.glb", ", \"aspectRatio\": 0.5", true);
        let s = load_scene(&f).unwrap();
        assert_eq!((s.image.width, s.image.height), (320, 640));
        let f = shot("free.glb", "", true);
        let s = load_scene(&f).unwrap();
        assert_eq!((s.image.width, s.image.height), (640, 480));
    }

    #[test]
    fn a_scene_file_brings_a_gltf_in_with_overrides() {
        let f = shot("in.glb", ", \"aspectRatio\": 2.0", true);
        let dir = f.parent().unwrap();
        let toml = dir.join("scene.toml");
        let text = "[gltf]\npath = \"in.glb\"\ncamera = \"Cam\"\n[image]\nwidth = 100\nspp = 2\n[camera]\nscheme = \"screw\"\nshutter = [0.0, 1.0]\n[sun]\ndirection = [0.0, 1.0, 0.0]\nirradiance = [1.0, 1.0, 1.0]\n[sky]\nradiance = [0.5, 0.5, 0.5]\n";
        std::fs::write(&toml, text).unwrap();
        let (s, warnings) = load_scene_with_warnings(&toml).unwrap();
        assert!(warnings.is_empty(), "{warnings:?}");
        assert_eq!((s.image.width, s.image.height, s.image.spp), (100, 50, 2));
        assert_eq!(s.camera.path.scheme(), Scheme::Screw);
        assert_eq!((s.camera.shutter.open, s.camera.shutter.close), (0.0, 1.0));
        assert_eq!(s.sun.unwrap().direction, DVec3::Y);
        assert_eq!(s.sky, DVec3::splat(0.5));
        // The scene's own camera keys replace the glTF's camera (and its aspect).
        let own = "[gltf]\npath = \"in.glb\"\n[camera]\n[[camera.keys]]\ntime = 0.0\neye = [0.0, 0.0, 9.0]\nlook = [0.0, 0.0, 0.0]\nup = [0.0, 1.0, 0.0]\nfov = 30.0\n";
        let s = parse_scene(own, &toml).unwrap();
        assert_eq!(s.camera.path.keys()[0].fov_deg, 30.0);
        assert_eq!((s.image.width, s.image.height), (640, 480));
        // Errors: an unknown field is located in the scene file; an absent camera node
        // names the glTF file and object.
        match parse_scene("[gltf]\npath = \"in.glb\"\nzoom = 2\n", &toml) {
            Err(SceneError::At { line, message, .. }) => {
                assert_eq!(line, 3, "{message}");
                assert!(message.contains("zoom"), "{message}");
            }
            other => panic!("{other:?}"),
        }
        match parse_scene("[gltf]\npath = \"in.glb\"\ncamera = \"Crane\"\n", &toml) {
            Err(SceneError::Gltf(e)) => {
                assert_eq!(e.file, dir.join("in.glb"));
                assert_eq!(e.object, "nodes");
            }
            other => panic!("{other:?}"),
        }
    }

    /// The aspect rule: an `[image]` with both sides keeps the camera's `aspectRatio` to
    /// whole pixels or is refused at the `[image]` table, naming the glTF camera and the
    /// sizes that fit; the scene carries the rule for later sizes; own keys lift it.
    #[test]
    fn an_image_of_another_shape_than_the_camera_is_refused() {
        let f = shot("aspect.glb", ", \"aspectRatio\": 1.5", true);
        let dir = f.parent().unwrap();
        let toml = dir.join("aspect.toml");
        let scene =
            |size: &str| format!("[gltf]\npath = \"aspect.glb\"\n[image]\n{size}\nspp = 2\n");
        match parse_scene(&scene("width = 100\nheight = 100"), &toml) {
            Err(SceneError::At { line, message, .. }) => {
                assert_eq!(line, 3, "{message}");
                let want = format!(
                    "[image]: {}: cameras[0] (node \"Cam\"): aspectRatio 1.5 does not fit a 100x100 image beyond rounding to whole pixels: 100x67 or 150x100 would",
                    f.display()
                );
                assert!(message.starts_with(&want), "{message}");
            }
            other => panic!("{other:?}"),
        }
        // 100/1.5 = 66.67: 67 fits, 66 does not; 150x100 is exact.
        assert!(parse_scene(&scene("width = 100\nheight = 66"), &toml).is_err());
        for (w, h) in [(100, 67), (150, 100)] {
            let s = parse_scene(&scene(&format!("width = {w}\nheight = {h}")), &toml).unwrap();
            assert_eq!((s.image.width, s.image.height), (w, h));
            let a = s.aspect.expect("the glTF camera's aspect");
            assert_eq!((a.ratio, a.file.as_path()), (1.5, f.as_path()));
            assert_eq!(a.camera, "cameras[0] (node \"Cam\")");
        }
        // No aspectRatio, or the scene's own keys: any size.
        let free = shot("aspect-free.glb", "", true);
        let text = "[gltf]\npath = \"aspect-free.glb\"\n[image]\nwidth = 100\nheight = 100\n";
        let free_toml = free.parent().unwrap().join("aspect.toml");
        assert_eq!(parse_scene(text, &free_toml).unwrap().aspect, None);
        let own = format!("{}[camera]\n[[camera.keys]]\ntime = 0.0\neye = [0.0, 0.0, 9.0]\nlook = [0.0, 0.0, 0.0]\nup = [0.0, 1.0, 0.0]\nfov = 30.0\n", scene("width = 100\nheight = 100"));
        let s = parse_scene(&own, &toml).unwrap();
        assert_eq!(
            ((s.image.width, s.image.height), s.aspect),
            ((100, 100), None)
        );
    }

    #[test]
    fn no_camera_when_one_is_needed() {
        let f = shot("nocam.glb", "", false);
        let e = load_scene(&f).unwrap_err();
        let SceneError::Gltf(g) = &e else {
            panic!("{e}")
        };
        assert_eq!(g.object, "cameras");
        assert!(
            e.to_string()
                .starts_with(&format!("{}: cameras: ", f.display())),
            "{e}"
        );
        assert!(e.to_string().contains("export_cameras"), "{e}");
        assert!(Path::new(&f).exists());
    }
}
