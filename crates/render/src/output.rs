//! Image output: PNG (8-bit sRGB) and OpenEXR (linear f32 RGB plus depth Z), picked by
//! the path's extension, written to a unique temporary file in the same folder
//! (`tempfile`) and renamed over the target only when complete.

use std::path::Path;

use crate::error::RenderError;
use crate::image::{srgb8, Image};

/// Write `image` to `path`: `.png` as 8-bit sRGB, `.exr` as linear f32 R, G, B and the
/// depth channel Z, through [`write_atomic`].
///
/// # Errors
/// `RenderError::Output` naming the path for an unknown extension, a missing output
/// folder, or a failed write or rename.
pub fn write_image(image: &Image, path: &Path) -> Result<(), RenderError> {
    let fail = |message: String| RenderError::Output {
        path: path.to_path_buf(),
        message,
    };
    let ext = path
        .extension()
        .and_then(|e| e.to_str())
        .map(str::to_ascii_lowercase);
    let format = match ext.as_deref() {
        Some("png") => Format::Png,
        Some("exr") => Format::Exr,
        Some(other) => {
            return Err(fail(format!(
                "unknown image format `.{other}`: use .png or .exr"
            )))
        }
        None => return Err(fail("no file extension: use .png or .exr".into())),
    };
    let n = image.width as usize * image.height as usize;
    if image.rgb.len() != n || image.depth.len() != n {
        return Err(fail(format!(
            "image buffers do not match {}×{}",
            image.width, image.height
        )));
    }
    write_atomic(path, |tmp| match format {
        Format::Png => write_png(image, tmp),
        Format::Exr => write_exr(image, tmp),
    })
}

/// Write a file as a whole or not at all: `write` fills a uniquely named temporary file
/// in `path`'s folder, which is then renamed over `path`. On any failure the temporary
/// file is removed and `path` is untouched; two writers in one process cannot collide.
///
/// # Errors
/// `RenderError::Output` naming `path` for a missing folder, the writer's own message,
/// or a failed rename.
pub fn write_atomic(
    path: &Path,
    write: impl FnOnce(&Path) -> Result<(), String>,
) -> Result<(), RenderError> {
    let fail = |message: String| RenderError::Output {
        path: path.to_path_buf(),
        message,
    };
    let dir = match path.parent() {
        Some(d) if !d.as_os_str().is_empty() => d,
        _ => Path::new("."),
    };
    if !dir.is_dir() {
        return Err(fail(format!(
            "output folder {} does not exist",
            dir.display()
        )));
    }
    let name = path
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_default();
    let prefix = format!(".{name}.");
    let mut builder = tempfile::Builder::new();
    builder.prefix(&prefix).suffix(".tmp");
    // tempfile creates 0600 files; an image is as readable as any file the user writes.
    #[cfg(unix)]
    builder
        .permissions(<std::fs::Permissions as std::os::unix::fs::PermissionsExt>::from_mode(0o644));
    let tmp = builder
        .tempfile_in(dir)
        .map_err(|e| fail(format!("cannot create a temporary file: {e}")))?;
    write(tmp.path()).map_err(fail)?;
    tmp.persist(path)
        .map_err(|e| fail(format!("cannot rename the finished file into place: {e}")))?;
    Ok(())
}

enum Format {
    Png,
    Exr,
}

fn write_png(image: &Image, path: &Path) -> Result<(), String> {
    let bytes: Vec<u8> = image
        .rgb
        .iter()
        .flat_map(|p| [srgb8(p[0]), srgb8(p[1]), srgb8(p[2])])
        .collect();
    image::save_buffer_with_format(
        path,
        &bytes,
        image.width,
        image.height,
        image::ExtendedColorType::Rgb8,
        image::ImageFormat::Png,
    )
    .map_err(|e| format!("PNG write failed: {e}"))
}

