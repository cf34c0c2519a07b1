//! A rendered image, its 8-bit sRGB encoding and its RMSE, and the checks of the image
//! settings every renderer applies.

use shutter_core::scene::ImageSettings;

use crate::error::RenderError;

/// A rendered image: linear RGB, row-major from the top-left pixel.
#[derive(Clone, Debug, PartialEq)]
pub struct Image {
    /// Width in pixels.
    pub width: u32,
    /// Height in pixels.
    pub height: u32,
    /// Linear RGB, the mean of the pixel's samples.
    pub rgb: Vec<[f32; 3]>,
    /// Camera distance of sample 0's hit; `f32::INFINITY` on a miss.
    pub depth: Vec<f32>,
    /// Input index of the triangle sample 0 hit ([`crate::layout::MISS`] on a miss,
    /// [`crate::layout::LIGHT_HIT_BIT`] | light for an area light).
    pub primitive: Vec<u32>,
}

impl Image {
    /// A `width` × `height` image of black misses.
    pub fn empty(width: u32, height: u32) -> Image {
        let n = width as usize * height as usize;
        Image {
            width,
            height,
            rgb: vec![[0.0; 3]; n],
            depth: vec![f32::INFINITY; n],
            primitive: vec![crate::layout::MISS; n],
        }
    }
}

/// The sRGB transfer function (IEC 61966-2-1) of a linear value, clamped to [0, 1] (NaN
/// as 0), to 8 bits rounded to nearest.
pub fn srgb8(linear: f32) -> u8 {
    let x = if linear.is_nan() {
        0.0
    } else {
        linear.clamp(0.0, 1.0)
    };
    let s = if x <= 0.003_130_8 {
        12.92 * x
    } else {
        1.055 * x.powf(1.0 / 2.4) - 0.055
    };
    (s * 255.0 + 0.5).floor().clamp(0.0, 255.0) as u8
}

/// Root-mean-square difference of two images' linear RGB, unclamped (emitters and sky
/// above 1 count), over every channel of every pixel; 0 for empty images.
///
/// # Panics
/// When the images differ in size.
pub fn rmse(a: &Image, b: &Image) -> f64 {
    assert_eq!(
        (a.width, a.height),
        (b.width, b.height),
        "rmse of images of different sizes"
    );
    let sum: f64 = a
        .rgb
        .iter()
        .zip(&b.rgb)
        .flat_map(|(p, q)| (0..3).map(move |c| f64::from(p[c]) - f64::from(q[c])))
        .map(|d| d * d)
        .sum();
    (sum / (a.rgb.len() * 3).max(1) as f64).sqrt()
}

/// Check the settings of a render: a non-empty image of sane size and spp ≥ 1.
///
/// # Errors
/// `RenderError::Settings` saying which.
pub(crate) fn check_settings(s: &ImageSettings) -> Result<(), RenderError> {
    if s.width == 0 || s.height == 0 {
        return Err(RenderError::Settings(format!(
            "image size {}×{}: both must be ≥ 1",
            s.width, s.height
        )));
    }
    if s.spp == 0 {
        return Err(RenderError::Settings("spp must be ≥ 1".into()));
    }
    if u64::from(s.width) * u64::from(s.height) > u64::from(u32::MAX / 2) {
        return Err(RenderError::Settings(format!(
            "image size {}×{} is too large",
            s.width, s.height
        )));
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn srgb8_endpoints_and_the_linear_toe() {
        assert_eq!(srgb8(0.0), 0);
        assert_eq!(srgb8(1.0), 255);
        assert_eq!(srgb8(7.0), 255);
        assert_eq!(srgb8(-1.0), 0);
        assert_eq!(srgb8(f32::NAN), 0);
        // The linear toe: 12.92·x below 0.0031308.
        assert_eq!(srgb8(0.001), (12.92f32 * 0.001 * 255.0 + 0.5).floor() as u8);
        // Mid grey 0.5 → 0.7354 → 188 (IEC 61966-2-1).
        assert_eq!(srgb8(0.5), 188);
    }

    #[test]
    fn rmse_counts_values_above_one() {
        let mut a = Image::empty(2, 1);
        let mut b = Image::empty(2, 1);
        a.rgb[0] = [3.0, 3.0, 3.0];
        b.rgb[0] = [1.0, 1.0, 1.0];
        // Two channels-worth of pixels: 3 of 6 channels differ by 2.
        let want = (3.0 * 4.0 / 6.0f64).sqrt();
        assert!((rmse(&a, &b) - want).abs() < 1e-12);
        assert_eq!(rmse(&a, &a), 0.0);
    }
}
