//! The comparison grid of `shutter compare`: one column a scheme, the render on top and
//! its difference against the reference scheme below, each labelled.

use std::path::Path;

use anyhow::{Context, Result};
use shutter_core::Scheme;
use shutter_render::{rmse, srgb8, write_atomic, Image};

use crate::font::{draw_text, CELL_H, CELL_W};

/// One column's content.
pub enum Tile {
    /// The scheme rendered.
    Image(Image),
    /// The scheme cannot take the path: why.
    Refused(String),
}

/// An RGB8 picture.
pub struct Picture {
    /// Width, pixels.
    pub width: u32,
    /// Height, pixels.
    pub height: u32,
    /// RGB8, row-major.
    pub rgb: Vec<u8>,
}

/// Amplification of the difference images, so that sub-percent differences show.
pub const DIFF_GAIN: f32 = 4.0;

fn wrap(text: &str, cols: usize) -> Vec<String> {
    let mut lines = Vec::new();
    let mut line = String::new();
    for word in text.split_whitespace() {
        if !line.is_empty() && line.len() + 1 + word.len() > cols {
            lines.push(std::mem::take(&mut line));
        }
        if !line.is_empty() {
            line.push(' ');
        }
        line.push_str(word);
    }
    if !line.is_empty() {
        lines.push(line);
    }
    lines
}

/// Lay the tiles out: row 1 the renders, row 2 |render − reference| × [`DIFF_GAIN`]
/// (linear, unclamped, then encoded like the renders), labelled with the unclamped RMSE.
///
/// # Errors
/// When no tile holds an image (nothing to size the grid by).
pub fn compose(tiles: &[(Scheme, Tile)], reference: Scheme) -> Result<Picture> {
    let (tw, th) = tiles
        .iter()
        .find_map(|(_, t)| match t {
            Tile::Image(i) => Some((i.width, i.height)),
            Tile::Refused(_) => None,
        })
        .context("no scheme could render this camera path")?;
    let scale = if tw >= 480 { 2 } else { 1 };
    let label_h = CELL_H * scale + 4;
    let gap = 4;
    let width = tiles.len() as u32 * (tw + gap) + gap;
    let height = 2 * (th + label_h) + 3 * gap;
    let mut rgb = vec![24u8; (width * height * 3) as usize];
    let reference = tiles.iter().find_map(|(s, t)| match t {
        Tile::Image(i) if *s == reference => Some(i),
        _ => None,
    });
    let white = [235, 235, 235];
    let cols = (tw / (CELL_W * scale)).max(1) as usize;
    for (k, (scheme, tile)) in tiles.iter().enumerate() {
        let x0 = gap + k as u32 * (tw + gap);
        let y_img = gap + label_h;
        let y_diff_label = y_img + th + gap;
        let y_diff = y_diff_label + label_h;
        draw_text(
            &mut rgb,
            width,
            height,
            (x0, gap + 2),
            scale,
            scheme.name(),
            white,
        );
        match tile {
            Tile::Refused(why) => {
                for y in y_img..y_img + th {
                    for x in x0..x0 + tw {
                        let o = ((y * width + x) * 3) as usize;
                        rgb[o..o + 3].copy_from_slice(&[70, 16, 16]);
                    }
                }
                let lines = wrap(&format!("cannot: {why}"), cols);
                for (i, l) in lines.iter().enumerate() {
                    let y = y_img + 4 + i as u32 * CELL_H * scale;
                    draw_text(&mut rgb, width, height, (x0 + 2, y), scale, l, white);
                }
            }
            Tile::Image(img) => {
                for y in 0..th {
                    for x in 0..tw {
                        let p = img.rgb[(y * img.width + x) as usize];
                        let o = (((y_img + y) * width + x0 + x) * 3) as usize;
                        for c in 0..3 {
                            rgb[o + c] = srgb8(p[c]);
                        }
                        if let Some(r) = reference {
                            let q = r.rgb[(y * r.width + x) as usize];
                            let o = (((y_diff + y) * width + x0 + x) * 3) as usize;
                            for c in 0..3 {
                                // Unclamped: a difference in an emitter or a sky
                                // above 1 shows; srgb8 clamps the display only.
                                let d = (p[c] - q[c]).abs();
                                rgb[o + c] = srgb8(d * DIFF_GAIN);
                            }
                        }
                    }
                }
                if let Some(r) = reference {
                    let label = format!("diff x{DIFF_GAIN} rmse {:.4}", rmse(img, r));
                    draw_text(
                        &mut rgb,
                        width,
                        height,
                        (x0, y_diff_label + 2),
                        scale,
                        &label,
                        white,
                    );
                }
            }
        }
    }
    Ok(Picture { width, height, rgb })
}

/// Write the picture as a PNG, whole or not at all ([`write_atomic`]).
///
/// # Errors
/// When encoding or writing fails (the message names the file).
pub fn write_png_atomic(p: &Picture, out: &Path) -> Result<()> {
    write_atomic(out, |tmp| {
        image::save_buffer_with_format(
            tmp,
            &p.rgb,
            p.width,
            p.height,
            image::ExtendedColorType::Rgb8,
            image::ImageFormat::Png,
        )
        .map_err(|e| format!("writing the grid: {e}"))
    })
    .map_err(anyhow::Error::new)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn img(w: u32, h: u32, v: f32) -> Image {
        Image {
            width: w,
            height: h,
            rgb: vec![[v; 3]; (w * h) as usize],
            depth: vec![f32::INFINITY; (w * h) as usize],
            primitive: vec![u32::MAX; (w * h) as usize],
        }
    }

    #[test]
    fn rmse_of_constant_images() {
        assert_eq!(rmse(&img(4, 3, 0.5), &img(4, 3, 0.5)), 0.0);
        assert!((rmse(&img(4, 3, 0.5), &img(4, 3, 0.25)) - 0.25).abs() < 1e-7);
    }

    #[test]
    fn grid_has_a_column_a_scheme_and_shows_differences() {
        let tiles = vec![
            (Scheme::MatrixLerp, Tile::Image(img(20, 10, 1.0))),
            (Scheme::TrsSlerp, Tile::Image(img(20, 10, 0.0))),
            (Scheme::Alexa, Tile::Refused("180 degree key".into())),
        ];
        let p = compose(&tiles, Scheme::TrsSlerp).unwrap();
        assert_eq!(p.width, 3 * 24 + 4);
        let px = |x: u32, y: u32| &p.rgb[((y * p.width + x) * 3) as usize..][..3];
        let label_h = CELL_H + 4;
        let y_img = 4 + label_h;
        let y_diff = y_img + 10 + 4 + label_h;
        assert_eq!(px(4 + 10, y_img + 5), [255, 255, 255]); // matrix-lerp's render
        assert_eq!(px(4 + 10, y_diff + 5), [255, 255, 255]); // |1 − 0|·gain, clamped
        assert_eq!(px(28 + 10, y_diff + 5), [0, 0, 0]); // the reference against itself
    }

    #[test]
    fn wrap_keeps_words_within_columns() {
        let l = wrap("alpha beta gamma delta", 11);
        assert_eq!(l, vec!["alpha beta", "gamma delta"]);
    }
}