fn write_exr(image: &Image, path: &Path) -> Result<(), String> {
    use exr::prelude::*;
    let w = image.width as usize;
    let channels = SpecificChannels::build()
        .with_channel("R")
        .with_channel("G")
        .with_channel("B")
        .with_channel("Z")
        .with_pixel_fn(|pos: Vec2<usize>| {
            let i = pos.y() * w + pos.x();
            let p = image.rgb[i];
            (p[0], p[1], p[2], image.depth[i])
        });
    let img = exr::image::Image::from_channels((w, image.height as usize), channels);
    // Compressed in order on one thread: exr's parallel writer stores the 64×64 tiles in
    // the order its workers finish (the file's line order is "unspecified"), so the same
    // picture could be written as different bytes; in order, it is always the same file.
    img.write()
        .non_parallel()
        .to_file(path)
        .map_err(|e| format!("OpenEXR write failed: {e}"))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn tiny() -> Image {
        Image {
            width: 2,
            height: 1,
            rgb: vec![[0.0, 0.5, 1.0], [0.2, 0.2, 0.2]],
            depth: vec![1.5, f32::INFINITY],
            primitive: vec![0, crate::layout::MISS],
        }
    }

    fn dir() -> std::path::PathBuf {
        let d = std::env::temp_dir().join(format!("shutter-render-output-{}", std::process::id()));
        std::fs::create_dir_all(&d).unwrap();
        d
    }

    #[test]
    fn exr_of_many_tiles_is_the_same_bytes_every_time() {
        let (w, h) = (300u32, 200u32);
        let n = (w * h) as usize;
        let image = Image {
            width: w,
            height: h,
            rgb: (0..n).map(|i| [i as f32, (i % 7) as f32, 0.5]).collect(),
            depth: vec![1.0; n],
            primitive: vec![0; n],
        };
        // A folder of its own: the round trip counts temporary files in dir().
        let d = dir().join("many-tiles");
        std::fs::create_dir_all(&d).unwrap();
        let first = d.join("a.exr");
        write_image(&image, &first).unwrap();
        for k in 0..4 {
            let again = d.join(format!("b{k}.exr"));
            write_image(&image, &again).unwrap();
            assert!(std::fs::read(&first).unwrap() == std::fs::read(&again).unwrap());
        }
    }

    #[test]
    fn png_and_exr_round_trip() {
        let d = dir();
        let png = d.join("a.png");
        write_image(&tiny(), &png).unwrap();
        let back = image::open(&png).unwrap().to_rgb8();
        assert_eq!(back.get_pixel(0, 0).0, [0, 188, 255]);
        let exr_path = d.join("a.exr");
        write_image(&tiny(), &exr_path).unwrap();
        use exr::prelude::*;
        let img = read_all_data_from_file(&exr_path).unwrap();
        let names: Vec<String> = img.layer_data[0]
            .channel_data
            .list
            .iter()
            .map(|c| c.name.to_string())
            .collect();
        assert_eq!(names, ["B", "G", "R", "Z"]);
        // No temporary files left behind.
        let leftovers: Vec<_> = std::fs::read_dir(&d)
            .unwrap()
            .filter_map(|e| e.ok())
            .filter(|e| e.file_name().to_string_lossy().ends_with(".tmp"))
            .collect();
        assert!(leftovers.is_empty());
        #[cfg(unix)]
        {
            use std::os::unix::fs::PermissionsExt;
            let mode = std::fs::metadata(&png).unwrap().permissions().mode();
            assert_eq!(mode & 0o777, 0o644, "{mode:o}");
        }
    }

    #[test]
    fn bad_extension_and_missing_folder_are_named() {
        let d = dir();
        let e = write_image(&tiny(), &d.join("a.jpg"))
            .unwrap_err()
            .to_string();
        assert!(e.contains(".jpg") && e.contains("a.jpg"), "{e}");
        let missing = d.join("no-such-dir").join("a.png");
        let e = write_image(&tiny(), &missing).unwrap_err().to_string();
        assert!(e.contains("no-such-dir"), "{e}");
        assert!(!missing.exists());
    }

    #[test]
    fn failure_overwrites_nothing() {
        let d = dir();
        let p = d.join("keep.png");
        std::fs::write(&p, b"old").unwrap();
        let mut bad = tiny();
        bad.rgb.pop();
        assert!(write_image(&bad, &p).is_err());
        assert_eq!(std::fs::read(&p).unwrap(), b"old");
    }
}
