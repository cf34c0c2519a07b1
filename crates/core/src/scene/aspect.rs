//! The aspect rule of a glTF shot: a camera with an `aspectRatio` (glTF 2.0 §5.13,
//! width / height) fixes the image's shape, and an image size that is not that ratio
//! rounded to whole pixels is refused (README, "glTF shots"). Shutter keeps the vertical
//! fov, so a wider image would see more at the sides than the camera was framed for.
//!
//! A `w × h` image fits the ratio `a` when one side is the other side's image under
//! rounding: `h = round(w / a)` or `w = round(h · a)`. Every size the scene's defaults
//! give fits by construction (one side chosen, the other rounded from it).

use std::path::PathBuf;

use super::file::MAX_IMAGE_SIDE;

/// A glTF camera's `aspectRatio`, which every image of the scene must keep.
#[derive(Clone, Debug, PartialEq)]
pub struct CameraAspect {
    /// The glTF file.
    pub file: PathBuf,
    /// The camera as the file names it: `cameras[i]`, with its node, e.g.
    /// `cameras[0] (node "Camera")`.
    pub camera: String,
    /// Width / height, finite and positive.
    pub ratio: f64,
}

/// An image size that does not keep the camera's aspect ratio; its message names the
/// file, the camera object and the sizes that would fit.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[error("{}: {camera}: aspectRatio {ratio} does not fit a {width}x{height} image beyond rounding to whole pixels: {fits} (or give one side and the other follows)", file.display())]
pub struct AspectMismatch {
    /// The glTF file.
    pub file: PathBuf,
    /// The camera object ([`CameraAspect::camera`]).
    pub camera: String,
    /// The camera's aspect ratio, as the file writes it (glTF's numbers are f32).
    pub ratio: f32,
    /// The refused width.
    pub width: u32,
    /// The refused height.
    pub height: u32,
    /// The sizes that fit, in words: `640x427 or 720x480 would`.
    pub fits: String,
}

/// `round(x)` as an image side, when it is one (1 to [`MAX_IMAGE_SIDE`]).
fn side(x: f64) -> Option<u32> {
    let r = x.round();
    (r >= 1.0 && r <= f64::from(MAX_IMAGE_SIDE)).then_some(r as u32)
}

impl CameraAspect {
    /// Whether a `width × height` image keeps the ratio: `height = round(width / ratio)`
    /// or `width = round(height · ratio)` (module docs).
    #[must_use]
    pub fn fits(&self, width: u32, height: u32) -> bool {
        side(f64::from(width) / self.ratio) == Some(height)
            || side(f64::from(height) * self.ratio) == Some(width)
    }

    /// Refuse a `width × height` image that does not keep the ratio.
    ///
    /// # Errors
    /// [`AspectMismatch`] naming the sizes that fit: the width kept
    /// (`width × round(width / ratio)`) and the height kept (`round(height · ratio) ×
    /// height`), each where it is a valid image side.
    pub fn check(&self, width: u32, height: u32) -> Result<(), AspectMismatch> {
        if self.fits(width, height) {
            return Ok(());
        }
        let sizes: Vec<String> = [
            side(f64::from(width) / self.ratio).map(|h| (width, h)),
            side(f64::from(height) * self.ratio).map(|w| (w, height)),
        ]
        .into_iter()
        .flatten()
        .map(|(w, h)| format!("{w}x{h}"))
        .collect();
        let fits = match sizes.as_slice() {
            [] => "no size with either side kept fits".to_string(),
            [one] => format!("{one} would"),
            many => format!("{} would", many.join(" or ")),
        };
        Err(AspectMismatch {
            file: self.file.clone(),
            camera: self.camera.clone(),
            ratio: self.ratio as f32,
            width,
            height,
            fits,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn aspect(ratio: f64) -> CameraAspect {
        CameraAspect {
            file: PathBuf::from("shot.glb"),
            camera: "cameras[0] (node \"Cam\")".into(),
            ratio,
        }
    }

    #[test]
    fn sizes_that_round_to_the_ratio_fit_and_others_do_not() {
        // 16:9 as Blender writes it (1.7777778, f32): 1920x1080, 640x360 and 64x36 fit
        // (1920/1.7777778 = 1079.99996…), and so do both roundings of an odd width:
        // 101/1.7777778 = 56.81 → 57, 57·1.7777778 = 101.33 → 101.
        let a = aspect(f64::from(1.777_777_8f32));
        for (w, h) in [(1920, 1080), (640, 360), (64, 36), (101, 57), (1, 1)] {
            assert!(a.fits(w, h), "{w}x{h}");
        }
        // 1 px off in either side is more than rounding here; 4:3 is another shape.
        for (w, h) in [(640, 361), (641, 360), (640, 480), (100, 100)] {
            assert!(!a.fits(w, h), "{w}x{h}");
        }
        // 3:2: 100x67 (66.67 → 67) and 150x100 fit, 100x66 does not (66·1.5 = 99).
        let a = aspect(1.5);
        assert!(a.fits(100, 67) && a.fits(150, 100));
        assert!(!a.fits(100, 66));
    }

    #[test]
    fn a_mismatch_names_the_file_the_camera_and_the_sizes_that_fit() {
        let e = aspect(1.5).check(100, 100).unwrap_err();
        assert_eq!((e.width, e.height), (100, 100));
        assert_eq!(
            e.to_string(),
            "shot.glb: cameras[0] (node \"Cam\"): aspectRatio 1.5 does not fit a 100x100 image beyond rounding to whole pixels: 100x67 or 150x100 would (or give one side and the other follows)"
        );
        assert_eq!(aspect(1.5).check(150, 100), Ok(()));
        // The ratio as the file writes it, not its f64 widening.
        let e = aspect(f64::from(1.777_777_8f32))
            .check(640, 480)
            .unwrap_err();
        assert!(
            e.to_string()
                .contains("aspectRatio 1.7777778 does not fit a 640x480 image"),
            "{e}"
        );
        assert_eq!(e.fits, "640x360 or 853x480 would");
        // A side past the largest image is not offered.
        let e = aspect(4.0).check(16_000, 16_000).unwrap_err();
        assert_eq!(e.fits, "16000x4000 would");
    }
}
